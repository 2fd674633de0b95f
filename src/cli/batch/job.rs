//! The batch job file (`docs/batch.md`): TOML, version 1, unknown keys refused, every number
//! checked, every model resolved before any rendering starts.

use anyhow::{bail, Context, Result};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use sumi::auto_look::LookChoice;

/// The job format version this sumi reads.
pub const JOB_VERSION: u32 = 1;

/// Most work items (models x views x poses) one job may expand to.
pub const MAX_ITEMS: usize = 1_000_000;

/// A job file as written.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct JobFile {
    /// Format version (1).
    pub version: u32,
    /// Output folder, relative to the job file.
    pub output: PathBuf,
    /// Output width and height in pixels.
    pub size: [u32; 2],
    /// Rendered at this many times the size, box-filtered down (1..=4).
    #[serde(default = "one")]
    pub supersample: u32,
    /// EXR layers besides the beauty: AOV names of `sumi render --aov`.
    #[serde(default)]
    pub layers: Vec<String>,
    /// Also write a display-transformed PNG per view.
    #[serde(default)]
    pub png: bool,
    /// The EXR compression: `"rle"` (the default), `"zip"`, `"piz"` or `"none"` (as
    /// `sumi render --compression`).
    #[serde(default)]
    pub compression: sumi::capture::ExrCompression,
    /// `"unit-box"`: each model is scaled and moved so its bind-pose box fits the unit cube
    /// centred at the origin (recorded in the sidecar); `"none"`.
    #[serde(default)]
    pub normalize: Normalize,
    /// The light setups: one preset of `sumi render --lights` (auto, rig, single, peer) or
    /// a list of them (each view is rendered under each).
    #[serde(default)]
    pub lights: LightSetups,
    /// The look of every model: `"auto"` (the automatic toon look, `docs/auto-look.md`) or
    /// a look file relative to the job file; none: each model's authored look.
    pub look: Option<String>,
    /// Models: paths or globs, relative to the job file.
    pub models: Vec<ModelEntry>,
    /// Views, in order.
    pub views: Vec<ViewEntry>,
    /// Poses, in order (default: the rest pose).
    #[serde(default)]
    pub poses: Vec<PoseEntry>,
}

/// The trimmed line of `text` holding byte `at` (what a parse error points at, so the
/// message shows the key).
fn source_line(text: &str, at: usize) -> &str {
    let at = at.min(text.len());
    let at = (0..=at)
        .rev()
        .find(|&i| text.is_char_boundary(i))
        .unwrap_or(0);
    let start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    let end = text[at..].find('\n').map_or(text.len(), |i| at + i);
    text[start..end].trim()
}

fn one() -> u32 {
    1
}

/// `lights = "peer"` or `lights = ["rig", "peer"]`.
#[derive(Deserialize, Debug, Clone)]
#[serde(untagged)]
pub enum LightSetups {
    /// One preset.
    One(String),
    /// Several, in order.
    Many(Vec<String>),
}

impl Default for LightSetups {
    fn default() -> Self {
        LightSetups::One("auto".into())
    }
}

impl LightSetups {
    /// The presets, in order.
    pub fn list(&self) -> Vec<String> {
        match self {
            LightSetups::One(s) => vec![s.clone()],
            LightSetups::Many(v) => v.clone(),
        }
    }
}

/// How models are normalised.
#[derive(Deserialize, Debug, Clone, Copy, PartialEq, Eq, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Normalize {
    /// As loaded.
    #[default]
    None,
    /// Into the unit cube centred at the origin.
    UnitBox,
}

/// A `[[models]]` entry.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub struct ModelEntry {
    /// One model file.
    pub path: Option<PathBuf>,
    /// A glob of model files (sorted by path).
    pub glob: Option<String>,
}

/// A `[[views]]` entry: one of `fixed`, `orbit`, `random`.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct ViewEntry {
    /// One camera.
    pub fixed: Option<FixedView>,
    /// `count` cameras evenly around the model at one elevation.
    pub orbit: Option<OrbitView>,
    /// `count` cameras drawn from ranges with a seed.
    pub random: Option<RandomView>,
}

/// A fixed camera around the model's centre (degrees, metres in normalised units).
#[derive(Deserialize, Debug, Clone, Copy)]
#[serde(deny_unknown_fields)]
pub struct FixedView {
    /// Azimuth, degrees (0 = in front).
    pub yaw: f32,
    /// Elevation, degrees.
    pub pitch: f32,
    /// Distance from the centre (0 = fit the model).
    #[serde(default)]
    pub distance: f32,
    /// Vertical field of view, degrees.
    #[serde(default = "fov")]
    pub fov: f32,
}

fn fov() -> f32 {
    30.0
}

/// An orbit ring.
#[derive(Deserialize, Debug, Clone, Copy)]
#[serde(deny_unknown_fields)]
pub struct OrbitView {
    /// Number of views (1..=3600).
    pub count: u32,
    /// Elevation, degrees.
    #[serde(default)]
    pub elevation: f32,
    /// Distance (0 = fit).
    #[serde(default)]
    pub distance: f32,
    /// Vertical field of view, degrees.
    #[serde(default = "fov")]
    pub fov: f32,
}

