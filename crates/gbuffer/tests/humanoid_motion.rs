//! Humanoid motion on the shared avatars: built-in poses on VRM 0.x and 1.0, pose files,
//! expressions, lookAt and VRMA clips. CPU only; skipped when the shared assets are absent.

mod scene_support;
mod vrm_support;

use glam::{Mat4, Quat, Vec3};
use scene_support::{shared_assets, TempDir};
use sumi_gbuffer::scene::motion::{
    apply_expressions, avatar_frame, load_pose_file, look_at, HumanoidPose, MotionError, Pose,
    PoseFile,
};
use sumi_gbuffer::scene::{self, ExpressionOverride, HumanBone, Limits, Scene};

/// The VRMA clip.
const VRMA: &str = "three-vrm/test.vrma";
use vrm_support::*;

fn load(rel: &str) -> Option<Scene> {
    let path = shared_assets()?.join(rel);
    Some(scene::load(&path, None, &Limits::default()).unwrap_or_else(|e| panic!("{e}")))
}

fn bone_world(scene: &Scene, worlds: &[Mat4], bone: HumanBone) -> Vec3 {
    let node = scene.avatar.as_ref().unwrap().humanoid.node(bone).unwrap();
    worlds[node].w_axis.truncate()
}

/// How far each hand drops (metres) and how far that is along the arm's length, and the
/// hands' positions along the avatar's left after the A-pose.
fn apose_hands(scene: &Scene) -> [(f32, f32, f32); 2] {
    let rest = Pose::rest(scene);
    let rest_worlds = rest.world_transforms(scene);
    let mut posed = rest.clone();
    HumanoidPose::apose().apply(scene, &mut posed);
    let worlds = posed.world_transforms(scene);
    let left = avatar_frame(scene) * Vec3::X;
    let hips = bone_world(scene, &worlds, HumanBone::Hips);
    [
        (HumanBone::LeftUpperArm, HumanBone::LeftHand),
        (HumanBone::RightUpperArm, HumanBone::RightHand),
    ]
    .map(|(arm, hand)| {
        let length =
            (bone_world(scene, &rest_worlds, hand) - bone_world(scene, &rest_worlds, arm)).length();
        let before = bone_world(scene, &rest_worlds, hand);
        let after = bone_world(scene, &worlds, hand);
        let drop = before.y - after.y;
        (drop, drop / length, (after - hips).dot(left))
    })
}

#[test]
fn apose_lowers_both_hands_alike_on_vrm0_and_vrm1() {
    let (Some(godette), Some(vrm1)) = (load(GODETTE), load(VRM1)) else {
        return;
    };
    assert_eq!(godette.front, Vec3::NEG_Z);
    let expected = scene::motion::APOSE_ARM_DEGREES.to_radians().sin();
    for (name, scene) in [("godette", &godette), ("vrm1", &vrm1)] {
        let [left, right] = apose_hands(scene);
        for (side, (drop, ratio, _)) in [("left", left), ("right", right)] {
            assert!(drop > 0.05, "{name} {side} hand drops {drop} m");
            assert!(
                (ratio - expected).abs() < 0.15,
                "{name} {side} hand drops {ratio} of the arm's length, expected ~{expected}"
            );
        }
        assert!(
            left.2 > 0.1,
            "{name}: left hand on the avatar's left: {}",
            left.2
        );
        assert!(
            right.2 < -0.1,
            "{name}: right hand on the avatar's right: {}",
            right.2
        );
    }
}

#[test]
fn tpose_is_the_rest_pose() {
    let Some(scene) = load(GODETTE) else { return };
    let mut pose = Pose::rest(&scene);
    HumanoidPose::tpose().apply(&scene, &mut pose);
    assert_eq!(pose, Pose::rest(&scene));
}

#[test]
fn hips_translation_moves_the_hips_in_the_avatar_frame() {
    let (Some(godette), Some(vrm1)) = (load(GODETTE), load(VRM1)) else {
        return;
    };
    for scene in [&godette, &vrm1] {
        let rest = Pose::rest(scene);
        let before = bone_world(scene, &rest.world_transforms(scene), HumanBone::Hips);
        let mut pose = rest.clone();
        let offset = Vec3::new(0.1, 0.05, 0.2);
        HumanoidPose {
            rotations: Vec::new(),
            hips_translation: Some(offset),
        }
        .apply(scene, &mut pose);
        let after = bone_world(scene, &pose.world_transforms(scene), HumanBone::Hips);
        let moved = after - before;
        let expected = avatar_frame(scene) * offset;
        assert!((moved - expected).length() < 1e-4, "{moved} vs {expected}");
    }
}

