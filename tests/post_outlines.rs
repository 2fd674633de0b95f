//! The outline pass on lavapipe: silhouette-only outer lines of a cube in front of a plane,
//! widths in proportion to the resolution, no false lines on a grazing plane or in a
//! sphere's interior, a closed outer outline on a flat-shaded (split-normal) cube, inner
//! lines on its creases, the edge detector and line coverage against the Rust twin, and no
//! stale segments from an earlier frame (the pooled edge image is cleared only in part).

mod common;

use common::post_render::{render_post, Chain, PostFrame, PostRig};
use common::post_scenes::{convex_hull, cube, floor, perimeter, polygon_distance, toon};
use common::scenes::{quad, scene_of, sphere};
use glam::{Mat4, Vec3};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::scene::{ImageData, Scene, TextureRef, ToonModel};
use sumi_post::gpu_types::{KIND_INNER, KIND_LINES, KIND_OUTER};
use sumi_post::outline::{edge_constants, line_reach, widest_line};
use sumi_post::twin::outline::{coverage, edges, side_kind, word_material};
use sumi_post::PostSettings;
use sumi_toon::LightRig;

const MAGENTA: Vec3 = Vec3::new(1.0, 0.0, 1.0);
const CUBE_HALF: f32 = 0.8;
const LINE_WIDTH: f32 = 4.0;

fn cube_transform() -> Mat4 {
    Mat4::from_rotation_y(35f32.to_radians()) * Mat4::from_rotation_x(25f32.to_radians())
}

/// A flat-shaded cube, with or without a plane behind it (all outlined toon materials of
/// the same outline ID, magenta lines of LINE_WIDTH px at 1080p).
fn cube_scene(with_plane: bool) -> Scene {
    let mut primitives = vec![cube("cube", CUBE_HALF, cube_transform(), 0)];
    if with_plane {
        primitives.push(quad("plane", Vec3::new(0.0, 0.0, -1.5), [5.0, 5.0], 1));
    }
    scene_of(
        primitives,
        vec![
            toon(
                "cube",
                ToonModel::Body,
                Vec3::new(0.1, 0.9, 0.2),
                MAGENTA,
                LINE_WIDTH,
            ),
            toon(
                "plane",
                ToonModel::Body,
                Vec3::splat(0.5),
                MAGENTA,
                LINE_WIDTH,
            ),
        ],
        vec![],
    )
}

fn cube_view(size: u32) -> View {
    View::look_at(
        Vec3::new(0.0, 0.0, 5.0),
        Vec3::ZERO,
        40f32.to_radians(),
        size,
        size,
    )
}

fn rig() -> LightRig {
    let mut rig = LightRig::single(Vec3::new(-0.3, -0.5, -0.8));
    rig.ambient = Vec3::splat(0.3);
    rig
}

/// Outer lines only.
fn outer_only() -> PostSettings {
    let mut s = PostSettings::none();
    s.outline.enabled = true;
    s.outline.inner.enabled = false;
    s.outline.color_lines.enabled = false;
    s
}

/// The cube's projected silhouette (pixels).
fn silhouette(view: &View) -> Vec<(f32, f32)> {
    let mut corners = Vec::new();
    for i in 0..8 {
        let s = |b: u32| if i & b != 0 { CUBE_HALF } else { -CUBE_HALF };
        let p = cube_transform().transform_point3(Vec3::new(s(1), s(2), s(4)));
        let (x, y, _) = view.project(p).expect("in front");
        corners.push((x, y));
    }
    convex_hull(corners)
}

fn centre(frame: &PostFrame, i: usize) -> (f32, f32) {
    let (x, y) = (i as u32 % frame.width, i as u32 / frame.width);
    (x as f32 + 0.5, y as f32 + 0.5)
}

