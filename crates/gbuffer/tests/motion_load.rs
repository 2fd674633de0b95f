//! Skins, morph targets and animations read from files, and the CPU reference
//! deformation: the shared Fox and VRM cube, synthetic files with hand-computed results,
//! and malformed files that must fail in one line naming the accessor or field. CPU only.

mod scene_support;
mod vrm_support;

use glam::{Mat4, Quat, Vec3};
use scene_support::*;
use serde_json::{json, Value};
use sumi_gbuffer::scene::motion::{deform_instance, deform_primitive, posed_bounds};
use sumi_gbuffer::scene::{self, Limits, Pose, Scene, SceneError};

/// A change to a test document, which may add accessors.
type Edit = Box<dyn FnOnce(&mut Value, &mut Builder)>;

fn load(path: &std::path::Path) -> Result<Scene, SceneError> {
    scene::load(path, None, &Limits::default())
}

fn close(a: [f32; 3], b: [f32; 3], eps: f32) -> bool {
    (Vec3::from_array(a) - Vec3::from_array(b)).length() <= eps
}

/// UNSIGNED_BYTE VEC4 joints.
fn joints(b: &mut Builder, values: &[[u8; 4]]) -> usize {
    let bytes: Vec<u8> = values.iter().flatten().copied().collect();
    b.raw(&bytes, 5121, values.len(), "VEC4", false)
}

/// A FLOAT MAT4 accessor.
fn mat4s(b: &mut Builder, ms: &[Mat4]) -> usize {
    let bytes: Vec<u8> = ms
        .iter()
        .flat_map(|m| m.to_cols_array())
        .flat_map(f32::to_le_bytes)
        .collect();
    b.raw(&bytes, 5126, ms.len(), "MAT4", false)
}

/// A skinned quad: node 0 places it with skin 0, whose joints are node 1 (at the origin)
/// and node 2 (at (0, 1, 0), rotated 90° about Z in the rest pose; bound unrotated).
/// Every vertex is weighted 0.25 on joint 0 through `WEIGHTS_0` and 0.25 on joint 1
/// through `WEIGHTS_1` (sum 0.5: renormalised to 0.5 / 0.5). `edit` may change the
/// document before it is written; `normals` false drops NORMAL (flat normals un-index it).
fn two_bone(normals: bool, edit: impl FnOnce(&mut Value, &mut Builder)) -> Value {
    let mut b = Builder::default();
    let (mut attributes, indices) = quad(&mut b);
    if !normals {
        attributes.as_object_mut().unwrap().remove("NORMAL");
    }
    attributes["JOINTS_0"] = json!(joints(&mut b, &[[0, 0, 0, 0]; 4]));
    attributes["WEIGHTS_0"] = json!(b.floats(&[0.25, 0.0, 0.0, 0.0].repeat(4), 4));
    attributes["JOINTS_1"] = json!(joints(&mut b, &[[1, 0, 0, 0]; 4]));
    attributes["WEIGHTS_1"] = json!(b.floats(&[0.25, 0.0, 0.0, 0.0].repeat(4), 4));
    let ibm = mat4s(
        &mut b,
        &[
            Mat4::IDENTITY,
            Mat4::from_translation(Vec3::new(0.0, -1.0, 0.0)),
        ],
    );
    let r = Quat::from_rotation_z(std::f32::consts::FRAC_PI_2).to_array();
    let mut doc = json!({
        "scene": 0,
        "scenes": [{"nodes": [0, 1]}],
        "nodes": [
            {"mesh": 0, "skin": 0},
            {"name": "A", "children": [2]},
            {"name": "B", "translation": [0.0, 1.0, 0.0], "rotation": r}
        ],
        "skins": [{"joints": [1, 2], "inverseBindMatrices": ibm, "skeleton": 1}],
        "meshes": [{"primitives": [{"attributes": attributes, "indices": indices}]}]
    });
    edit(&mut doc, &mut b);
    b.embed(doc)
}