fn sample_pose_file() -> PoseFile {
    let mut pose = HumanoidPose::apose();
    pose.rotations
        .push((HumanBone::Head, Quat::from_rotation_y(0.3)));
    pose.rotations.sort_by_key(|(b, _)| *b);
    pose.hips_translation = Some(Vec3::new(0.0, -0.05, 0.01));
    PoseFile {
        pose,
        expressions: vec![("blink".into(), 0.25), ("happy".into(), 1.0)],
    }
}

#[test]
fn pose_file_round_trips_through_toml_and_json() {
    let dir = TempDir::new("pose-round-trip");
    let file = sample_pose_file();
    let path = dir.write("pose.toml", file.to_toml());
    assert_eq!(load_pose_file(&path).unwrap(), file);
    let json = r#"{ "version": 1,
        "bones": { "leftUpperArm": { "euler": [0, 0, -45] }, "rightUpperArm": { "rotation": [0, 0, 0.38268343, 0.9238795] },
            "leftThumbIntermediate": { "euler": [0, 10, 0] } },
        "expressions": { "joy": 0.5 } }"#;
    let path = dir.write("pose.json", json);
    let read = load_pose_file(&path).unwrap();
    let apose = HumanoidPose::apose();
    for bone in [HumanBone::LeftUpperArm, HumanBone::RightUpperArm] {
        let (got, want) = (
            read.pose.rotation(bone).unwrap(),
            apose.rotation(bone).unwrap(),
        );
        assert!(
            got.dot(want).abs() > 1.0 - 1e-6,
            "{bone:?}: {got:?} vs {want:?}"
        );
    }
    // The 0.x thumb name is the 1.0 leftThumbProximal.
    assert!(read.pose.rotation(HumanBone::LeftThumbProximal).is_some());
    assert_eq!(read.expressions, vec![("joy".to_string(), 0.5)]);
}

#[test]
fn malformed_pose_files_are_one_line_errors_naming_file_and_key() {
    let dir = TempDir::new("pose-malformed");
    let cases: &[(&str, &str, &[&str])] = &[
        (
            "bones.toml",
            "[bones]\nleftArm = { euler = [0, 0, 1] }",
            &["bones.leftArm", "unknown bone"],
        ),
        ("top.toml", "pose = 1", &["pose", "unknown key"]),
        (
            "field.toml",
            "[bones]\nhips = { spin = 1 }",
            &["bones.hips.spin", "unknown key"],
        ),
        (
            "nan.toml",
            "[bones]\nhead = { rotation = [nan, 0, 0, 1] }",
            &["bones.head.rotation", "finite"],
        ),
        (
            "zero.toml",
            "[bones]\nhead = { rotation = [0, 0, 0, 0] }",
            &["bones.head.rotation", "zero"],
        ),
        (
            "long.toml",
            "[bones]\nhead = { rotation = [0, 0, 0, 2] }",
            &["bones.head.rotation", "unit"],
        ),
        (
            "both.toml",
            "[bones]\nhead = { rotation = [0, 0, 0, 1], euler = [0, 0, 0] }",
            &["bones.head", "not both"],
        ),
        (
            "move.toml",
            "[bones]\nhead = { translation = [0, 1, 0] }",
            &["bones.head.translation", "hips"],
        ),
        (
            "short.toml",
            "[bones]\nhead = { euler = [0, 1] }",
            &["bones.head.euler", "3 numbers"],
        ),
        (
            "weight.toml",
            "[expressions]\nhappy = 2.0",
            &["expressions.happy", "0..1"],
        ),
        ("version.toml", "version = 2", &["version"]),
        ("syntax.toml", "[bones\n", &["line 1"]),
        ("syntax.json", "{ \"bones\": ", &["JSON"]),
        ("pose.yaml", "bones: {}", &[".toml or .json"]),
    ];
    for (name, text, keywords) in cases {
        let path = dir.write(name, text);
        let message = match load_pose_file(&path) {
            Ok(p) => panic!("{name} loaded: {p:?}"),
            Err(e) => e.to_string(),
        };
        assert!(message.contains(name), "{name}: {message}");
        assert!(!message.contains('\n'), "{name}: one line: {message}");
        for k in *keywords {
            assert!(message.contains(k), "{name} lacks {k:?}: {message}");
        }
    }
    let big = dir.write("big.toml", vec![b'#'; 2 << 20]);
    let message = load_pose_file(&big).unwrap_err().to_string();
    assert!(
        message.contains("big.toml") && message.contains("cap"),
        "{message}"
    );
}

