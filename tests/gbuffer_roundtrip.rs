//! GPU round trip of the G-buffer encoding: GLSL `encode_gbuffer` -> G-buffer targets on
//! lavapipe -> Rust `GBuffer::decode`. Every shading-model ID x flag combination must come
//! back exactly and a dense normal sweep within the documented angular error.

mod common;

use glam::Vec3;
use sumi_core::graph::{ClearValue, GraphExecutor, LoadOp, PassKind, RenderGraph, TransientImage};
use sumi_core::{vk, BindingDecl, Buffer, DescriptorKind, GraphicsPipelineDesc, Pipeline};
use sumi_gbuffer::layout::{FieldKind, FIELDS, TARGETS};
use sumi_gbuffer::pack::srgb_encode;
use sumi_gbuffer::{target_format, GBuffer};

const SIZE: u32 = 64;
/// Worst angle between a unit normal and its decoded 2x12-bit octahedral encoding.
const NORMAL_BOUND_DEGREES: f32 = 0.07;

fn hash(i: u32, salt: u32) -> f32 {
    let mut x = i.wrapping_mul(0x9E37_79B9) ^ salt.wrapping_mul(0x85EB_CA6B);
    x ^= x >> 15;
    x = x.wrapping_mul(0x2C1B_3C6D);
    x ^= x >> 12;
    (x & 0xFFFF) as f32 / 65535.0
}

