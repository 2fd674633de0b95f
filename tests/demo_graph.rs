//! The core demo graph on lavapipe: pixel-exact output, validation clean, no per-frame
//! Vulkan objects, and proof that synchronization validation is live.

mod common;

use sumi_core::demo::DemoGraph;
use sumi_core::graph::{GraphExecutor, RenderGraph};

fn render(executor: &mut GraphExecutor, demo: &DemoGraph, width: u32, height: u32) -> Vec<u8> {
    let mut graph = RenderGraph::new();
    let outputs = demo.add_to(&mut graph, width, height).expect("demo graph");
    let id = graph.readback(&outputs.output);
    let frame = executor.run(graph).expect("frame runs");
    assert_eq!(
        frame.timings().len(),
        4,
        "three passes and the readback run"
    );
    frame.readback(id).to_vec()
}

fn assert_matches_reference(pixels: &[u8], width: u32, height: u32) {
    let expected = DemoGraph::expected(width, height);
    assert_eq!(pixels.len(), expected.len() * 4);
    let mut worst = 0;
    for (i, (got, want)) in pixels.chunks_exact(4).zip(&expected).enumerate() {
        for c in 0..4 {
            let diff = (i32::from(got[c]) - i32::from(want[c])).abs();
            worst = worst.max(diff);
            assert!(
                diff <= 1,
                "pixel ({}, {}) channel {c}: got {:?}, expected {:?}",
                i as u32 % width,
                i as u32 / width,
                &got[..4],
                want
            );
        }
    }
    assert!(worst <= 1);
}

#[test]
fn demo_graph_matches_cpu_reference_and_is_validation_clean() {
    let device = common::validated_device();
    let demo = DemoGraph::new(&device).unwrap();
    let mut executor = GraphExecutor::new(&device).unwrap();
    let (w, h) = (96, 64);
    let first = render(&mut executor, &demo, w, h);
    assert_matches_reference(&first, w, h);
    let objects_after_first = device.objects_created();
    let images_after_first = executor.pooled_images();
    for _ in 0..3 {
        let again = render(&mut executor, &demo, w, h);
        assert_eq!(again, first, "output is deterministic");
    }
    assert_eq!(
        device.objects_created(),
        objects_after_first,
        "steady-state frames create no Vulkan object"
    );
    assert_eq!(executor.pooled_images(), images_after_first);
    common::assert_clean(&device);
    drop(executor);
    drop(demo);
    common::drop_and_assert_clean(device);
}

/// An executor told not to keep its images frees them once the GPU is done: the pool is
/// empty, an image read back in place lives on only until its readback is taken (its
/// memory is freed then), and the next frame makes them again, with the same output.
#[test]
fn an_executor_that_keeps_no_images_frees_them_after_each_frame() {
    let device = common::validated_device();
    let demo = DemoGraph::new(&device).unwrap();
    let mut executor = GraphExecutor::new(&device).unwrap();
    let (w, h) = (96, 64);
    let kept = render(&mut executor, &demo, w, h);
    assert!(
        executor.pooled_images() > 0,
        "frames keep their images by default"
    );
    executor.keep_images(false);
    for _ in 0..2 {
        let mut graph = RenderGraph::new();
        let outputs = demo.add_to(&mut graph, w, h).expect("demo graph");
        let id = graph.readback(&outputs.output);
        let mut frame = executor.run(graph).expect("frame runs");
        assert_eq!(
            frame.readback(id),
            &kept[..],
            "the readback survives the images"
        );
        let before = device.allocated_bytes();
        let taken = frame.take_readback(id);
        let after = device.allocated_bytes();
        assert_eq!(taken, kept);
        if device.properties.device_type == sumi_core::vk::PhysicalDeviceType::CPU {
            assert!(
                after < before,
                "taking an in-place readback frees its image ({before} -> {after} bytes)"
            );
            assert!(
                frame.readback(id).is_empty(),
                "a taken readback reads as empty"
            );
        }
        assert_eq!(executor.pooled_images(), 0, "no image is kept");
    }
    executor.keep_images(true);
    assert_eq!(render(&mut executor, &demo, w, h), kept);
    assert!(executor.pooled_images() > 0);
    common::assert_clean(&device);
    drop(executor);
    drop(demo);
    common::drop_and_assert_clean(device);
}

/// On a CPU device a read-back colour image is rendered into mapped linear memory and read
/// there; the bytes equal those of the copy to a readback buffer, also for a width whose
/// rows the driver pads.
#[test]
fn in_place_readbacks_equal_copied_ones() {
    let device = common::validated_device();
    let demo = DemoGraph::new(&device).unwrap();
    let mut executor = GraphExecutor::new(&device).unwrap();
    for (w, h) in [(96, 64), (104, 56)] {
        executor.read_back_in_place(false);
        let copied = render(&mut executor, &demo, w, h);
        assert_eq!(executor.in_place_readbacks(), 0);
        executor.read_back_in_place(true);
        let in_place = render(&mut executor, &demo, w, h);
        if device.properties.device_type == sumi_core::vk::PhysicalDeviceType::CPU {
            assert!(
                executor.in_place_readbacks() > 0,
                "read in place on a CPU device"
            );
        }
        assert_eq!(in_place, copied, "{w}x{h}");
    }
    common::assert_clean(&device);
    drop(executor);
    drop(demo);
    common::drop_and_assert_clean(device);
}

#[test]
fn missing_barriers_are_reported_as_hazards() {
    let device = common::validated_device();
    let demo = DemoGraph::new(&device).unwrap();
    let mut executor = GraphExecutor::new(&device).unwrap();
    executor.debug_skip_barriers(true);
    let _ = render(&mut executor, &demo, 32, 32);
    let hazards = device.validation_log().sync_hazards();
    assert!(
        !hazards.is_empty(),
        "sync validation must catch missing barriers:\n{}",
        device.validation_log().report()
    );
    assert!(hazards.iter().any(|m| m.id.contains("SYNC-HAZARD")));
}
