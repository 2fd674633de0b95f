//! Device selection errors, pipeline binding checks, imported images and depth/stencil
//! attachments on lavapipe with validation.

mod common;

use sumi_core::demo::COMBINE_BINDINGS;

use sumi_core::graph::{
    Access, ClearValue, ExternalState, GraphExecutor, ImportedImage, LoadOp, PassKind, RenderGraph,
    TransientImage,
};
use sumi_core::physical::DeviceSelector;
use sumi_core::shaders::{self, demo_combine_comp as combine};
use sumi_core::{
    vk, BindingDecl, CoreError, DescriptorKind, Device, DeviceOptions, Image, ImageDesc, Pipeline,
};

#[test]
fn forcing_a_missing_device_names_it_and_the_available_ones() {
    let options = DeviceOptions {
        selector: Some(DeviceSelector::Name("no-such-gpu".into())),
        ..DeviceOptions::validated()
    };
    let err = Device::new(&options).err().expect("no device matches");
    let text = err.to_string();
    assert!(
        matches!(err, CoreError::ForcedDeviceMissing { .. }),
        "{text}"
    );
    assert!(
        text.contains("no-such-gpu") && text.contains("llvmpipe"),
        "{text}"
    );
}

#[test]
fn pipeline_with_wrong_bindings_fails_at_creation() {
    let device = common::validated_device();
    let mut wrong_kind = COMBINE_BINDINGS;
    wrong_kind[0] = BindingDecl::new(combine::U_ALBEDO, DescriptorKind::SampledImage);
    let err = Pipeline::compute(
        &device,
        "wrong",
        &shaders::DEMO_COMBINE_COMP,
        &wrong_kind,
        &[],
    )
    .err()
    .unwrap();
    assert!(err.to_string().contains("binding 0"), "{err}");
    let missing = &wrong_kind[1..];
    let err = Pipeline::compute(
        &device,
        "missing",
        &shaders::DEMO_COMBINE_COMP,
        missing,
        &[],
    )
    .err()
    .unwrap();
    assert!(err.to_string().contains("u_albedo"), "{err}");
    let err = Pipeline::compute(&device, "stage", &shaders::DEMO_PRESENT_FRAG, &[], &[])
        .err()
        .unwrap();
    assert!(err.to_string().contains("Fragment"), "{err}");
    common::assert_clean(&device);
    common::drop_and_assert_clean(device);
}

#[test]
fn pass_that_binds_less_than_its_pipeline_uses_is_an_error() {
    let device = common::validated_device();
    let decls = COMBINE_BINDINGS;
    let pipeline =
        Pipeline::compute(&device, "combine", &shaders::DEMO_COMBINE_COMP, &decls, &[]).unwrap();
    let mut executor = GraphExecutor::new(&device).unwrap();
    let mut graph = RenderGraph::new();
    let mut out = graph.create_image(
        "out",
        TransientImage {
            format: vk::Format::R16G16B16A16_SFLOAT,
            width: 8,
            height: 8,
        },
    );
    graph
        .add_pass("underbound", PassKind::Compute)
        .bind_storage_write(combine::U_OUT, &mut out)
        .execute(|ctx| ctx.bind_pipeline(&pipeline));
    graph.readback(&out);
    let err = executor
        .run(graph)
        .err()
        .expect("missing bindings are an error");
    assert!(
        err.to_string().contains("underbound") && err.to_string().contains("not bound"),
        "{err}"
    );
    drop(executor);
    drop(pipeline);
    common::drop_and_assert_clean(device);
}

#[test]
fn imported_image_and_depth_stencil_attachment_round_trip() {
    let device = common::validated_device();
    let desc = ImageDesc::new(
        vk::Format::R8G8B8A8_UNORM,
        16,
        8,
        vk::ImageUsageFlags::COLOR_ATTACHMENT | vk::ImageUsageFlags::TRANSFER_SRC,
    );
    let host = Image::new(&device, "host image", desc).unwrap();
    let mut executor = GraphExecutor::new(&device).unwrap();
    let final_state = ExternalState::after(Access::TransferSrc);
    for frame in 0..2 {
        let mut graph = RenderGraph::new();
        let initial = if frame == 0 {
            ExternalState::UNDEFINED
        } else {
            final_state
        };
        let mut target = graph.import_image(
            "host",
            ImportedImage {
                raw: host.raw,
                view: host.view,
                desc,
                initial,
            },
        );
        let mut depth = graph.create_image(
            "depth stencil",
            TransientImage {
                format: vk::Format::D32_SFLOAT_S8_UINT,
                width: 16,
                height: 8,
            },
        );
        graph
            .add_pass("clear", PassKind::Raster)
            .color(
                &mut target,
                LoadOp::Clear(ClearValue::Color([0.0, 0.5, 1.0, 1.0])),
            )
            .depth(&mut depth, LoadOp::Clear(ClearValue::DepthStencil(0.75, 3)));
        graph.export_image(&target, final_state);
        let depth_id = graph.readback(&depth);
        let frame_out = executor.run(graph).unwrap();
        let depth_bytes = frame_out.readback(depth_id);
        assert_eq!(depth_bytes.len(), 16 * 8 * 4);
        assert!(depth_bytes
            .chunks_exact(4)
            .all(|c| f32::from_le_bytes(c.try_into().unwrap()) == 0.75));
    }
    let pixels = host
        .read_back(
            &device,
            (final_state.stage, final_state.access, final_state.layout),
        )
        .unwrap();
    assert!(
        pixels.chunks_exact(4).all(|p| p == [0, 128, 255, 255]),
        "{:?}",
        &pixels[..8]
    );
    common::assert_clean(&device);
    drop(executor);
    drop(host);
    common::drop_and_assert_clean(device);
}

#[test]
fn a_leaked_object_is_reported_at_device_destruction() {
    let device = common::validated_device();
    let info = vk::SamplerCreateInfo::default();
    // SAFETY: a valid create info; the sampler is leaked on purpose.
    let leaked = unsafe { device.raw.create_sampler(&info, None) }.unwrap();
    device.set_name(leaked, "deliberately leaked sampler");
    let log = device.validation_log().clone();
    drop(device);
    assert!(
        log.error_count() > 0,
        "the layer must report the leaked sampler"
    );
    assert!(
        log.report().contains("deliberately leaked sampler") || log.report().contains("VkSampler"),
        "{}",
        log.report()
    );
}
