//! The demo character loads with sumi's scene loader, with the toon setup it was made with.

use glam::{Mat4, Vec3};
use std::collections::BTreeMap;
use sumi_gbuffer::scene::{self, LightKind, Limits, Projection, Scene, ToonModel};

fn load() -> (Scene, usize) {
    let bytes = sumi_demo_character::build().expect("the generator runs");
    // One folder per call: tests run in parallel threads of one process.
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("sumi-demo-load-{}-{call}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("demo.glb");
    std::fs::write(&path, &bytes).unwrap();
    let scene = scene::load(&path, None, &Limits::default()).expect("the loader accepts it");
    std::fs::remove_dir_all(&dir).ok();
    (scene, bytes.len())
}

#[test]
fn size_and_triangle_count_are_in_range() {
    let (scene, bytes) = load();
    assert!(bytes < 2 << 20, "GLB is {bytes} bytes, the budget is 2 MiB");
    let triangles: usize = scene.primitives.iter().map(|p| p.indices.len() / 3).sum();
    assert!(
        (3_000..=60_000).contains(&triangles),
        "{triangles} triangles"
    );
    let (_, stats) = sumi_demo_character::build_with_stats().unwrap();
    assert_eq!(stats.triangles, triangles);
    assert_eq!(stats.bytes, bytes);
}

#[test]
fn materials_carry_the_intended_toon_models() {
    let (scene, _) = load();
    let want = [
        ("Face", ToonModel::Face),
        ("Skin", ToonModel::Body),
        ("Eye", ToonModel::Body),
        ("Eyebrow", ToonModel::Eyebrow),
        ("Hair", ToonModel::Hair),
        ("Cloth", ToonModel::Body),
        ("Collar", ToonModel::Body),
        ("Ribbon", ToonModel::Body),
    ];
    assert_eq!(
        scene.materials.len(),
        want.len(),
        "no default material is needed"
    );
    for (name, model) in want {
        let m = &scene.materials[scene.material_by_name(name).expect(name)];
        let toon = m
            .toon
            .as_ref()
            .unwrap_or_else(|| panic!("{name} has no toon data"));
        assert_eq!(toon.model, model, "{name}");
        if model != ToonModel::Hair {
            let ramp = toon.ramp.unwrap_or_else(|| panic!("{name} has no ramp"));
            assert_eq!(ramp.rows, 4, "{name}");
        }
    }
    let face = scene.materials[scene.material_by_name("Face").unwrap()]
        .toon
        .clone()
        .unwrap();
    assert!(face.face_sdf.is_some() && face.shadow_mask.is_some() && face.lines_mask.is_some());
    assert_eq!(face.head.as_deref(), Some("head"));
    assert!(face.receives_hair_shadow && !face.hair_mask);
    let hair = scene.materials[scene.material_by_name("Hair").unwrap()]
        .toon
        .clone()
        .unwrap();
    assert!(hair.highlight_mask.is_some() && hair.hair_mask);
    let cloth = scene.materials[scene.material_by_name("Cloth").unwrap()]
        .toon
        .clone()
        .unwrap();
    assert!(cloth.ao.is_some() && cloth.shadow_mask.is_some() && cloth.shadow_mask_alpha > 0.0);
    // The ramp rows are those of the atlas: skin, hair, cloth, eye.
    let row = |name: &str| {
        scene.materials[scene.material_by_name(name).unwrap()]
            .toon
            .as_ref()
            .unwrap()
            .ramp
            .unwrap()
            .row
    };
    assert_eq!(
        [row("Face"), row("Eyebrow"), row("Cloth"), row("Eye")],
        [0, 1, 2, 3]
    );
}

#[test]
fn ramp_and_face_map_are_clamped_and_unmipmapped() {
    let (scene, _) = load();
    let toon = scene.materials[scene.material_by_name("Face").unwrap()]
        .toon
        .clone()
        .unwrap();
    for texture in [toon.ramp.unwrap().texture, toon.face_sdf.unwrap().texture] {
        let s = scene.textures[texture].sampler;
        assert_eq!(s.wrap_u, scene::Wrap::ClampToEdge);
        assert_eq!(s.wrap_v, scene::Wrap::ClampToEdge);
        assert_eq!(s.mipmap, None);
    }
}

#[test]
fn head_frame_follows_the_head_node() {
    let (scene, _) = load();
    assert_eq!(scene.heads.len(), 1);
    let head = &scene.heads[0];
    assert_eq!(head.name, "head");
    let node = scene.node_by_name("Head").expect("a Head node");
    assert_eq!(head.node, node);
    assert_eq!(node, sumi_demo_character::HEAD_NODE);
    let (front, right) = head.world_vectors(&scene.nodes[node].world);
    assert!((front - Vec3::Z).length() < 1e-6 && (right - Vec3::NEG_X).length() < 1e-6);
    let centre = scene.nodes[node].world.w_axis.truncate();
    assert!((centre - Vec3::new(0.0, 1.5, 0.0)).length() < 1e-6);
    // The face, eyes, brows and hair hang under the Head node.
    for name in ["Face", "Eyes", "Eyebrows", "Hair"] {
        let n = scene.node_by_name(name).unwrap();
        assert_eq!(scene.nodes[n].parent, Some(node), "{name}");
    }
}

#[test]
fn camera_and_light_rig_are_placed() {
    let (scene, _) = load();
    assert_eq!(scene.cameras.len(), 1);
    let cam = &scene.cameras[0];
    assert!(matches!(cam.projection, Projection::Perspective { .. }));
    // On +Z, looking down -Z at the head.
    let eye = cam.world.w_axis.truncate();
    let forward = cam.world.transform_vector3(Vec3::NEG_Z);
    assert!(eye.z > 1.0 && (forward - Vec3::NEG_Z).length() < 1e-6);
    let names: Vec<&str> = scene.lights.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(names, ["Key", "Fill", "Rim"]);
    for (l, want) in scene.lights.iter().zip(sumi_demo_character::LIGHTS) {
        assert_eq!(l.kind, LightKind::Directional);
        let d = Vec3::from_array(want.direction.map(|v| v as f32)).normalize();
        assert!(
            (l.direction - d).length() < 1e-5,
            "{}: {}",
            l.name,
            l.direction
        );
    }
    // The key comes from the front, above, on the character's right (-X).
    let key = -scene.lights[0].direction;
    assert!(key.z > 0.0 && key.y > 0.0 && key.x < 0.0);
    let rim = -scene.lights[2].direction;
    assert!(rim.z < 0.0, "the rim light is behind");
}

#[test]
fn bust_proportions() {
    let (scene, _) = load();
    let b = scene.bounds;
    let height = b.max.y - b.min.y;
    assert!((0.55..0.7).contains(&height), "bust height {height}");
    assert!(b.max.y > 1.6 && b.max.y < 1.7, "top {}", b.max.y);
    // Symmetric about x = 0.
    assert!((b.max.x + b.min.x).abs() < 1e-3);
    let _ = Mat4::IDENTITY;
}

#[test]
fn face_uvs_are_mirror_symmetric() {
    let (scene, _) = load();
    let face = scene
        .primitives
        .iter()
        .find(|p| scene.materials[p.material].name == "Face")
        .expect("a face primitive");
    // Index vertices by their quantised position, then look up every mirror image.
    let key = |p: [f32; 3]| {
        (
            (p[0] * 1e5).round() as i64,
            (p[1] * 1e5).round() as i64,
            (p[2] * 1e5).round() as i64,
        )
    };
    let by_pos: BTreeMap<_, [f32; 2]> = face
        .vertices
        .iter()
        .map(|v| (key(v.position), v.uv0))
        .collect();
    let mut checked = 0;
    for v in &face.vertices {
        let m = key([-v.position[0], v.position[1], v.position[2]]);
        let uv = by_pos
            .get(&m)
            .unwrap_or_else(|| panic!("no mirror image of {:?}", v.position));
        assert!((uv[0] - (1.0 - v.uv0[0])).abs() < 1e-5 && (uv[1] - v.uv0[1]).abs() < 1e-5);
        checked += 1;
    }
    assert!(checked > 1000);
}

#[test]
fn face_map_lights_the_side_the_light_comes_from() {
    // Sample the decoded face map at a cheek on each side of the face: light from the
    // head's +right side (the character's right, -X, smaller u) at 45 degrees from the front
    // lights the right cheek and leaves the left cheek's far side dark.
    let (scene, _) = load();
    let toon = scene.materials[scene.material_by_name("Face").unwrap()]
        .toon
        .clone()
        .unwrap();
    let image = &scene.images[scene.textures[toon.face_sdf.unwrap().texture].image];
    let sample = |x: f64, y: f64| {
        let uv = sumi_demo_character::head::face_uv(glam::DVec3::new(x, y, 0.0));
        let px = ((uv.x * image.width as f64) as usize).min(image.width as usize - 1);
        let py = ((uv.y * image.height as f64) as usize).min(image.height as usize - 1);
        image.rgba8[(py * image.width as usize + px) * 4] as f32 / 255.0
    };
    let sweep = 0.75; // 45 degrees from the front
    let right_cheek = sample(-0.05, -0.04);
    let left_cheek = sample(0.065, -0.04);
    assert!(right_cheek <= sweep, "right cheek {right_cheek}");
    assert!(left_cheek > sweep, "left cheek {left_cheek}");
    // The map grows from the right edge (lit early) to the left edge (lit last).
    let (a, b, c) = (sample(-0.07, 0.0), sample(0.0, 0.0), sample(0.07, 0.0));
    assert!(a < b && b < c, "{a} {b} {c}");
    // Just beyond the nose, the nose's shadow keeps texels dark longer than the same spot
    // higher up on the face.
    let beyond_nose = sample(0.004, sumi_demo_character::head::NOSE_TIP + 0.003);
    let forehead = sample(0.004, 0.04);
    assert!(
        beyond_nose > forehead + 0.05,
        "nose {beyond_nose} forehead {forehead}"
    );
}
