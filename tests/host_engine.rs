//! The host-engine path of `examples/host_engine.rs`: the host's own instance (validation on,
//! its own messenger), device and image; sumi renders into that image; the pixels equal
//! sumi's own beauty through the sRGB encoding, and the host's validation saw nothing.

mod common;

#[path = "../examples/host_engine.rs"]
mod host_engine;

use glam::Vec3;
use host_engine::{render_on_host, Host, HOST_VALIDATION_MESSAGES};
use std::sync::atomic::Ordering;
use sumi::{FrameRequest, Renderer};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::pack::srgb_encode;
use sumi_gbuffer::scene::{load, Limits};

#[test]
fn sumi_renders_into_an_image_the_host_owns() {
    let dir = std::env::temp_dir().join(format!("sumi-host-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let model = dir.join("quads.glb");
    let quads = [
        ("Face", [0.0, 0.0, 0.0], 1.0, 1.0),
        ("Prop", [1.5, -0.7, 0.0], 0.3, 0.3),
    ];
    std::fs::write(&model, common::glb::quads_glb(&quads)).unwrap();
    let scene = load(&model, None, &Limits::default()).unwrap();
    std::fs::remove_dir_all(&dir).ok();
    let (w, h) = (64, 48);
    let view = View::look_at(
        Vec3::new(0.0, 0.0, 5.0),
        Vec3::ZERO,
        45f32.to_radians(),
        w,
        h,
    );

    let host = Host::new().expect("host instance and device");
    let pixels =
        render_on_host(&host, scene.clone(), &view, w, h).expect("render into the host image");
    drop(host);
    assert_eq!(
        HOST_VALIDATION_MESSAGES.load(Ordering::SeqCst),
        0,
        "the host's validation layer saw no message"
    );

    // The same frame through sumi's own device and readback.
    let device = common::validated_device();
    let mut renderer = Renderer::new(&device, scene).unwrap();
    renderer.set_view(&view).unwrap();
    renderer
        .set_lights(&sumi_toon::LightRig::key_fill_rim())
        .unwrap();
    let frame = renderer.render(&FrameRequest::new(w, h)).unwrap();
    let mut lit = 0;
    for (i, p) in frame.beauty().iter().enumerate() {
        for c in 0..3 {
            let want = (srgb_encode(p[c].clamp(0.0, 1.0)) * 255.0).round();
            let got = f32::from(pixels[i * 4 + c]);
            assert!(
                (want - got).abs() <= 1.0,
                "pixel {i} channel {c}: host {got}, sumi {want}"
            );
        }
        if p[3] > 0.0 {
            lit += 1;
        }
    }
    assert!(lit > 500, "the quads cover the image ({lit} pixels)");
    drop(renderer);
    common::drop_and_assert_clean(device);
}
