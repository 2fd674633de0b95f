//! `sumi bench`: per-pass GPU time of the demo graph and the graph's own CPU cost.

use anyhow::{Context, Result};
use std::time::Duration;
use sumi_core::demo::DemoGraph;
use sumi_core::graph::{
    compile, ClearValue, GraphExecutor, ImageHandle, LoadOp, PassKind, RenderGraph, TransientImage,
};
use sumi_core::shaders::{self, bench_step_comp as step};
use sumi_core::{vk, BindingDecl, DescriptorKind, Device, DeviceOptions, Pipeline};

/// Arguments of `sumi bench`.
#[derive(clap::Args)]
pub struct BenchArgs {
    /// Frame size of the demo graph.
    #[arg(long, default_value = "1920x1080", value_parser = super::parse_size)]
    size: (u32, u32),
    /// Measured frames (after warm-up).
    #[arg(long, default_value_t = 20)]
    frames: usize,
    /// Warm-up frames, not measured.
    #[arg(long, default_value_t = 3)]
    warmup: usize,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

fn median(mut values: Vec<f64>) -> f64 {
    if values.is_empty() {
        return 0.0;
    }
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        (values[n / 2 - 1] + values[n / 2]) / 2.0
    }
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1e3
}

/// One measured figure: a name and its median over the frames, in milliseconds.
struct Row {
    name: String,
    median_ms: f64,
}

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

/// Runs the benchmark and prints its table or JSON.
pub fn run(args: &BenchArgs) -> Result<()> {
    let (width, height) = args.size;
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
        .map(|(name, v)| Row {
            name: format!("gpu: {name}"),
            median_ms: median(v),
        })
        .collect();
    rows.push(Row {
        name: "gpu: demo frame total".into(),
        median_ms: median(gpu_total),
    });
    rows.push(Row {
        name: "wall: demo frame (build+run+wait)".into(),
        median_ms: median(wall),
    });
    rows.push(Row {
        name: "cpu: 21-pass graph compile".into(),
        median_ms: median(compile_ms),
    });
    rows.push(Row {
        name: "cpu: 21-pass graph record".into(),
        median_ms: median(record_ms),
    });
    if args.json {
        let entries: Vec<String> = rows
            .iter()
            .map(|r| {
                format!(
                    "    {{\"name\": {:?}, \"median_ms\": {:.4}}}",
                    r.name, r.median_ms
                )
            })
            .collect();
        println!(
            "{{\n  \"device\": {:?},\n  \"size\": [{width}, {height}],\n  \"frames\": {},\n  \"steady_state_objects_created\": {steady_objects},\n  \"rows\": [\n{}\n  ]\n}}",
            device.name,
            args.frames,
            entries.join(",\n")
        );
    } else {
        println!(
            "device: {}  size: {width}x{height}  frames: {} (after {} warm-up)",
            device.name, args.frames, args.warmup
        );
        println!("{:<40} {:>12}", "measure", "median ms");
        for r in &rows {
            println!("{:<40} {:>12.3}", r.name, r.median_ms);
        }
        println!("Vulkan objects created in steady-state frames: {steady_objects}");
    }
    Ok(())
}