#[test]
fn two_bones_blend_half_and_half_with_eight_influences() {
    let dir = TempDir::new("two-bone");
    let scene = load(&write_json(&dir, "skin.gltf", &two_bone(true, |_, _| {}))).unwrap();
    assert_eq!(scene.skins.len(), 1);
    assert_eq!(scene.skins[0].joints, [1, 2]);
    assert_eq!(scene.skins[0].skeleton, Some(1));
    assert_eq!(scene.instances[0].skin, Some(0));
    let weights = scene.primitives[0].skin.as_ref().expect("skin weights");
    for v in 0..4 {
        assert_eq!(weights.joints[v][0], 0);
        assert_eq!(weights.joints[v][4], 1, "joint 1 read from JOINTS_1");
        assert!((weights.weights[v][0] - 0.5).abs() < 1e-6, "renormalised");
        assert!((weights.weights[v][4] - 0.5).abs() < 1e-6);
    }
    // Joint B's matrix is T(0,1,0)·Rz(90°)·T(0,-1,0): (x, y) → (1 - y, 1 + x).
    let pose = Pose::rest(&scene);
    let worlds = pose.world_transforms(&scene);
    let out = deform_instance(&scene, 0, &pose, &worlds);
    let expected = [
        [0.5, 0.5, 0.0],
        [1.0, 1.0, 0.0],
        [0.5, 1.5, 0.0],
        [0.0, 1.0, 0.0],
    ];
    for (v, e) in out.iter().zip(expected) {
        assert!(close(v.position, e, 1e-5), "{:?} != {e:?}", v.position);
        assert!(close(v.normal, [0.0, 0.0, 1.0], 1e-5));
    }
    // Posed bounds follow the skinned vertices.
    let bounds = posed_bounds(&scene, &pose, &worlds);
    assert!(close(bounds.max.to_array(), [1.0, 1.5, 0.0], 1e-5));
}

#[test]
fn flat_normals_carry_skin_weights_with_the_vertices() {
    // Vertex 2 alone follows joint 1: un-indexed, every copy of it must still do so.
    let edit = |doc: &mut Value, b: &mut Builder| {
        let j = joints(b, &[[0, 0, 0, 0], [0, 0, 0, 0], [1, 0, 0, 0], [0, 0, 0, 0]]);
        let attributes = &mut doc["meshes"][0]["primitives"][0]["attributes"];
        attributes["JOINTS_0"] = json!(j);
        let attributes = attributes.as_object_mut().unwrap();
        attributes.remove("JOINTS_1");
        attributes.remove("WEIGHTS_1");
    };
    let dir = TempDir::new("flat-skin");
    let indexed = load(&write_json(&dir, "a.gltf", &two_bone(true, edit))).unwrap();
    let flat = load(&write_json(&dir, "b.gltf", &two_bone(false, edit))).unwrap();
    let pose = Pose::rest(&indexed);
    let worlds = pose.world_transforms(&indexed);
    let a = deform_instance(&indexed, 0, &pose, &worlds);
    let b = deform_instance(&flat, 0, &pose, &worlds);
    assert_eq!(b.len(), 6);
    for (k, i) in [0, 1, 2, 0, 2, 3].into_iter().enumerate() {
        assert!(close(a[i].position, b[k].position, 1e-6), "vertex {k}");
    }
    assert!(close(a[2].position, [0.0, 2.0, 0.0], 1e-5));
}

#[test]
fn skin_problems_name_the_accessor_or_field() {
    let dir = TempDir::new("skin-bad");
    let cases: Vec<(&str, Edit, Vec<&str>)> = vec![
        (
            "joint.gltf",
            Box::new(|doc, b| {
                let j = joints(b, &[[5, 0, 0, 0]; 4]);
                doc["meshes"][0]["primitives"][0]["attributes"]["JOINTS_1"] = json!(j);
            }),
            vec!["accessor", "JOINTS_1", "uses joint 5", "skin 0", "2 joints"],
        ),
        (
            "ibm.gltf",
            Box::new(|doc, b| {
                let ibm = mat4s(b, &[Mat4::IDENTITY]);
                doc["skins"][0]["inverseBindMatrices"] = json!(ibm);
            }),
            vec!["inverseBindMatrices", "count 1", "2 joints"],
        ),
        (
            "joints.gltf",
            Box::new(|doc, _| doc["skins"][0]["joints"] = json!([1, 9])),
            vec!["schema", "skins[0].joints[1]"],
        ),
        (
            "pair.gltf",
            Box::new(|doc, _| {
                let attributes = &mut doc["meshes"][0]["primitives"][0]["attributes"];
                attributes.as_object_mut().unwrap().remove("WEIGHTS_1");
            }),
            vec!["JOINTS_1", "no matching WEIGHTS_1"],
        ),
        (
            "nodeskin.gltf",
            Box::new(|doc, _| doc["nodes"][0]["skin"] = json!(3)),
            vec!["schema", "nodes[0].skin"],
        ),
    ];
    for (name, edit, keywords) in cases {
        let path = write_json(&dir, name, &two_bone(true, edit));
        let message = expect_error(load(&path), name, &keywords);
        assert_eq!(message.lines().count(), 1, "{message}");
    }
}