/// The cube (copied with the thumbnail the shared folder lacks) with every morphed node's
/// weights sized by hand (two targets per mesh) until the loader fills `Node::weights`.
fn cube() -> Option<(Scene, Pose)> {
    let source = shared_assets()?.join(CUBE);
    let dir = TempDir::new("motion-cube");
    let path = mutate_cube(&source, dir.path(), "cube.gltf", |_| {});
    let scene = scene::load(&path, None, &Limits::default()).unwrap_or_else(|e| panic!("{e}"));
    let mut pose = Pose::rest(&scene);
    for (w, node) in pose.weights.iter_mut().zip(&scene.nodes) {
        if node.mesh.is_some() && w.is_empty() {
            *w = vec![0.0; 2];
        }
    }
    Some((scene, pose))
}

fn weights(scene: &Scene, values: &[(&str, f32)], pose: &mut Pose) -> Result<(), MotionError> {
    let values: Vec<(String, f32)> = values.iter().map(|(n, w)| (n.to_string(), *w)).collect();
    apply_expressions(scene, &values, pose).map(|_| ())
}

#[test]
fn expressions_set_morph_weights_on_the_cube() {
    let Some((scene, mut pose)) = cube() else {
        return;
    };
    let (eye_l, eye_r, mouth) = (18, 20, 21);
    weights(&scene, &[("aa", 0.5), ("blink", 1.0)], &mut pose).unwrap();
    assert_eq!(pose.weights[mouth][1], 1.5, "aa: 0.5 × bind weight 3");
    assert_eq!(pose.weights[eye_l][1], -0.75);
    assert_eq!(pose.weights[eye_r][1], -0.75);
    // 0.x names are accepted, and expressions not named go back to 0.
    weights(&scene, &[("a", 1.0)], &mut pose).unwrap();
    assert_eq!(pose.weights[mouth][1], 3.0);
    assert_eq!(pose.weights[eye_l][1], 0.0);
    let message = weights(&scene, &[("wink", 1.0)], &mut pose)
        .unwrap_err()
        .to_string();
    assert!(
        message.contains("\"wink\"") && message.contains("blinkLeft"),
        "{message}"
    );
}

#[test]
fn is_binary_and_overrides_follow_the_spec() {
    let Some((mut scene, mut pose)) = cube() else {
        return;
    };
    let avatar = scene.avatar.as_mut().unwrap();
    let aa = avatar
        .expressions
        .iter()
        .position(|e| e.key() == "aa")
        .unwrap();
    avatar.expressions[aa].is_binary = true;
    avatar.expressions[aa].override_blink = ExpressionOverride::Block;
    weights(&scene, &[("aa", 0.4), ("blink", 1.0)], &mut pose).unwrap();
    assert_eq!(pose.weights[21][1], 0.0, "binary 0.4 is off");
    assert_eq!(pose.weights[18][1], -0.75, "and blocks nothing");
    weights(&scene, &[("aa", 0.6), ("blink", 1.0)], &mut pose).unwrap();
    assert_eq!(pose.weights[21][1], 3.0, "binary 0.6 is on");
    assert_eq!(pose.weights[18][1], 0.0, "blink blocked");
    let avatar = scene.avatar.as_mut().unwrap();
    avatar.expressions[aa].is_binary = false;
    avatar.expressions[aa].override_blink = ExpressionOverride::Blend;
    let values = vec![("aa".to_string(), 0.25), ("blink".to_string(), 1.0)];
    let applied = apply_expressions(&scene, &values, &mut pose).unwrap();
    assert_eq!(applied.blink, 0.75);
    assert!((pose.weights[18][1] - -0.75 * 0.75).abs() < 1e-6);
}

fn eye_normalized(scene: &Scene, pose: &Pose, bone: HumanBone) -> Quat {
    let rest = scene.avatar.as_ref().unwrap().humanoid.get(bone).unwrap();
    rest.normalized_local_rotation(pose.locals[rest.node].rotation)
}

