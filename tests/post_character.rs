//! Eyebrows through hair and the hair shadow on the face, on lavapipe, on purpose-built
//! quad scenes, against the Rust twins.

mod common;

use common::post_render::{render_post, PostFrame};
use common::post_scenes::toon;
use common::scenes::{quad, scene_of};
use glam::Vec3;
use sumi_gbuffer::camera::View;
use sumi_gbuffer::scene::{Scene, ToonModel};
use sumi_post::hair_shadow::hair_shadow_constants;
use sumi_post::twin::character::{eyebrow_covered, hair_shadow_amount};
use sumi_post::PostSettings;
use sumi_toon::LightRig;

const SKIN: Vec3 = Vec3::new(0.9, 0.75, 0.65);
const HAIR: Vec3 = Vec3::new(0.35, 0.25, 0.5);
const BROW_COLOR: Vec3 = Vec3::new(0.05, 0.05, 0.9);
const BROW_LINE: Vec3 = Vec3::new(1.0, 0.0, 1.0);

fn rig() -> LightRig {
    let mut rig = LightRig::single(Vec3::new(0.3, -0.4, -0.8));
    rig.ambient = Vec3::splat(0.4);
    rig
}

fn view() -> View {
    View::look_at(
        Vec3::new(0.0, 0.0, 3.0),
        Vec3::ZERO,
        40f32.to_radians(),
        400,
        300,
    )
}

/// Materials: 0 face, 1 eyebrow, 2 hair, 3 hair (second quad). No outlines.
fn materials() -> Vec<sumi_gbuffer::scene::Material> {
    let mut m = vec![
        toon("face", ToonModel::Face, SKIN, Vec3::ZERO, 0.0),
        toon(
            "brow",
            ToonModel::Eyebrow,
            Vec3::new(0.3, 0.2, 0.1),
            Vec3::ZERO,
            0.0,
        ),
        toon("hair near", ToonModel::Hair, HAIR, Vec3::ZERO, 0.0),
        toon("hair close", ToonModel::Hair, HAIR, Vec3::ZERO, 0.0),
    ];
    for material in &mut m {
        if let Some(t) = material.toon.as_mut() {
            t.outline = false;
        }
    }
    m
}

/// A brow quad 2 mm in front of a face quad; its left half is covered by a hair quad 6 cm
/// in front, its right half by a hair quad 6 mm in front (under the 1 cm threshold).
fn brow_scene() -> Scene {
    scene_of(
        vec![
            quad("face", Vec3::ZERO, [1.2, 0.9], 0),
            quad("brow", Vec3::new(0.0, 0.3, 0.002), [0.5, 0.08], 1),
            quad("hair near", Vec3::new(-0.35, 0.4, 0.062), [0.35, 0.3], 2),
            quad("hair close", Vec3::new(0.35, 0.4, 0.008), [0.35, 0.3], 3),
        ],
        materials(),
        vec![],
    )
}

/// Whether every pixel within `r` of (x, y) satisfies `keep`.
fn interior(frame: &PostFrame, x: i32, y: i32, r: i32, keep: impl Fn(usize) -> bool) -> bool {
    for dy in -r..=r {
        for dx in -r..=r {
            let (qx, qy) = (x + dx, y + dy);
            if qx < 0 || qy < 0 || qx >= frame.width as i32 || qy >= frame.height as i32 {
                return false;
            }
            if !keep(frame.index(qx as u32, qy as u32)) {
                return false;
            }
        }
    }
    true
}

