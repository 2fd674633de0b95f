//! VRM avatars read from the shared test files: version, meta and licence, humanoid bones
//! with their rest pose, expressions with their binds, lookAt, firstPerson. CPU only.

mod scene_support;
mod vrm_support;

use glam::Quat;
use scene_support::{shared_assets, TempDir};
use sumi_gbuffer::scene::{
    self, AllowedUser, AnnotationTarget, Avatar, AvatarPermission, CommercialUsage, CreditNotation,
    ExpressionPreset, FirstPersonType, HumanBone, Licence, LicenseName, Limits, LookAtType,
    Modification, Scene, Usage, VrmVersion,
};
use vrm_support::*;

fn load(rel: &str) -> Option<Scene> {
    let path = shared_assets()?.join(rel);
    Some(scene::load(&path, None, &Limits::default()).unwrap_or_else(|e| panic!("{e}")))
}

fn avatar(scene: &Scene) -> &Avatar {
    scene.avatar.as_ref().expect("the file is a VRM avatar")
}

#[test]
fn godette_vrm0_meta_licence_and_bones() {
    let Some(scene) = load(GODETTE) else { return };
    let a = avatar(&scene);
    assert_eq!(
        a.version,
        VrmVersion::V0 {
            spec_version: "0.0".into()
        }
    );
    assert_eq!(a.meta.name, "Low-Poly Godette");
    assert_eq!(a.meta.version.as_deref(), Some("0.21"));
    assert_eq!(a.meta.authors, ["SirRichard94"]);
    assert_eq!(
        a.meta.contact.as_deref(),
        Some("https://github.com/SirRichard94/low-poly-godette")
    );
    assert_eq!(a.meta.references, ["Adapted to VRM by Lyuma"]);
    assert_eq!(a.meta.thumbnail_image, Some(1), "texture 4 → image 1");
    let Licence::V0(l) = &a.meta.licence else {
        panic!("0.x licence expected")
    };
    assert_eq!(l.allowed_user, Some(AllowedUser::Everyone));
    assert_eq!(l.violent_usage, Some(Usage::Allow));
    assert_eq!(l.sexual_usage, Some(Usage::Allow));
    assert_eq!(l.commercial_usage, Some(Usage::Allow));
    assert_eq!(l.license_name, Some(LicenseName::CcBy));
    assert_eq!(l.other_permission_url, None, "empty string reads as none");
    assert_eq!(l.other_license_url, None);
    assert_eq!(a.humanoid.bones.len(), 45);
    let hips = a.humanoid.get(HumanBone::Hips).expect("hips");
    assert_eq!(hips.node, 1);
    assert_eq!(a.humanoid.node(HumanBone::Spine), Some(2));
    assert_eq!(scene.spring_bones.group_count(), 3);
    // Each bone's rest pose is its node's transform.
    for b in &a.humanoid.bones {
        assert_eq!(b.world, scene.nodes[b.node].world, "{}", b.bone.name());
    }
    assert_eq!(scene.front, glam::Vec3::NEG_Z);
    assert!(!scene.ignored_extensions.iter().any(|e| e == "VRM"));
}

#[test]
fn godette_blend_shape_groups_are_vrm1_expressions() {
    let Some(scene) = load(GODETTE) else { return };
    let a = avatar(&scene);
    assert_eq!(a.expressions.len(), 17);
    use ExpressionPreset::*;
    for (preset, v0) in [
        (Neutral, "Neutral"),
        (Aa, "A"),
        (Ih, "I"),
        (Ou, "U"),
        (Ee, "E"),
        (Oh, "O"),
        (Blink, "Blink"),
        (Happy, "Joy"),
        (Angry, "Angry"),
        (Sad, "Sorrow"),
        (Relaxed, "Fun"),
        (LookUp, "LookUp"),
        (LookDown, "LookDown"),
        (LookLeft, "LookLeft"),
        (LookRight, "LookRight"),
        (BlinkLeft, "Blink_L"),
        (BlinkRight, "Blink_R"),
    ] {
        let x = a.preset(preset).unwrap_or_else(|| panic!("{preset:?}"));
        assert_eq!(x.name, v0);
    }
    let aa = a.expression("aa").expect("aa");
    assert_eq!(aa.morph_target_binds.len(), 1);
    let bind = aa.morph_target_binds[0];
    assert_eq!((bind.mesh, bind.node, bind.index), (0, None, 5));
    assert!((bind.weight - 1.0).abs() < 1e-6, "100 → 1");
    assert_eq!(a.preset(Blink).map(|x| x.morph_target_binds.len()), Some(2));
    assert_eq!(a.preset(Angry).map(|x| x.morph_target_binds.len()), Some(4));
    assert!(a.preset(Neutral).is_some_and(|x| x.bind_count() == 0));
    // lookAt and firstPerson from the 0.x firstPerson object.
    assert_eq!(a.look_at.kind, LookAtType::Expression);
    assert!((a.look_at.offset_from_head_bone.y - 0.146).abs() < 1e-6);
    assert_eq!(a.look_at.horizontal_outer.curve.len(), 3);
    assert!((a.look_at.vertical_up.output_scale - 2.9).abs() < 1e-6);
    assert_eq!(a.first_person.first_person_bone, Some(5));
    assert_eq!(a.first_person.annotations.len(), 2);
    assert_eq!(
        a.first_person.annotations[1].target,
        AnnotationTarget::Mesh(1)
    );
    assert_eq!(a.first_person.annotations[1].kind, FirstPersonType::Auto);
}

