//! The MToon shading model on lavapipe against its Rust twin: lighting (main light with
//! shadows, additional point and spot lights, GI with equalization, rim mix, emission) in
//! every lighting variant, and the base pass's MToon terms (shade colour, parametric rim,
//! matcap, UV animation) decoded from the G-buffer.

mod common;

use common::lit::render_lit;
use common::scenes::{horizontal_ramp, quad, scene_of, sphere};
use glam::{Vec2, Vec3, Vec4};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::encoding::mtoon_rim_bound;
use sumi_gbuffer::scene::{MToonMaterial, Material, OutlineWidthMode, Scene, TextureRef};
use sumi_gbuffer::ShadingModel;
use sumi_toon::twin::mtoon::{animate_uv, matcap_uv, rim_term};
use sumi_toon::{LightRig, LightingVariant, ShadowSettings};

/// Relative bound of GPU against twin. llvmpipe decodes the sRGB base-colour target about
/// 0.15 % below the exact sRGB curve the twin uses (an unlit material shows it alone); MToon's
/// GI and light sum scale that to at most 0.25 % here.
const BOUND: f32 = 3e-3;

fn mtoon(name: &str, base: Vec4, t: MToonMaterial) -> Material {
    Material {
        name: name.into(),
        base_color_factor: base,
        mtoon: Some(t),
        ..Material::default()
    }
}

/// Four MToon spheres with different parameters on an MToon floor.
fn spheres() -> Scene {
    let soft = MToonMaterial {
        shade_color: Vec3::new(0.3, 0.15, 0.2),
        shading_toony: 0.5,
        shading_shift: -0.2,
        gi_equalization: 0.3,
        ..MToonMaterial::default()
    };
    let rim = MToonMaterial {
        shade_color: Vec3::new(0.2, 0.2, 0.4),
        rim_color: Vec3::new(0.8, 0.5, 0.2),
        rim_fresnel_power: 2.0,
        rim_lift: 0.1,
        rim_lighting_mix: 0.5,
        gi_equalization: 1.0,
        ..MToonMaterial::default()
    };
    let hard = MToonMaterial {
        shade_color: Vec3::new(0.5, 0.1, 0.1),
        shading_toony: 0.98,
        shading_shift: 0.3,
        gi_equalization: 0.0,
        rim_color: Vec3::splat(0.3),
        rim_lighting_mix: 0.0,
        outline_width_mode: OutlineWidthMode::ScreenCoordinates,
        outline_width: 0.002,
        ..MToonMaterial::default()
    };
    let mut glow = mtoon(
        "glow",
        Vec4::new(0.6, 0.8, 0.9, 1.0),
        MToonMaterial {
            shade_color: Vec3::new(0.1, 0.3, 0.4),
            ..MToonMaterial::default()
        },
    );
    glow.emissive_factor = Vec3::new(0.5, 0.2, 0.0);
    let floor = mtoon(
        "floor",
        Vec4::new(0.5, 0.5, 0.5, 1.0),
        MToonMaterial {
            shade_color: Vec3::splat(0.25),
            ..MToonMaterial::default()
        },
    );
    let mut floor_quad = quad("floor", Vec3::ZERO, [4.0, 4.0], 4);
    for v in &mut floor_quad.vertices {
        let p = v.position;
        v.position = [p[0], -0.9, -p[1]];
        v.normal = [0.0, 1.0, 0.0];
    }
    scene_of(
        vec![
            sphere("soft", Vec3::new(-2.1, 0.0, 0.0), 0.65, 24, 48, 0),
            sphere("rim", Vec3::new(-0.7, 0.0, 0.0), 0.65, 24, 48, 1),
            sphere("hard", Vec3::new(0.7, 0.0, 0.0), 0.65, 24, 48, 2),
            sphere("glow", Vec3::new(2.1, 0.0, 0.0), 0.65, 24, 48, 3),
            floor_quad,
        ],
        vec![
            mtoon("soft", Vec4::new(0.9, 0.7, 0.6, 1.0), soft),
            mtoon("rim", Vec4::new(0.7, 0.8, 0.6, 1.0), rim),
            mtoon("hard", Vec4::new(0.9, 0.9, 0.9, 1.0), hard),
            glow,
            floor,
        ],
        vec![],
    )
}

fn three_lights() -> LightRig {
    let mut rig = common::lit::three_lights();
    rig.ambient = Vec3::new(0.3, 0.32, 0.35);
    rig.ambient_ground = Some(Vec3::new(0.05, 0.04, 0.03));
    rig
}

fn view(width: u32, height: u32) -> View {
    View::look_at(
        Vec3::new(0.0, 1.0, 6.0),
        Vec3::new(0.0, -0.2, 0.0),
        45f32.to_radians(),
        width,
        height,
    )
}

