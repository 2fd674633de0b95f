//! The motion options shared by `sumi render` and `sumi bench`: glTF clip, humanoid pose,
//! VRMA clip, expressions, lookAt and spring bones.

use anyhow::{bail, Context, Result};
use std::path::PathBuf;
use sumi_gbuffer::camera::View;
use sumi_gbuffer::scene::motion::{load_pose_file, HumanoidPose, MotionSpec};
use sumi_gbuffer::scene::{load_vrma, Limits, Playback, Scene};

/// What the eyes follow.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LookTarget {
    /// The camera of each frame.
    Camera,
    /// A fixed world point.
    Point(glam::Vec3),
}

/// A humanoid pose: built in, or a pose file.
#[derive(Debug, Clone, PartialEq)]
pub enum PoseArg {
    /// The T-pose (VRM's rest pose).
    TPose,
    /// Arms lowered.
    APose,
    /// A pose file (TOML or JSON, `docs/motion.md`).
    File(PathBuf),
}

/// `--expression`'s `name=weight` pairs, in the order given.
#[derive(Debug, Clone, PartialEq)]
pub struct ExpressionList(pub Vec<(String, f32)>);

/// Loop or hold a clip after its end.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum PlaybackArg {
    /// Wrap around.
    Loop,
    /// Hold the last key.
    Clamp,
}

/// Motion options.
#[derive(clap::Args, Debug, Clone)]
pub struct MotionArgs {
    /// A glTF animation of the model to play, by name or index (`sumi info` lists them);
    /// frame N of a range is at clip time `--time` + N / `--fps`.
    #[arg(long, value_name = "NAME|INDEX")]
    pub animation: Option<String>,
    /// What a clip does after its end.
    #[arg(long, value_enum, default_value = "loop")]
    pub playback: PlaybackArg,
    /// A humanoid pose: `tpose`, `apose` or a pose file (.toml / .json) of normalized bone
    /// rotations (VRM avatars).
    #[arg(long, value_name = "tpose|apose|FILE", value_parser = parse_pose)]
    pub pose: Option<PoseArg>,
    /// A VRMA clip (`VRMC_vrm_animation`) retargeted onto the avatar.
    #[arg(long, value_name = "FILE.vrma")]
    pub clip: Option<PathBuf>,
    /// Expression weights, `name=weight` comma separated, weights 0..=1 (VRM 1.0 preset
    /// names, VRM 0.x names, or the avatar's custom names), e.g. `happy=1,blink=0.5`.
    #[arg(long, value_name = "NAME=W,...", value_parser = parse_expressions)]
    pub expression: Option<ExpressionList>,
    /// Turn the eyes toward `camera` or a world point `X,Y,Z` (the avatar's lookAt).
    #[arg(long, value_name = "camera|X,Y,Z", value_parser = parse_look_at, allow_hyphen_values = true)]
    pub look_at: Option<LookTarget>,
    /// No spring-bone simulation (hair and cloth stay in their animated pose).
    #[arg(long)]
    pub no_springs: bool,
}

impl MotionArgs {
    /// Whether any motion option is given.
    pub fn any(&self) -> bool {
        self.animation.is_some()
            || self.pose.is_some()
            || self.clip.is_some()
            || self.expression.is_some()
            || self.look_at.is_some()
    }

    /// The motion of `scene` these options ask for (`None` without motion options and
    /// without spring bones: the rest pose). Names and files are checked here, so a bad
    /// value fails before the first frame, with a message naming the option.
    pub fn spec(&self, scene: &Scene) -> Result<Option<MotionSpec>> {
        let springs = !self.no_springs && has_springs(scene);
        if !self.any() && !springs {
            return Ok(None);
        }
        let animation = match &self.animation {
            Some(which) => Some(animation_index(scene, which)?),
            None => None,
        };
        let needs_avatar = |option: &str| -> Result<()> {
            if scene.avatar.is_none() {
                bail!(
                    "{option}: {} is not a VRM avatar (no humanoid)",
                    scene.source.display()
                );
            }
            Ok(())
        };
        let mut expressions = Vec::new();
        let pose = match &self.pose {
            None => None,
            Some(p) => {
                needs_avatar("--pose")?;
                Some(match p {
                    PoseArg::TPose => HumanoidPose::tpose(),
                    PoseArg::APose => HumanoidPose::apose(),
                    PoseArg::File(path) => {
                        let file = load_pose_file(path).context("--pose")?;
                        expressions = file.expressions;
                        file.pose
                    }
                })
            }
        };
        let clip = match &self.clip {
            None => None,
            Some(path) => {
                needs_avatar("--clip")?;
                Some(load_vrma(path, &Limits::default()).context("--clip")?)
            }
        };
        if self.expression.is_some() || !expressions.is_empty() {
            needs_avatar("--expression")?;
        }
        for (name, weight) in self.expression.iter().flat_map(|e| &e.0) {
            match expressions.iter_mut().find(|(n, _)| n == name) {
                Some(slot) => slot.1 = *weight,
                None => expressions.push((name.clone(), *weight)),
            }
        }
        if self.look_at.is_some() {
            needs_avatar("--look-at")?;
        }
        let spec = MotionSpec {
            animation,
            playback: match self.playback {
                PlaybackArg::Loop => Playback::Loop,
                PlaybackArg::Clamp => Playback::Clamp,
            },
            pose,
            clip,
            expressions,
            springs,
        };
        Ok(Some(spec))
    }

