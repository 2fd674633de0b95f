//! The spring-bone simulation: a deterministic, fixed-step verlet simulation of every
//! spring joint of [`Scene::spring_bones`] (see `docs/motion-springs.md`).
//!
//! Its whole state is each tail's current and previous position, so the pose after steps
//! `0..n` from a [`SpringSimulation::reset`] is a pure function of the scene, the reset
//! pose and the poses passed to each step: a player that pre-rolls from a clip's start at
//! [`SPRING_STEP`] renders a chunk of frames exactly as a long run does.

mod collide;
mod joint;

pub use joint::TailState;

use super::Pose;
use crate::scene::{Scene, SpringTail};
use glam::{Mat4, Vec3};
use joint::JointSetup;

/// The fixed step the simulation is meant to run at, in seconds.
pub const SPRING_STEP: f32 = 1.0 / 60.0;

/// The state of all spring joints of a scene.
#[derive(Debug, Clone, PartialEq)]
pub struct SpringSimulation {
    /// The joints in evaluation order (ancestors before descendants, then file order).
    setups: Vec<JointSetup>,
    /// Each joint's tail (same order).
    tails: Vec<TailState>,
}

impl SpringSimulation {
    /// A simulation of the scene's spring bones, reset to the rest pose. `None` when the
    /// scene has no joint to simulate (a joint whose tail sits on it in the rest pose is
    /// left out).
    pub fn new(scene: &Scene) -> Option<SpringSimulation> {
        let rest = Pose::rest(scene);
        let bones = &scene.spring_bones;
        let count = scene.nodes.len();
        let mut setups = Vec::new();
        for spring in &bones.springs {
            let colliders: Vec<usize> = spring
                .collider_groups
                .iter()
                .filter_map(|&g| bones.collider_groups.get(g))
                .flat_map(|g| g.colliders.iter().copied())
                .collect();
            for j in &spring.joints {
                let tail_ok = match j.tail {
                    SpringTail::Node(t) => t < count,
                    SpringTail::Local(_) => true,
                };
                if j.node >= count || !tail_ok || spring.center.is_some_and(|c| c >= count) {
                    continue;
                }
                let Some(bone_axis) = joint::tail_local(scene, &rest, j).try_normalize() else {
                    continue;
                };
                setups.push(JointSetup {
                    joint: *j,
                    center: spring.center,
                    colliders: colliders.clone(),
                    bone_axis,
                    rest_rotation: scene.nodes[j.node].rest.rotation,
                });
            }
        }
        if setups.is_empty() {
            return None;
        }
        let depth = |mut i: usize| {
            let mut d = 0usize;
            while let Some(p) = scene.nodes[i].parent {
                d += 1;
                i = p;
                if d > count {
                    break;
                }
            }
            d
        };
        setups.sort_by_key(|s| depth(s.joint.node));
        let tails = vec![
            TailState {
                prev: Vec3::ZERO,
                current: Vec3::ZERO,
            };
            setups.len()
        ];
        let mut sim = SpringSimulation { setups, tails };
        sim.reset(scene, &rest);
        Some(sim)
    }

    /// Resets the state to `pose`: every tail at rest (no velocity) where `pose`'s world
    /// transforms put it.
    pub fn reset(&mut self, scene: &Scene, pose: &Pose) {
        let worlds = pose.world_transforms(scene);
        for (setup, state) in self.setups.iter().zip(&mut self.tails) {
            let node = setup.joint.node;
            let tail = worlds[node].transform_point3(joint::tail_local(scene, pose, &setup.joint));
            let (to_center, _) = joint::center_space(setup.center, &worlds);
            let at = to_center.transform_point3(tail);
            *state = TailState {
                prev: at,
                current: at,
            };
        }
    }

    /// Advances one fixed step of `dt` seconds from the animated `pose` (what animation,
    /// humanoid, expressions and constraints produced this step) and writes the spring
    /// joints' local rotations into `pose.locals`. A `dt` that is not a positive finite
    /// number changes nothing.
    pub fn step(&mut self, scene: &Scene, pose: &mut Pose, dt: f32) {
        if !(dt.is_finite() && dt > 0.0) || pose.locals.len() < scene.nodes.len() {
            return;
        }
        let mut worlds = pose.world_transforms(scene);
        for (setup, state) in self.setups.iter().zip(&mut self.tails) {
            let rotation = joint::step(scene, pose, setup, state, &worlds, dt);
            let node = setup.joint.node;
            pose.locals[node].rotation = rotation;
            refresh_subtree(scene, pose, &mut worlds, node);
        }
    }

    /// Each joint's tail state, in evaluation order, in its spring's centre space.
    pub fn tails(&self) -> &[TailState] {
        &self.tails
    }

    /// The joint nodes, in the order of [`SpringSimulation::tails`].
    pub fn joint_nodes(&self) -> Vec<usize> {
        self.setups.iter().map(|s| s.joint.node).collect()
    }

    /// Each tail's current position in world space, given the world transforms `worlds`
    /// (for the centre nodes), in the order of [`SpringSimulation::tails`].
    pub fn world_tails(&self, worlds: &[Mat4]) -> Vec<Vec3> {
        self.setups
            .iter()
            .zip(&self.tails)
            .map(|(s, t)| {
                joint::center_space(s.center, worlds)
                    .1
                    .transform_point3(t.current)
            })
            .collect()
    }
}

/// Recomputes the world transforms of `node` and its descendants from `pose`.
fn refresh_subtree(scene: &Scene, pose: &Pose, worlds: &mut [Mat4], node: usize) {
    let mut stack = vec![node];
    while let Some(i) = stack.pop() {
        let parent = scene.nodes[i].parent.map_or(Mat4::IDENTITY, |p| worlds[p]);
        worlds[i] = parent * pose.locals[i].matrix();
        stack.extend(
            scene.nodes[i]
                .children
                .iter()
                .copied()
                .filter(|&c| c < worlds.len()),
        );
    }
}
