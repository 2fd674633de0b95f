//! `sumi bench --model`: the whole pipeline of a model (shadow map, base pass, custom
//! depths, lighting) at the requested size, per pass.

use super::{ms, BenchArgs, LightingArg, Report, Row};
use anyhow::{Context, Result};
use glam::Vec3;
use std::path::Path;
use sumi::FrameRequest;
use sumi_core::{Device, DeviceOptions};
use sumi_gbuffer::scene::motion::MotionPlayer;
use sumi_gbuffer::scene::LightKind;
use sumi_toon::{LightRig, LightingVariant, RigLight, ShadowSettings};

/// One directional light, plus point lights on a ring around the model for `count > 1`.
pub(super) fn rig(count: usize, shadows: bool, bounds: &sumi_gbuffer::scene::Aabb) -> LightRig {
    let mut rig = LightRig::single(Vec3::new(-0.4, -0.5, -0.75));
    let (center, radius) = (bounds.center(), bounds.radius().max(0.1));
    for i in 1..count {
        let a = i as f32 / (count - 1) as f32 * std::f32::consts::TAU;
        rig.lights.push(RigLight {
            kind: LightKind::Point,
            color: Vec3::new(1.0, 0.9, 0.8),
            intensity: radius * radius,
            position: center + Vec3::new(a.cos(), 0.3, a.sin()) * radius * 1.5,
            direction: Vec3::NEG_Z,
            range: Some(radius * 4.0),
        });
    }
    rig.ambient = Vec3::splat(0.05);
    rig.shadows = shadows.then(ShadowSettings::default);
    rig
}

/// Measures `model`'s pipeline.
pub fn run(args: &BenchArgs, model: &Path) -> Result<Report> {
    let (width, height) = args.frame_size();
    let device = Device::new(&DeviceOptions::default()).context("creating the Vulkan device")?;
    let mut renderer = crate::cli::look::load_renderer(&device, model, args.look.as_ref())?;
    let bounds = renderer.scene().bounds;
    let view = args.camera.view(renderer.scene(), 0.0, width, height)?;
    renderer.set_view(&view)?;
    renderer.set_lights(&rig(args.lights, args.shadows, &bounds))?;
    let mut post = sumi_post::PostSettings::default();
    if args.no_post {
        post = sumi_post::PostSettings::none();
    }
    post.output.enabled = args.display;
    let request = FrameRequest {
        width,
        height,
        post,
        hair_shadow_light_fixed: false,
        gbuffer: false,
        emission: false,
        ids: false,
        gbuffer_targets: None,
        hull_outlines: true,
        supersample: 1,
        lighting: match args.lighting {
            LightingArg::Fullscreen => LightingVariant::Fullscreen,
            LightingArg::Unified => LightingVariant::FullscreenUnified,
            LightingArg::Compute => LightingVariant::Compute,
            LightingArg::Forward => LightingVariant::Forward,
        },
    };
    let mut motion = match args.motion.spec(renderer.scene())? {
        Some(spec) => Some(MotionPlayer::new(renderer.scene(), spec)?),
        None => None,
    };
    let mut per_pass: Vec<(String, Vec<f64>)> = Vec::new();
    let (mut gpu_total, mut wall, mut pose_ms) = (Vec::new(), Vec::new(), Vec::new());
    let (mut compile_ms, mut record_ms, mut wait_ms) = (Vec::new(), Vec::new(), Vec::new());
    let mut objects_before = 0;
    for frame in 0..args.warmup + args.frames {
        if frame == args.warmup {
            objects_before = device.objects_created();
        }
        if let Some(player) = &mut motion {
            let start = std::time::Instant::now();
            let time = frame as f32 / super::BENCH_FPS;
            let pose = player.pose_at(renderer.scene(), time, args.motion.look_target(&view))?;
            renderer.set_pose(&pose)?;
            if frame >= args.warmup {
                pose_ms.push(ms(start.elapsed()));
            }
        }
        let start = std::time::Instant::now();
        let timed = renderer.render_timed(&request)?;
        let elapsed = start.elapsed();
        if frame < args.warmup {
            continue;
        }
        wall.push(ms(elapsed));
        gpu_total.push(timed.gpu_total_ms);
        compile_ms.push(ms(timed.cpu.compile));
        record_ms.push(ms(timed.cpu.record));
        wait_ms.push(ms(timed.cpu.submit_wait));
        for (name, t) in timed.passes {
            match per_pass.iter_mut().find(|(n, _)| *n == name) {
                Some((_, v)) => v.push(t),
                None => per_pass.push((name, vec![t])),
            }
        }
    }
    let mut rows: Vec<Row> = per_pass
        .into_iter()
        .map(|(name, v)| Row::new(format!("gpu: {name}"), v))
        .collect();
    rows.push(Row::new("gpu: frame total", gpu_total));
    if !pose_ms.is_empty() {
        rows.push(Row::new("cpu: pose (evaluate + upload)", pose_ms));
    }
    rows.push(Row::new("cpu: graph compile", compile_ms));
    rows.push(Row::new("cpu: acquire + record", record_ms));
    rows.push(Row::new("cpu: submit + wait", wait_ms));
    let fps: Vec<f64> = wall.iter().map(|ms| 1000.0 / ms.max(1e-6)).collect();
    rows.push(Row::new("wall: frame (build+run+wait)", wall));
    rows.push(Row::new("frames per second (render + readback)", fps));
    let triangles: usize = renderer
        .scene()
        .instances
        .iter()
        .map(|i| renderer.scene().primitives[i.primitive].indices.len() / 3)
        .sum();
    Ok(Report {
        device: device.name.clone(),
        subject: format!(
            "{} ({triangles} triangles, {} lights{}, {:?} lighting{})",
            model.display(),
            args.lights,
            if args.shadows { ", shadows" } else { "" },
            request.lighting,
            match (request.lighting, renderer.lights_forward(&request)) {
                (LightingVariant::Forward, false) => ": deferred, the G-buffer is read",
                _ => "",
            },
        ),
        size: [width, height],
        frames: args.frames,
        steady_state_objects_created: device.objects_created() - objects_before,
        rows,
    })
}