#[test]
fn vrm1_avatar_meta_and_53_bones() {
    let Some(scene) = load(VRM1) else { return };
    let a = avatar(&scene);
    assert_eq!(a.version, VrmVersion::V1);
    assert_eq!(a.meta.name, "VRMC_materials_mtoon UV Animation Test");
    assert_eq!(a.meta.authors, ["pixiv Inc."]);
    assert_eq!(a.meta.version.as_deref(), Some("v1.0.0"));
    let Licence::V1(l) = &a.meta.licence else {
        panic!("1.0 licence expected")
    };
    assert_eq!(l.avatar_permission, AvatarPermission::Everyone);
    assert_eq!(l.commercial_usage, CommercialUsage::Corporation);
    assert_eq!(l.credit_notation, CreditNotation::Unnecessary);
    assert_eq!(
        l.modification,
        Modification::AllowModificationRedistribution
    );
    assert!(l.allow_excessively_violent_usage && l.allow_excessively_sexual_usage);
    assert!(l.allow_political_or_religious_usage && l.allow_redistribution);
    assert!(!l.allow_antisocial_or_hate_usage);
    assert_eq!(l.license_url, "https://vrm.dev/licenses/1.0/");
    assert_eq!(a.humanoid.bones.len(), 53);
    assert_eq!(a.humanoid.node(HumanBone::Hips), Some(52));
    assert_eq!(a.humanoid.node(HumanBone::LeftThumbMetacarpal), Some(6));
    assert_eq!(a.humanoid.missing_optional(), 2, "jaw and upperChest");
    assert_eq!(scene.front, glam::Vec3::Z);
}

#[test]
fn three_vrm_cube_expressions_with_morph_binds() {
    let Some(dir) = shared_assets() else { return };
    let tmp = TempDir::new("vrm-cube");
    let path = mutate_cube(&dir.join(CUBE), tmp.path(), "cube.gltf", |_| {});
    let scene = scene::load(&path, None, &Limits::default()).unwrap_or_else(|e| panic!("{e}"));
    let a = avatar(&scene);
    assert_eq!(a.version, VrmVersion::V1);
    assert_eq!(a.meta.name, "Cube");
    assert_eq!(a.meta.thumbnail_image, Some(0));
    let Licence::V1(l) = &a.meta.licence else {
        panic!("1.0 licence expected")
    };
    assert_eq!(l.copyright_information.as_deref(), Some("pixiv Inc."));
    assert_eq!(a.humanoid.bones.len(), 17);
    assert_eq!(a.expressions.len(), 4);
    let aa = a.preset(ExpressionPreset::Aa).expect("aa");
    let bind = aa.morph_target_binds[0];
    assert_eq!((bind.node, bind.index), (Some(21), 1));
    assert_eq!(bind.weight, 3.0, "kept, with a warning (outside 0..1)");
    let blink = a.expression("blink").expect("blink");
    assert_eq!(blink.morph_target_binds.len(), 2);
    assert_eq!(blink.morph_target_binds[1].node, Some(20));
    assert_eq!(blink.morph_target_binds[1].weight, -0.75);
    assert!(!blink.is_binary);
    assert_eq!(a.look_at.kind, LookAtType::Bone);
    assert_eq!(
        a.look_at.offset_from_head_bone.to_array(),
        [0.0, 0.25, 0.01]
    );
    assert_eq!(a.look_at.horizontal_inner.map(45.0), 5.0);
    assert_eq!(a.first_person.annotations.len(), 4);
    assert_eq!(
        a.first_person.annotations[0].kind,
        FirstPersonType::ThirdPersonOnly
    );
    assert_eq!(scene.spring_bones.group_count(), 0);
}

#[test]
fn normalized_bone_rotations_reach_the_raw_bones() {
    let Some(scene) = load(VRM1) else { return };
    let a = avatar(&scene);
    for b in &a.humanoid.bones {
        let rest = b.raw_local_rotation(Quat::IDENTITY);
        assert!(rest.dot(b.rotation).abs() > 1.0 - 1e-5, "{}", b.bone.name());
        // A normalized rotation turns the bone about the same world axis: the bone's new
        // world rotation is the normalized rotation applied on top of its rest one.
        let n = Quat::from_rotation_z(0.4);
        let raw = b.raw_local_rotation(n);
        let parent = scene.nodes[b.node].parent.map_or(Quat::IDENTITY, |p| {
            scene.nodes[p].world.to_scale_rotation_translation().1
        });
        let world = parent * raw;
        assert!(
            world.dot(n * b.world_rotation).abs() > 1.0 - 1e-4,
            "{}",
            b.bone.name()
        );
        assert!(b.normalized_local_rotation(raw).dot(n).abs() > 1.0 - 1e-4);
    }
}

#[test]
fn unread_extensions_are_listed_not_fatal() {
    let Some(dir) = shared_assets() else { return };
    let tmp = TempDir::new("vrm-ignored");
    let path = mutate_glb(&dir.join(VRM1), tmp.path(), "ignored.vrm", |j| {
        let used = j["extensionsUsed"].as_array_mut().unwrap();
        used.push("VRMC_springBone_limit".into());
        used.push("EXT_not_read_by_sumi".into());
        used.push("VRMC_node_constraint".into());
    });
    let scene = scene::load(&path, None, &Limits::default()).unwrap();
    for ext in ["VRMC_springBone_limit", "EXT_not_read_by_sumi"] {
        assert!(
            scene.ignored_extensions.iter().any(|e| e == ext),
            "{:?}",
            scene.ignored_extensions
        );
    }
    assert!(!scene
        .ignored_extensions
        .iter()
        .any(|e| e == "VRMC_vrm" || e == "KHR_materials_unlit" || e == "VRMC_node_constraint"));
}
