//! The automatic look rendered on lavapipe with validation: on Godette (VRM 0.x, MToon, a
//! face whose UVs are mirrored) the face shadow map baked from the face mesh makes the SDF
//! face shadow sweep across the face as the light turns round the head, mirrored for light
//! from the other side, measured on the rendered face pixels (found by the ID pass).

mod common;

use glam::Vec3;
use sumi::auto_look::{load_scene_with_cache, LookChoice};
use sumi::renderer::{FrameRequest, Renderer};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::scene::auto::Role;
use sumi_gbuffer::scene::{Limits, ToonModel};
use sumi_toon::LightRig;

const SIZE: u32 = 160;

/// Luminance of every pixel of a frame.
fn luminance(frame: &sumi::Frame) -> Vec<f32> {
    frame
        .beauty_rgba16f
        .chunks_exact(8)
        .map(|p| {
            let f = |i: usize| half::f16::from_le_bytes([p[i], p[i + 1]]).to_f32();
            0.2126 * f(0) + 0.7152 * f(2) + 0.0722 * f(4)
        })
        .collect()
}

#[test]
fn godettes_auto_face_shadow_sweeps_with_the_light_and_mirrors() {
    let Some(assets) = common::gbuffer::shared_assets() else {
        return;
    };
    let cache = common::cli::fresh_dir("auto_look_render");
    let path = assets.join("vrm0/Godette_vrm_v4.vrm");
    let loaded =
        load_scene_with_cache(&path, Some(&LookChoice::Auto), &Limits::default(), &cache).unwrap();
    let auto = loaded.auto.as_ref().unwrap();
    let head = auto.head.clone().unwrap();
    let face = auto.with_role(Role::Face).next().unwrap().material;
    let toon = loaded.scene.materials[face].toon.as_ref().unwrap();
    assert_eq!(toon.model, ToonModel::Face);
    assert_eq!(
        toon.face_sdf.unwrap().tex_coord,
        1,
        "Godette's face UVs are mirrored: the map is read through the head projection"
    );

    let device = common::validated_device();
    let mut renderer = Renderer::new(&device, loaded.scene).unwrap();
    let target = head.origin + Vec3::Y * 0.22;
    let view = View::look_at(
        target + head.front * 1.3,
        target,
        30f32.to_radians(),
        SIZE,
        SIZE,
    );
    renderer.set_view(&view).unwrap();
    let request = FrameRequest {
        ids: true,
        ..FrameRequest::new(SIZE, SIZE)
    };
    // `deg` round the head from the front towards the character's right (negative: left).
    let mut render = |deg: f32| {
        let t = deg.to_radians();
        let to_light = head.front * t.cos() + head.right * t.sin();
        renderer.set_lights(&LightRig::single(-to_light)).unwrap();
        renderer.render(&request).unwrap()
    };
    let front = render(0.0);
    let ids = front.ids.clone().unwrap();
    let face_pixels: Vec<usize> = (0..ids.len())
        .filter(|&i| ids[i][2] == face as u32 + 1)
        .collect();
    assert!(
        face_pixels.len() > 2000,
        "{} face pixels",
        face_pixels.len()
    );
    let reference = luminance(&front);
    let right_on_screen = view.project(head.origin + head.right * 0.2).unwrap().0
        > view.project(head.origin).unwrap().0;
    // Lit share of the face, and the mean screen x of its lit pixels (-1 left .. 1 right).
    let mut measure = |deg: f32| {
        let lum = luminance(&render(deg));
        let lit: Vec<usize> = face_pixels
            .iter()
            .copied()
            .filter(|&i| lum[i] >= 0.9 * reference[i])
            .collect();
        let mean_x = lit
            .iter()
            .map(|&i| (i as u32 % SIZE) as f32 / SIZE as f32 * 2.0 - 1.0)
            .sum::<f32>()
            / lit.len().max(1) as f32;
        (lit.len() as f32 / face_pixels.len() as f32, mean_x)
    };
    let mut previous = -1.0f32;
    let mut shares = Vec::new();
    for deg in [165.0, 135.0, 105.0, 75.0, 45.0, 15.0] {
        let (right, right_x) = measure(deg);
        let (left, left_x) = measure(-deg);
        shares.push((deg, right, left));
        assert!(
            right >= previous - 0.01,
            "the lit share grows as the light comes round: {shares:?}"
        );
        assert!(
            (right - left).abs() < 0.1,
            "light from the other side lights the mirrored share: {shares:?}"
        );
        if right > 0.1 && right < 0.9 {
            assert_eq!(
                right_x > 0.0,
                right_on_screen,
                "at {deg}° the lit part is on the light's side (x {right_x})"
            );
            assert_eq!(left_x > 0.0, !right_on_screen, "at -{deg}° (x {left_x})");
        }
        previous = right;
    }
    eprintln!("lit shares (deg, right, left): {shares:?}");
    let (first, last) = (shares[0].1, shares[shares.len() - 1].1);
    assert!(
        first < 0.35,
        "light from behind leaves most of the face unlit: {shares:?}"
    );
    assert!(
        last > 0.9,
        "light from the front lights the face: {shares:?}"
    );
    drop(renderer);
    common::drop_and_assert_clean(device);
}
