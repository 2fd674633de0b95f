//! Reading the deform pass's posed vertices back to the host, for the GPU-vs-twin tests.
#![allow(dead_code)]

use sumi_core::graph::{Access, GraphExecutor, PassKind, RenderGraph};
use sumi_core::{vk, Buffer, BufferDesc, Device, MemoryLocation};
use sumi_gbuffer::base_pass::BasePipelines;
use sumi_gbuffer::deform::add_deform_pass;
use sumi_gbuffer::scene::Vertex;
use sumi_gbuffer::upload::GpuScene;

/// Runs the deform pass of `gpu` (its pose as last set) and returns every posed vertex.
pub fn read_posed(
    device: &Device,
    executor: &mut GraphExecutor,
    gpu: &GpuScene,
    base: &BasePipelines,
) -> Vec<Vertex> {
    let deform = gpu.deform.as_ref().expect("the scene deforms");
    let size = deform.posed.desc.size;
    let host = Buffer::new(
        device,
        "posed readback",
        BufferDesc {
            size,
            usage: vk::BufferUsageFlags::TRANSFER_DST,
            location: MemoryLocation::GpuToCpu,
        },
    )
    .expect("readback buffer");
    {
        let mut graph = RenderGraph::new();
        let geometry = add_deform_pass(&mut graph, gpu, base.deform());
        let posed = geometry.posed.expect("a deform pass");
        let mut target = graph.import_buffer("posed readback", host.raw, size);
        let (src, dst) = (deform.posed.raw, host.raw);
        let mut pass = graph.add_pass("copy posed vertices", PassKind::Transfer);
        pass.read_buffer(&posed, Access::TransferSrc)
            .write_buffer(&mut target, Access::TransferDst)
            .side_effect();
        pass.execute(move |ctx| {
            let region = vk::BufferCopy::default().size(size);
            // SAFETY: both buffers are alive and `size` bytes long; the graph ordered the copy
            // after the deform pass.
            unsafe { ctx.device.raw.cmd_copy_buffer(ctx.cmd, src, dst, &[region]) };
            Ok(())
        });
        executor.run(graph).expect("deform frame");
    }
    let bytes = host.mapped().expect("host-visible readback");
    let floats: Vec<f32> = bytes
        .chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect();
    floats
        .chunks_exact(18)
        .map(|f| Vertex {
            position: [f[0], f[1], f[2]],
            normal: [f[3], f[4], f[5]],
            tangent: [f[6], f[7], f[8], f[9]],
            uv0: [f[10], f[11]],
            uv1: [f[12], f[13]],
            color: [f[14], f[15], f[16], f[17]],
        })
        .collect()
}
