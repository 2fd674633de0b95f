//! Behaviour of the toon lighting on purpose-built scenes: ramps set the band count, the
//! face shadow sweeps monotonically (mirrored for the mirrored light), the hair highlight
//! stays in its mask, the rim appears only above its threshold, directional + point + spot
//! lights each light where they should, and a caster throws a crisp shadow of its size.

mod common;

use common::lit::{render_lit, Lit};
use common::scenes::{horizontal_ramp, quad, scene_of, sphere};
use glam::{Vec3, Vec4};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::scene::{
    ImageData, LightKind, Material, RampRef, Scene, TextureRef, ToonMaterial, ToonModel,
};
use sumi_toon::{LightRig, LightingVariant, RigLight, ShadowSettings};

fn toon(model: ToonModel, edit: impl FnOnce(&mut ToonMaterial)) -> Material {
    let mut t = ToonMaterial::new(model);
    t.rim_color = Vec3::ZERO;
    edit(&mut t);
    Material {
        name: format!("{model:?}"),
        base_color_factor: Vec4::ONE,
        toon: Some(t),
        ..Material::default()
    }
}

fn lit(scene: &Scene, view: &View, rig: &LightRig) -> Lit {
    let device = common::validated_device();
    let out = render_lit(&device, scene, view, rig, LightingVariant::Fullscreen);
    common::assert_clean(&device);
    out
}

fn front_view(w: u32, h: u32) -> View {
    View::look_at(
        Vec3::new(0.0, 0.0, 4.0),
        Vec3::ZERO,
        40f32.to_radians(),
        w,
        h,
    )
}

/// A 1-row ramp of `colors` in equal hard steps.
fn stepped_ramp(colors: &[[u8; 3]]) -> ImageData {
    let width = 256u32;
    let rgba8 = (0..width)
        .flat_map(|x| {
            let c = colors[(x as usize * colors.len()) / width as usize];
            [c[0], c[1], c[2], 255]
        })
        .collect();
    ImageData {
        name: "ramp".into(),
        width,
        height: 1,
        rgba8,
    }
}

fn bands(colors: Option<&[[u8; 3]]>) -> usize {
    let images: Vec<ImageData> = colors.map(stepped_ramp).into_iter().collect();
    let has_ramp = !images.is_empty();
    let material = toon(ToonModel::Body, |t| {
        if has_ramp {
            t.ramp = Some(RampRef {
                texture: 0,
                row: 0,
                rows: 1,
            });
        }
    });
    let scene = scene_of(
        vec![sphere("s", Vec3::ZERO, 1.0, 48, 96, 0)],
        vec![material],
        images,
    );
    let out = lit(
        &scene,
        &front_view(200, 200),
        &LightRig::single(Vec3::new(-1.0, 0.0, -0.3)),
    );
    let mut counts: Vec<(Vec3, usize)> = Vec::new();
    let mut covered = 0;
    for p in out.hdr.iter().filter(|p| p.w > 0.0) {
        covered += 1;
        let c = p.truncate();
        match counts.iter_mut().find(|(k, _)| k.distance(c) < 0.02) {
            Some((_, n)) => *n += 1,
            None => counts.push((c, 1)),
        }
    }
    counts.iter().filter(|(_, n)| *n * 50 > covered).count()
}

#[test]
fn the_ramp_sets_the_number_of_bands() {
    assert_eq!(bands(None), 2, "the built-in ramp has two bands");
    let four = [
        [40, 40, 80],
        [100, 90, 140],
        [180, 170, 200],
        [255, 250, 240],
    ];
    assert_eq!(bands(Some(&four)), 4, "a four-step ramp gives four bands");
    let three = [[60, 40, 60], [160, 120, 140], [255, 240, 230]];
    assert_eq!(bands(Some(&three)), 3);
}

/// The first unlit column of the middle row of a face quad lit from angle `theta` (radians,
/// 0 = in front, positive towards the head's right = -X).
fn face_boundary(out: &Lit) -> Option<u32> {
    let y = out.height / 2;
    let row: Vec<f32> = (0..out.width)
        .map(|x| out.hdr[(y * out.width + x) as usize])
        .filter(|p| p.w > 0.0)
        .map(|p| p.x)
        .collect();
    let max = row.iter().copied().fold(0.0, f32::max);
    let min = row.iter().copied().fold(f32::INFINITY, f32::min);
    if max - min < 0.1 {
        return None;
    }
    let mid = (max + min) * 0.5;
    let first_lit = row[0] > mid;
    row.iter()
        .position(|&v| (v > mid) != first_lit)
        .map(|i| i as u32)
}

