//! `sumi batch JOB.toml`: models x views x poses rendered by one device into EXR (and PNG)
//! files with a camera sidecar each and a `manifest.jsonl`, resumable and shardable
//! (`docs/batch.md`).

mod job;
mod manifest;
mod sidecar;
mod slurm;
mod views;

use super::render::writer::{write_job, Encoding, WriteJob};
use super::view_args::{front_yaw, LightArgs, LightConvention, LightsArg};
use anyhow::{bail, Context, Result};
use clap::ValueEnum;
use job::{Job, Normalize};
use manifest::{Entry, OutputFile};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use sumi::capture::{Aov, ExrFormat, ExrHeader};
use sumi::renderer::{FrameRequest, Renderer};
use sumi_core::{Device, DeviceOptions};
use sumi_gbuffer::scene::motion::{HumanoidPose, MotionPlayer, MotionSpec};
use sumi_gbuffer::scene::{Playback, Pose, Scene};

/// Arguments of `sumi batch`.
#[derive(clap::Args, Debug)]
pub struct BatchArgs {
    /// The job file (TOML, `docs/batch.md`).
    pub job: PathBuf,
    /// Render only shard K of N (1-based): the items whose index is K-1 modulo N. Its
    /// manifest is `manifest.shard-K-of-N.jsonl`.
    #[arg(long, value_name = "K/N", value_parser = parse_shard)]
    pub shard: Option<(usize, usize)>,
    /// Stop at the first item that fails (default: record it and go on).
    #[arg(long)]
    pub fail_fast: bool,
    /// Merge the N shard manifests into `manifest.jsonl` and exit.
    #[arg(long, value_name = "N")]
    pub merge_shards: Option<usize>,
    /// Submit the job to Slurm: an array of `--tasks` shard tasks and a merge job after
    /// them, scripts in `OUTPUT/slurm/` (`docs/batch.md`).
    #[arg(long, conflicts_with_all = ["shard", "merge_shards", "fail_fast"])]
    pub slurm: bool,
    /// Shard tasks of `--slurm`.
    #[arg(long, value_name = "N", requires = "slurm", value_parser = slurm::parse_tasks,
          default_value_t = slurm::DEFAULT_TASKS)]
    pub tasks: usize,
    /// With `--slurm`: write the scripts and print the sbatch commands, submit nothing.
    #[arg(long, requires = "slurm")]
    pub dry_run: bool,
}

/// Parses `K/N` with 1 <= K <= N <= 100000.
fn parse_shard(text: &str) -> std::result::Result<(usize, usize), String> {
    let bad = || format!("{text:?} is not K/N with 1 <= K <= N <= 100000");
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let (k, n) = (
        k.trim().parse::<usize>().map_err(|_| bad())?,
        n.trim().parse::<usize>().map_err(|_| bad())?,
    );
    if k == 0 || k > n || n > 100_000 {
        return Err(bad());
    }
    Ok((k, n))
}

/// The AOV a job layer name selects.
pub(crate) fn layer_aov(name: &str) -> Option<Aov> {
    Aov::from_str(name, true).ok()
}

/// The manifest file of a run (the shard's, or the whole job's).
fn manifest_path(output: &Path, shard: Option<(usize, usize)>) -> PathBuf {
    match shard {
        Some((k, n)) => output.join(format!("manifest.shard-{k}-of-{n}.jsonl")),
        None => output.join("manifest.jsonl"),
    }
}

/// A file-name-safe form of `text`.
fn slug(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The pose entry's name and its motion (None for the rest pose without expressions).
fn motion_of(job: &Job, p: usize, scene: &Scene) -> Result<(String, Option<MotionSpec>)> {
    let Some(entry) = job.file.poses.get(p) else {
        return Ok(("rest".into(), None));
    };
    let pose = match (entry.pose.as_str(), &job.pose_files[p]) {
        ("rest", _) => None,
        ("tpose", _) => Some(HumanoidPose::tpose()),
        ("apose", _) => Some(HumanoidPose::apose()),
        (_, Some(file)) => Some(
            sumi_gbuffer::scene::motion::load_pose_file(file)
                .with_context(|| format!("poses[{p}]"))?
                .pose,
        ),
        (other, None) => bail!("poses[{p}]: unknown pose {other:?}"),
    };
    if (pose.is_some() || !entry.expressions.is_empty()) && scene.avatar.is_none() {
        bail!("poses[{p}]: the model is not a VRM avatar (no humanoid)");
    }
    let name = match &job.pose_files[p] {
        Some(file) => file
            .file_stem()
            .map_or("pose".into(), |s| s.to_string_lossy().into_owned()),
        None => entry.pose.clone(),
    };
    if pose.is_none() && entry.expressions.is_empty() {
        return Ok((name, None));
    }
    Ok((
        name,
        Some(MotionSpec {
            animation: None,
            playback: Playback::Loop,
            pose,
            clip: None,
            expressions: entry
                .expressions
                .iter()
                .map(|(k, v)| (k.clone(), *v))
                .collect(),
            springs: false,
        }),
    ))
}

/// Everything one model's items share.
struct ModelRun<'a> {
    job: &'a Job,
    index: usize,
    path: &'a Path,
    cameras: &'a [views::CameraSpec],
}

