//! Role inference on synthetic scenes: a head node with parts on it, a body node with parts
//! on it, materials named in VRoid 0.x, VRoid 1.0 and other styles.

use super::*;
use crate::scene::{Head, Instance, Material, Node, Primitive, Scene, Trs, Vertex};
use glam::{Mat4, Vec3};

const BODY: usize = 1;
const HEAD: usize = 2;

/// A scene with a root, a body node at the origin and a head node at 1.5 m; `parts` are
/// (material name, on the head?, centre in world space).
fn scene(parts: &[(&str, bool, Vec3)], with_head: bool) -> Scene {
    let mut s = Scene::default();
    s.nodes.push(Node::new("root", None, Trs::default()));
    s.nodes.push(Node::new("body", Some(0), Trs::default()));
    let mut head = Node::new("J_Bip_C_Head", Some(BODY), Trs::default());
    head.world = Mat4::from_translation(Vec3::new(0.0, 1.5, 0.0));
    s.nodes.push(head);
    if with_head {
        s.heads.push(Head {
            name: "head".into(),
            node: HEAD,
            local_front: Vec3::Z,
            local_right: -Vec3::X,
        });
    }
    for (i, (name, on_head, centre)) in parts.iter().enumerate() {
        s.materials.push(Material {
            name: name.to_string(),
            ..Material::default()
        });
        let vertices = [Vec3::X, Vec3::Y, Vec3::Z]
            .iter()
            .map(|d| Vertex {
                position: (*centre + *d * 0.01).to_array(),
                normal: [0.0, 0.0, 1.0],
                ..Vertex::default()
            })
            .collect();
        s.primitives.push(Primitive {
            name: format!("part {i}"),
            vertices,
            indices: vec![0, 1, 2],
            material: i,
            ..Primitive::default()
        });
        s.instances.push(Instance {
            primitive: i,
            node: if *on_head { HEAD } else { BODY },
            world: Mat4::IDENTITY,
            skin: None,
        });
    }
    s
}

fn role_of(auto: &AutoLook, name: &str) -> Option<Role> {
    auto.materials.iter().find(|m| m.name == name).unwrap().role
}

#[test]
fn vroid_1_0_avatar_parts_get_their_roles() {
    let face = Vec3::new(0.0, 1.5, 0.08);
    let parts = [
        ("N00_000_00_Face_00_SKIN (Instance)", true, face),
        ("N00_000_00_FaceBrow_00_FACE (Instance)", true, face),
        ("N00_000_00_FaceEyelash_00_FACE (Instance)", true, face),
        ("N00_000_00_FaceMouth_00_FACE (Instance)", true, face),
        ("N00_000_00_EyeIris_00_EYE (Instance)", true, face),
        (
            "N00_000_00_HairBack_00_HAIR (Instance)",
            true,
            Vec3::new(0.0, 1.6, -0.05),
        ),
        (
            "N00_000_00_Body_00_SKIN (Instance)",
            false,
            Vec3::new(0.0, 1.0, 0.0),
        ),
        (
            "N00_002_03_Tops_01_CLOTH (Instance)",
            false,
            Vec3::new(0.0, 1.1, 0.0),
        ),
    ];
    let auto = AutoLook::infer(&scene(&parts, true));
    let expect = [
        Role::Face,
        Role::Eyebrow,
        Role::Eyelash,
        Role::Mouth,
        Role::Eye,
        Role::Hair,
        Role::Skin,
        Role::Cloth,
    ];
    for ((name, _, _), role) in parts.iter().zip(expect) {
        assert_eq!(
            role_of(&auto, name),
            Some(role),
            "{name}: {:?}",
            auto.materials
        );
    }
    assert!(auto.fallbacks().is_empty(), "{:?}", auto.fallbacks());
    let head = auto.head.as_ref().unwrap();
    assert_eq!(head.node, HEAD);
    let face_entry = auto.with_role(Role::Face).next().unwrap();
    assert_eq!(face_entry.evidence.head_share, Some(1.0));
    let c = face_entry.evidence.centroid.unwrap();
    assert!(
        c.z > 0.05 && c.y.abs() < 0.02,
        "face centroid in head space {c}"
    );
}

#[test]
fn vroid_0_x_names_get_their_roles() {
    let face = Vec3::new(0.0, 1.5, 0.08);
    let parts = [
        ("F00_000_00_Face_00", true, face),
        ("F00_000_00_FaceBrow_00", true, face),
        ("F00_000_00_EyeWhite_00", true, face),
        ("F00_000_Hair_00", true, face),
        ("F00_000_00_Body_00", false, Vec3::ZERO),
        ("F00_001_01_Bottoms_01", false, Vec3::ZERO),
    ];
    let auto = AutoLook::infer(&scene(&parts, true));
    let expect = [
        Role::Face,
        Role::Eyebrow,
        Role::Eye,
        Role::Hair,
        Role::Skin,
        Role::Cloth,
    ];
    for ((name, _, _), role) in parts.iter().zip(expect) {
        assert_eq!(role_of(&auto, name), Some(role), "{name}");
    }
}