#[test]
fn the_face_shadow_sweeps_monotonically_and_mirrors() {
    let face = toon(ToonModel::Face, |t| {
        t.face_sdf = Some(TextureRef::default());
        t.sdf_smoothing = 0.01;
    });
    let scene = scene_of(
        vec![quad("face", Vec3::ZERO, [1.0, 1.0], 0)],
        vec![face],
        vec![horizontal_ramp("face map", 256, 4)],
    );
    let view = front_view(240, 240);
    let light = |deg: f32| {
        let t = deg.to_radians();
        // Direction the light travels: from (−sin t, 0, cos t) towards the face.
        LightRig::single(-Vec3::new(-t.sin(), 0.0, t.cos()))
    };
    let device = common::validated_device();
    let run = |deg: f32| {
        render_lit(
            &device,
            &scene,
            &view,
            &light(deg),
            LightingVariant::Fullscreen,
        )
    };
    let mut previous: Option<u32> = None;
    for deg in [30.0, 55.0, 80.0, 105.0, 130.0, 155.0] {
        let right = run(deg);
        let left = run(-deg);
        let b = face_boundary(&right).expect("a lit/shadow boundary crosses the face");
        let m = face_boundary(&left).expect("and for the mirrored light");
        let width = (0..right.width)
            .filter(|&x| right.hdr[((right.height / 2) * right.width + x) as usize].w > 0.0)
            .count() as u32;
        assert!(
            (b as i64 - (width - m) as i64).abs() <= 2,
            "at ±{deg}°: boundary {b} and mirrored {m} of {width}"
        );
        if let Some(p) = previous {
            assert!(
                b < p,
                "the boundary moves monotonically: {p} then {b} at {deg}°"
            );
        }
        previous = Some(b);
    }
    // Crossing the centre line: near the front almost all the face is lit from either
    // side, the unlit sliver is the same size on both sides, and it vanishes at 0°: no
    // seam and no flip.
    let unlit = |deg: f32| {
        let out = run(deg);
        let y = out.height / 2;
        let row: Vec<f32> = (0..out.width)
            .map(|x| out.hdr[(y * out.width + x) as usize])
            .filter(|p| p.w > 0.0)
            .map(|p| p.x)
            .collect();
        let max = row.iter().copied().fold(0.0, f32::max);
        (row.iter().filter(|&&v| v < max * 0.8).count(), row.len())
    };
    let (left, width) = unlit(-3.0);
    let (centre, _) = unlit(0.0);
    let (right, _) = unlit(3.0);
    assert_eq!(centre, 0, "all lit with the light in front");
    assert!(
        left * 50 <= width && right * 50 <= width,
        "slivers {left} and {right} of {width}"
    );
    assert!(
        left.abs_diff(right) <= 1,
        "symmetric across the centre line: {left} vs {right}"
    );
    common::assert_clean(&device);
}

#[test]
fn the_hair_highlight_stays_inside_its_mask() {
    let band_mask = ImageData {
        name: "band".into(),
        width: 4,
        height: 64,
        rgba8: (0..64u32)
            .flat_map(|y| {
                let v = if (24..40).contains(&y) { 255 } else { 0 };
                [[v, v, v, 255]; 4].into_iter().flatten()
            })
            .collect(),
    };
    let hair = |mask: bool| {
        toon(ToonModel::Hair, |t| {
            t.highlight_mask = mask.then(TextureRef::default);
            t.highlight_edges = [0.2, 0.3];
            t.shininess = 8.0;
        })
    };
    let view = front_view(200, 200);
    let rig = LightRig::single(Vec3::new(0.0, 0.0, -1.0));
    let with = lit(
        &scene_of(
            vec![sphere("h", Vec3::ZERO, 1.0, 48, 96, 0)],
            vec![hair(true)],
            vec![band_mask],
        ),
        &view,
        &rig,
    );
    let mut inside = 0;
    for i in 0..with.hdr.len() {
        if with.hdr[i].w == 0.0 {
            continue;
        }
        let g = with.gbuffer(i);
        let diffuse = g.base_color * g.normal.dot(Vec3::Z).max(0.0);
        let highlight = with.hdr[i].x - diffuse.x;
        if highlight > 0.05 {
            assert!(
                g.highlight_mask > 0.0,
                "highlight at pixel {i} outside the mask"
            );
            inside += 1;
        }
    }
    assert!(inside > 50, "the band shows ({inside} pixels)");
}

