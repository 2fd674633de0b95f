//! `sumi bench` without a model: per-pass GPU time of the core demo graph and the graph's own
//! CPU cost (compile and record of a 21-pass chain).

use super::{ms, BenchArgs, Report, Row};
use anyhow::{Context, Result};
use sumi_core::demo::DemoGraph;
use sumi_core::graph::{
    compile, ClearValue, GraphExecutor, ImageHandle, LoadOp, PassKind, RenderGraph, TransientImage,
};
use sumi_core::shaders::{self, bench_step_comp as step};
use sumi_core::{vk, BindingDecl, DescriptorKind, Device, DeviceOptions, Pipeline};

/// Builds the 20-pass chain: a clear, 19 compute links, a readback.
fn chain_graph<'a>(pipeline: &'a Pipeline) -> (RenderGraph<'a>, ImageHandle) {
    let mut graph = RenderGraph::new();
    let image = TransientImage {
        format: vk::Format::R8G8B8A8_UNORM,
        width: 64,
        height: 64,
    };
    let mut images: Vec<_> = (0..20)
        .map(|i| graph.create_image(&format!("chain {i}"), image))
        .collect();
    graph
        .add_pass("chain clear", PassKind::Raster)
        .color(&mut images[0], LoadOp::Clear(ClearValue::Color([0.0; 4])));
    for i in 1..20 {
        let (before, after) = images.split_at_mut(i);
        graph
            .add_pass(&format!("chain {i}"), PassKind::Compute)
            .bind_storage_read(step::U_SRC, &before[i - 1])
            .bind_storage_write(step::U_DST, &mut after[0])
            .execute(move |ctx| {
                ctx.bind_pipeline(pipeline)?;
                ctx.dispatch_2d(64, 64, [8, 8]);
                Ok(())
            });
    }
    let last = images
        .pop()
        .context("chain has images")
        .unwrap_or_else(|_| unreachable!());
    (graph, last)
}

/// Measures the demo graph.
pub fn run(args: &BenchArgs) -> Result<Report> {
    let (width, height) = args.frame_size();
    let device = Device::new(&DeviceOptions::default()).context("creating the Vulkan device")?;
    let demo = DemoGraph::new(&device)?;
    let mut executor = GraphExecutor::new(&device)?;
    let mut per_pass: Vec<(String, Vec<f64>)> = Vec::new();
    let mut gpu_total = Vec::new();
    let mut wall = Vec::new();
    let mut objects_before = 0;
    for frame in 0..args.warmup + args.frames {
        if frame == args.warmup {
            objects_before = device.objects_created();
        }
        let start = std::time::Instant::now();
        let mut graph = RenderGraph::new();
        let outputs = demo.add_to(&mut graph, width, height)?;
        graph.readback(&outputs.output);
        let out = executor.run(graph)?;
        let elapsed = start.elapsed();
        if frame < args.warmup {
            continue;
        }
        wall.push(ms(elapsed));
        gpu_total.push(out.total_gpu_ms());
        for t in out.timings() {
            match per_pass.iter_mut().find(|(n, _)| *n == t.name) {
                Some((_, v)) => v.push(t.gpu_ms),
                None => per_pass.push((t.name.clone(), vec![t.gpu_ms])),
            }
        }
    }
    let steady_objects = device.objects_created() - objects_before;

    let chain_bindings = [
        BindingDecl::new(step::U_SRC, DescriptorKind::StorageImage),
        BindingDecl::new(step::U_DST, DescriptorKind::StorageImage),
    ];
    let chain = Pipeline::compute(
        &device,
        "bench chain step",
        &shaders::BENCH_STEP_COMP,
        &chain_bindings,
        &[],
    )?;
    let (mut compile_ms, mut record_ms) = (Vec::new(), Vec::new());
    for frame in 0..args.warmup + args.frames {
        let (mut graph, last) = chain_graph(&chain);
        graph.readback(&last);
        let start = std::time::Instant::now();
        compile(&graph)?;
        let pure_compile = start.elapsed();
        let out = executor.run(graph)?;
        if frame >= args.warmup {
            compile_ms.push(ms(pure_compile));
            record_ms.push(ms(out.cpu_times().record));
        }
    }

    let mut rows: Vec<Row> = per_pass
        .into_iter()
        .map(|(name, v)| Row::new(format!("gpu: {name}"), v))
        .collect();
    rows.push(Row::new("gpu: demo frame total", gpu_total));
    rows.push(Row::new("wall: demo frame (build+run+wait)", wall));
    rows.push(Row::new("cpu: 21-pass graph compile", compile_ms));
    rows.push(Row::new("cpu: 21-pass graph record", record_ms));
    Ok(Report {
        device: device.name.clone(),
        subject: "core demo graph".into(),
        size: [width, height],
        frames: args.frames,
        steady_state_objects_created: steady_objects,
        rows,
    })
}
