// The way data-set scripts use three-vrm (CharacterGen's Anime3D: colour, normal and depth
// per view): Godette at SIZE x SIZE from VIEWS orbit views, three renders per view (the MToon
// scene, then the scene with MeshNormalMaterial and MeshDepthMaterial overrides), each read
// back whole with readPixels, as a script saving the images must. Reports views per second
// over ROUNDS rounds after one warm-up round.
import * as THREE from 'three';
import { GLTFLoader } from 'three/addons/loaders/GLTFLoader.js';
import { VRMLoaderPlugin, VRMUtils } from '@pixiv/three-vrm';

const q = new URLSearchParams(location.search);
const SIZE = +(q.get('size') || 768);
const VIEWS = +(q.get('views') || 8);
const ROUNDS = +(q.get('rounds') || 3);
const AA = q.get('aa') === '1';
const result = { size: SIZE, views: VIEWS, rounds: ROUNDS, aa: AA };
window.__views = { done: false, result };

async function main() {
  const canvas = document.getElementById('c');
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: AA, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  renderer.setSize(SIZE, SIZE, false);
  renderer.outputColorSpace = THREE.SRGBColorSpace;
  const gl = renderer.getContext();
  const scene = new THREE.Scene();
  const light = new THREE.DirectionalLight(0xffffff, Math.PI);
  light.position.set(-0.5, 0.8, 0.6);
  scene.add(light, new THREE.AmbientLight(0xffffff, 0.3 * Math.PI));
  const loader = new GLTFLoader();
  loader.register((parser) => new VRMLoaderPlugin(parser));
  const gltf = await loader.loadAsync('/assets/Godette_vrm_v4.vrm');
  const vrm = gltf.userData.vrm;
  VRMUtils.rotateVRM0(vrm);
  vrm.update(0);
  scene.add(vrm.scene);
  scene.updateMatrixWorld(true);
  const box = new THREE.Box3().setFromObject(vrm.scene);
  const centre = box.getCenter(new THREE.Vector3());
  const radius = box.getBoundingSphere(new THREE.Sphere()).radius;
  const fov = 30;
  const distance = (radius * 1.05) / Math.sin(THREE.MathUtils.degToRad(fov / 2));
  const camera = new THREE.PerspectiveCamera(fov, 1, distance / 100, distance * 10);
  const overrides = [null, new THREE.MeshNormalMaterial(), new THREE.MeshDepthMaterial()];
  const pixels = new Uint8Array(SIZE * SIZE * 4);
  const round = () => {
    for (let v = 0; v < VIEWS; v++) {
      const yaw = (2 * Math.PI * v) / VIEWS, pitch = THREE.MathUtils.degToRad(15);
      camera.position.set(
        centre.x + distance * Math.sin(yaw) * Math.cos(pitch),
        centre.y + distance * Math.sin(pitch),
        centre.z + distance * Math.cos(yaw) * Math.cos(pitch),
      );
      camera.lookAt(centre);
      for (const m of overrides) {
        scene.overrideMaterial = m;
        renderer.render(scene, camera);
        gl.readPixels(0, 0, SIZE, SIZE, gl.RGBA, gl.UNSIGNED_BYTE, pixels);
      }
    }
    scene.overrideMaterial = null;
  };
  round();
  const times = [];
  for (let r = 0; r < ROUNDS; r++) {
    const t0 = performance.now();
    round();
    times.push(performance.now() - t0);
  }
  times.sort((a, b) => a - b);
  const median = times[Math.floor(times.length / 2)];
  result.roundMs = times;
  result.viewsPerSecond = (VIEWS * 1000) / median;
  result.renderer = gl.getParameter(gl.RENDERER);
}

main().then(() => { window.__views.done = true; }, (e) => {
  result.error = String(e && e.stack || e);
  window.__views.done = true;
});