#[test]
fn the_rim_appears_only_above_its_threshold() {
    let rim = toon(ToonModel::Body, |t| {
        t.rim_color = Vec3::new(1.0, 0.0, 0.0);
        t.rim_exponent = 2.0;
        t.rim_threshold = 0.3;
    });
    let plain = toon(ToonModel::Body, |_| {});
    let view = front_view(200, 200);
    let rig = LightRig::single(Vec3::new(0.0, -0.3, -1.0));
    let sphere_of = |m: Material| {
        scene_of(
            vec![sphere("s", Vec3::ZERO, 1.0, 48, 96, 0)],
            vec![m],
            vec![],
        )
    };
    let with = lit(&sphere_of(rim), &view, &rig);
    let without = lit(&sphere_of(plain), &view, &rig);
    let (mut rim_pixels, mut checked) = (0, 0);
    for i in 0..with.hdr.len() {
        if with.hdr[i].w == 0.0 {
            continue;
        }
        let g = with.gbuffer(i);
        let v = (view.position - with.world(i)).normalize();
        let r = (1.0 - g.normal.dot(v).clamp(0.0, 1.0)).powf(2.0);
        let added = with.hdr[i].x - without.hdr[i].x;
        checked += 1;
        if r < 0.3 - 0.01 {
            assert!(
                added.abs() < 1e-3,
                "rim below the threshold at pixel {i} (rim {r})"
            );
        } else if r > 0.3 + 0.01 {
            assert!(
                added > 0.29,
                "no rim above the threshold at pixel {i} (rim {r}, added {added})"
            );
            rim_pixels += 1;
        }
    }
    assert!(
        rim_pixels > 100 && rim_pixels * 3 < checked,
        "a silhouette ring: {rim_pixels} of {checked}"
    );
}

#[test]
fn directional_point_and_spot_lights_each_light_their_part() {
    let floor = Material {
        name: "floor".into(),
        roughness_factor: 1.0,
        metallic_factor: 0.0,
        ..Material::default()
    };
    let mut plane = quad("floor", Vec3::ZERO, [3.0, 3.0], 0);
    for v in &mut plane.vertices {
        let p = v.position;
        v.position = [p[0], 0.0, -p[1]];
        v.normal = [0.0, 1.0, 0.0];
    }
    let scene = scene_of(vec![plane], vec![floor], vec![]);
    let view = View::look_at(
        Vec3::new(0.0, 5.0, 0.01),
        Vec3::ZERO,
        60f32.to_radians(),
        200,
        200,
    );
    let sun = RigLight::directional(Vec3::new(0.0, -1.0, 0.0), Vec3::ONE, 0.2);
    let point = RigLight {
        kind: LightKind::Point,
        color: Vec3::ONE,
        intensity: 2.0,
        position: Vec3::new(-1.5, 0.5, 0.0),
        direction: Vec3::NEG_Y,
        range: Some(2.5),
    };
    let spot_pos = Vec3::new(1.5, 2.0, 0.0);
    let spot = RigLight {
        kind: LightKind::Spot {
            inner_cone: 0.15,
            outer_cone: 0.3,
        },
        color: Vec3::ONE,
        intensity: 8.0,
        position: spot_pos,
        direction: Vec3::NEG_Y,
        range: None,
    };
    let rig_of = |lights: Vec<RigLight>| LightRig {
        lights,
        main: Some(0),
        ..LightRig::default()
    };
    let device = common::validated_device();
    let run = |lights| {
        render_lit(
            &device,
            &scene,
            &view,
            &rig_of(lights),
            LightingVariant::Fullscreen,
        )
    };
    let all = run(vec![sun, point, spot]);
    let no_point = run(vec![sun, spot]);
    let no_spot = run(vec![sun, point]);
    let sun_only = run(vec![sun]);
    let (mut spot_lit, mut point_lit) = (0, 0);
    for i in 0..all.hdr.len() {
        if all.hdr[i].w == 0.0 {
            continue;
        }
        let p = all.world(i);
        assert!(all.hdr[i].x >= sun_only.hdr[i].x - 1e-3, "lights only add");
        let spot_part = all.hdr[i].x - no_spot.hdr[i].x;
        let point_part = all.hdr[i].x - no_point.hdr[i].x;
        let cone = (p - spot_pos).normalize().angle_between(Vec3::NEG_Y);
        if cone > 0.3 + 0.01 {
            assert!(spot_part.abs() < 1e-3, "spot light outside its cone at {p}");
        } else if cone < 0.15 - 0.01 {
            assert!(
                spot_part > 0.5,
                "spot light missing inside its inner cone at {p}"
            );
            spot_lit += 1;
        }
        let d = p.distance(point.position);
        if d > 2.5 + 0.01 {
            assert!(
                point_part.abs() < 1e-3,
                "point light beyond its range at {p}"
            );
        } else if d < 1.0 {
            assert!(point_part > 0.1, "point light missing near it at {p}");
            point_lit += 1;
        }
    }
    assert!(
        spot_lit > 100 && point_lit > 100,
        "both lights cover pixels ({spot_lit}, {point_lit})"
    );
    common::assert_clean(&device);
}