#[test]
fn mtoon_lighting_matches_the_rust_twin_in_every_variant() {
    let device = common::validated_device();
    let scene = spheres();
    for variant in [
        LightingVariant::Fullscreen,
        LightingVariant::FullscreenUnified,
        LightingVariant::Compute,
    ] {
        let lit = render_lit(&device, &scene, &view(320, 160), &three_lights(), variant);
        let (worst, count, at) = lit.worst_error(Some(ShadingModel::MToon as u8));
        assert!(count > 10000, "{variant:?}: {count} MToon pixels");
        assert!(
            worst <= BOUND,
            "{variant:?}: GPU and twin differ by {worst} at pixel {at} (GPU {:?}, twin {:?})",
            lit.hdr[at],
            lit.twin(at)
        );
    }
    common::assert_clean(&device);
}

#[test]
fn mtoon_with_shadows_and_the_threejs_convention_matches_the_twin() {
    let device = common::validated_device();
    let scene = spheres();
    let mut rig = three_lights();
    rig.shadows = Some(ShadowSettings {
        resolution: 1024,
        ..ShadowSettings::default()
    });
    let lit = render_lit(
        &device,
        &scene,
        &view(320, 160),
        &rig,
        LightingVariant::Fullscreen,
    );
    rig.direct_over_pi = true;
    let dim = render_lit(
        &device,
        &scene,
        &view(320, 160),
        &rig,
        LightingVariant::Fullscreen,
    );
    for frame in [&lit, &dim] {
        let mut over = 0;
        let mut total = 0;
        for i in 0..frame.depth.len() {
            if let Some(want) = frame.twin(i) {
                total += 1;
                let e = (frame.hdr[i].truncate() - want).abs().max_element()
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
    }
    // The floor in front of the spheres is lit; the pi convention dims its direct light.
    let i = (150 * 320 + 160) as usize;
    let (a, b) = (lit.hdr[i].truncate(), dim.hdr[i].truncate());
    assert!(b.x < a.x * 0.8, "direct / pi is darker: {a} vs {b}");
    common::assert_clean(&device);
}

#[test]
fn mtoon_shading_shift_and_gi_equalization_change_the_picture() {
    let device = common::validated_device();
    let base = spheres();
    let lit = render_lit(
        &device,
        &base,
        &view(160, 80),
        &three_lights(),
        LightingVariant::Fullscreen,
    );
    let mut shifted = base.clone();
    let mut flat = base.clone();
    for m in &mut shifted.materials {
        if let Some(t) = m.mtoon.as_mut() {
            t.shading_shift -= 0.6;
        }
    }
    for m in &mut flat.materials {
        if let Some(t) = m.mtoon.as_mut() {
            t.gi_equalization = 1.0 - t.gi_equalization;
        }
    }
    let darker = render_lit(
        &device,
        &shifted,
        &view(160, 80),
        &three_lights(),
        LightingVariant::Fullscreen,
    );
    let other_gi = render_lit(
        &device,
        &flat,
        &view(160, 80),
        &three_lights(),
        LightingVariant::Fullscreen,
    );
    let sum = |f: &common::lit::Lit| f.hdr.iter().map(|p| p.x + p.y + p.z).sum::<f32>();
    assert!(sum(&darker) < sum(&lit) * 0.97, "a negative shift darkens");
    let changed = lit
        .hdr
        .iter()
        .zip(&other_gi.hdr)
        .filter(|(a, b)| (**a - **b).abs().max_element() > 0.01)
        .count();
    assert!(changed > 1000, "giEqualization changes {changed} pixels");
    for f in [&darker, &other_gi] {
        let (worst, _, at) = f.worst_error(Some(ShadingModel::MToon as u8));
        assert!(worst <= BOUND, "twin differs by {worst} at {at}");
    }
    common::assert_clean(&device);
}

/// A quad facing the camera with MToon `t` and the given textures.
fn facing_quad(t: MToonMaterial, base_texture: Option<TextureRef>, images: usize) -> Scene {
    let material = Material {
        name: "quad".into(),
        base_color_factor: Vec4::ONE,
        base_color_texture: base_texture,
        mtoon: Some(t),
        ..Material::default()
    };
    let images = (0..images)
        .map(|i| horizontal_ramp(&format!("ramp {i}"), 256, 4))
        .collect();
    scene_of(
        vec![quad("quad", Vec3::ZERO, [1.0, 1.0], 0)],
        vec![material],
        images,
    )
}

fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// The horizontal ramp's value at `u` (bilinear along x, clamped at the texel centres),
/// decoded as sRGB when `srgb`.
fn ramp_at(u: f32, srgb: bool) -> f32 {
    let p = (u.rem_euclid(1.0) * 256.0 - 0.5).clamp(0.0, 255.0);
    let (i, f) = (p.floor(), p.fract());
    let texel = |x: f32| {
        let v = (x as u32 * 255 / 255) as f32 / 255.0;
        if srgb {
            srgb_to_linear(v)
        } else {
            v
        }
    };
    texel(i) * (1.0 - f) + texel((i + 1.0).min(255.0)) * f
}

#[test]
fn mtoon_surface_terms_in_the_gbuffer_match_the_twin() {
    let device = common::validated_device();
    let scene = sphere_with_matcap();
    let v = View::look_at(
        Vec3::new(0.3, 0.4, 3.0),
        Vec3::ZERO,
        40f32.to_radians(),
        160,
        160,
    );
    let lit = render_lit(
        &device,
        &scene,
        &v,
        &three_lights(),
        LightingVariant::Fullscreen,
    );
    let t = scene.materials[0].mtoon.clone().unwrap_or_default();
    let bound = mtoon_rim_bound(t.matcap_factor, true, t.rim_color);
    let (mut worst_rim, mut worst_shade, mut count) = (0.0f32, 0.0f32, 0);
    for i in 0..lit.depth.len() {
        if lit.depth[i] >= 1.0 {
            continue;
        }
        let g = lit.gbuffer(i);
        let p = lit.world(i);
        let to_camera = (v.position - p).normalize();
        if g.normal.dot(to_camera) < 0.25 {
            continue; // grazing: the 12-bit normal moves the fresnel term too much
        }
        let n_view = (v.view.transform_vector3(g.normal)).normalize();
        let p_view = v.view.transform_point3(p);
        let muv = matcap_uv(n_view, -p_view.normalize());
        let matcap = Vec3::splat(ramp_at(muv.x, true));
        let want = rim_term(
            g.normal,
            to_camera,
            matcap,
            t.matcap_factor,
            t.rim_color,
            t.rim_fresnel_power,
            t.rim_lift,
        );
        worst_rim = worst_rim.max((g.mtoon_rim(bound) - want).abs().max_element());
        worst_shade = worst_shade.max((g.mtoon_shade() - t.shade_color).abs().max_element());
        count += 1;
    }
    assert!(count > 5000, "{count} pixels compared");
    assert!(worst_rim < 0.02, "rim term differs by {worst_rim}");
    assert!(worst_shade < 0.005, "shade colour differs by {worst_shade}");
    let (worst, _, at) = lit.worst_error(Some(ShadingModel::MToon as u8));
    assert!(
        worst <= BOUND,
        "lighting differs from the twin by {worst} at {at}"
    );
    common::assert_clean(&device);
}

fn sphere_with_matcap() -> Scene {
    let t = MToonMaterial {
        shade_color: Vec3::new(0.35, 0.2, 0.3),
        matcap_factor: Vec3::new(0.6, 0.5, 0.4),
        matcap_texture: Some(TextureRef::default()),
        rim_color: Vec3::new(0.2, 0.4, 0.9),
        rim_fresnel_power: 3.0,
        rim_lift: 0.05,
        ..MToonMaterial::default()
    };
    let material = mtoon("matcap", Vec4::new(0.8, 0.8, 0.8, 1.0), t);
    scene_of(
        vec![sphere("sphere", Vec3::ZERO, 1.0, 32, 64, 0)],
        vec![material],
        vec![horizontal_ramp("matcap", 256, 4)],
    )
}

#[test]
fn mtoon_uv_animation_scrolls_with_the_frame_time() {
    let device = common::validated_device();
    let t = MToonMaterial {
        uv_scroll_speed: Vec2::new(0.25, 0.0),
        ..MToonMaterial::default()
    };
    let scene = facing_quad(t, Some(TextureRef::default()), 1);
    let mut v = View::look_at(
        Vec3::new(0.0, 0.0, 2.0),
        Vec3::ZERO,
        60f32.to_radians(),
        128,
        128,
    );
    let still = render_lit(
        &device,
        &scene,
        &v,
        &LightRig::default(),
        LightingVariant::Fullscreen,
    );
    v.time = 1.0;
    let moved = render_lit(
        &device,
        &scene,
        &v,
        &LightRig::default(),
        LightingVariant::Fullscreen,
    );
    let row = 64 * 128;
    let (mut worst, mut count) = (0.0f32, 0);
    for x in 0..128 {
        let i = row + x;
        if still.depth[i] >= 1.0 {
            continue;
        }
        // The quad spans x = -1..1 at z = 0; its u is (x + 1) / 2.
        let p = still.world(i);
        let u = (p.x + 1.0) * 0.5;
        let want = ramp_at(
            animate_uv(Vec2::new(u, 0.5), Vec2::new(0.25, 0.0), 0.0, 1.0, 1.0).x,
            true,
        );
        let got = moved.gbuffer(i).base_color.x;
        let base_u = ramp_at(u, true);
        assert!(
            (still.gbuffer(i).base_color.x - base_u).abs() < 0.02,
            "unanimated at {x}"
        );
        if (0.02..0.73).contains(&u) {
            worst = worst.max((got - want).abs());
            count += 1;
        }
    }
    assert!(count > 40, "{count} pixels compared");
    assert!(worst < 0.02, "animated base colour differs by {worst}");
    common::assert_clean(&device);
}
