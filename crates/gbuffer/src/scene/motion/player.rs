//! The motion player: every source of motion of one render combined, in order, into the
//! pose of each instant. Stateless apart from the spring bones, whose state is a pure
//! function of the number of fixed steps since time 0, so any frame can be rendered alone
//! (see [`MotionPlayer::pose_at`]).

use super::{
    apply_constraints, apply_expressions, apply_look_at, find_expression, look_at, HumanoidPose,
    MotionError, Pose, SpringSimulation, VrmaClip, SPRING_STEP,
};
use crate::scene::{Playback, Scene};
use glam::{Quat, Vec3};

/// What moves the scene over a render.
#[derive(Debug, Clone, Default)]
pub struct MotionSpec {
    /// The glTF animation to play (index into `Scene::animations`).
    pub animation: Option<usize>,
    /// What the glTF animation and the VRMA clip do after their end.
    pub playback: Playback,
    /// A humanoid pose, applied after the clips (its bones win).
    pub pose: Option<HumanoidPose>,
    /// A VRMA clip retargeted onto the avatar.
    pub clip: Option<VrmaClip>,
    /// Expression weights, applied over the clip's (a name given here wins).
    pub expressions: Vec<(String, f32)>,
    /// Simulate spring bones.
    pub springs: bool,
}

/// The spring bones' state: the simulation after `steps` fixed steps from time 0, and the
/// spring joints' local rotations it gave.
struct SpringState {
    simulation: SpringSimulation,
    steps: Option<u64>,
    joints: Vec<usize>,
    rotations: Vec<Quat>,
}

/// Plays a [`MotionSpec`] on a scene.
pub struct MotionPlayer {
    spec: MotionSpec,
    springs: Option<SpringState>,
}

/// The number of whole spring steps in `time` seconds (a frame time that is a multiple of
/// the step within rounding counts as that multiple).
fn steps_at(time: f32) -> u64 {
    (f64::from(time.max(0.0)) / f64::from(SPRING_STEP) + 1e-3).floor() as u64
}

impl MotionPlayer {
    /// A player of `spec` on `scene`. Expression names are checked here, so a bad name is
    /// an error before the first frame.
    pub fn new(scene: &Scene, spec: MotionSpec) -> Result<MotionPlayer, MotionError> {
        if !spec.expressions.is_empty() {
            let mut probe = Pose::rest(scene);
            apply_expressions(scene, &spec.expressions, &mut probe)?;
        }
        let springs = match spec.springs {
            true => SpringSimulation::new(scene).map(|simulation| SpringState {
                joints: simulation.joint_nodes(),
                simulation,
                steps: None,
                rotations: Vec::new(),
            }),
            false => None,
        };
        Ok(MotionPlayer { spec, springs })
    }

    /// Whether the pose changes with time (a clip plays, or springs move).
    pub fn is_animated(&self) -> bool {
        self.spec.animation.is_some() || self.spec.clip.is_some() || self.spec.springs
    }

    /// The pose at `time` seconds with the eyes on `look_target` (world space), if given.
    ///
    /// Spring bones are simulated at [`SPRING_STEP`] from time 0 over the animated pose of
    /// each step (without the look target), so the pose at a time does not depend on which
    /// times were asked before: a frame range rendered alone equals the same frames of a
    /// longer run, bit for bit. Going back in time restarts from 0.
    pub fn pose_at(
        &mut self,
        scene: &Scene,
        time: f32,
        look_target: Option<Vec3>,
    ) -> Result<Pose, MotionError> {
        let mut pose = self.animated(scene, time, look_target)?;
        let target = steps_at(time);
        let Some(mut state) = self.springs.take() else {
            return Ok(pose);
        };
        let result = (|| {
            if state.steps.is_none_or(|done| done > target) {
                let start = self.animated(scene, 0.0, None)?;
                state.simulation.reset(scene, &start);
                state.rotations = state
                    .joints
                    .iter()
                    .map(|&j| start.locals.get(j).map_or(Quat::IDENTITY, |l| l.rotation))
                    .collect();
                state.steps = Some(0);
            }
            let mut done = state.steps.unwrap_or(0);
            while done < target {
                done += 1;
                let mut step = self.animated(scene, done as f32 * SPRING_STEP, None)?;
                state.simulation.step(scene, &mut step, SPRING_STEP);
                for (r, &j) in state.rotations.iter_mut().zip(&state.joints) {
                    if let Some(local) = step.locals.get(j) {
                        *r = local.rotation;
                    }
                }
            }
            state.steps = Some(done);
            Ok(())
        })();
        for (r, &j) in state.rotations.iter().zip(&state.joints) {
            if let Some(local) = pose.locals.get_mut(j) {
                local.rotation = *r;
            }
        }
        self.springs = Some(state);
        result.map(|()| pose)
    }

    /// The pose at `time` from every source but the spring bones.
    pub fn animated(
        &self,
        scene: &Scene,
        time: f32,
        look_target: Option<Vec3>,
    ) -> Result<Pose, MotionError> {
        let spec = &self.spec;
        let mut pose = Pose::rest(scene);
        if let Some(clip) = spec.animation.and_then(|a| scene.animations.get(a)) {
            clip.apply(spec.playback.clip_time(time, clip.duration), &mut pose);
        }
        let mut expressions: Vec<(String, f32)> = Vec::new();
        let mut clip_gaze = None;
        if let Some(clip) = &spec.clip {
            let sample = clip.sample(spec.playback.clip_time(time, clip.duration()), scene);
            sample.pose.apply(scene, &mut pose);
            expressions = sample.expressions;
            clip_gaze = sample.look_at;
        }
        if let Some(humanoid) = &spec.pose {
            humanoid.apply(scene, &mut pose);
        }
        let gaze = match (look_target, clip_gaze) {
            (Some(target), _) => look_at(scene, target, &mut pose),
            (None, Some((yaw, pitch))) => apply_look_at(scene, yaw, pitch, &mut pose),
            (None, None) => Vec::new(),
        };
        for (name, weight) in gaze.into_iter().chain(spec.expressions.iter().cloned()) {
            match expressions.iter_mut().find(|(n, _)| *n == name) {
                Some(slot) => slot.1 = weight,
                None => expressions.push((name, weight)),
            }
        }
        if let Some(avatar) = &scene.avatar {
            // A clip or the gaze may name expressions this avatar lacks: those are skipped
            // (names given by the user were checked in `new`).
            expressions.retain(|(name, _)| {
                find_expression(avatar, name).is_some()
                    || spec.expressions.iter().any(|(n, _)| n == name)
            });
            if !expressions.is_empty() {
                apply_expressions(scene, &expressions, &mut pose)?;
            }
        }
        if !scene.node_constraints.is_empty() {
            apply_constraints(scene, &mut pose);
        }
        Ok(pose)
    }
}
