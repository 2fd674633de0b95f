//! `sumi batch JOB.toml`: models x views x poses rendered by one device into EXR (and PNG)
//! files with a camera sidecar each and a `manifest.jsonl`, resumable and shardable
//! (`docs/batch.md`).

mod job;
mod manifest;
mod model;
mod output;
mod sidecar;
mod slurm;
mod views;

use anyhow::{bail, Context, Result};
use clap::ValueEnum;
use job::Job;
use manifest::Entry;
use model::ModelRun;
use output::ItemWriter;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use sumi::auto_look::{load_scene, LookChoice};
use sumi::capture::Aov;
use sumi::renderer::Renderer;
use sumi_core::{Device, DeviceOptions};
use sumi_gbuffer::scene::{Limits, Scene};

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

/// Parses model `path` on a worker thread while the previous model renders. The upload stays
/// on the render thread: uploading while another model's frames run made the frames of the
/// model in flight differ from a run without the overlap (and `vkDeviceWaitIdle` in a
/// renderer's teardown raced the upload's queue submissions), so shards would not match.
/// The automatic look's bakes run here too (CPU only, deterministic).
fn load_later(path: PathBuf, look: Option<LookChoice>) -> std::thread::JoinHandle<Result<Scene>> {
    std::thread::spawn(move || {
        let loaded = load_scene(&path, look.as_ref(), &Limits::default())?;
        for line in &loaded.fallbacks {
            eprintln!("sumi: warning: {}: look auto: {line}", path.display());
        }
        Ok(loaded.scene)
    })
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
    let per_model = job.file.lights.list().len() * job.file.poses.len().max(1) * cameras.len();
    let runs: Vec<ModelRun<'_>> = job
        .models
        .iter()
        .enumerate()
        .map(|(m, path)| ModelRun {
            job: &job,
            index: m,
            path,
            cameras: &cameras,
            items: (m * per_model..(m + 1) * per_model)
                .filter(|&i| args.shard.is_none_or(|(k, n)| i % n == k - 1))
                .filter(|i| !entries.contains_key(i))
                .collect(),
        })
        .filter(|r| !r.items.is_empty())
        .collect();
    let device = Device::new(&DeviceOptions::default()).context("creating the Vulkan device")?;
    let mut appender = manifest::Appender::open(&manifest_file)?;
    let mut writer = ItemWriter::start(model::encoding(job.file.compression))?;
    let mut fresh: Vec<Entry> = Vec::new();
    let mut failed = 0;
    let mut done = |e: Entry| -> Result<()> {
        appender.push(&e)?;
        let is_error = e.status == "error";
        if is_error || e.status == "skipped" {
            eprintln!(
                "sumi: batch item {} ({} view {}) {}: {}",
                e.index,
                e.model,
                e.view,
                e.status,
                e.error.as_deref().unwrap_or("")
            );
        }
        fresh.push(e);
        if is_error {
            failed += 1;
            if args.fail_fast {
                bail!("stopped at the first failure (--fail-fast)");
            }
        }
        Ok(())
    };
    let mut next = runs
        .first()
        .map(|r| load_later(r.path.to_path_buf(), job.look.clone()));
    let mut result = Ok(());
    for (k, run) in runs.iter().enumerate() {
        let scene = match next.take().map(|h| h.join()) {
            Some(Ok(scene)) => scene,
            _ => Err(anyhow::anyhow!(
                "{}: the loader thread failed",
                run.path.display()
            )),
        };
        next = runs
            .get(k + 1)
            .map(|r| load_later(r.path.to_path_buf(), job.look.clone()));
        let renderer = scene.and_then(|s| Renderer::new(&device, s));
        result = model::run_model(run, renderer, &mut writer, &mut done);
        if result.is_err() {
            break;
        }
    }
    match writer.finish() {
        Ok(tail) => {
            for e in tail {
                if result.is_ok() {
                    result = done(e);
                }
            }
        }
        Err(e) => result = result.and(Err(e)),
    }
    let written = fresh.iter().filter(|e| e.status == "ok").count();
    for e in fresh {
        entries.insert(e.index, e);
    }
    manifest::rewrite(&manifest_file, &entries)?;
    result?;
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