/// Seeded random views.
#[derive(Deserialize, Debug, Clone, Copy)]
#[serde(deny_unknown_fields)]
pub struct RandomView {
    /// Number of views (1..=100000).
    pub count: u32,
    /// Seed.
    pub seed: u64,
    /// Azimuth range, degrees.
    pub yaw: [f32; 2],
    /// Elevation range, degrees.
    pub pitch: [f32; 2],
    /// Distance range (0..0 = fit).
    #[serde(default)]
    pub distance: [f32; 2],
    /// Field-of-view range, degrees.
    #[serde(default = "fov_range")]
    pub fov: [f32; 2],
}

fn fov_range() -> [f32; 2] {
    [30.0, 30.0]
}

/// A `[[poses]]` entry.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub struct PoseEntry {
    /// `rest`, `tpose`, `apose` or a pose file (TOML/JSON, relative to the job file).
    pub pose: String,
    /// Expression weights (VRM expression names), 0..=1.
    #[serde(default)]
    pub expressions: std::collections::BTreeMap<String, f32>,
    /// A VRMA clip played on the avatar (relative to the job file), under the pose.
    pub clip: Option<PathBuf>,
    /// The clip's time in seconds (0..=86400).
    #[serde(default)]
    pub time: f32,
}

/// The job, checked, with its models resolved.
#[derive(Debug)]
pub struct Job {
    /// The parsed file.
    pub file: JobFile,
    /// Output folder (resolved).
    pub output: PathBuf,
    /// Model files, in work order.
    pub models: Vec<PathBuf>,
    /// Pose files resolved against the job's folder (`None` for built-in poses).
    pub pose_files: Vec<Option<PathBuf>>,
    /// The job file's folder (relative paths in the job are resolved against it).
    pub folder: PathBuf,
    /// The look applied to every model (`look`, resolved).
    pub look: Option<LookChoice>,
}

fn check_range(key: &str, v: f32, lo: f32, hi: f32) -> Result<()> {
    if !v.is_finite() || v < lo || v > hi {
        bail!("{key} = {v} must be a finite number in {lo}..={hi}");
    }
    Ok(())
}

fn check_pair(key: &str, v: [f32; 2], lo: f32, hi: f32) -> Result<()> {
    check_range(&format!("{key}[0]"), v[0], lo, hi)?;
    check_range(&format!("{key}[1]"), v[1], lo, hi)?;
    if v[0] > v[1] {
        bail!("{key} = {v:?}: the range's start is above its end");
    }
    Ok(())
}

fn check_view(i: usize, v: &ViewEntry) -> Result<()> {
    let key = |k: &str| format!("views[{i}].{k}");
    let kinds = [v.fixed.is_some(), v.orbit.is_some(), v.random.is_some()];
    if kinds.iter().filter(|&&k| k).count() != 1 {
        bail!("views[{i}]: give exactly one of fixed, orbit, random");
    }
    if let Some(f) = &v.fixed {
        check_range(&key("fixed.yaw"), f.yaw, -3600.0, 3600.0)?;
        check_range(&key("fixed.pitch"), f.pitch, -89.0, 89.0)?;
        check_range(&key("fixed.distance"), f.distance, 0.0, 1e4)?;
        check_range(&key("fixed.fov"), f.fov, 1.0, 170.0)?;
    }
    if let Some(o) = &v.orbit {
        if !(1..=3600).contains(&o.count) {
            bail!("{} = {} must be 1..=3600", key("orbit.count"), o.count);
        }
        check_range(&key("orbit.elevation"), o.elevation, -89.0, 89.0)?;
        check_range(&key("orbit.distance"), o.distance, 0.0, 1e4)?;
        check_range(&key("orbit.fov"), o.fov, 1.0, 170.0)?;
    }
    if let Some(r) = &v.random {
        if !(1..=100_000).contains(&r.count) {
            bail!("{} = {} must be 1..=100000", key("random.count"), r.count);
        }
        check_pair(&key("random.yaw"), r.yaw, -3600.0, 3600.0)?;
        check_pair(&key("random.pitch"), r.pitch, -89.0, 89.0)?;
        check_pair(&key("random.distance"), r.distance, 0.0, 1e4)?;
        check_pair(&key("random.fov"), r.fov, 1.0, 170.0)?;
    }
    Ok(())
}

