//! MToon's hull outlines on lavapipe with validation: drawn by default for an MToon material
//! with an outline mode, in its outline colour; a `screenCoordinates` width is the same
//! fraction of the image height at 540p, 1080p and 2160p, a `worldCoordinates` width shrinks
//! with distance as the twin's projection says, the outline-width texture at 0 removes the
//! outline there, and a transparent material's outline is blended with its alpha.

mod common;

use common::scenes::{scene_of, sphere};
use glam::{Vec2, Vec3, Vec4};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::scene::{
    AlphaMode, ImageData, MToonMaterial, Material, OutlineStyle, OutlineWidthMode, Scene,
    TextureRef,
};
use sumi_toon::twin::forward::{hull_clip_position, over, premultiplied, HullCamera, HullMode};

const ORANGE: Vec3 = Vec3::new(1.0, 0.5, 0.0);
const RADIUS: f32 = 0.6;

fn outlined(mode: OutlineWidthMode, width: f32, texture: Option<TextureRef>) -> Material {
    Material {
        name: "outlined".into(),
        base_color_factor: Vec4::new(0.2, 0.3, 0.8, 1.0),
        mtoon: Some(MToonMaterial {
            outline_width_mode: mode,
            outline_width: width,
            outline_color: ORANGE,
            outline_lighting_mix: 0.0,
            outline_width_texture: texture,
            shade_color: Vec3::new(0.1, 0.15, 0.4),
            ..MToonMaterial::default()
        }),
        ..Material::default()
    }
}

fn ball(material: Material, images: Vec<ImageData>) -> Scene {
    scene_of(
        vec![sphere("ball", Vec3::ZERO, RADIUS, 24, 48, 0)],
        vec![material],
        images,
    )
}

fn view(distance: f32, width: u32, height: u32) -> View {
    View::look_at(
        Vec3::new(0.0, 0.0, distance),
        Vec3::ZERO,
        40f32.to_radians(),
        width,
        height,
    )
}

fn render(scene: Scene, view: &View) -> Vec<Vec4> {
    common::forward::render_beauty(scene, view)
}

fn is_colour(c: Vec4, want: Vec4) -> bool {
    (c - want).abs().max_element() < 0.01
}

/// Pixels of colour `want` on the middle row, walking from the `right` (or left) edge
/// of the image inwards until the sphere's surface.
fn run_at_edge(beauty: &[Vec4], view: &View, want: Vec4, right: bool) -> usize {
    let (w, y) = (view.width as usize, view.height as usize / 2);
    let xs: Box<dyn Iterator<Item = usize>> = if right {
        Box::new((0..w).rev())
    } else {
        Box::new(0..w)
    };
    let mut count = 0;
    for x in xs {
        let c = beauty[y * w + x];
        if is_colour(c, want) {
            count += 1;
        } else if c.w > 0.0 {
            break;
        }
    }
    count
}

/// The twin's on-screen distance (pixels) between the sphere's rightmost point and its
/// outline vertex, for the frame's camera.
fn twin_width(view: &View, mode: HullMode, width: f32) -> f32 {
    let cam = HullCamera {
        view: view.view,
        proj: view.proj,
        size: Vec2::new(view.width as f32, view.height as f32),
    };
    let p = Vec3::new(RADIUS, 0.0, 0.0);
    let to_px = |c: Vec4| c.x / c.w * view.width as f32 / 2.0;
    to_px(hull_clip_position(p, Vec3::X, mode, width, &cam))
        - to_px(hull_clip_position(p, Vec3::X, mode, 0.0, &cam))
}

#[test]
fn an_mtoon_outline_mode_means_a_hull_outline_by_default() {
    let m = outlined(OutlineWidthMode::ScreenCoordinates, 0.01, None);
    assert_eq!(m.outline_style(), OutlineStyle::Hull);
    let none = outlined(OutlineWidthMode::None, 0.01, None);
    assert_eq!(none.outline_style(), OutlineStyle::None);
}

#[test]
fn screen_width_is_the_same_fraction_of_the_height_at_540p_1080p_and_2160p() {
    let width = 0.01;
    let mut fractions = Vec::new();
    for (w, h) in [(960u32, 540u32), (1920, 1080), (3840, 2160)] {
        // Nearer than the distance where the frustum is 2 m tall: a constant screen width.
        let v = view(2.5, w, h);
        let beauty = render(
            ball(
                outlined(OutlineWidthMode::ScreenCoordinates, width, None),
                vec![],
            ),
            &v,
        );
        let run = run_at_edge(&beauty, &v, ORANGE.extend(1.0), true) as f32;
        let twin = twin_width(&v, HullMode::Screen, width);
        assert!((twin - width * h as f32).abs() < 0.01 * twin, "twin {twin}");
        assert!(
            (run - twin).abs() <= 1.5,
            "{h}p: {run} px of outline, twin {twin}"
        );
        fractions.push(run / h as f32);
    }
    for f in &fractions {
        assert!((f - width).abs() < 1.5 / 540.0, "fractions {fractions:?}");
    }
}

