//! The display transform runs only over the lit area (`sumi_post::output::lit_area`): the
//! frame's lit image is 0 everywhere else, with hull outlines in image heights and in
//! metres wider than the post lines' margin, post outlines and a real avatar.

mod common;

use common::scenes::{scene_of, sphere};
use glam::{Vec3, Vec4};
use sumi::renderer::{FrameRequest, Renderer};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::scene::{load, Limits, MToonMaterial, Material, OutlineWidthMode, Scene};
use sumi_post::outline::edge_image_rect;
use sumi_post::output::lit_area;
use sumi_toon::LightRig;

/// A ball with a hull outline of `width` in `mode`.
fn outlined_ball(mode: OutlineWidthMode, width: f32) -> Scene {
    let material = Material {
        name: "outlined".into(),
        base_color_factor: Vec4::new(0.2, 0.3, 0.8, 1.0),
        mtoon: Some(MToonMaterial {
            outline_width_mode: mode,
            outline_width: width,
            outline_color: Vec3::new(1.0, 0.5, 0.0),
            ..MToonMaterial::default()
        }),
        ..Material::default()
    };
    scene_of(
        vec![sphere("ball", Vec3::ZERO, 0.4, 24, 48, 0)],
        vec![material],
        vec![],
    )
}

fn inside((x0, y0, w, h): (u32, u32, u32, u32), x: u32, y: u32) -> bool {
    x >= x0 && y >= y0 && x - x0 < w && y - y0 < h
}

/// Renders `scene` from `view` with every post pass and the display transform on; checks
/// that no lit pixel lies outside the lit area and that the area leaves part of the frame
/// out. Returns how many lit pixels lie outside the post lines' area (the scene's
/// rectangle grown by the lines' margin).
fn lit_pixels_beyond_the_lines(scene: Scene, view: &View) -> usize {
    let device = common::validated_device();
    let mut renderer = Renderer::new(&device, scene).expect("renderer");
    renderer.set_view(view).expect("view");
    renderer
        .set_lights(&LightRig::single(Vec3::new(-0.3, -0.5, -0.8)))
        .expect("lights");
    let request = FrameRequest::new(view.width, view.height);
    let frame = renderer.render(&request).expect("frame");
    assert!(frame.display.is_some(), "the display transform ran");
    let size = (view.width, view.height);
    let area = lit_area(renderer.gpu_scene())
        .clamped(size)
        .expect("something is lit");
    assert!(
        u64::from(area.2) * u64::from(area.3) < u64::from(size.0) * u64::from(size.1),
        "the lit area {area:?} is the whole frame: nothing is left out"
    );
    let lines = edge_image_rect(renderer.gpu_scene()).expect("lines' area");
    let mut beyond = 0;
    for (i, p) in frame.beauty().into_iter().enumerate() {
        let (x, y) = (i as u32 % size.0, i as u32 / size.0);
        if p.iter().any(|&c| c != 0.0) {
            assert!(inside(area, x, y), "lit pixel ({x}, {y}) outside {area:?}");
            beyond += usize::from(!inside(lines, x, y));
        }
    }
    drop(renderer);
    common::drop_and_assert_clean(device);
    beyond
}

#[test]
fn hull_outlines_wider_than_the_lines_margin_stay_inside_the_lit_area() {
    let view = View::look_at(
        Vec3::new(0.0, 0.0, 3.0),
        Vec3::ZERO,
        40f32.to_radians(),
        480,
        270,
    );
    for (mode, width) in [
        (OutlineWidthMode::ScreenCoordinates, 0.25),
        (OutlineWidthMode::WorldCoordinates, 0.6),
    ] {
        let beyond = lit_pixels_beyond_the_lines(outlined_ball(mode, width), &view);
        assert!(
            beyond > 100,
            "{mode:?}: only {beyond} outline pixels beyond the lines' area"
        );
    }
}

#[test]
fn godette_and_the_demo_are_lit_only_inside_the_lit_area() {
    let demo = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/demo.glb");
    let mut models = vec![demo];
    if let Some(assets) = common::gbuffer::shared_assets() {
        models.push(assets.join("vrm0/Godette_vrm_v4.vrm"));
    }
    for path in models {
        let scene = load(&path, None, &Limits::default()).expect("model");
        let (centre, radius) = (scene.bounds.center(), scene.bounds.radius());
        let eye = centre + Vec3::new(0.0, 0.0, 4.0 * radius);
        let view = View::look_at(eye, centre, 30f32.to_radians(), 320, 240);
        lit_pixels_beyond_the_lines(scene, &view);
    }
}