/// The models of one entry, sorted.
fn resolve_models(folder: &Path, i: usize, m: &ModelEntry) -> Result<Vec<PathBuf>> {
    match (&m.path, &m.glob) {
        (Some(p), None) => {
            let path = folder.join(p);
            if !path.is_file() {
                bail!("models[{i}].path: {} is not a file", path.display());
            }
            Ok(vec![path])
        }
        (None, Some(g)) => {
            let matcher = globset::Glob::new(g)
                .with_context(|| format!("models[{i}].glob {g:?}"))?
                .compile_matcher();
            let mut found = Vec::new();
            let mut stack = vec![folder.to_path_buf()];
            while let Some(dir) = stack.pop() {
                let entries = std::fs::read_dir(&dir)
                    .with_context(|| format!("models[{i}].glob: reading {}", dir.display()))?;
                for entry in entries.flatten() {
                    let path = entry.path();
                    if path.is_dir() {
                        stack.push(path);
                    } else if path
                        .strip_prefix(folder)
                        .is_ok_and(|rel| matcher.is_match(rel))
                    {
                        found.push(path);
                    }
                }
            }
            found.sort();
            if found.is_empty() {
                bail!(
                    "models[{i}].glob {g:?} matches no file under {}",
                    folder.display()
                );
            }
            Ok(found)
        }
        _ => bail!("models[{i}]: give exactly one of path, glob"),
    }
}

impl Job {
    /// Reads and checks the job at `path`: every error names the key or the path.
    pub fn load(path: &Path) -> Result<Job> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read the job file {}", path.display()))?;
        let file: JobFile = toml::from_str(&text).map_err(|e| {
            let line = e.span().map(|span| source_line(&text, span.start));
            match line.filter(|l| !l.is_empty()) {
                Some(line) => anyhow::anyhow!("{}: {line}: {}", path.display(), e.message().trim()),
                None => anyhow::anyhow!("{}: {}", path.display(), e.message().trim()),
            }
        })?;
        Job::check(path, file).with_context(|| path.display().to_string())
    }

    fn check(path: &Path, file: JobFile) -> Result<Job> {
        if file.version != JOB_VERSION {
            bail!(
                "version = {}: this sumi reads job version {JOB_VERSION}",
                file.version
            );
        }
        let [w, h] = file.size;
        if !(1..=16384).contains(&w) || !(1..=16384).contains(&h) {
            bail!("size = {:?}: each side must be 1..=16384", file.size);
        }
        if !(1..=4).contains(&file.supersample) {
            bail!("supersample = {} must be 1..=4", file.supersample);
        }
        for layer in &file.layers {
            if super::layer_aov(layer).is_none() {
                bail!(
                    "layers: unknown layer {layer:?} (depth, albedo, normal, shading, lines, material, ao, emission)"
                );
            }
        }
        let setups = file.lights.list();
        if setups.is_empty() || setups.len() > 64 {
            bail!("lights: 1 to 64 light setups");
        }
        for (i, l) in setups.iter().enumerate() {
            if !["auto", "rig", "single", "peer"].contains(&l.as_str()) {
                bail!("lights[{i}] = {l:?}: one of auto, rig, single, peer");
            }
        }
        if file.models.is_empty() {
            bail!("models: at least one [[models]] entry");
        }
        if file.views.is_empty() {
            bail!("views: at least one [[views]] entry");
        }
        for (i, v) in file.views.iter().enumerate() {
            check_view(i, v)?;
        }
        let folder = path
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."))
            .to_path_buf();
        let look = match file.look.as_deref() {
            None => None,
            Some("auto") => Some(LookChoice::Auto),
            Some(other) => {
                let look = folder.join(other);
                if !look.is_file() {
                    bail!("look: {} is not \"auto\" or a file", look.display());
                }
                Some(LookChoice::File(look))
            }
        };
        let mut models = Vec::new();
        for (i, m) in file.models.iter().enumerate() {
            models.extend(resolve_models(&folder, i, m)?);
        }
        let mut pose_files = Vec::new();
        for (i, p) in file.poses.iter().enumerate() {
            for (name, w) in &p.expressions {
                check_range(&format!("poses[{i}].expressions.{name}"), *w, 0.0, 1.0)?;
            }
            check_range(&format!("poses[{i}].time"), p.time, 0.0, 86400.0)?;
            if let Some(clip) = &p.clip {
                if !folder.join(clip).is_file() {
                    bail!(
                        "poses[{i}].clip: {} is not a file",
                        folder.join(clip).display()
                    );
                }
            }
            pose_files.push(match p.pose.as_str() {
                "rest" | "tpose" | "apose" => None,
                other => {
                    let file = folder.join(other);
                    if !file.is_file() {
                        bail!(
                            "poses[{i}].pose: {} is not rest, tpose, apose or a file",
                            file.display()
                        );
                    }
                    Some(file)
                }
            });
        }
        let output = folder.join(&file.output);
        std::fs::create_dir_all(&output)
            .with_context(|| format!("output: cannot create {}", output.display()))?;
        sumi::capture::check_writable_folder(&output)
            .with_context(|| format!("output: {}", output.display()))?;
        let items = models.len()
            * setups.len()
            * super::views::count(&file.views)
            * file.poses.len().max(1);
        if items > MAX_ITEMS {
            bail!("the job expands to {items} outputs, more than {MAX_ITEMS}");
        }
        Ok(Job {
            file,
            output,
            models,
            pose_files,
            folder,
            look,
        })
    }
}