#[test]
fn a_caster_throws_a_crisp_shadow_of_its_size() {
    let floor = Material {
        name: "floor".into(),
        roughness_factor: 1.0,
        metallic_factor: 0.0,
        ..Material::default()
    };
    let mut plane = quad("floor", Vec3::ZERO, [3.0, 3.0], 0);
    let mut caster = quad("caster", Vec3::ZERO, [0.5, 0.5], 0);
    for (quad, y) in [(&mut plane, 0.0), (&mut caster, 1.0)] {
        for v in &mut quad.vertices {
            let p = v.position;
            v.position = [p[0], y, -p[1]];
            v.normal = [0.0, 1.0, 0.0];
        }
    }
    let scene = scene_of(vec![plane, caster], vec![floor], vec![]);
    // Look from below the caster's edge so the floor under it is visible: a slanted view.
    let view = View::look_at(
        Vec3::new(0.0, 6.0, 3.0),
        Vec3::ZERO,
        50f32.to_radians(),
        256,
        256,
    );
    let mut rig = LightRig::single(Vec3::new(0.0, -1.0, 0.0));
    rig.shadows = Some(ShadowSettings {
        resolution: 1024,
        edge: 0.0,
        ..ShadowSettings::default()
    });
    let out = lit(&scene, &view, &rig);
    // Floor pixels (y = 0) in shadow: darker than half the lit floor.
    let (mut shadowed, mut soft) = (0, 0);
    for i in 0..out.hdr.len() {
        if out.hdr[i].w == 0.0 {
            continue;
        }
        let p = out.world(i);
        if p.y.abs() > 0.01 {
            continue;
        }
        let v = out.hdr[i].x;
        if v < 0.05 {
            shadowed += 1;
            assert!(
                p.x.abs() < 0.55 && p.z.abs() < 0.55,
                "shadow outside the caster's footprint at {p}"
            );
        } else if v < 0.95 {
            soft += 1;
        }
    }
    // The expected footprint: the 1 x 1 square under the caster, minus what the caster hides.
    let mut expected = 0;
    for i in 0..out.hdr.len() {
        let p = out.world(i);
        if out.hdr[i].w > 0.0 && p.y.abs() < 0.01 && p.x.abs() < 0.5 && p.z.abs() < 0.5 {
            expected += 1;
        }
    }
    assert!(
        expected > 200,
        "part of the footprint is visible ({expected} pixels)"
    );
    let ratio = shadowed as f32 / expected as f32;
    assert!(
        (0.9..=1.1).contains(&ratio),
        "shadow {shadowed} px for a {expected} px footprint"
    );
    assert!(
        soft * 10 < shadowed,
        "crisp edge: {soft} partly lit pixels for {shadowed} shadowed"
    );
}