/// Sum of the line coverage, and the largest distance of a covered pixel from `hull`.
fn coverage_stats(frame: &PostFrame, hull: &[(f32, f32)]) -> (f32, f32) {
    let (mut sum, mut farthest) = (0.0f32, 0.0f32);
    for i in 0..frame.post.len() {
        let c = frame.coverage(i, MAGENTA);
        if c > 0.02 {
            sum += c;
            farthest = farthest.max(polygon_distance(hull, centre(frame, i)).abs());
        }
    }
    (sum, farthest)
}

#[test]
fn cube_in_front_of_a_plane_gets_outer_lines_on_its_silhouette_only() {
    let device = common::validated_device();
    let view = cube_view(512);
    let frame = render_post(&device, &cube_scene(true), &view, &rig(), &outer_only());
    let hull = silhouette(&view);
    let width = LINE_WIDTH * 512.0 / 1080.0;
    let (sum, farthest) = coverage_stats(&frame, &hull);
    let expected = perimeter(&hull) * width;
    eprintln!("coverage {sum} for perimeter x width {expected}, farthest line pixel {farthest} px");
    assert!(
        farthest <= 0.5 * width + 1.5,
        "a line pixel {farthest} px from the silhouette (line width {width})"
    );
    assert!(
        (sum / expected - 1.0).abs() < 0.15,
        "line coverage {sum} for perimeter x width {expected}"
    );
    common::assert_clean(&device);
}

#[test]
fn line_widths_follow_the_output_height() {
    let device = common::validated_device();
    let mut widths = Vec::new();
    for size in [512, 1024] {
        let view = cube_view(size);
        let frame = render_post(&device, &cube_scene(true), &view, &rig(), &outer_only());
        let hull = silhouette(&view);
        let (sum, farthest) = coverage_stats(&frame, &hull);
        let width = sum / perimeter(&hull);
        let expected = LINE_WIDTH * size as f32 / 1080.0;
        eprintln!("{size}: line width {width} px (expected {expected}), farthest {farthest} px");
        assert!(
            farthest <= 0.5 * expected + 1.5,
            "{size}: a line pixel {farthest} px from the silhouette"
        );
        assert!(
            (width / expected - 1.0).abs() < 0.15,
            "{size}: measured line width {width} px, expected {expected}"
        );
        widths.push(width);
    }
    let ratio = widths[1] / widths[0];
    assert!(
        (ratio / 2.0 - 1.0).abs() < 0.10,
        "1024 / 512 line width ratio {ratio} (widths {widths:?})"
    );
    common::assert_clean(&device);
}

/// Whether pixel (x, y) is within `radius` px of a change of material or background in the
/// G-buffer (where a line may legitimately be).
fn near_region_boundary(frame: &PostFrame, x: i32, y: i32, radius: i32) -> bool {
    let region = |x: i32, y: i32| {
        let i = frame.index(x as u32, y as u32);
        if frame.depth[i] >= 1.0 {
            u32::MAX
        } else {
            u32::from(frame.gbuffer[i].material_index)
        }
    };
    let (w, h) = (frame.width as i32, frame.height as i32);
    let me = region(x, y);
    for dy in -radius..=radius {
        for dx in -radius..=radius {
            let (qx, qy) = (x + dx, y + dy);
            if qx >= 0 && qy >= 0 && qx < w && qy < h && region(qx, qy) != me {
                return true;
            }
        }
    }
    false
}

/// Pixels with a visible line farther than `radius` px from any region boundary.
fn false_line_pixels(frame: &PostFrame, radius: i32) -> usize {
    let mut count = 0;
    for y in 0..frame.height as i32 {
        for x in 0..frame.width as i32 {
            let i = frame.index(x as u32, y as u32);
            if frame.coverage(i, MAGENTA) > 0.05 && !near_region_boundary(frame, x, y, radius) {
                count += 1;
            }
        }
    }
    count
}