#[test]
fn eyebrows_show_through_hair_beyond_the_depth_threshold_only() {
    let device = common::validated_device();
    let mut settings = PostSettings::none();
    settings.eyebrow.enabled = true;
    settings.eyebrow.color = BROW_COLOR;
    settings.eyebrow.opacity = 0.8;
    settings.eyebrow.outline_color = BROW_LINE;
    settings.eyebrow.outline_width = 6.0;
    let frame = render_post(&device, &brow_scene(), &view(), &rig(), &settings);
    let brow = |i: usize| frame.custom_depth[i] < 1.0;
    let material = |i: usize| frame.gbuffer[i].material_index;
    let (mut covered, mut close, mut hair_only, mut outline) = (0, 0, 0, 0);
    for y in 0..frame.height as i32 {
        for x in 0..frame.width as i32 {
            let i = frame.index(x as u32, y as u32);
            let (lit, post) = (frame.lit[i].truncate(), frame.post[i].truncate());
            if interior(&frame, x, y, 3, |j| brow(j) && material(j) == 2) {
                // Covered by the near hair: the brow colour at the opacity.
                let want = lit.lerp(BROW_COLOR, 0.8);
                assert!(
                    (post - want).abs().max_element() < 4e-3,
                    "({x}, {y}): {post} instead of the brow colour mix {want}"
                );
                covered += 1;
            } else if interior(&frame, x, y, 3, |j| brow(j) && material(j) == 3) {
                // Covered by hair closer than the threshold: unchanged.
                assert!(
                    (post - lit).abs().max_element() < 2e-3,
                    "({x}, {y}): brow under close hair is visible ({post} vs {lit})"
                );
                close += 1;
            } else if interior(&frame, x, y, 4, |j| !brow(j) && material(j) == 2) {
                assert!(
                    (post - lit).abs().max_element() < 2e-3,
                    "({x}, {y}): hair away from the brow changed"
                );
                hair_only += 1;
            }
            if !brow(i) && material(i) == 2 && frame.coverage(i, BROW_LINE) > 0.5 {
                outline += 1;
            }
        }
    }
    eprintln!(
        "{covered} covered, {close} under close hair, {hair_only} hair, {outline} outline px"
    );
    assert!(covered > 300 && close > 300 && hair_only > 2000);
    // The covered brow's outline, outside its left, top and bottom edges under the near
    // hair (~22 + 2 x 70 px long, 6 px at 1080p = 1.7 px wide, half of it outside).
    assert!(outline > 120, "{outline} eyebrow-outline pixels");

    // Every pixel's covered state against the twin (away from the brow's edge, where its
    // outline is drawn).
    let inputs = frame.inputs();
    let mut differ = 0;
    for y in 0..frame.height as i32 {
        for x in 0..frame.width as i32 {
            let i = frame.index(x as u32, y as u32);
            if !interior(&frame, x, y, 3, |j| brow(j) == brow(i)) {
                continue;
            }
            let gpu = (frame.post[i].truncate() - frame.lit[i].truncate())
                .abs()
                .max_element()
                > 1e-3;
            if gpu != eyebrow_covered(&inputs, settings.eyebrow.threshold, x, y) {
                differ += 1;
            }
        }
    }
    assert!(
        differ <= 4,
        "{differ} pixels disagree with the twin on covered brows"
    );
    common::assert_clean(&device);
}

/// A face quad, a hair square 5 cm in front of it, and a hair band 60 cm behind it (hidden).
fn hair_scene() -> Scene {
    scene_of(
        vec![
            quad("face", Vec3::ZERO, [1.2, 0.9], 0),
            quad("fringe", Vec3::new(0.0, 0.25, 0.05), [0.3, 0.3], 2),
            quad("back hair", Vec3::new(0.0, -0.55, -0.6), [0.8, 0.2], 3),
        ],
        materials(),
        vec![],
    )
}

struct Shadow {
    /// Shadowed face pixels and the mean of their centres.
    count: usize,
    centre: (f32, f32),
    /// Shadowed face pixels below screen row `low_row` (under the back hair).
    low: usize,
    /// Hair pixels that changed.
    on_hair: usize,
}

/// The shadow amount of a face pixel (shadow colour 0.5 grey: post = lit * (1 - a / 2)).
fn amount(frame: &PostFrame, i: usize) -> f32 {
    let (lit, post) = (frame.lit[i], frame.post[i]);
    (2.0 * (1.0 - post.y / lit.y.max(1e-4))).clamp(0.0, 1.0)
}