    /// The world point the eyes follow in a frame seen from `view`.
    pub fn look_target(&self, view: &View) -> Option<glam::Vec3> {
        match self.look_at? {
            LookTarget::Camera => Some(view.position),
            LookTarget::Point(p) => Some(p),
        }
    }
}

/// Whether `scene` declares spring bones (VRM 0.x or `VRMC_springBone`).
fn has_springs(scene: &Scene) -> bool {
    !scene.spring_bones.is_empty()
}

/// The animation `which` (a name or an index) of `scene`.
fn animation_index(scene: &Scene, which: &str) -> Result<usize> {
    let by_index = which
        .parse::<usize>()
        .ok()
        .filter(|&i| i < scene.animations.len());
    if let Some(i) = by_index.or_else(|| scene.animations.iter().position(|a| a.name == which)) {
        return Ok(i);
    }
    if scene.animations.is_empty() {
        bail!(
            "--animation {which:?}: {} has no animations",
            scene.source.display()
        );
    }
    let names: Vec<String> = scene
        .animations
        .iter()
        .enumerate()
        .map(|(i, a)| format!("{i}: {}", a.name))
        .collect();
    bail!(
        "--animation {which:?}: no such animation; the model has {}",
        names.join(", ")
    )
}

/// Parses `--pose`.
pub fn parse_pose(text: &str) -> std::result::Result<PoseArg, String> {
    match text.trim() {
        "" => Err("an empty pose: use tpose, apose or a pose file".into()),
        "tpose" | "t-pose" => Ok(PoseArg::TPose),
        "apose" | "a-pose" => Ok(PoseArg::APose),
        path => Ok(PoseArg::File(PathBuf::from(path))),
    }
}

/// Parses `--expression`: `name=weight` pairs, weights finite in 0..=1, each name once.
pub fn parse_expressions(text: &str) -> std::result::Result<ExpressionList, String> {
    let mut out: Vec<(String, f32)> = Vec::new();
    for item in text.split(',').map(str::trim).filter(|s| !s.is_empty()) {
        let (name, weight) = item
            .split_once('=')
            .ok_or_else(|| format!("{item:?} is not name=weight"))?;
        let name = name.trim();
        if name.is_empty() {
            return Err(format!("{item:?}: the expression name is empty"));
        }
        let weight = super::parse_ranged(weight, 0.0, 1.0)
            .map_err(|e| format!("expression {name}: weight {e}"))?;
        if out.iter().any(|(n, _)| n == name) {
            return Err(format!("expression {name} is given twice"));
        }
        out.push((name.to_string(), weight));
    }
    if out.is_empty() {
        return Err(format!("{text:?}: no name=weight pairs"));
    }
    Ok(ExpressionList(out))
}

/// Parses `--look-at`: `camera` or `X,Y,Z` (finite, within ±1e6 m).
pub fn parse_look_at(text: &str) -> std::result::Result<LookTarget, String> {
    if text.trim() == "camera" {
        return Ok(LookTarget::Camera);
    }
    let parts: Vec<&str> = text.split(',').collect();
    if parts.len() != 3 {
        return Err(format!("{text:?} is neither camera nor X,Y,Z"));
    }
    let mut v = [0.0f32; 3];
    for (slot, part) in v.iter_mut().zip(parts) {
        *slot = super::parse_ranged(part, -1e6, 1e6)?;
    }
    Ok(LookTarget::Point(glam::Vec3::from_array(v)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expression_lists_are_checked() {
        assert_eq!(
            parse_expressions("happy=1, blink=0.5"),
            Ok(ExpressionList(vec![
                ("happy".into(), 1.0),
                ("blink".into(), 0.5)
            ]))
        );
        for bad in [
            "happy",
            "=1",
            "happy=2",
            "happy=nan",
            "a=1,a=0",
            "",
            "happy=-0.1",
        ] {
            assert!(parse_expressions(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn look_targets_and_poses_parse() {
        assert_eq!(parse_look_at("camera"), Ok(LookTarget::Camera));
        assert_eq!(
            parse_look_at("1,-2,3.5"),
            Ok(LookTarget::Point(glam::Vec3::new(1.0, -2.0, 3.5)))
        );
        for bad in ["cam", "1,2", "1,2,nan", "1,2,3,4"] {
            assert!(parse_look_at(bad).is_err(), "{bad}");
        }
        assert_eq!(parse_pose("apose"), Ok(PoseArg::APose));
        assert_eq!(parse_pose("my.toml"), Ok(PoseArg::File("my.toml".into())));
        assert!(parse_pose(" ").is_err());
    }
}
