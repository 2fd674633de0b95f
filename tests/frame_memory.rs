//! How frames use memory, on lavapipe with the validation layers. Transient images sharing
//! memory (`GraphExecutor::alias_memory`): the demo character's deferred frame with the
//! shadow map, every post pass and every read-back target is the same with shared memory as
//! with memory per image, holds less memory, and is free of synchronization hazards. Frames
//! given back (`Renderer::recycle`): the next frame's readbacks are copied into their
//! buffers, with the same bytes.

mod common;

use std::path::PathBuf;
use sumi::{Frame, FrameRequest, Renderer};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::scene::{load, Limits};
use sumi_toon::{LightRig, ShadowSettings};

const SIZE: u32 = 192;

/// Everything a frame read back, as bytes.
fn outputs(frame: &Frame) -> Vec<Vec<u8>> {
    let gbuffer = frame.gbuffer.as_ref().expect("the G-buffer is read back");
    let mut all = vec![
        frame.beauty_rgba16f.clone(),
        frame.display.clone().unwrap_or_default(),
        gbuffer.stencil.clone(),
        gbuffer.depth.iter().flat_map(|d| d.to_le_bytes()).collect(),
    ];
    all.extend(gbuffer.targets.iter().cloned());
    if let Some(ids) = &frame.ids {
        all.push(ids.iter().flatten().flat_map(|v| v.to_le_bytes()).collect());
    }
    all
}

fn demo_renderer(device: &sumi_core::Device) -> Renderer {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/demo.glb");
    let scene = load(&path, None, &Limits::default()).unwrap();
    let mut renderer = Renderer::new(device, scene).unwrap();
    let camera = renderer.scene().cameras.first().unwrap().clone();
    renderer
        .set_view(&View::from_camera(&camera, SIZE, SIZE))
        .unwrap();
    let mut rig = LightRig::from_scene(renderer.scene());
    rig.shadows = Some(ShadowSettings {
        resolution: 512,
        ..ShadowSettings::default()
    });
    renderer.set_lights(&rig).unwrap();
    renderer
}

/// The default frame with every G-buffer target read back.
fn gbuffer_request() -> FrameRequest {
    FrameRequest {
        gbuffer: true,
        ..FrameRequest::new(SIZE, SIZE)
    }
}

#[test]
fn a_frame_with_shared_transient_memory_equals_one_with_memory_per_image() {
    let device = common::validated_device();
    let mut renderer = demo_renderer(&device);
    let request = gbuffer_request();
    let mut render = |alias: bool| {
        renderer.alias_transient_memory(alias);
        let frame = renderer.render(&request).unwrap();
        // The same frame again reuses the pooled images (and their shared memory), which
        // hold the first frame's contents.
        let again = renderer.render(&request).unwrap();
        assert_eq!(
            outputs(&again),
            outputs(&frame),
            "alias {alias}: deterministic"
        );
        let bytes = renderer.transient_memory_bytes();
        // A frame that keeps no images empties the pool for the next case.
        renderer.keep_frame_images(false);
        renderer.render(&request).unwrap();
        renderer.keep_frame_images(true);
        (outputs(&frame), bytes)
    };
    let (separate, separate_bytes) = render(false);
    let (shared, shared_bytes) = render(true);
    assert!(
        shared == separate,
        "every readback is the same with shared memory"
    );
    assert!(
        shared_bytes < separate_bytes,
        "shared memory holds less: {shared_bytes} bytes against {separate_bytes}"
    );
    common::assert_clean(&device);
    drop(renderer);
    common::drop_and_assert_clean(device);
}

#[test]
fn a_frame_given_back_lends_its_buffers_to_the_next_frame() {
    let device = common::validated_device();
    let mut renderer = demo_renderer(&device);
    let request = FrameRequest {
        ids: true,
        ..gbuffer_request()
    };
    let first = renderer.render(&request).unwrap();
    let expected = outputs(&first);
    let beauty = first.beauty_rgba16f.as_ptr();
    let depth = first.gbuffer.as_ref().map(|g| g.depth.as_ptr());
    let ids = first.ids.as_ref().map(|i| i.as_ptr());
    renderer.recycle(first);
    let second = renderer.render(&request).unwrap();
    assert_eq!(
        outputs(&second),
        expected,
        "the same bytes in reused buffers"
    );
    let reused = std::iter::once(&second.beauty_rgba16f)
        .chain(second.gbuffer.iter().flat_map(|g| &g.targets))
        .any(|b| b.as_ptr() == beauty);
    assert!(
        reused,
        "the first frame's beauty buffer took one of the copies"
    );
    assert_eq!(
        second.gbuffer.as_ref().map(|g| g.depth.as_ptr()),
        depth,
        "the depths are decoded into the first frame's vector"
    );
    assert_eq!(
        second.ids.as_ref().map(|i| i.as_ptr()),
        ids,
        "the ids are decoded into the first frame's vector"
    );
    common::assert_clean(&device);
    drop(renderer);
    common::drop_and_assert_clean(device);
}

/// Frames whose lit areas move, grow and shrink, each given back before the next: every
/// beauty equals the same frame rendered into a new buffer (the lit-area copy zeroes what
/// the earlier frame left outside the new area).
#[test]
fn given_back_beauty_buffers_hold_only_the_new_frame() {
    let device = common::validated_device();
    let mut recycling = demo_renderer(&device);
    let mut fresh = demo_renderer(&device);
    let request = FrameRequest::new(SIZE, SIZE);
    let bounds = recycling.scene().bounds;
    // (yaw, margin): the character whole, then small and off to the side, then close up.
    let shots = [
        (0.0f32, 1.05f32),
        (1.6, 3.0),
        (3.5, 0.6),
        (0.3, 2.0),
        (5.0, 1.2),
    ];
    let mut kept = None;
    for (i, &(yaw, margin)) in shots.iter().enumerate() {
        let view = View::framing(&bounds, yaw, 0.2, 0.6, margin, SIZE, SIZE);
        recycling.set_view(&view).unwrap();
        fresh.set_view(&view).unwrap();
        let frame = recycling.render(&request).unwrap();
        let expected = fresh.render(&request).unwrap();
        assert_eq!(
            frame.beauty_rgba16f, expected.beauty_rgba16f,
            "shot {i}: the same beauty as a new buffer's"
        );
        if let Some(pointer) = kept {
            assert_eq!(
                frame.beauty_rgba16f.as_ptr(),
                pointer,
                "shot {i}: the given-back buffer is reused"
            );
        }
        kept = Some(frame.beauty_rgba16f.as_ptr());
        recycling.recycle(frame);
    }
    common::assert_clean(&device);
    drop((recycling, fresh));
    common::drop_and_assert_clean(device);
}