#[test]
fn a_mesh_without_its_skin_is_drawn_unskinned() {
    let dir = TempDir::new("unskinned");
    let doc = two_bone(true, |doc, _| {
        doc["nodes"][0].as_object_mut().unwrap().remove("skin");
    });
    let scene = load(&write_json(&dir, "noskin.gltf", &doc)).unwrap();
    assert_eq!(scene.instances[0].skin, None);
    assert!(scene.primitives[0].skin.is_none());
}

/// A quad mesh with one morph target moving vertex 2 by +1 in z through a sparse accessor
/// (no buffer view: zeros, then one substituted element).
fn sparse_morph(edit: impl FnOnce(&mut Value, &mut Builder)) -> Value {
    let mut b = Builder::default();
    let (attributes, indices) = quad(&mut b);
    let index_view = b.view(&2u16.to_le_bytes());
    let values: Vec<u8> = [0.0f32, 0.0, 1.0]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    let value_view = b.view(&values);
    b.accessors.push(json!({
        "componentType": 5126, "count": 4, "type": "VEC3",
        "sparse": {
            "count": 1,
            "indices": {"bufferView": index_view, "componentType": 5123},
            "values": {"bufferView": value_view}
        }
    }));
    let target = b.accessors.len() - 1;
    let mut doc = json!({
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{
            "name": "Face",
            "primitives": [{"attributes": attributes, "indices": indices,
                            "targets": [{"POSITION": target}]}],
            "weights": [0.5],
            "extras": {"targetNames": ["up"]}
        }]
    });
    edit(&mut doc, &mut b);
    b.embed(doc)
}

#[test]
fn sparse_morph_targets_displace_by_their_weight() {
    let dir = TempDir::new("sparse-morph");
    let scene = load(&write_json(&dir, "m.gltf", &sparse_morph(|_, _| {}))).unwrap();
    let target = &scene.primitives[0].targets[0];
    assert_eq!(target.positions[2], [0.0, 0.0, 1.0]);
    assert_eq!(target.positions[0], [0.0; 3]);
    assert!(target.normals.is_empty());
    assert_eq!(scene.meshes.len(), 1);
    assert_eq!(scene.meshes[0].weights, [0.5]);
    assert_eq!(scene.meshes[0].target_names, ["up"]);
    assert_eq!(
        scene.nodes[0].weights,
        [0.5],
        "node weights default to the mesh's"
    );
    let out = deform_primitive(&scene.primitives[0], &[0.5], None);
    assert_eq!(out[2].position, [1.0, 1.0, 0.5]);
    assert_eq!(out[1].position, [1.0, 0.0, 0.0]);
    // A sparse accessor costs no bytes, so displacements are capped by count.
    let limits = Limits {
        max_morph_values: 11,
        ..Limits::default()
    };
    let path = write_json(&dir, "m.gltf", &sparse_morph(|_, _| {}));
    let message = expect_error(
        scene::load(&path, None, &limits),
        "m.gltf",
        &["max_morph_values", "target 0 POSITION"],
    );
    assert_eq!(message.lines().count(), 1);
}

#[test]
fn morph_count_mismatches_are_errors_naming_the_mesh_or_node() {
    let dir = TempDir::new("morph-bad");
    let cases: Vec<(&str, Edit, Vec<&str>)> = vec![
        (
            "weights.gltf",
            Box::new(|doc, _| doc["meshes"][0]["weights"] = json!([0.5, 0.5])),
            vec!["mesh 0 (Face)", "weights has 2 entries", "1 morph targets"],
        ),
        (
            "prims.gltf",
            Box::new(|doc, _| {
                let mut second = doc["meshes"][0]["primitives"][0].clone();
                second.as_object_mut().unwrap().remove("targets");
                doc["meshes"][0]["primitives"]
                    .as_array_mut()
                    .unwrap()
                    .push(second);
            }),
            vec!["mesh 0 (Face)", "primitive 1 has 0 morph targets"],
        ),
        (
            "node.gltf",
            Box::new(|doc, _| doc["nodes"][0]["weights"] = json!([])),
            vec!["node 0", "weights has 0 entries", "1 morph targets"],
        ),
        (
            "count.gltf",
            Box::new(|doc, b| {
                let short = b.floats(&[0.0; 9], 3);
                doc["meshes"][0]["primitives"][0]["targets"][0]["NORMAL"] = json!(short);
            }),
            vec!["accessor", "target 0 NORMAL", "count 3", "POSITION's 4"],
        ),
    ];
    for (name, edit, keywords) in cases {
        let path = write_json(&dir, name, &sparse_morph(edit));
        let message = expect_error(load(&path), name, &keywords);
        assert_eq!(message.lines().count(), 1, "{message}");
    }
}

