//! Device tests of failing frames: an allocation that cannot succeed yields an error naming
//! the image, leaves no object behind, and the executor renders the next frame.

use super::*;
use crate::{Device, DeviceOptions};
use ash::vk;

fn fill_pass(graph: &mut RenderGraph<'_>, image: &mut ImageHandle, name: &str) {
    graph
        .add_pass(name, PassKind::Raster)
        .color(image, LoadOp::Clear(ClearValue::Color([0.0; 4])))
        .side_effect();
}

#[test]
fn an_oversize_transient_image_fails_naming_the_image_and_the_heap() {
    let device = Device::new(&DeviceOptions::validated()).unwrap();
    let largest = 16384u64 * 16384 * 16;
    if device.memory_heap_bytes() >= largest {
        eprintln!("skipped: the heap holds a 16384x16384 RGBA32F image");
        return;
    }
    let mut executor = GraphExecutor::new(&device).unwrap();
    let live = device.objects_live();
    let mut graph = RenderGraph::new();
    let mut big = graph.create_image(
        "oversize test image",
        TransientImage {
            format: vk::Format::R32G32B32A32_SFLOAT,
            width: 16384,
            height: 16384,
        },
    );
    fill_pass(&mut graph, &mut big, "fill oversize");
    let err = executor
        .run(graph)
        .err()
        .expect("a 4 GiB image cannot fit")
        .to_string();
    assert!(err.contains("oversize test image"), "{err}");
    assert!(err.contains("16384x16384") && err.contains("heap"), "{err}");
    assert!(!err.contains('\n'), "one line: {err}");
    assert_eq!(
        device.objects_live(),
        live,
        "the failed image was destroyed"
    );

    let mut graph = RenderGraph::new();
    let mut small = graph.create_image(
        "small image",
        TransientImage {
            format: vk::Format::R8G8B8A8_UNORM,
            width: 8,
            height: 8,
        },
    );
    fill_pass(&mut graph, &mut small, "fill small");
    graph.readback(&small);
    let out = executor.run(graph).unwrap();
    assert_eq!(out.timings().len(), 2);
    assert_eq!(
        device.validation_log().error_count(),
        0,
        "{}",
        device.validation_log().report()
    );
}
