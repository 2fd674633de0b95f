//! Bounds that follow the motion, cheaply and conservatively: a skinned vertex is a convex
//! combination of its joints' transforms of it, so it lies in the union of each joint's
//! transform of the box of the vertices that joint influences. Morph targets grow those
//! boxes by the largest displacement the current weights allow. Framing, the shadow-map fit
//! and the post passes' screen rectangles use these bounds, so nothing is clipped.

use crate::scene::{Aabb, Pose, Scene};
use glam::{Mat4, Vec3};

/// What one instance's posed bounds are made from.
#[derive(Debug, Clone, PartialEq)]
enum Shape {
    /// Not deformed: the primitive's bounds under the node's world transform.
    Rigid(Aabb),
    /// Morphed, not skinned: the rest bounds grown by the morph reach, under the node.
    Morphed(Aabb),
    /// Skinned: per joint (index into the skin's joints), the box of the vertices it moves.
    Skinned(Vec<(usize, Aabb)>),
}

/// Precomputed per-instance bounds data of a scene.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PosedBounds {
    shapes: Vec<Shape>,
    /// Per instance, per morph target, the longest position displacement.
    reach: Vec<Vec<f32>>,
}

fn longest(d: &[[f32; 3]]) -> f32 {
    d.iter()
        .map(|v| Vec3::from_array(*v).length())
        .fold(0.0, f32::max)
}

impl PosedBounds {
    /// The bounds data of `scene` (one pass over its skinned vertices).
    pub fn new(scene: &Scene) -> PosedBounds {
        let mut out = PosedBounds::default();
        for inst in &scene.instances {
            let Some(p) = scene.primitives.get(inst.primitive) else {
                out.shapes.push(Shape::Rigid(Aabb::EMPTY));
                out.reach.push(Vec::new());
                continue;
            };
            out.reach
                .push(p.targets.iter().map(|t| longest(&t.positions)).collect());
            let skin = inst.skin.and_then(|s| scene.skins.get(s));
            let shape = match (&p.skin, skin) {
                (Some(weights), Some(skin)) => {
                    let mut boxes = vec![Aabb::EMPTY; skin.joints.len()];
                    for (v, (joints, w)) in p
                        .vertices
                        .iter()
                        .zip(weights.joints.iter().zip(&weights.weights))
                    {
                        for (&j, &w) in joints.iter().zip(w) {
                            if let Some(b) = boxes.get_mut(j as usize).filter(|_| w > 0.0) {
                                b.add_point(Vec3::from_array(v.position));
                            }
                        }
                    }
                    Shape::Skinned(
                        boxes
                            .into_iter()
                            .enumerate()
                            .filter(|(_, b)| !b.is_empty())
                            .collect(),
                    )
                }
                _ if !p.targets.is_empty() => Shape::Morphed(p.bounds),
                _ => Shape::Rigid(p.bounds),
            };
            out.shapes.push(shape);
        }
        out
    }

    /// World bounds of instance `i` under `pose` (node world transforms `worlds`, and
    /// `joints[s]` the joint matrices of skin `s` under them).
    fn instance(
        &self,
        scene: &Scene,
        i: usize,
        pose: &Pose,
        worlds: &[Mat4],
        joints: &[Vec<Mat4>],
    ) -> Aabb {
        let (Some(shape), Some(inst)) = (self.shapes.get(i), scene.instances.get(i)) else {
            return Aabb::EMPTY;
        };
        let world = worlds.get(inst.node).copied().unwrap_or(inst.world);
        let weights = pose.weights.get(inst.node).map_or(&[][..], |w| &w[..]);
        let reach: f32 = self.reach[i]
            .iter()
            .zip(weights)
            .map(|(r, w)| r * w.abs())
            .sum();
        let grow = |b: &Aabb| Aabb {
            min: b.min - Vec3::splat(reach),
            max: b.max + Vec3::splat(reach),
        };
        match shape {
            Shape::Rigid(b) => b.transformed(&world),
            Shape::Morphed(b) => grow(b).transformed(&world),
            Shape::Skinned(boxes) => {
                let Some(joints) = inst.skin.and_then(|s| joints.get(s)) else {
                    return Aabb::EMPTY;
                };
                boxes
                    .iter()
                    .filter_map(|(j, b)| joints.get(*j).map(|m| grow(b).transformed(m)))
                    .fold(Aabb::EMPTY, |a, b| a.union(&b))
            }
        }
    }

    /// World bounds of the instances `keep` selects under `pose`.
    pub fn bounds(
        &self,
        scene: &Scene,
        pose: &Pose,
        worlds: &[Mat4],
        keep: impl Fn(usize) -> bool,
    ) -> Aabb {
        self.instance_bounds(scene, pose, worlds)
            .into_iter()
            .enumerate()
            .filter(|&(i, _)| keep(i))
            .fold(Aabb::EMPTY, |a, (_, b)| a.union(&b))
    }

    /// World bounds of every instance under `pose`, in `Scene::instances` order (each
    /// skin's joint matrices computed once).
    pub fn instance_bounds(&self, scene: &Scene, pose: &Pose, worlds: &[Mat4]) -> Vec<Aabb> {
        let joints: Vec<Vec<Mat4>> = (0..scene.skins.len())
            .map(|s| Pose::joint_matrices(scene, s, worlds))
            .collect();
        (0..scene.instances.len())
            .map(|i| self.instance(scene, i, pose, worlds, &joints))
            .collect()
    }
}
