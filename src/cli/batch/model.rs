//! Rendering one model's items of a batch: its poses, then its views, each frame handed to
//! the writer thread with its sidecar and manifest entry.

use super::job::{Job, Normalize};
use super::manifest::Entry;
use super::output::{ItemFiles, ItemWriter};
use super::{sidecar, slug, views};
use crate::cli::render::writer::{Encoding, WriteJob};
use crate::cli::view_args::{front_yaw, LightArgs, LightConvention, LightsArg};
use anyhow::{bail, Context, Result};
use std::path::Path;
use std::sync::Arc;
use sumi::capture::cryptomatte::CryptoNames;
use sumi::capture::{Aov, ExrFormat, ExrHeader};
use sumi::renderer::{FrameRequest, Renderer};
use sumi_gbuffer::scene::motion::{HumanoidPose, MotionPlayer, MotionSpec};
use sumi_gbuffer::scene::{Playback, Pose, Scene};

/// What one model's items share.
pub struct ModelRun<'a> {
    /// The job.
    pub job: &'a Job,
    /// The model's position in the job's model list.
    pub index: usize,
    /// The model file.
    pub path: &'a Path,
    /// The job's cameras.
    pub cameras: &'a [views::CameraSpec],
    /// The items of this model to render, in order.
    pub items: Vec<usize>,
}

/// Whether pose entry `p` needs a humanoid.
fn needs_avatar(job: &Job, p: usize) -> bool {
    job.file
        .poses
        .get(p)
        .is_some_and(|e| e.pose != "rest" || !e.expressions.is_empty() || e.clip.is_some())
}

/// The pose entry's name and its motion (None for the rest pose without expressions).
pub fn motion_of(job: &Job, p: usize, scene: &Scene) -> Result<(String, Option<MotionSpec>)> {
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
    let clip = match &entry.clip {
        Some(path) => Some(
            sumi_gbuffer::scene::load_vrma(
                &job.folder.join(path),
                &sumi_gbuffer::scene::Limits::default(),
            )
            .with_context(|| format!("poses[{p}].clip"))?,
        ),
        None => None,
    };
    if pose.is_none() && entry.expressions.is_empty() && clip.is_none() {
        return Ok((name, None));
    }
    Ok((
        name,
        Some(MotionSpec {
            animation: None,
            playback: Playback::Loop,
            pose,
            clip,
            expressions: entry
                .expressions
                .iter()
                .map(|(k, v)| (k.clone(), *v))
                .collect(),
            springs: false,
        }),
    ))
}

/// An entry for item `index` that was not rendered.
fn unrendered(run: &ModelRun<'_>, index: usize, status: &str, why: String) -> Entry {
    let views = run.cameras.len();
    let poses = run.job.file.poses.len().max(1);
    let first = run.index * run.job.file.lights.list().len() * poses * views;
    let combo = (index - first) / views;
    Entry {
        index,
        model: run.path.display().to_string(),
        view: (index - first) % views,
        lights: run.job.file.lights.list()[combo / poses].clone(),
        pose: format!("{}", combo % poses),
        status: status.into(),
        error: Some(why),
        outputs: Vec::new(),
    }
}

