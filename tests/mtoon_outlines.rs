//! MToon outlines drawn as sumi's post outlines (a look file's `style = "post"`; by default
//! MToon outlines are hulls, tests/hull_outlines.rs): an MToon material with an outline mode
//! gets outer outlines in its outline colour, one without gets none, and a
//! `worldCoordinates` width (metres) is projected per pixel exactly as the twin does; a
//! `screenCoordinates` width stays the same fraction of the image height.

mod common;

use common::post_render::render_post;
use common::scenes::{scene_of, sphere};
use glam::{Vec3, Vec4};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::scene::{
    MToonMaterial, Material, OutlineOverride, OutlineStyle, OutlineWidthMode, Scene,
};
use sumi_post::gpu_types::KIND_OUTER;
use sumi_post::outline::{edge_constants, metres_to_1080};
use sumi_post::twin::outline::{edges, side_kind};
use sumi_post::PostSettings;
use sumi_toon::LightRig;

const ORANGE: Vec3 = Vec3::new(1.0, 0.5, 0.0);

fn spheres(mode: OutlineWidthMode, width: f32) -> Scene {
    let outlined = MToonMaterial {
        outline_width_mode: mode,
        outline_width: width,
        outline_color: ORANGE,
        ..MToonMaterial::default()
    };
    let plain = MToonMaterial::default();
    let material = |name: &str, t| Material {
        name: name.into(),
        base_color_factor: Vec4::new(0.2, 0.3, 0.8, 1.0),
        mtoon: Some(t),
        ..Material::default()
    };
    let post = |mut m: Material| {
        m.outline_override = Some(OutlineOverride {
            style: OutlineStyle::Post,
            ..OutlineOverride::default()
        });
        m
    };
    scene_of(
        vec![
            sphere("outlined", Vec3::new(-0.8, 0.0, 0.0), 0.6, 24, 48, 0),
            sphere("plain", Vec3::new(0.8, 0.0, 0.0), 0.6, 24, 48, 1),
        ],
        vec![
            post(material("outlined", outlined)),
            material("plain", plain),
        ],
        vec![],
    )
}

fn view(width: u32, height: u32) -> View {
    View::look_at(
        Vec3::new(0.0, 0.0, 4.0),
        Vec3::ZERO,
        40f32.to_radians(),
        width,
        height,
    )
}

fn settings() -> PostSettings {
    let mut s = PostSettings::none();
    s.outline.enabled = true;
    s
}

/// Orange-covered pixels in the left and right halves of the frame.
fn orange_pixels(frame: &common::post_render::PostFrame) -> (usize, usize) {
    let (mut left, mut right) = (0, 0);
    for y in 0..frame.height {
        for x in 0..frame.width {
            let i = frame.index(x, y);
            if frame.coverage(i, ORANGE) > 0.5 {
                if x < frame.width / 2 {
                    left += 1;
                } else {
                    right += 1;
                }
            }
        }
    }
    (left, right)
}

#[test]
fn world_width_outlines_match_the_twin_and_only_outlined_materials_get_them() {
    let device = common::validated_device();
    let scene = spheres(OutlineWidthMode::WorldCoordinates, 0.03);
    let frame = render_post(
        &device,
        &scene,
        &view(256, 160),
        &LightRig::default(),
        &settings(),
    );
    let (left, right) = orange_pixels(&frame);
    assert!(left > 200, "outlined sphere: {left} orange pixels");
    assert_eq!(right, 0, "the sphere without an outline mode has none");
    let constants = edge_constants(Some(&settings().outline), None, &frame.frame.proj);
    let twin = edges(&frame.inputs(), &constants);
    let gpu = frame.edges.as_ref().expect("edge image");
    let outer: usize = gpu
        .iter()
        .map(|e| {
            (0..4)
                .filter(|&side| side_kind(e[0], side) == KIND_OUTER)
                .count()
        })
        .sum();
    assert!(outer > 300, "{outer} outer segments");
    let differ = gpu.iter().zip(&twin).filter(|(a, b)| a != b).count();
    assert!(
        differ * 1000 <= gpu.len(),
        "{differ} edge texels differ from the twin"
    );
    common::assert_clean(&device);
}

#[test]
fn world_width_outlines_scale_with_distance() {
    let device = common::validated_device();
    let scene = spheres(OutlineWidthMode::WorldCoordinates, 0.03);
    let near = render_post(
        &device,
        &scene,
        &view(256, 160),
        &LightRig::default(),
        &settings(),
    );
    let mut far_view = view(256, 160);
    far_view = View::look_at(
        far_view.position * 1.6,
        Vec3::ZERO,
        40f32.to_radians(),
        256,
        160,
    );
    let far = render_post(
        &device,
        &scene,
        &far_view,
        &LightRig::default(),
        &settings(),
    );
    let (a, b) = (orange_pixels(&near).0 as f32, orange_pixels(&far).0 as f32);
    // Outline area ~ perimeter x width, both shrink with distance: 1.6^2 = 2.56.
    assert!(a / b > 1.8 && a / b < 3.6, "near {a} / far {b}");
    common::assert_clean(&device);
}

#[test]
fn screen_width_outlines_are_a_fixed_fraction_of_the_image() {
    let device = common::validated_device();
    let scene = spheres(OutlineWidthMode::ScreenCoordinates, 0.01);
    let small = render_post(
        &device,
        &scene,
        &view(256, 160),
        &LightRig::default(),
        &settings(),
    );
    let large = render_post(
        &device,
        &scene,
        &view(512, 320),
        &LightRig::default(),
        &settings(),
    );
    let (a, b) = (
        orange_pixels(&small).0 as f32,
        orange_pixels(&large).0 as f32,
    );
    // Twice the size: perimeter and width both double, so four times the pixels.
    assert!(b / a > 3.3 && b / a < 4.8, "small {a}, large {b}");
    let gpu_scene = sumi_gbuffer::upload::GpuScene::upload(&device, &scene).expect("upload");
    assert!(metres_to_1080(&gpu_scene) > 0.0);
    drop(gpu_scene);
    common::assert_clean(&device);
}
