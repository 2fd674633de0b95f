//! The deform pass (GPU skinning and morph targets) against its Rust twin
//! (`scene::motion::deform`), on lavapipe with validation: a synthetic two-bone bar with
//! eight influences and sparse morph targets, morph weights 0 / 0.5 / 1, and `Fox.glb` at
//! three clip times.

mod common;

use common::posed::read_posed;
use common::{assert_clean, validated_device};
use glam::{Mat4, Quat, Vec3};
use sumi_core::graph::GraphExecutor;
use sumi_gbuffer::base_pass::BasePipelines;
use sumi_gbuffer::scene::motion::deform_instance;
use sumi_gbuffer::scene::{
    Aabb, Instance, Material, Mesh, MorphTarget, Node, Playback, Pose, Primitive, Scene, Skin,
    SkinWeights, Trs, Vertex,
};
use sumi_gbuffer::upload::GpuScene;

fn node(name: &str, parent: Option<usize>, translation: Vec3, children: Vec<usize>) -> Node {
    let rest = Trs {
        translation,
        ..Trs::IDENTITY
    };
    Node {
        children,
        ..Node::new(name, parent, rest)
    }
}

/// A bar along +Y from 0 to 2, bone 0 at the origin, bone 1 at y = 1 (child of bone 0).
/// Vertices below y = 1 follow bone 0, above it bone 1, at y = 1 half each; the last
/// vertex spreads over all eight influence slots. Two morph targets: one moves vertex 0
/// only (sparse), one moves every vertex along +X and tilts the normals.
fn two_bone_bar() -> Scene {
    let mut vertices = Vec::new();
    let mut joints = Vec::new();
    let mut weights = Vec::new();
    for k in 0..=4 {
        let y = k as f32 * 0.5;
        for x in [-0.1f32, 0.1] {
            vertices.push(Vertex {
                position: [x, y, 0.0],
                normal: [x.signum(), 0.0, 0.0],
                tangent: [0.0, 1.0, 0.0, 1.0],
                uv0: [x, y],
                uv1: [x, y],
                color: [1.0; 4],
            });
            let (j, w) = match k {
                0 | 1 => (
                    [0u16, 0, 0, 0, 0, 0, 0, 0],
                    [1.0f32, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                ),
                2 => (
                    [0, 1, 0, 0, 0, 0, 0, 0],
                    [0.5, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                ),
                _ => (
                    [1, 0, 0, 0, 0, 0, 0, 0],
                    [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
                ),
            };
            joints.push(j);
            weights.push(w);
        }
    }
    vertices.push(Vertex {
        position: [0.0, 1.5, 0.1],
        normal: [0.0, 0.0, 1.0],
        tangent: [1.0, 0.0, 0.0, -1.0],
        ..vertices[0]
    });
    joints.push([0, 1, 0, 1, 0, 1, 0, 1]);
    weights.push([0.125; 8]);
    let count = vertices.len();
    let mut bounds = Aabb::EMPTY;
    for v in &vertices {
        bounds.add_point(Vec3::from(v.position));
    }
    let mut sparse = vec![[0.0; 3]; count];
    sparse[0] = [0.0, 0.0, 1.0];
    let targets = vec![
        MorphTarget {
            positions: sparse,
            normals: Vec::new(),
            tangents: Vec::new(),
        },
        MorphTarget {
            positions: vec![[0.1, 0.0, 0.0]; count],
            normals: vec![[0.0, 0.5, 0.0]; count],
            tangents: vec![[0.2, 0.0, 0.0]; count],
        },
    ];
    let indices: Vec<u32> = (0..4u32)
        .flat_map(|k| {
            let a = k * 2;
            [a, a + 1, a + 3, a, a + 3, a + 2]
        })
        .chain([8, 9, 10])
        .collect();
    let primitive = Primitive {
        name: "bar".into(),
        vertices,
        indices,
        material: 0,
        bounds,
        skin: Some(SkinWeights { joints, weights }),
        targets,
    };
    let mut mesh_node = node("bar", None, Vec3::ZERO, Vec::new());
    mesh_node.mesh = Some(0);
    mesh_node.skin = Some(0);
    mesh_node.weights = vec![0.0, 0.0];
    let nodes = vec![
        node("bone 0", None, Vec3::ZERO, vec![1]),
        node("bone 1", Some(0), Vec3::Y, Vec::new()),
        mesh_node,
    ];
    let mut scene = Scene {
        primitives: vec![primitive],
        instances: vec![Instance {
            primitive: 0,
            node: 2,
            world: Mat4::IDENTITY,
            skin: Some(0),
        }],
        nodes,
        meshes: vec![Mesh {
            name: "bar".into(),
            primitives: vec![0],
            weights: vec![0.0, 0.0],
            target_names: vec!["push".into(), "shift".into()],
        }],
        materials: vec![Material::default()],
        bounds,
        ..Scene::default()
    };
    let worlds = Pose::rest(&scene).world_transforms(&scene);
    scene.skins = vec![Skin {
        name: "bar skin".into(),
        joints: vec![0, 1],
        inverse_bind: vec![worlds[0].inverse(), worlds[1].inverse()],
        skeleton: Some(0),
    }];
    scene
}

fn assert_matches(gpu: &[Vertex], twin: &[Vertex], what: &str) {
    assert_eq!(gpu.len(), twin.len(), "{what}: vertex count");
    for (i, (g, t)) in gpu.iter().zip(twin).enumerate() {
        let close =
            |a: &[f32], b: &[f32], tol: f32| a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol);
        assert!(
            close(&g.position, &t.position, 1e-4)
                && close(&g.normal, &t.normal, 1e-4)
                && close(&g.tangent, &t.tangent, 1e-4)
                && g.uv0 == t.uv0
                && g.color == t.color,
            "{what}: vertex {i}: GPU {g:?} vs twin {t:?}"
        );
    }
}

/// Poses `scene` with `pose` on the GPU and compares every deformed instance's posed vertices
/// with the twin's.
fn check_pose(
    device: &sumi_core::Device,
    executor: &mut GraphExecutor,
    gpu: &mut GpuScene,
    base: &BasePipelines,
    scene: &Scene,
    pose: &Pose,
    what: &str,
) -> Vec<Vertex> {
    gpu.set_pose(scene, pose).expect("set pose");
    let posed = read_posed(device, executor, gpu, base);
    let worlds = pose.world_transforms(scene);
    let deform = gpu.deform.as_ref().expect("deforms");
    for d in &deform.layout.instances {
        let twin = deform_instance(scene, d.instance, pose, &worlds);
        let at = d.job.dst as usize;
        assert_matches(
            &posed[at..at + twin.len()],
            &twin,
            &format!("{what}, instance {}", d.instance),
        );
    }
    posed
}

#[test]
fn two_bone_bar_skins_and_morphs_like_the_twin() {
    let device = validated_device();
    let scene = two_bone_bar();
    let mut gpu = GpuScene::upload(&device, &scene).expect("upload");
    let base = BasePipelines::new(&device, &gpu).expect("pipelines");
    let mut executor = GraphExecutor::new(&device).expect("executor");

    // Rest pose: skinning with the inverse bind matrices gives the bind pose back.
    let rest = Pose::rest(&scene);
    let posed = check_pose(
        &device,
        &mut executor,
        &mut gpu,
        &base,
        &scene,
        &rest,
        "rest",
    );
    for (p, v) in posed.iter().zip(&scene.primitives[0].vertices) {
        assert!((Vec3::from(p.position) - Vec3::from(v.position)).length() < 1e-5);
    }

    // Bone 1 turned 90° about +Z: the tip (0, 2) goes to (-1, 1); the joint vertices, half
    // on each bone, to the average of both.
    let mut pose = Pose::rest(&scene);
    pose.locals[1].rotation = Quat::from_rotation_z(std::f32::consts::FRAC_PI_2);
    let posed = check_pose(
        &device,
        &mut executor,
        &mut gpu,
        &base,
        &scene,
        &pose,
        "bent",
    );
    let tip = Vec3::from(posed[8].position);
    assert!(
        (tip - Vec3::new(-1.0, 0.9, 0.0)).length() < 1e-5,
        "tip {tip}"
    );
    let joint = Vec3::from(posed[4].position);
    // (-0.1, 1) on bone 0 stays; on bone 1 it goes to (0, 0.9): the mean is (-0.05, 0.95).
    assert!(
        (joint - Vec3::new(-0.05, 0.95, 0.0)).length() < 1e-5,
        "joint {joint}"
    );

    // Morph weights 0, 0.5 and 1 on top of the bend.
    for w in [0.0f32, 0.5, 1.0] {
        let mut morphed = pose.clone();
        morphed.weights[2] = vec![w, w];
        let posed = check_pose(
            &device,
            &mut executor,
            &mut gpu,
            &base,
            &scene,
            &morphed,
            &format!("morph {w}"),
        );
        // Vertex 0 (bone 0 only): p + w·(0, 0, 1) + w·(0.1, 0, 0).
        let expected = Vec3::new(-0.1 + 0.1 * w, 0.0, w);
        assert!((Vec3::from(posed[0].position) - expected).length() < 1e-5);
    }
    assert_clean(&device);
    drop((gpu, base, executor));
    common::drop_and_assert_clean(device);
}

#[test]
fn fox_matches_the_twin_at_three_clip_times() {
    let Some(assets) = common::gbuffer::shared_assets() else {
        return;
    };
    let device = validated_device();
    let scene = sumi_gbuffer::scene::load(
        &assets.join("gltf/Fox.glb"),
        None,
        &sumi_gbuffer::scene::Limits::default(),
    )
    .expect("Fox.glb loads");
    let mut gpu = GpuScene::upload(&device, &scene).expect("upload");
    let base = BasePipelines::new(&device, &gpu).expect("pipelines");
    let mut executor = GraphExecutor::new(&device).expect("executor");
    let clip = &scene.animations[0];
    let mut previous: Option<Vec<Vertex>> = None;
    for t in [0.1f32, 0.5, 1.7] {
        let mut pose = Pose::rest(&scene);
        clip.apply(Playback::Loop.clip_time(t, clip.duration), &mut pose);
        let posed = check_pose(
            &device,
            &mut executor,
            &mut gpu,
            &base,
            &scene,
            &pose,
            &format!("Fox at {t} s"),
        );
        if let Some(before) = previous.replace(posed.clone()) {
            assert_ne!(before, posed, "the fox moves between clip times");
        }
    }
    assert_clean(&device);
    drop((gpu, base, executor));
    common::drop_and_assert_clean(device);
}