#[test]
fn world_width_shrinks_with_distance_as_projected() {
    let width = 0.05;
    let mut runs = Vec::new();
    for distance in [3.0f32, 6.0] {
        let v = view(distance, 960, 540);
        let beauty = render(
            ball(
                outlined(OutlineWidthMode::WorldCoordinates, width, None),
                vec![],
            ),
            &v,
        );
        let run = run_at_edge(&beauty, &v, ORANGE.extend(1.0), true) as f32;
        let twin = twin_width(&v, HullMode::World, width);
        assert!(
            (run - twin).abs() <= 1.5,
            "at {distance} m: {run} px, twin {twin}"
        );
        runs.push(run);
    }
    let ratio = runs[0] / runs[1];
    assert!((1.6..2.4).contains(&ratio), "3 m vs 6 m: {runs:?}");
}

#[test]
fn the_outline_width_texture_at_zero_removes_the_outline_there() {
    // Four texels: G = 0 on the left half of U, 255 on the right. The sphere's U is 0.25 at
    // its right silhouette (x > 0) and 0.75 at its left, each between two equal texels.
    let image = ImageData {
        name: "width".into(),
        width: 4,
        height: 1,
        rgba8: [0u8, 0, 255, 255]
            .iter()
            .flat_map(|&g| [0, g, 0, 255])
            .collect(),
    };
    let texture = TextureRef {
        texture: 0,
        ..TextureRef::default()
    };
    let v = view(2.5, 960, 540);
    let material = outlined(OutlineWidthMode::ScreenCoordinates, 0.01, Some(texture));
    let beauty = render(ball(material, vec![image]), &v);
    let orange = ORANGE.extend(1.0);
    assert_eq!(
        run_at_edge(&beauty, &v, orange, true),
        0,
        "width 0: no outline"
    );
    let left = run_at_edge(&beauty, &v, orange, false) as f32;
    assert!((left - 5.4).abs() <= 1.5, "width 1: {left} px");
}

#[test]
fn a_transparent_materials_outline_is_blended_with_its_alpha() {
    let mut material = outlined(OutlineWidthMode::ScreenCoordinates, 0.01, None);
    material.alpha_mode = AlphaMode::Blend;
    material.base_color_factor.w = 0.5;
    let v = view(2.5, 960, 540);
    let beauty = render(ball(material, vec![]), &v);
    let want = over(premultiplied(ORANGE, 0.5), Vec4::ZERO);
    let run = run_at_edge(&beauty, &v, want, true) as f32;
    assert!((run - 5.4).abs() <= 1.5, "{run} px of blended outline");
}

#[test]
fn outline_lighting_mix_multiplies_the_outline_colour_by_the_lit_surface() {
    let mut material = outlined(OutlineWidthMode::ScreenCoordinates, 0.01, None);
    if let Some(m) = material.mtoon.as_mut() {
        m.outline_lighting_mix = 1.0;
    }
    let v = view(2.5, 960, 540);
    let beauty = render(ball(material, vec![]), &v);
    // On the middle row, right side: the outline's outermost pixels and the sphere's last
    // surface pixel share (nearly) the normal, so the outline is orange x that colour.
    let (w, y) = (v.width as usize, v.height as usize / 2);
    let row = &beauty[y * w..(y + 1) * w];
    let outer = row.iter().rposition(|c| c.w > 0.0).expect("covered pixels");
    let lit_outline = row[outer];
    let inner = row[outer - 8];
    assert!(
        !is_colour(inner, ORANGE.extend(1.0)),
        "8 px in is the surface"
    );
    let want = sumi_toon::twin::forward::outline_color(ORANGE, inner.truncate(), 1.0);
    assert!(
        (lit_outline.truncate() - want).abs().max_element() < 0.06,
        "outline {lit_outline}, surface {inner}, want {want}"
    );
    assert!(
        (lit_outline.truncate() - ORANGE).abs().max_element() > 0.05,
        "not plain orange"
    );
}

/// Pixels with alpha > 0 in the first layer of an EXR.
fn covered(path: &std::path::Path) -> usize {
    common::forward::exr_channel(path, "A")
        .iter()
        .filter(|&&a| a > 0.0)
        .count()
}

#[test]
fn the_mtoon_cube_gets_its_hull_from_sumi_render_and_no_outlines_removes_it() {
    let Some(assets) = common::gbuffer::shared_assets() else {
        eprintln!("../shared/assets not found: skipped");
        return;
    };
    let model = assets.join("mtoon-cube/cube.gltf");
    let dir = common::cli::fresh_dir("hull-cli");
    let render = |name: &str, extra: &[&str]| {
        let out = dir.join(name);
        let mut args = vec![
            "render",
            model.to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
            "--size",
            "192x108",
            "--fov",
            "30",
            "--fit",
            "box",
            "--data-window",
            "full",
        ];
        args.extend_from_slice(extra);
        common::cli::sumi_ok(&args);
        covered(&out)
    };
    let with_hull = render("hull.exr", &[]);
    let without = render("none.exr", &["--no-outlines"]);
    // The hull (0.02 m on a 2 m cube) widens the silhouette by about a pixel at this size.
    assert!(
        with_hull > without + 100,
        "{with_hull} vs {without} covered pixels"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