#[test]
fn grazing_plane_and_sphere_interior_give_no_false_lines() {
    let device = common::validated_device();
    let scene = scene_of(
        vec![
            sphere("ball", Vec3::ZERO, 0.5, 32, 64, 0),
            floor("floor", -0.5, 200.0, 1),
        ],
        vec![
            toon(
                "ball",
                ToonModel::Body,
                Vec3::new(0.1, 0.9, 0.2),
                MAGENTA,
                2.0,
            ),
            toon("floor", ToonModel::Body, Vec3::splat(0.5), MAGENTA, 2.0),
        ],
        vec![],
    );
    // The eye 0.15 above the floor: the floor is seen at grazing angles up to the horizon.
    let view = View::look_at(
        Vec3::new(0.0, -0.35, 4.0),
        Vec3::new(0.0, -0.3, 0.0),
        45f32.to_radians(),
        640,
        360,
    );
    let mut settings = PostSettings::none();
    settings.outline.enabled = true;
    let frame = render_post(&device, &scene, &view, &rig(), &settings);
    let lines = (0..frame.post.len())
        .filter(|&i| frame.coverage(i, MAGENTA) > 0.05)
        .count();
    assert!(
        lines > 200,
        "the sphere's silhouette has lines ({lines} px)"
    );
    let false_lines = false_line_pixels(&frame, 2);
    assert_eq!(false_lines, 0, "line pixels away from every silhouette");

    // Without the slope correction the same thresholds draw false lines: the test sees them.
    settings.outline.depth_slope_correction = false;
    let uncorrected = render_post(&device, &scene, &view, &rig(), &settings);
    let false_uncorrected = false_line_pixels(&uncorrected, 2);
    eprintln!("{lines} line pixels; false: {false_lines} corrected, {false_uncorrected} plain");
    assert!(
        false_uncorrected > 100,
        "the plain depth test should fire on the grazing floor ({false_uncorrected} px)"
    );
    common::assert_clean(&device);
}

/// Flood fill from the image border through pixels of line coverage below 0.5; returns
/// whether it reached a pixel deeper than 3 px inside `hull`.
fn outline_leaks(frame: &PostFrame, hull: &[(f32, f32)]) -> bool {
    let (w, h) = (frame.width as i32, frame.height as i32);
    let open = |x: i32, y: i32| frame.coverage(frame.index(x as u32, y as u32), MAGENTA) < 0.5;
    let mut seen = vec![false; (w * h) as usize];
    let mut stack = Vec::new();
    for x in 0..w {
        stack.push((x, 0));
        stack.push((x, h - 1));
    }
    for y in 0..h {
        stack.push((0, y));
        stack.push((w - 1, y));
    }
    while let Some((x, y)) = stack.pop() {
        if x < 0 || y < 0 || x >= w || y >= h {
            continue;
        }
        let i = (y * w + x) as usize;
        if seen[i] || !open(x, y) {
            continue;
        }
        seen[i] = true;
        if polygon_distance(hull, (x as f32 + 0.5, y as f32 + 0.5)) < -3.0 {
            return true;
        }
        stack.extend_from_slice(&[(x + 1, y), (x - 1, y), (x, y + 1), (x, y - 1)]);
    }
    false
}