#[test]
fn look_at_turns_the_cube_eyes_within_the_range_map() {
    let Some((scene, rest)) = cube() else { return };
    let avatar = scene.avatar.as_ref().unwrap();
    let head = avatar.humanoid.get(HumanBone::Head).unwrap();
    let origin = head
        .world
        .transform_point3(avatar.look_at.offset_from_head_bone);
    let mut pose = rest.clone();
    assert!(look_at(&scene, origin + scene.front * 2.0, &mut pose).is_empty());
    for eye in [HumanBone::LeftEye, HumanBone::RightEye] {
        let q = eye_normalized(&scene, &pose, eye);
        assert!(q.dot(Quat::IDENTITY).abs() > 1.0 - 1e-6, "{eye:?} {q:?}");
    }
    // 45° to the avatar's left: yaw 45 → 45/90 × outputScale 10 = 5°, both eyes.
    let left = avatar_frame(&scene) * Vec3::X;
    let mut pose = rest.clone();
    look_at(&scene, origin + (scene.front + left) * 2.0, &mut pose);
    for eye in [HumanBone::LeftEye, HumanBone::RightEye] {
        let q = eye_normalized(&scene, &pose, eye);
        let gaze = q * scene.front;
        assert!(gaze.dot(left) > 0.0, "{eye:?} looks left: {gaze}");
        let angle = gaze.angle_between(scene.front).to_degrees();
        assert!((angle - 5.0).abs() < 1e-3, "{eye:?} turns {angle}°");
    }
}

#[test]
fn vrma_extension_maps_bones_expressions_and_look_at() {
    let Some(assets) = shared_assets() else {
        return;
    };
    let clip = scene::load_vrma(&assets.join(VRMA), &Limits::default()).unwrap();
    assert_eq!(clip.bones.len(), 51);
    assert_eq!(clip.bones[0], (HumanBone::Hips, 0));
    assert!(clip.bones.contains(&(HumanBone::RightUpperArm, 25)));
    assert_eq!(clip.expressions, vec![("happy".to_string(), 51)]);
    assert_eq!(clip.look_at, Some(52));
    assert!(clip.scene.ignored_extensions.is_empty());
}

#[test]
fn malformed_vrma_extensions_name_the_field() {
    let Some(assets) = shared_assets() else {
        return;
    };
    let source = assets.join(VRMA);
    let dir = TempDir::new("vrma-malformed");
    type Edit = fn(&mut serde_json::Value);
    let cases: &[(&str, Edit, &[&str])] = &[
        (
            "node.vrma",
            |j| {
                j["extensions"]["VRMC_vrm_animation"]["humanoid"]["humanBones"]["hips"]["node"] =
                    999.into()
            },
            &["humanBones.hips.node", "out of range"],
        ),
        (
            "bone.vrma",
            |j| {
                j["extensions"]["VRMC_vrm_animation"]["humanoid"]["humanBones"]["tail"] =
                    serde_json::json!({ "node": 1 })
            },
            &["humanBones.tail", "unknown bone"],
        ),
        (
            "preset.vrma",
            |j| {
                j["extensions"]["VRMC_vrm_animation"]["expressions"]["preset"]["joy"] =
                    serde_json::json!({ "node": 51 })
            },
            &["expressions.preset.joy", "unknown preset"],
        ),
        (
            "version.vrma",
            |j| j["extensions"]["VRMC_vrm_animation"]["specVersion"] = "2.0".into(),
            &["specVersion"],
        ),
        (
            "none.vrma",
            |j| {
                j["extensions"]
                    .as_object_mut()
                    .unwrap()
                    .remove("VRMC_vrm_animation");
            },
            &["no VRMC_vrm_animation"],
        ),
    ];
    for (name, edit, keywords) in cases {
        let path = mutate_glb(&source, dir.path(), name, edit);
        scene_support::expect_error(scene::load_vrma(&path, &Limits::default()), name, keywords);
    }
}

/// The clip's float accessor `index` read straight from the GLB (for the check below while
/// the loader does not read animations yet).
fn accessor(glb: &Glb, index: usize) -> Vec<f32> {
    let a = &glb.json["accessors"][index];
    let view = &glb.json["bufferViews"][a["bufferView"].as_u64().unwrap() as usize];
    let width = match a["type"].as_str().unwrap() {
        "SCALAR" => 1,
        "VEC3" => 3,
        _ => 4,
    };
    let start =
        (view["byteOffset"].as_u64().unwrap_or(0) + a["byteOffset"].as_u64().unwrap_or(0)) as usize;
    let count = a["count"].as_u64().unwrap() as usize * width;
    glb.bin[start..start + 4 * count]
        .chunks(4)
        .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
        .collect()
}