#[test]
fn unknown_names_are_placed_by_geometry_or_reported() {
    let parts = [
        ("material 0", false, Vec3::ZERO),
        ("material 1", true, Vec3::new(0.0, 1.6, 0.0)),
    ];
    let auto = AutoLook::infer(&scene(&parts, true));
    assert_eq!(role_of(&auto, "material 0"), Some(Role::Cloth));
    let on_head = &auto.materials[1];
    assert_eq!(
        on_head.role, None,
        "a head part with no name is not guessed"
    );
    assert!(
        on_head.reason.contains("face, hair or accessory"),
        "{}",
        on_head.reason
    );
    assert!(auto
        .fallbacks()
        .iter()
        .any(|f| f.contains("material 1") && f.contains("authored")));
}

#[test]
fn names_that_contradict_the_geometry_are_reported() {
    // "Surface" contains "face" but sits on the body; "Shirt" sits wholly on the head; skin
    // may sit anywhere (ears, neck).
    let parts = [
        ("Surface", false, Vec3::ZERO),
        ("Shirt", true, Vec3::new(0.0, 1.5, 0.05)),
        ("Face", true, Vec3::new(0.0, 1.5, 0.05)),
        ("Skin", true, Vec3::new(0.0, 1.5, 0.05)),
    ];
    let auto = AutoLook::infer(&scene(&parts, true));
    assert_eq!(role_of(&auto, "Skin"), Some(Role::Skin));
    for name in ["Surface", "Shirt"] {
        let m = auto.materials.iter().find(|m| m.name == name).unwrap();
        assert_eq!(m.role, None, "{name}");
        assert!(m.reason.contains("disagree"), "{}", m.reason);
    }
    assert_eq!(role_of(&auto, "Face"), Some(Role::Face));
}

#[test]
fn two_named_roles_are_resolved_by_geometry_or_reported() {
    let parts = [
        // Hair and accessory both fit a head part: reported.
        ("HairRibbon", true, Vec3::new(0.0, 1.6, 0.0)),
        // Face and hair: on the body neither fits... only neither; on the head both fit.
        ("FaceHair", true, Vec3::new(0.0, 1.6, 0.0)),
        // Cloth and accessory on the body: both fit, reported.
        ("ShirtBadge", false, Vec3::ZERO),
    ];
    let auto = AutoLook::infer(&scene(&parts, true));
    for m in &auto.materials {
        assert_eq!(m.role, None, "{}: {}", m.name, m.reason);
        assert!(m.candidates.len() >= 2, "{:?}", m.candidates);
        assert!(m.reason.contains("ambiguous"), "{}", m.reason);
    }
}

#[test]
fn a_scene_without_a_head_says_which_features_fall_back() {
    let parts = [("Face", true, Vec3::ZERO), ("Hair", true, Vec3::ZERO)];
    let auto = AutoLook::infer(&scene(&parts, false));
    assert!(auto.head.is_err());
    // Names still decide without a head frame.
    assert_eq!(role_of(&auto, "Face"), Some(Role::Face));
    let fallbacks = auto.fallbacks();
    assert!(
        fallbacks
            .iter()
            .any(|f| f.starts_with("face shadow map") && f.contains("no head frame")),
        "{fallbacks:?}"
    );
    let text = write_look(
        &scene(&parts, false),
        &auto,
        &LookImages::default(),
        "x.gltf",
    );
    let value: toml::Value = toml::from_str(&text).unwrap();
    assert!(value.get("heads").is_none(), "{text}");
    let models: Vec<&str> = value["materials"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["model"].as_str().unwrap())
        .collect();
    assert_eq!(models, ["body", "hair"], "{text}");
}

#[test]
fn a_scene_without_a_face_material_says_so() {
    let parts = [("Hair", true, Vec3::ZERO), ("Tops", false, Vec3::ZERO)];
    let auto = AutoLook::infer(&scene(&parts, true));
    let fallbacks = auto.fallbacks();
    assert!(
        fallbacks
            .iter()
            .any(|f| f.contains("no material has the face role")),
        "{fallbacks:?}"
    );
}

#[test]
fn the_written_look_parses_and_names_every_decided_material() {
    let face = Vec3::new(0.0, 1.5, 0.08);
    let parts = [
        ("Face [main]*", true, face),
        ("Hair", true, face),
        ("FaceBrow", true, face),
        ("material 9", true, face),
    ];
    let s = scene(&parts, true);
    let auto = AutoLook::infer(&s);
    let mut images = LookImages::default();
    images.face_maps.insert(0, "face_map.png".into());
    images.hair_masks.insert(1, "hair \"band\".png".into());
    let text = write_look(&s, &auto, &images, "model.vrm");
    let value: toml::Value = toml::from_str(&text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    let materials = value["materials"].as_array().unwrap();
    assert_eq!(materials.len(), 3, "{text}");
    let pattern = materials[0]["match"].as_str().unwrap();
    let glob = globset::Glob::new(pattern).unwrap().compile_matcher();
    assert!(
        glob.is_match("Face [main]*") && !glob.is_match("Face m*"),
        "{pattern}"
    );
    assert_eq!(materials[0]["model"].as_str(), Some("face"));
    assert_eq!(materials[0]["head"].as_str(), Some(AUTO_HEAD));
    assert_eq!(
        materials[1]["highlight_mask"].as_str(),
        Some("hair \"band\".png")
    );
    assert_eq!(materials[2]["model"].as_str(), Some("eyebrow"));
    assert_eq!(value["heads"][0]["node"].as_str(), Some("J_Bip_C_Head"));
    assert!(text.contains("\"material 9\": no role"), "{text}");
}
