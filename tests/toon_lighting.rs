//! The toon lighting pass on lavapipe against its Rust twin, per shading model, with
//! directional, point and spot lights together; both the full-screen and the compute
//! variant; and with the main light's shadow map.

mod common;

use common::lit::{render_lit, three_lights};
use common::scenes::{horizontal_ramp, quad, scene_of, sphere};
use glam::{Vec3, Vec4};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::scene::{Material, Scene, TextureRef, ToonMaterial, ToonModel};
use sumi_gbuffer::ShadingModel;
use sumi_toon::{LightingVariant, ShadowSettings};

const BOUND: f32 = 2e-3;

fn toon(name: &str, model: ToonModel) -> Material {
    Material {
        name: name.into(),
        base_color_factor: Vec4::new(0.9, 0.7, 0.6, 1.0),
        toon: Some(ToonMaterial::new(model)),
        ..Material::default()
    }
}

/// Four spheres (default lit, toon body, toon face, toon hair) on a default-lit floor.
fn spheres() -> Scene {
    let mut face = toon("face", ToonModel::Face);
    if let Some(t) = face.toon.as_mut() {
        t.face_sdf = Some(TextureRef::default());
        t.sdf_smoothing = 0.05;
    }
    let lit = Material {
        name: "pbr".into(),
        base_color_factor: Vec4::new(0.8, 0.3, 0.2, 1.0),
        metallic_factor: 0.3,
        roughness_factor: 0.45,
        ..Material::default()
    };
    let floor = Material {
        name: "floor".into(),
        base_color_factor: Vec4::new(0.5, 0.5, 0.5, 1.0),
        metallic_factor: 0.0,
        roughness_factor: 0.8,
        ..Material::default()
    };
    let mut floor_quad = quad("floor", Vec3::ZERO, [4.0, 4.0], 4);
    for v in &mut floor_quad.vertices {
        let p = v.position;
        v.position = [p[0], -0.9, -p[1]];
        v.normal = [0.0, 1.0, 0.0];
    }
    scene_of(
        vec![
            sphere("pbr", Vec3::new(-2.1, 0.0, 0.0), 0.65, 24, 48, 0),
            sphere("body", Vec3::new(-0.7, 0.0, 0.0), 0.65, 24, 48, 1),
            sphere("face", Vec3::new(0.7, 0.0, 0.0), 0.65, 24, 48, 2),
            sphere("hair", Vec3::new(2.1, 0.0, 0.0), 0.65, 24, 48, 3),
            floor_quad,
        ],
        vec![
            lit,
            toon("body", ToonModel::Body),
            face,
            toon("hair", ToonModel::Hair),
            floor,
        ],
        vec![horizontal_ramp("face map", 64, 4)],
    )
}

fn view() -> View {
    View::look_at(
        Vec3::new(0.0, 1.0, 6.0),
        Vec3::new(0.0, -0.2, 0.0),
        45f32.to_radians(),
        320,
        160,
    )
}

/// Each lit shading model covers more than 1000 pixels of `lit` and agrees with the twin
/// within `BOUND` there (`label` names the case in the messages).
fn assert_every_model_matches(lit: &common::lit::Lit, label: &str) {
    for model in [
        ShadingModel::DefaultLit,
        ShadingModel::ToonBody,
        ShadingModel::ToonFace,
        ShadingModel::ToonHair,
    ] {
        let (worst, count, at) = lit.worst_error(Some(model as u8));
        assert!(count > 1000, "{label} {model:?}: {count} pixels covered");
        assert!(
            worst <= BOUND,
            "{label} {model:?}: GPU and twin differ by {worst} at pixel {at} (GPU {:?}, twin {:?})",
            lit.hdr[at],
            lit.twin(at)
        );
    }
}

#[test]
fn every_shading_model_matches_the_rust_twin_with_three_kinds_of_light() {
    let device = common::validated_device();
    let scene = spheres();
    for variant in [
        LightingVariant::Fullscreen,
        LightingVariant::FullscreenUnified,
        LightingVariant::Compute,
    ] {
        let lit = render_lit(&device, &scene, &view(), &three_lights(), variant);
        assert_every_model_matches(&lit, &format!("{variant:?}"));
    }
    common::assert_clean(&device);
}

/// The main light is lit before the loop over the others (outside its branch, which CPU
/// rasterisers would run once per light), and the GPU's light list puts it first: a rig
/// whose main light is last in its list must still match the twin.
#[test]
fn a_main_light_listed_last_matches_the_rust_twin() {
    let device = common::validated_device();
    let scene = spheres();
    let mut rig = three_lights();
    rig.lights.rotate_left(1);
    assert_eq!(
        rig.main_light(),
        Some(2),
        "the directional light is now last"
    );
    let lit = render_lit(&device, &scene, &view(), &rig, LightingVariant::Fullscreen);
    assert_every_model_matches(&lit, "main light last");
    common::assert_clean(&device);
}

/// A rig of one light draws with the pipelines compiled without the loop over the other
/// lights (`EXTRA_LIGHTS` off): a directional light alone and a point light alone still
/// match the twin, and a rig of three lights needs the loop.
#[test]
fn a_rig_of_one_light_matches_the_rust_twin() {
    let device = common::validated_device();
    let scene = spheres();
    let three = three_lights();
    assert!(three.has_lights_beyond_main());
    for kept in 0..2 {
        let mut rig = three.clone();
        rig.lights = vec![three.lights[kept]];
        rig.main = None;
        assert!(!rig.has_lights_beyond_main(), "light {kept} alone");
        let lit = render_lit(&device, &scene, &view(), &rig, LightingVariant::Fullscreen);
        assert_every_model_matches(&lit, &format!("light {kept} alone"));
    }
    common::assert_clean(&device);
}

#[test]
fn shadowed_frame_matches_the_rust_twin() {
    let device = common::validated_device();
    let scene = spheres();
    let mut rig = three_lights();
    rig.shadows = Some(ShadowSettings {
        resolution: 1024,
        ..ShadowSettings::default()
    });
    let lit = render_lit(&device, &scene, &view(), &rig, LightingVariant::Fullscreen);
    assert!(lit.shadow.is_some(), "the main light casts a shadow map");
    let mut over = 0;
    let mut total = 0;
    for i in 0..lit.depth.len() {
        if let Some(want) = lit.twin(i) {
            total += 1;
            let e = (lit.hdr[i].truncate() - want).abs().max_element()
                / want.abs().max_element().max(1.0);
            if e > BOUND {
                over += 1;
            }
        }
    }
    assert!(
        over * 1000 <= total * 2,
        "{over} of {total} pixels differ from the twin by more than {BOUND}"
    );
    common::assert_clean(&device);
}