/// The renderer's light rig arguments for light preset `preset`, fixed to the model's front.
fn light_args(preset: &str) -> LightArgs {
    LightArgs {
        lights: match preset {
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
    }
}

/// Renders `run`'s items with the model's `renderer` (or records its load error for each),
/// handing frames to `writer`; `done` receives every entry (errors and skips at once,
/// written items once their files are in place).
pub fn run_model(
    run: &ModelRun<'_>,
    renderer: Result<Renderer>,
    writer: &mut ItemWriter,
    done: &mut dyn FnMut(Entry) -> Result<()>,
) -> Result<()> {
    let job = run.job;
    let model = run.path.display().to_string();
    let mut renderer = match renderer {
        Ok(r) => r,
        Err(e) => {
            for &i in &run.items {
                done(unrendered(run, i, "error", format!("{e:#}")))?;
            }
            return Ok(());
        }
    };
    let bounds = renderer.bounds();
    let n = views::normalization(&bounds, job.file.normalize == Normalize::UnitBox);
    let front = front_yaw(renderer.scene());
    let [w, h] = job.file.size;
    let ss = job.file.supersample;
    let mut aovs: Vec<Aov> = job
        .file
        .layers
        .iter()
        .filter_map(|l| super::layer_aov(l))
        .collect();
    aovs.sort();
    aovs.dedup();
    let request = FrameRequest {
        gbuffer: aovs.iter().any(|a| a.needs_gbuffer()),
        emission: aovs.contains(&Aov::Emission),
        ids: aovs.iter().any(|a| a.needs_ids()),
        gbuffer_targets: Some(sumi::capture::gbuffer_targets(&aovs)),
        supersample: ss,
        ..FrameRequest::new(w * ss, h * ss)
    };
    // The GPU's display image is only needed for PNG files.
    let mut request = request;
    request.post.output.enabled = job.file.png;
    let crypto = aovs
        .contains(&Aov::Cryptomatte)
        .then(|| Arc::new(CryptoNames::of(renderer.scene())));
    let model_dir = format!(
        "m{:04}_{}",
        run.index,
        slug(&run.path.file_stem().unwrap_or_default().to_string_lossy())
    );
    let views = run.cameras.len();
    let poses = job.file.poses.len().max(1);
    let setups = job.file.lights.list();
    let first = run.index * setups.len() * poses * views;
    for combo in 0..setups.len() * poses {
        let (l, p) = (combo / poses, combo % poses);
        let todo: Vec<usize> = run
            .items
            .iter()
            .copied()
            .filter(|&i| (i - first) / views == combo)
            .collect();
        if todo.is_empty() {
            continue;
        }
        let rig = light_args(&setups[l]).rig(renderer.scene(), 0.0)?;
        renderer.set_lights(&rig)?;
        if needs_avatar(job, p) && renderer.scene().avatar.is_none() {
            for &i in &todo {
                let why = format!("poses[{p}] needs a VRM humanoid; {model} has none");
                done(unrendered(run, i, "skipped", why))?;
            }
            continue;
        }
        let (pose_name, spec) = match motion_of(job, p, renderer.scene()) {
            Ok(m) => m,
            Err(e) => {
                for &i in &todo {
                    done(unrendered(run, i, "error", format!("{e:#}")))?;
                }
                continue;
            }
        };
        let time = job.file.poses.get(p).map_or(0.0, |e| e.time);
        let pose = match spec {
            Some(spec) => {
                MotionPlayer::new(renderer.scene(), spec)?.pose_at(renderer.scene(), time, None)?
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
        // With several light setups each gets its folder level: l00_rig/p00_rest/...
        let pose_dir = match setups.len() {
            1 => format!("p{p:02}_{}", slug(&pose_name)),
            _ => format!("l{l:02}_{}/p{p:02}_{}", slug(&setups[l]), slug(&pose_name)),
        };
        let folder = job.output.join(&model_dir).join(&pose_dir);
        std::fs::create_dir_all(&folder)
            .with_context(|| format!("creating {}", folder.display()))?;
        for i in todo {
            let v = (i - first) % views;
            let lights = setups[l].clone();
            let camera = &run.cameras[v];
            let view = views::view(camera, &bounds, front, n, w * ss, h * ss);
            renderer.set_view(&view)?;
            for written in writer.written_frames() {
                renderer.recycle(written);
            }
            let frame = renderer.render(&request)?;
            let stem = format!("{model_dir}/{pose_dir}/v{v:04}");
            let mut settings = format!(
                "renderer=sumi {}\ninput={model}\nview={v}\npose={pose_name}",
                env!("CARGO_PKG_VERSION")
            );
            if aovs.contains(&Aov::Bone) {
                settings.push('\n');
                settings.push_str(&sumi::capture::bone_legend());
            }
            let header = ExrHeader {
                world_to_camera: view.view.to_cols_array(),
                world_to_ndc: view.view_proj().to_cols_array(),
                settings,
                attributes: Vec::new(),
            };
            let sidecar = sidecar::Sidecar::new(
                &view,
                &sidecar::SidecarInputs {
                    model: &model,
                    size: job.file.size,
                    fov_degrees: camera.fov,
                    normalization: n,
                    pose: &pose_name,
                    look: job.file.look.as_deref().unwrap_or("authored"),
                    expressions: &expressions,
                    seed: camera.seed,
                    yaw_pitch: [camera.yaw, camera.pitch],
                },
            );
            let mut files = vec![format!("{stem}.exr"), format!("{stem}.json")];
            if job.file.png {
                files.push(format!("{stem}.png"));
            }
            writer.push(ItemFiles {
                frame: WriteJob {
                    path: job.output.join(&files[0]),
                    frame,
                    aovs: aovs.clone(),
                    supersample: ss,
                    header,
                    preview: job.file.png,
                    crypto: crypto.clone(),
                },
                sidecar: (
                    job.output.join(&files[1]),
                    serde_json::to_string_pretty(&sidecar)?,
                ),
                root: job.output.clone(),
                files,
                entry: Entry {
                    index: i,
                    model: model.clone(),
                    view: v,
                    lights,
                    pose: pose_name.clone(),
                    status: "ok".into(),
                    error: None,
                    outputs: Vec::new(),
                },
            })?;
            for e in writer.finished()? {
                done(e)?;
            }
        }
    }
    Ok(())
}

/// How the job's files are encoded.
pub fn encoding(compression: sumi::capture::ExrCompression) -> Encoding {
    Encoding {
        exr: ExrFormat {
            compression,
            ..ExrFormat::default()
        },
        output: sumi_post::PostSettings::default().output,
    }
}