/// Renders the items of one model that `wanted` selects and are not done; every item
/// finished is passed to `done`.
fn run_model(
    device: &Device,
    run: &ModelRun<'_>,
    wanted: &dyn Fn(usize) -> bool,
    done: &mut dyn FnMut(Entry) -> Result<()>,
) -> Result<()> {
    let job = run.job;
    let poses = job.file.poses.len().max(1);
    let views = run.cameras.len();
    let first = run.index * poses * views;
    let items: Vec<usize> = (first..first + poses * views)
        .filter(|&i| wanted(i))
        .collect();
    if items.is_empty() {
        return Ok(());
    }
    let model = run.path.display().to_string();
    let fail_all = |error: String, done: &mut dyn FnMut(Entry) -> Result<()>| -> Result<()> {
        for &i in &items {
            let (p, v) = ((i - first) / views, (i - first) % views);
            done(Entry {
                index: i,
                model: model.clone(),
                view: v,
                pose: format!("{p}"),
                status: "error".into(),
                error: Some(error.clone()),
                outputs: Vec::new(),
            })?;
        }
        Ok(())
    };
    let mut renderer = match Renderer::load(device, run.path, None) {
        Ok(r) => r,
        Err(e) => return fail_all(format!("{e:#}"), done),
    };
    let lights = LightArgs {
        lights: match job.file.lights.as_str() {
            "rig" => LightsArg::Rig,
            "single" => LightsArg::Single,
            "peer" => LightsArg::Peer,
            _ => LightsArg::Auto,
        },
        ambient: None,
        no_shadows: false,
        rim_lit_side: false,
        light_yaw: 0.0,
        ambient_ground: None,
        light_convention: LightConvention::Spec,
    };
    let rig = lights.rig(renderer.scene(), 0.0)?;
    renderer.set_lights(&rig)?;
    let bounds = renderer.bounds();
    let n = views::normalization(&bounds, job.file.normalize == Normalize::UnitBox);
    let front = front_yaw(renderer.scene());
    let [w, h] = job.file.size;
    let ss = job.file.supersample;
    let mut aovs: Vec<Aov> = job
        .file
        .layers
        .iter()
        .filter_map(|l| layer_aov(l))
        .collect();
    aovs.sort();
    aovs.dedup();
    let request = FrameRequest {
        gbuffer: !aovs.is_empty(),
        emission: aovs.contains(&Aov::Emission),
        supersample: ss,
        ..FrameRequest::new(w * ss, h * ss)
    };
    let encoding = Encoding {
        exr: ExrFormat::default(),
        output: request.post.output,
    };
    let model_dir = format!(
        "m{:04}_{}",
        run.index,
        slug(&run.path.file_stem().unwrap_or_default().to_string_lossy())
    );
    for p in 0..poses {
        let todo: Vec<usize> = items
            .iter()
            .copied()
            .filter(|&i| (i - first) / views == p)
            .collect();
        if todo.is_empty() {
            continue;
        }
        let (pose_name, spec) = match motion_of(job, p, renderer.scene()) {
            Ok(m) => m,
            Err(e) => {
                for &i in &todo {
                    done(Entry {
                        index: i,
                        model: model.clone(),
                        view: (i - first) % views,
                        pose: format!("{p}"),
                        status: "error".into(),
                        error: Some(format!("{e:#}")),
                        outputs: Vec::new(),
                    })?;
                }
                continue;
            }
        };
        let pose = match spec {
            Some(spec) => {
                MotionPlayer::new(renderer.scene(), spec)?.pose_at(renderer.scene(), 0.0, None)?
            }
            None => Pose::rest(renderer.scene()),
        };
        renderer.set_pose(&pose)?;
        let expressions = job
            .file
            .poses
            .get(p)
            .map(|e| e.expressions.clone())
            .unwrap_or_default();
        let pose_dir = format!("p{p:02}_{}", slug(&pose_name));
        for i in todo {
            let v = (i - first) % views;
            let camera = &run.cameras[v];
            let view = views::view(camera, &bounds, front, n, w * ss, h * ss);
            renderer.set_view(&view)?;
            let frame = renderer.render(&request)?;
            let stem = format!("{model_dir}/{pose_dir}/v{v:04}");
            let folder = job.output.join(&model_dir).join(&pose_dir);
            std::fs::create_dir_all(&folder)
                .with_context(|| format!("creating {}", folder.display()))?;
            let exr = format!("{stem}.exr");
            let header = ExrHeader {
                world_to_camera: view.view.to_cols_array(),
                world_to_ndc: view.view_proj().to_cols_array(),
                settings: format!(
                    "renderer=sumi {}\ninput={model}\nview={v}\npose={pose_name}",
                    env!("CARGO_PKG_VERSION")
                ),
            };
            let sidecar = sidecar::Sidecar::new(
                &view,
                &sidecar::SidecarInputs {
                    model: &model,
                    size: job.file.size,
                    fov_degrees: camera.fov,
                    normalization: n,
                    pose: &pose_name,
                    expressions: &expressions,
                    seed: camera.seed,
                    yaw_pitch: [camera.yaw, camera.pitch],
                },
            );
            write_job(
                &WriteJob {
                    path: job.output.join(&exr),
                    frame,
                    aovs: aovs.clone(),
                    supersample: ss,
                    header,
                    preview: job.file.png,
                },
                encoding,
            )?;
            let json = format!("{stem}.json");
            let text = serde_json::to_string_pretty(&sidecar)?;
            sumi::capture::write_atomically(&job.output.join(&json), |f| {
                use std::io::Write;
                f.write_all(text.as_bytes())?;
                Ok(())
            })?;
            let mut files = vec![exr, json];
            if job.file.png {
                files.push(format!("{stem}.png"));
            }
            let outputs = files
                .into_iter()
                .map(|path| {
                    let sha256 = manifest::sha256_of(&job.output.join(&path))?;
                    Ok(OutputFile { path, sha256 })
                })
                .collect::<Result<Vec<_>>>()?;
            done(Entry {
                index: i,
                model: model.clone(),
                view: v,
                pose: pose_name.clone(),
                status: "ok".into(),
                error: None,
                outputs,
            })?;
        }
    }
    Ok(())
}