fn shadow(frame: &PostFrame, low_row: u32) -> Shadow {
    let mut s = Shadow {
        count: 0,
        centre: (0.0, 0.0),
        low: 0,
        on_hair: 0,
    };
    for y in 0..frame.height {
        for x in 0..frame.width {
            let i = frame.index(x, y);
            let m = frame.gbuffer[i].material_index;
            if m == 2 || m == 3 {
                if (frame.post[i] - frame.lit[i]).abs().max_element() > 1e-3 {
                    s.on_hair += 1;
                }
            } else if frame.depth[i] < 1.0 && amount(frame, i) > 0.1 {
                s.count += 1;
                s.centre.0 += x as f32 + 0.5;
                s.centre.1 += y as f32 + 0.5;
                if y >= low_row {
                    s.low += 1;
                }
            }
        }
    }
    s.centre.0 /= s.count.max(1) as f32;
    s.centre.1 /= s.count.max(1) as f32;
    s
}

#[test]
fn hair_shadows_the_face_away_from_the_light_only_from_hair_in_front() {
    let device = common::validated_device();
    let view = view();
    let mut settings = PostSettings::none();
    settings.hair_shadow.enabled = true;
    settings.hair_shadow.color = Vec3::splat(0.5);
    settings.hair_shadow.offset = 0.08;
    settings.hair_shadow.softness = 0.005;
    let (fringe_x, fringe_y, _) = view.project(Vec3::new(0.0, 0.25, 0.05)).unwrap();
    let (_, low_row, _) = view.project(Vec3::new(0.0, -0.25, 0.0)).unwrap();
    let low_row = low_row as u32;

    // Light from the upper left (travelling right, down, into the scene).
    settings.hair_shadow.light_direction = Vec3::new(1.0, -1.0, -1.0);
    let left = render_post(&device, &hair_scene(), &view, &rig(), &settings);
    let s = shadow(&left, low_row);
    eprintln!(
        "light from the upper left: {} px, centre {:?} (fringe at {fringe_x}, {fringe_y}), {} under the back hair, {} on hair",
        s.count, s.centre, s.low, s.on_hair
    );
    assert!(s.count > 500, "{} shadowed face pixels", s.count);
    assert!(
        s.centre.0 > fringe_x + 5.0 && s.centre.1 > fringe_y + 5.0,
        "the shadow lies right of and below the fringe"
    );
    assert_eq!(s.on_hair, 0, "hair pixels are never shadowed");
    assert_eq!(s.low, 0, "the hair behind the face casts nothing");

    // The twin agrees pixel by pixel.
    let inputs = left.inputs();
    let constants = hair_shadow_constants(&settings.hair_shadow);
    let mut differ = 0;
    for y in 0..left.height as i32 {
        for x in 0..left.width as i32 {
            let i = left.index(x as u32, y as u32);
            if let Some(want) = hair_shadow_amount(&inputs, &constants, x, y) {
                if (amount(&left, i) - want).abs() > 0.02 {
                    differ += 1;
                }
            }
        }
    }
    assert!(differ <= 4, "{differ} face pixels differ from the twin");

    // Moving the light to the upper right moves the shadow to the left of the fringe.
    settings.hair_shadow.light_direction = Vec3::new(-1.0, -1.0, -1.0);
    let right = render_post(&device, &hair_scene(), &view, &rig(), &settings);
    let s = shadow(&right, low_row);
    eprintln!(
        "light from the upper right: {} px, centre {:?}",
        s.count, s.centre
    );
    assert!(s.count > 500 && s.centre.0 < fringe_x - 5.0 && s.centre.1 > fringe_y + 5.0);
    assert_eq!(s.on_hair + s.low, 0);

    // Without the depth compare the back hair would shadow the face: the test sees it.
    settings.hair_shadow.depth_tolerance = 10.0;
    let unchecked = render_post(&device, &hair_scene(), &view, &rig(), &settings);
    let s = shadow(&unchecked, low_row);
    assert!(s.low > 200, "{} pixels shadowed by the back hair", s.low);
    common::assert_clean(&device);
}
