//! The Rust twins with one directional light of unit intensity and no ambient equal the
//! project spec's seed formulas exactly (SPEC features 2-6), and light culling keeps the
//! main light and every light that can reach the scene.

use glam::Vec3;
use sumi_gbuffer::gpu_types::MaterialParams;
use sumi_gbuffer::scene::{Aabb, LightKind, Scene};
use sumi_gbuffer::upload::RampAtlas;
use sumi_gbuffer::{GBuffer, ShadingModel};
use sumi_toon::twin::{self, shade_pixel, LightingInputs};
use sumi_toon::{LightRig, RigLight};

fn pixel(model: ShadingModel, normal: Vec3) -> GBuffer {
    GBuffer {
        base_color: Vec3::new(0.8, 0.6, 0.5),
        ao: 0.9,
        normal,
        shading_model: model as u8,
        flags: 0,
        roughness: 0.5,
        metallic: 0.0,
        material_index: 0,
        shadow_mask: 0.7,
        face_sdf: 0.3,
        face_sdf_mirrored: 0.6,
        highlight_mask: 1.0,
        outline_id: 1,
        lines_mask: 0.0,
        hair_mask: 0.0,
        emission: glam::Vec3::ONE,
    }
}

fn material() -> MaterialParams {
    MaterialParams {
        toon: [0.25, 1.0, 0.05, 0.5],
        hair: [1.0, 16.0, 0.3, 0.5],
        rim: [0.2, 0.3, 0.4, 3.0],
        rim_params: [0.1, 1.0, 1.0 / 255.0, 0.0],
        head_front: [0.0, 0.0, 1.0, 0.0],
        head_right: [-1.0, 0.0, 0.0, 0.0],
        ..MaterialParams::default()
    }
}

fn shade(g: &GBuffer, l: Vec3, v: Vec3) -> Vec3 {
    let rig = LightRig::single(-l);
    let ramp = RampAtlas::build(&Scene::default());
    let params = rig.params(&Aabb::EMPTY);
    let lights = rig.light_data();
    let inputs = LightingInputs {
        lights: &lights,
        params: &params,
        ramp: &ramp,
        shadow_map: None,
        main_only: false,
    };
    shade_pixel(g, &material(), Vec3::ZERO, v, &inputs)
}

fn rim(n: Vec3, v: Vec3) -> Vec3 {
    let m = material();
    let mut r = (1.0 - n.dot(v).clamp(0.0, 1.0)).powf(m.rim[3]);
    if r < m.rim_params[0] {
        r = 0.0;
    }
    Vec3::new(m.rim[0], m.rim[1], m.rim[2]) * r
}

#[test]
fn body_is_the_seed_cel_formula() {
    let ramp = RampAtlas::build(&Scene::default());
    let n = Vec3::new(0.3, 0.5, 0.8).normalize();
    let v = Vec3::new(0.0, 0.2, 1.0).normalize();
    for l in [
        Vec3::new(0.5, 0.5, 0.7),
        Vec3::new(-0.8, 0.1, 0.2),
        Vec3::new(0.0, -1.0, 0.0),
    ] {
        let l = l.normalize();
        let g = pixel(ShadingModel::ToonBody, n);
        let half_lambert = n.dot(l) * 0.5 + 0.5;
        let light_with_ao = half_lambert * g.ao;
        let shadow = light_with_ao + (g.shadow_mask - light_with_ao) * 0.25;
        let want = g.base_color * ramp.sample(0, shadow) + rim(n, v);
        assert_eq!(shade(&g, l, v), want);
    }
}

#[test]
fn face_is_the_seed_sdf_formula_with_the_documented_sweep() {
    let ramp = RampAtlas::build(&Scene::default());
    let v = Vec3::Z;
    let n = Vec3::Z;
    for deg in [-150.0f32, -60.0, -5.0, 5.0, 60.0, 150.0] {
        let t = deg.to_radians();
        let l = Vec3::new(-t.sin(), 0.0, t.cos());
        let g = pixel(ShadingModel::ToonFace, n);
        let (sweep, mirrored) = twin::face_light(Vec3::Z, Vec3::NEG_X, l);
        assert!(
            (sweep - (1.0 - deg.abs() / 180.0)).abs() < 1e-5,
            "angle-linear sweep"
        );
        assert_eq!(
            mirrored,
            deg < 0.0,
            "mirrored for light from the head's left"
        );
        let map = if mirrored {
            g.face_sdf_mirrored
        } else {
            g.face_sdf
        };
        let smoothed = twin::smoothstep(map - 0.05, map + 0.05, sweep);
        let sdf_range = g.shadow_mask * smoothed;
        let shadow = sdf_range + (g.shadow_mask - sdf_range) * 0.25;
        let want = g.base_color * ramp.sample(0, shadow) + rim(n, v);
        assert!((shade(&g, l, v) - want).abs().max_element() < 1e-6);
    }
}

#[test]
fn hair_is_the_seed_blinn_phong_band() {
    let n = Vec3::new(0.1, 0.6, 0.8).normalize();
    let v = Vec3::Z;
    let l = Vec3::new(0.2, 0.7, 0.6).normalize();
    let g = pixel(ShadingModel::ToonHair, n);
    let diffuse = g.base_color * n.dot(l).max(0.0);
    let h = (l + v).normalize();
    let specular = 1.0 * n.dot(h).max(0.0).powf(16.0) * g.highlight_mask;
    let band = twin::smoothstep(0.3, 0.5, specular);
    let want = diffuse + Vec3::splat(band) + rim(n, v);
    assert!((shade(&g, l, v) - want).abs().max_element() < 1e-6);
}

#[test]
fn culling_keeps_the_main_light_and_lights_in_reach() {
    let bounds = Aabb {
        min: Vec3::splat(-1.0),
        max: Vec3::splat(1.0),
    };
    let point = |x: f32, range: Option<f32>| RigLight {
        kind: LightKind::Point,
        color: Vec3::ONE,
        intensity: 1.0,
        position: Vec3::new(x, 0.0, 0.0),
        direction: Vec3::NEG_Z,
        range,
    };
    let rig = LightRig {
        lights: vec![
            point(10.0, Some(2.0)),
            RigLight::directional(Vec3::NEG_Y, Vec3::ONE, 1.0),
            point(2.5, Some(2.0)),
            point(50.0, None),
            point(-9.0, Some(1.0)),
        ],
        main: Some(4),
        ..LightRig::default()
    };
    let culled = rig.culled(&bounds);
    let xs: Vec<f32> = culled.lights.iter().map(|l| l.position.x).collect();
    assert_eq!(
        xs,
        vec![0.0, 2.5, 50.0, -9.0],
        "out-of-reach lights dropped, order kept"
    );
    assert_eq!(
        culled.main,
        Some(3),
        "the main light survives and is re-indexed"
    );
}