/// The two-bone file with one animation whose sampler input is `times` (and output fits
/// `path`), plus a morph-less node 3 for bad weights channels.
fn animated(times: &[f32], path: &str, node: usize) -> Value {
    two_bone(true, |doc, b| {
        let input = b.floats(times, 1);
        let dims = if path == "rotation" { 4 } else { 3 };
        let output = b.floats(&vec![0.0; times.len() * dims], dims);
        doc["nodes"]
            .as_array_mut()
            .unwrap()
            .push(json!({"name": "Empty"}));
        doc["scenes"][0]["nodes"] = json!([0, 1, 3]);
        doc["animations"] = json!([{
            "name": "Wave",
            "samplers": [{"input": input, "output": output}],
            "channels": [
                {"sampler": 0, "target": {"node": node, "path": path}},
                {"sampler": 0, "target": {"path": path}}
            ]
        }]);
    })
}

#[test]
fn animations_load_with_their_duration_and_skip_targetless_channels() {
    let dir = TempDir::new("anim");
    let path = write_json(
        &dir,
        "a.gltf",
        &animated(&[0.0, 0.5, 2.0], "translation", 2),
    );
    let scene = load(&path).unwrap();
    assert_eq!(scene.animations.len(), 1);
    let clip = &scene.animations[0];
    assert_eq!(clip.name, "Wave");
    assert_eq!(
        clip.channels.len(),
        1,
        "the channel without a node is skipped"
    );
    assert_eq!(clip.channels[0].node, 2);
    assert_eq!(clip.channels[0].components, 3);
    assert_eq!(clip.duration, 2.0);
    // Over the animation cap: a one-line error naming the limit.
    let limits = Limits {
        max_animation_values: 5,
        ..Limits::default()
    };
    let message = expect_error(
        scene::load(&path, None, &limits),
        "a.gltf",
        &["max_animation_values", "output"],
    );
    assert_eq!(message.lines().count(), 1);
}

#[test]
fn animation_problems_name_the_accessor_or_field() {
    let dir = TempDir::new("anim-bad");
    let cases: Vec<(&str, Value, Vec<&str>)> = vec![
        (
            "times.gltf",
            animated(&[0.0, 1.0, 1.0], "rotation", 2),
            vec![
                "accessor",
                "input of animation 0 (Wave) channel 0",
                "strictly increasing",
            ],
        ),
        (
            "negative.gltf",
            animated(&[-1.0, 1.0], "scale", 2),
            vec!["input", "negative time"],
        ),
        (
            "weights.gltf",
            animated(&[0.0, 1.0], "weights", 3),
            vec!["channel 0", "weights of node 3 (Empty)", "no morph targets"],
        ),
        (
            "node.gltf",
            animated(&[0.0, 1.0], "scale", 7),
            vec!["channel 0", "target node 7 does not exist"],
        ),
    ];
    for (name, doc, keywords) in cases {
        let path = write_json(&dir, name, &doc);
        let message = expect_error(load(&path), name, &keywords);
        assert_eq!(message.lines().count(), 1, "{message}");
    }
    // A rotation output of the wrong count.
    let mut doc = animated(&[0.0, 1.0], "rotation", 2);
    doc["animations"][0]["samplers"][0]["interpolation"] = json!("CUBICSPLINE");
    let path = write_json(&dir, "spline.gltf", &doc);
    expect_error(
        load(&path),
        "spline.gltf",
        &["output", "× 3 (CUBICSPLINE)", "need 24"],
    );
}

#[test]
fn vrm_cube_morph_weights_give_position_plus_weighted_delta() {
    let Some(assets) = shared_assets() else {
        return;
    };
    let tmp = TempDir::new("cube-morph");
    let cube = assets.join(vrm_support::CUBE);
    let path = vrm_support::mutate_cube(&cube, tmp.path(), "cube.gltf", |_| {});
    let scene = load(&path).unwrap();
    let mesh = &scene.meshes[0];
    assert_eq!(mesh.name, "Cube");
    assert_eq!(mesh.weights, [0.0, 0.0]);
    let primitive = &scene.primitives[mesh.primitives[0]];
    assert_eq!(primitive.targets.len(), 2);
    let raw = std::fs::read(tmp.path().join("cube_mesh_morph_x.bin")).unwrap();
    let dx: Vec<f32> = raw
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect();
    for w in [0.0, 0.5, 1.0] {
        let out = deform_primitive(primitive, &[w, 0.0], None);
        for (v, (rest, d)) in out.iter().zip(primitive.vertices.iter().zip(dx.chunks(3))) {
            let expected = Vec3::from_array(rest.position) + w * Vec3::from_slice(d);
            assert!(close(v.position, expected.to_array(), 1e-6));
        }
    }
}