/// A dense sweep of the sphere (Fibonacci spiral) with the axes and diagonals mixed in.
fn sweep_normal(i: u32, count: u32) -> Vec3 {
    let specials = [
        Vec3::X,
        -Vec3::X,
        Vec3::Y,
        -Vec3::Y,
        Vec3::Z,
        -Vec3::Z,
        Vec3::ONE.normalize(),
        -Vec3::ONE.normalize(),
    ];
    if (i as usize) < specials.len() {
        return specials[i as usize];
    }
    let golden = std::f32::consts::PI * (3.0 - 5f32.sqrt());
    let z = 1.0 - 2.0 * (i as f32 + 0.5) / count as f32;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = golden * i as f32;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

fn input(i: u32) -> GBuffer {
    GBuffer {
        base_color: Vec3::new(hash(i, 1), hash(i, 2), hash(i, 3)),
        ao: hash(i, 4),
        normal: sweep_normal(i, SIZE * SIZE),
        shading_model: (i % 16) as u8,
        flags: ((i / 16) % 16) as u8,
        roughness: hash(i, 5),
        metallic: hash(i, 6),
        material_index: ((i * 37) % 65536) as u16,
        shadow_mask: hash(i, 7),
        face_sdf: hash(i, 8),
        face_sdf_mirrored: hash(i, 9),
        highlight_mask: hash(i, 10),
        outline_id: (i % 256) as u8,
        lines_mask: hash(i, 11),
        hair_mask: hash(i, 12),
        emission: Vec3::new(hash(i, 13), hash(i, 14), hash(i, 15)),
    }
}

fn input_bytes(pixels: &[GBuffer]) -> Vec<u8> {
    let mut out = Vec::new();
    for g in pixels {
        let n = g.normal;
        let values = [
            n.x,
            n.y,
            n.z,
            f32::from(g.shading_model),
            f32::from(g.flags),
            f32::from(g.material_index),
            g.roughness,
            g.metallic,
            g.base_color.x,
            g.base_color.y,
            g.base_color.z,
            g.ao,
            g.shadow_mask,
            g.face_sdf,
            g.face_sdf_mirrored,
            g.highlight_mask,
            f32::from(g.outline_id),
            g.lines_mask,
            g.hair_mask,
            0.0,
            g.emission.x,
            g.emission.y,
            g.emission.z,
            0.0,
        ];
        out.extend(values.iter().flat_map(|v| v.to_le_bytes()));
    }
    out
}

#[test]
fn glsl_encoding_round_trips_through_rust_decoding() {
    let device = common::validated_device();
    let pixels: Vec<GBuffer> = (0..SIZE * SIZE).map(input).collect();
    let data = input_bytes(&pixels);
    let inputs = Buffer::with_data(
        &device,
        "gbuffer test inputs",
        vk::BufferUsageFlags::STORAGE_BUFFER,
        &data,
    )
    .unwrap();
    let formats: Vec<vk::Format> = (0..TARGETS.len()).map(target_format).collect();
    let mut desc = GraphicsPipelineDesc::new(
        "gbuffer encode test",
        &sumi_core::shaders::FULLSCREEN_VERT,
        Some(&sumi_gbuffer::shaders::ENCODE_TEST_FRAG),
    );
    let bindings = [BindingDecl::new(
        sumi_gbuffer::shaders::encode_test_frag::INPUTS,
        DescriptorKind::StorageBuffer,
    )];
    desc.bindings = &bindings;
    desc.color_formats = &formats;
    let pipeline = Pipeline::graphics(&device, &desc).unwrap();
    let mut executor = GraphExecutor::new(&device).unwrap();

    let mut graph = RenderGraph::new();
    let mut targets: Vec<_> = formats
        .iter()
        .enumerate()
        .map(|(t, &format)| {
            graph.create_image(
                TARGETS[t].name,
                TransientImage {
                    format,
                    width: SIZE,
                    height: SIZE,
                },
            )
        })
        .collect();
    let mut pass = graph.add_pass("encode", PassKind::Raster);
    for t in targets.iter_mut() {
        pass.color(t, LoadOp::Clear(ClearValue::Color([0.0; 4])));
    }
    pass.bind_static_buffer(
        0,
        DescriptorKind::StorageBuffer,
        inputs.raw,
        0,
        data.len() as u64,
    )
    .execute(|ctx| {
        ctx.bind_pipeline(&pipeline)?;
        ctx.push_constants(&pipeline, &SIZE.to_le_bytes())?;
        ctx.draw(3);
        Ok(())
    });
    let ids: Vec<_> = targets.iter().map(|t| graph.readback(t)).collect();
    let frame = executor.run(graph).unwrap();
    let planes: Vec<&[u8]> = ids.iter().map(|&id| frame.readback(id)).collect();

    let mut combos = std::collections::HashSet::new();
    let mut worst_degrees = 0f32;
    for (i, want) in pixels.iter().enumerate() {
        let mut texels = [[0u8; 4]; TARGETS.len()];
        for (t, plane) in planes.iter().enumerate() {
            texels[t].copy_from_slice(&plane[i * 4..i * 4 + 4]);
        }
        let got = GBuffer::decode(&texels);
        assert_eq!(
            (got.shading_model, got.flags),
            (want.shading_model, want.flags),
            "pixel {i}"
        );
        assert_eq!(got.material_index, want.material_index, "pixel {i}");
        assert_eq!(got.outline_id, want.outline_id, "pixel {i}");
        combos.insert((got.shading_model, got.flags));
        let angle = got
            .normal
            .dot(want.normal)
            .clamp(-1.0, 1.0)
            .acos()
            .to_degrees();
        worst_degrees = worst_degrees.max(angle);
        let rust = GBuffer::decode(&want.encode());
        let fields_gpu = got.to_fields();
        let fields_rust = rust.to_fields();
        for (k, f) in FIELDS.iter().enumerate() {
            if f.kind == FieldKind::Unorm && !f.name.starts_with("normal") {
                let step = 1.0 / ((1u32 << f.bits) - 1) as f32;
                // Base colour and emission are compared in the stored (sRGB-encoded) space: one 8-bit step.
                let (a, b) = if f.name.starts_with("base_color") || f.name.starts_with("emission") {
                    (srgb_encode(fields_gpu[k]), srgb_encode(fields_rust[k]))
                } else {
                    (fields_gpu[k], fields_rust[k])
                };
                assert!(
                    (a - b).abs() <= step * 1.01,
                    "pixel {i} field {}: gpu {} rust {}",
                    f.name,
                    fields_gpu[k],
                    fields_rust[k]
                );
            }
        }
    }
    assert_eq!(combos.len(), 256, "every ID x flag combination covered");
    assert!(
        worst_degrees <= NORMAL_BOUND_DEGREES,
        "worst normal error {worst_degrees} degrees"
    );
    eprintln!(
        "worst normal error: {worst_degrees:.4} degrees over {} normals",
        pixels.len()
    );
    common::assert_clean(&device);
    drop(executor);
    drop(pipeline);
    drop(inputs);
    common::drop_and_assert_clean(device);
}