/// The clip's first animation as the glTF loader will read it (LINEAR channels).
fn animation_by_hand(glb: &Glb) -> scene::Animation {
    let a = &glb.json["animations"][0];
    let mut channels = Vec::new();
    for c in a["channels"].as_array().unwrap() {
        let s = &a["samplers"][c["sampler"].as_u64().unwrap() as usize];
        let path = match c["target"]["path"].as_str().unwrap() {
            "rotation" => scene::ChannelPath::Rotation,
            _ => scene::ChannelPath::Translation,
        };
        channels.push(scene::Channel {
            node: c["target"]["node"].as_u64().unwrap() as usize,
            path,
            interpolation: scene::Interpolation::Linear,
            times: accessor(glb, s["input"].as_u64().unwrap() as usize),
            values: accessor(glb, s["output"].as_u64().unwrap() as usize),
            components: if path == scene::ChannelPath::Rotation {
                4
            } else {
                3
            },
        });
    }
    let duration = channels
        .iter()
        .map(|c| *c.times.last().unwrap())
        .fold(0.0, f32::max);
    scene::Animation {
        name: "clip".into(),
        channels,
        duration,
    }
}

/// End to end: the clip's right upper arm turns 90°; on Godette (VRM 0.x) the arm must point
/// where the clip's arm points, turned into her frame. Until the loader reads animations,
/// the clip's animation is read here by hand.
#[test]
fn vrma_onto_godette_moves_her_right_hand_where_the_clip_says() {
    let (Some(assets), Some(godette)) = (shared_assets(), load(GODETTE)) else {
        return;
    };
    let mut clip = scene::load_vrma(&assets.join(VRMA), &Limits::default()).unwrap();
    if clip.duration() == 0.0 {
        eprintln!("note: Scene::animations is empty; reading {VRMA}'s animation by hand");
        clip.animation = animation_by_hand(&read_glb(&assets.join(VRMA)));
    }
    assert_eq!(clip.duration(), 3.0);
    let clip_rest = Pose::rest(&clip.scene).world_transforms(&clip.scene);
    let rotation = |m: Mat4| m.to_scale_rotation_translation().1;
    let clip_at = |t: f32| {
        let mut pose = Pose::rest(&clip.scene);
        clip.animation.apply(t, &mut pose);
        let w = pose.world_transforms(&clip.scene);
        let dir = (w[27].w_axis - w[25].w_axis).truncate().normalize();
        // How the clip's upper arm turned from its rest, in world space.
        (dir, rotation(w[25]) * rotation(clip_rest[25]).inverse())
    };
    let rest_worlds = Pose::rest(&godette).world_transforms(&godette);
    let arm = godette
        .avatar
        .as_ref()
        .unwrap()
        .humanoid
        .node(HumanBone::RightUpperArm)
        .unwrap();
    let frame = avatar_frame(&godette);
    for t in [0.0, 0.25, 0.5, 0.75, 1.0, 2.0] {
        let sample = clip.sample(t, &godette);
        let mut pose = Pose::rest(&godette);
        sample.pose.apply(&godette, &mut pose);
        let w = pose.world_transforms(&godette);
        let hand = bone_world(&godette, &w, HumanBone::RightHand)
            - bone_world(&godette, &w, HumanBone::RightUpperArm);
        let (dir, turn) = clip_at(t);
        let want = frame * dir;
        let angle = hand.normalize().angle_between(want).to_degrees();
        assert!(angle < 10.0, "t = {t}: right arm {angle}° off the clip's");
        let turned = rotation(w[arm]) * rotation(rest_worlds[arm]).inverse();
        let want = frame * turn * frame.inverse();
        let off = turned.angle_between(want).to_degrees();
        assert!(
            off < 1.0,
            "t = {t}: the arm turned {off}° off the clip's turn"
        );
        if t == 0.5 {
            assert!(
                turn.angle_between(Quat::IDENTITY) > 1.5,
                "the clip turns 90° at 0.5 s"
            );
        }
        let left = bone_world(&godette, &w, HumanBone::LeftHand);
        let left_rest = bone_world(&godette, &rest_worlds, HumanBone::LeftHand);
        assert!(
            (left - left_rest).length() < 1e-4,
            "the left hand is not animated"
        );
    }
}