#[test]
fn fox_skin_and_clips_deform_plausibly() {
    let Some(assets) = shared_assets() else {
        return;
    };
    let scene = load(&assets.join("gltf/Fox.glb")).unwrap();
    assert_eq!(scene.skins.len(), 1);
    assert_eq!(scene.skins[0].joints.len(), 24);
    let names: Vec<&str> = scene.animations.iter().map(|a| a.name.as_str()).collect();
    assert_eq!(names, ["Survey", "Walk", "Run"]);
    for clip in &scene.animations {
        assert!(
            clip.duration > 0.3 && clip.duration < 10.0,
            "{} lasts {}",
            clip.name,
            clip.duration
        );
    }
    let instance = scene
        .instances
        .iter()
        .position(|i| i.skin.is_some())
        .expect("a skinned instance");
    let inst = scene.instances[instance];
    let primitive = &scene.primitives[inst.primitive];
    let size = primitive.bounds.transformed(&inst.world).radius() * 2.0;

    // The rest pose is the bind pose: skinning reproduces the node-placed vertices.
    let rest = Pose::rest(&scene);
    let worlds = rest.world_transforms(&scene);
    let bind = deform_instance(&scene, instance, &rest, &worlds);
    for (v, r) in bind.iter().zip(&primitive.vertices) {
        let placed = inst.world.transform_point3(Vec3::from_array(r.position));
        assert!(
            close(v.position, placed.to_array(), 1e-3 * size),
            "{:?} != {placed:?}",
            v.position
        );
    }

    let center = scene.bounds.center();
    for clip in &scene.animations {
        for t in [0.1, 0.45, 0.8] {
            let mut pose = rest.clone();
            clip.apply(t * clip.duration, &mut pose);
            let worlds = pose.world_transforms(&scene);
            let out = deform_instance(&scene, instance, &pose, &worlds);
            let moved = out
                .iter()
                .zip(&bind)
                .map(|(a, b)| {
                    (Vec3::from_array(a.position) - Vec3::from_array(b.position)).length()
                })
                .fold(0.0f32, f32::max);
            assert!(moved > 1e-3 * size, "{} at {t}: nothing moved", clip.name);
            for v in &out {
                let p = Vec3::from_array(v.position);
                assert!(p.is_finite() && Vec3::from_array(v.normal).is_finite());
                assert!(
                    (p - center).length() < 2.0 * size,
                    "{} at {t}: {p}",
                    clip.name
                );
            }
            let bounds = posed_bounds(&scene, &pose, &worlds);
            assert!(!bounds.is_empty() && bounds.radius() < 2.0 * size);
        }
    }
}

#[test]
fn godette_reads_vrm0_target_names_and_skins_to_its_bind_pose() {
    let Some(assets) = shared_assets() else {
        return;
    };
    let scene = load(&assets.join(vrm_support::GODETTE)).unwrap();
    assert_eq!(scene.skins.len(), 1);
    let face = scene
        .meshes
        .iter()
        .find(|m| m.name == "FaceMesh")
        .expect("FaceMesh");
    assert_eq!(face.weights.len(), 15);
    // VRM 0.x writes the names in primitives[0].extras.targetNames.
    assert_eq!(face.target_names.len(), 15);
    assert_eq!(face.target_names[0], "HideHairBalls");
    let rest = Pose::rest(&scene);
    let worlds = rest.world_transforms(&scene);
    let size = scene.bounds.radius() * 2.0;
    for (i, inst) in scene.instances.iter().enumerate() {
        assert!(inst.skin.is_some(), "every Godette primitive is skinned");
        let primitive = &scene.primitives[inst.primitive];
        let out = deform_instance(&scene, i, &rest, &worlds);
        for (v, r) in out.iter().zip(&primitive.vertices) {
            let placed = inst.world.transform_point3(Vec3::from_array(r.position));
            assert!(close(v.position, placed.to_array(), 1e-3 * size));
        }
    }
}