/// Merges the `n` shard manifests of `job` into `manifest.jsonl`.
fn merge(job: &Job, n: usize) -> Result<()> {
    let mut all = BTreeMap::new();
    for k in 1..=n {
        let path = manifest_path(&job.output, Some((k, n)));
        if !path.is_file() {
            bail!("--merge-shards {n}: {} is missing", path.display());
        }
        all.extend(manifest::read(&path));
    }
    manifest::rewrite(&manifest_path(&job.output, None), &all)?;
    eprintln!("merged {n} shard manifests: {} items", all.len());
    Ok(())
}

/// Runs `sumi batch`.
pub fn run(args: &BatchArgs) -> Result<()> {
    let job = Job::load(&args.job)?;
    if args.slurm {
        return slurm::submit(&job, &args.job, args.tasks, args.dry_run);
    }
    if let Some(n) = args.merge_shards {
        return merge(&job, n);
    }
    let cameras = views::cameras(&job.file.views);
    let manifest_file = manifest_path(&job.output, args.shard);
    let mut entries = manifest::read(&manifest_file);
    entries.retain(|_, e| manifest::is_done(&job.output, e));
    let skipped = entries.len();
    let wanted =
        |i: usize| args.shard.is_none_or(|(k, n)| i % n == k - 1) && !entries.contains_key(&i);
    let device = Device::new(&DeviceOptions::default()).context("creating the Vulkan device")?;
    let mut appender = manifest::Appender::open(&manifest_file)?;
    let mut fresh: Vec<Entry> = Vec::new();
    let mut failed = 0;
    let mut failure: Option<anyhow::Error> = None;
    for (m, path) in job.models.iter().enumerate() {
        let run = ModelRun {
            job: &job,
            index: m,
            path,
            cameras: &cameras,
        };
        let mut done = |e: Entry| -> Result<()> {
            appender.push(&e)?;
            if e.status != "ok" {
                failed += 1;
                eprintln!(
                    "sumi: batch item {} ({} view {}): {}",
                    e.index,
                    e.model,
                    e.view,
                    e.error.as_deref().unwrap_or("failed")
                );
                if args.fail_fast {
                    fresh.push(e);
                    bail!("stopped at the first failure (--fail-fast)");
                }
            }
            fresh.push(e);
            Ok(())
        };
        if let Err(e) = run_model(&device, &run, &wanted, &mut done) {
            failure = Some(e);
            break;
        }
    }
    let written = fresh.iter().filter(|e| e.status == "ok").count();
    for e in fresh {
        entries.insert(e.index, e);
    }
    manifest::rewrite(&manifest_file, &entries)?;
    if let Some(e) = failure {
        return Err(e);
    }
    eprintln!(
        "batch: {written} written, {skipped} already done, {failed} failed ({})",
        manifest_file.display()
    );
    if failed > 0 {
        bail!(
            "{failed} items failed (listed in {})",
            manifest_file.display()
        );
    }
    Ok(())
}