#[test]
fn flat_shaded_cube_keeps_a_closed_outer_outline() {
    let device = common::validated_device();
    for with_plane in [false, true] {
        let view = cube_view(512);
        let frame = render_post(
            &device,
            &cube_scene(with_plane),
            &view,
            &rig(),
            &outer_only(),
        );
        let hull = silhouette(&view);
        assert!(
            !outline_leaks(&frame, &hull),
            "plane {with_plane}: the outer outline has a gap"
        );
        // Along the whole silhouette, every half pixel has a line within a pixel.
        for k in 0..hull.len() {
            let (a, b) = (hull[k], hull[(k + 1) % hull.len()]);
            let steps = (((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt() * 2.0) as usize;
            for s in 0..steps {
                let t = s as f32 / steps as f32;
                let (px, py) = (a.0 + (b.0 - a.0) * t, a.1 + (b.1 - a.1) * t);
                let mut best = 0.0f32;
                for dy in -1..=1 {
                    for dx in -1..=1 {
                        let (x, y) = (px as i32 + dx, py as i32 + dy);
                        best = best.max(frame.coverage(frame.index(x as u32, y as u32), MAGENTA));
                    }
                }
                assert!(
                    best > 0.5,
                    "plane {with_plane}: no line near ({px}, {py}) on the silhouette"
                );
            }
        }
    }
    // The inner lines draw the split-normal creases.
    let mut settings = outer_only();
    settings.outline.inner.enabled = true;
    let frame = render_post(
        &device,
        &cube_scene(false),
        &cube_view(512),
        &rig(),
        &settings,
    );
    let edges = frame.edges.as_ref().expect("edge image");
    let inner = count_kind(edges, KIND_INNER);
    // Three visible creases from the silhouette to the near corner, ~100 px each.
    eprintln!("{inner} inner-line segments");
    assert!(inner > 200, "{inner} inner-line segments on the creases");
    common::assert_clean(&device);
}

/// Segments of `kind` in an edge image.
fn count_kind(edges: &[[u32; 2]], kind: u32) -> usize {
    edges
        .iter()
        .map(|e| (0..4).filter(|&side| side_kind(e[0], side) == kind).count())
        .sum()
}

/// A lines mask: 1 in a vertical band over the middle third, 0 elsewhere.
fn stripe(name: &str, width: u32, height: u32) -> ImageData {
    let rgba8 = (0..height)
        .flat_map(|_| {
            (0..width).flat_map(move |x| {
                let v = if (width / 3..2 * width / 3).contains(&x) {
                    255
                } else {
                    0
                };
                [v, v, v, 255]
            })
        })
        .collect();
    ImageData {
        name: name.into(),
        width,
        height,
        rgba8,
    }
}

#[test]
fn edges_and_line_coverage_match_the_rust_twin() {
    let device = common::validated_device();
    let mut lined = toon(
        "lined",
        ToonModel::Body,
        Vec3::new(0.9, 0.8, 0.2),
        Vec3::new(0.0, 0.2, 1.0),
        3.0,
    );
    if let Some(t) = lined.toon.as_mut() {
        t.lines_mask = Some(TextureRef::default());
    }
    let scene = scene_of(
        vec![
            cube("cube", 0.6, cube_transform(), 0),
            sphere("ball", Vec3::new(1.4, 0.3, -0.5), 0.6, 24, 48, 1),
            quad("lined", Vec3::new(-1.5, -0.6, 0.2), [0.6, 0.5], 2),
            quad("plane", Vec3::new(0.0, 0.0, -2.0), [6.0, 6.0], 3),
        ],
        vec![
            toon(
                "cube",
                ToonModel::Body,
                Vec3::new(0.1, 0.9, 0.2),
                MAGENTA,
                2.5,
            ),
            toon(
                "ball",
                ToonModel::Hair,
                Vec3::new(0.8, 0.3, 0.2),
                Vec3::new(0.0, 1.0, 1.0),
                2.0,
            ),
            lined,
            toon(
                "plane",
                ToonModel::Body,
                Vec3::splat(0.5),
                Vec3::new(1.0, 1.0, 0.0),
                1.5,
            ),
        ],
        vec![stripe("lines mask", 64, 4)],
    );
    let view = View::look_at(
        Vec3::new(0.3, 0.4, 5.0),
        Vec3::ZERO,
        45f32.to_radians(),
        400,
        300,
    );
    let mut settings = PostSettings::none();
    settings.outline.enabled = true;
    let frame = render_post(&device, &scene, &view, &rig(), &settings);
    let inputs = frame.inputs();
    let constants = edge_constants(Some(&settings.outline), None, &frame.frame.proj);
    let twin = edges(&inputs, &constants);
    let gpu = frame.edges.as_ref().expect("edge image");
    let kinds = |k: u32| count_kind(gpu, k);
    assert!(
        kinds(KIND_OUTER) > 500,
        "outer segments {}",
        kinds(KIND_OUTER)
    );
    assert!(
        kinds(KIND_INNER) > 100,
        "inner segments {}",
        kinds(KIND_INNER)
    );
    assert!(
        kinds(KIND_LINES) > 40,
        "colour-line segments {}",
        kinds(KIND_LINES)
    );
    let differ = gpu.iter().zip(&twin).filter(|(a, b)| a != b).count();
    eprintln!(
        "segments: {} outer, {} inner, {} colour; {differ} texels differ from the twin",
        kinds(KIND_OUTER),
        kinds(KIND_INNER),
        kinds(KIND_LINES)
    );
    assert!(
        differ * 1000 <= gpu.len(),
        "{differ} of {} edge texels differ from the twin",
        gpu.len()
    );

    // The line pass against the twin's coverage of the GPU's own segments.
    let reach = line_reach(
        widest_line(&frame.materials, 0.0, Some(&settings.outline), None),
        frame.height,
    );
    let mut worst = (0.0f32, 0usize);
    let mut bad = 0;
    for y in 0..frame.height as i32 {
        for x in 0..frame.width as i32 {
            let i = frame.index(x as u32, y as u32);
            let lit = frame.lit[i];
            let want = match coverage(gpu, frame.width, frame.height, reach, 0.0, x, y) {
                Some((c, word)) => {
                    let m = &frame.materials[word_material(word) as usize];
                    let line = Vec3::from_slice(&m.outline[..3]);
                    lit.truncate().lerp(line, c).extend(c + lit.w * (1.0 - c))
                }
                None => lit,
            };
            let e = (frame.post[i] - want).abs().max_element();
            if e > worst.0 {
                worst = (e, i);
            }
            if e > 4e-3 {
                bad += 1;
            }
        }
    }
    eprintln!("line pass: {bad} pixels off the twin, worst {worst:?}");
    assert!(
        bad * 1000 <= frame.post.len(),
        "{bad} pixels differ from the twin line pass (worst {} at {})",
        worst.0,
        worst.1
    );
    common::assert_clean(&device);
}

#[test]
fn a_moved_camera_reads_no_stale_segments() {
    // The edge image is pooled and cleared only around the scene: after a frame with the
    // cube a little to the left, a frame with it a little to the right (the old outline
    // inside the new frame's cleared area, on pixels the new frame's edge pass does not
    // shade) must equal a fresh renderer's.
    let device = common::validated_device();
    let scene = cube_scene(false);
    let settings = PostSettings::default();
    let view_at = |x: f32| {
        View::look_at(
            Vec3::new(x, 0.0, 9.0),
            Vec3::new(x, 0.0, 0.0),
            40f32.to_radians(),
            480,
            270,
        )
    };
    let (left, right) = (view_at(0.3), view_at(-0.3));
    let mut reused = PostRig::new(&device, &scene, &left, &rig());
    let first = reused.render(&settings, Chain::Fused, true);
    reused.gpu.set_view(&right).expect("view");
    reused.view = right;
    let second = reused.render(&settings, Chain::Fused, true);
    let fresh = PostRig::new(&device, &scene, &right, &rig()).render(&settings, Chain::Fused, true);
    let lined = |f: &PostFrame| {
        (0..f.post.len())
            .filter(|&i| f.coverage(i, MAGENTA) > 0.5)
            .count()
    };
    assert!(
        lined(&first) > 200 && lined(&second) > 200,
        "both frames draw the outline"
    );
    let moved = (0..first.post.len())
        .filter(|&i| (first.coverage(i, MAGENTA) > 0.5) != (second.coverage(i, MAGENTA) > 0.5))
        .count();
    assert!(moved > 200, "the outline moved ({moved} pixels changed)");
    let stale = second
        .post
        .iter()
        .zip(&fresh.post)
        .filter(|(a, b)| a != b)
        .count();
    assert_eq!(
        stale, 0,
        "{stale} pixels differ from a fresh renderer's frame"
    );
    common::assert_clean(&device);
}
