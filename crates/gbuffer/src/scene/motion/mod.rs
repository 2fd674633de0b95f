//! Motion: what moves a loaded scene away from its rest pose, evaluated on the CPU (this
//! module has no Vulkan; the GPU only skins and morphs with what it computes).
//!
//! A [`Pose`] holds, for one instant, every node's local transform, every node's morph
//! weights and the material values expressions change. It starts as the rest pose and is
//! changed in order by: glTF animation, humanoid pose or VRMA clip, lookAt (which for
//! expression-type lookAt yields expression weights), expressions, node constraints and
//! spring bones. [`Pose::world_transforms`] and
//! [`Pose::joint_matrices`] then give what skinning needs.

mod bounds;
mod constraint;
mod deform;
mod error;
mod expressions;
mod humanoid_pose;
mod look_at;
mod material_binds;
mod player;
mod pose_file;
pub mod spring;
pub mod vrma;

pub use bounds::PosedBounds;
pub use constraint::apply_constraints;
pub use deform::{cofactor, deform_instance, deform_primitive, posed_bounds};
pub use error::MotionError;
pub use expressions::{apply_expressions, base_color, find_expression, AppliedExpressions};
pub use humanoid_pose::{avatar_frame, HumanoidPose, APOSE_ARM_DEGREES};
pub use look_at::{apply_look_at, look_at, look_at_angles};
pub use material_binds::{bound_materials, posed_material};
pub use player::{MotionPlayer, MotionSpec};
pub use pose_file::{load_pose_file, parse_pose, PoseFile, MAX_POSE_FILE_BYTES};
pub use spring::{SpringSimulation, TailState, SPRING_STEP};
pub use vrma::{VrmaClip, VrmaSample};

use crate::scene::{MaterialColorType, Scene};
use glam::{Mat4, Quat, Vec2, Vec3, Vec4};

/// A local transform as translation, rotation and scale.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trs {
    /// Translation.
    pub translation: Vec3,
    /// Rotation (unit quaternion).
    pub rotation: Quat,
    /// Scale.
    pub scale: Vec3,
}

impl Default for Trs {
    fn default() -> Self {
        Trs::IDENTITY
    }
}

impl Trs {
    /// No translation, rotation or scale.
    pub const IDENTITY: Trs = Trs {
        translation: Vec3::ZERO,
        rotation: Quat::IDENTITY,
        scale: Vec3::ONE,
    };

    /// The matrix `T · R · S`.
    pub fn matrix(&self) -> Mat4 {
        Mat4::from_scale_rotation_translation(self.scale, self.rotation, self.translation)
    }

    /// The decomposition of an affine matrix (shear is lost; glTF node matrices have none).
    pub fn from_matrix(m: &Mat4) -> Trs {
        let (scale, rotation, translation) = m.to_scale_rotation_translation();
        Trs {
            translation,
            rotation: rotation.normalize(),
            scale,
        }
    }
}

/// A material value set by an expression's material-colour bind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaterialColorValue {
    /// Index into `Scene::materials`.
    pub material: usize,
    /// Which colour.
    pub kind: MaterialColorType,
    /// The colour (linear RGBA).
    pub value: Vec4,
}

/// A texture transform set by an expression's texture-transform bind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TextureTransformValue {
    /// Index into `Scene::materials`.
    pub material: usize,
    /// UV scale.
    pub scale: Vec2,
    /// UV offset.
    pub offset: Vec2,
}

/// The state of a scene at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Pose {
    /// Local transform of every node (`Scene::nodes` order).
    pub locals: Vec<Trs>,
    /// Morph weights of every node's mesh (empty for nodes without a morphed mesh).
    pub weights: Vec<Vec<f32>>,
    /// Material colours changed by expressions.
    pub material_colors: Vec<MaterialColorValue>,
    /// Texture transforms changed by expressions.
    pub texture_transforms: Vec<TextureTransformValue>,
}

impl Pose {
    /// The rest pose: the file's node transforms and default morph weights.
    pub fn rest(scene: &Scene) -> Pose {
        Pose {
            locals: scene.nodes.iter().map(|n| n.rest).collect(),
            weights: scene.nodes.iter().map(|n| n.weights.clone()).collect(),
            material_colors: Vec::new(),
            texture_transforms: Vec::new(),
        }
    }

    /// World transforms of every node. Nodes come parents first only by chance, so this
    /// walks the parent links with memoisation (the hierarchy was checked acyclic at load).
    pub fn world_transforms(&self, scene: &Scene) -> Vec<Mat4> {
        let count = scene.nodes.len();
        let mut world: Vec<Option<Mat4>> = vec![None; count];
        let mut chain = Vec::new();
        for start in 0..count {
            let mut at = Some(start);
            while let Some(i) = at {
                if world[i].is_some() {
                    break;
                }
                chain.push(i);
                at = scene.nodes[i].parent;
            }
            while let Some(i) = chain.pop() {
                let parent = scene.nodes[i]
                    .parent
                    .and_then(|p| world[p])
                    .unwrap_or(Mat4::IDENTITY);
                let local = self.locals.get(i).map_or(Mat4::IDENTITY, Trs::matrix);
                world[i] = Some(parent * local);
            }
        }
        world
            .into_iter()
            .map(|m| m.unwrap_or(Mat4::IDENTITY))
            .collect()
    }

    /// The joint matrices of skin `skin` (`world(joint) · inverseBind`) under the node world
    /// transforms `worlds`. Skinned vertices come out in world space.
    pub fn joint_matrices(scene: &Scene, skin: usize, worlds: &[Mat4]) -> Vec<Mat4> {
        let Some(skin) = scene.skins.get(skin) else {
            return Vec::new();
        };
        skin.joints
            .iter()
            .zip(&skin.inverse_bind)
            .map(|(&j, ibm)| worlds.get(j).copied().unwrap_or(Mat4::IDENTITY) * *ibm)
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::Node;

    fn node(name: &str, parent: Option<usize>, rest: Trs) -> Node {
        Node::new(name, parent, rest)
    }

    #[test]
    fn world_transforms_apply_parents_in_any_node_order() {
        let t = |x: f32| Trs {
            translation: Vec3::new(x, 0.0, 0.0),
            ..Trs::IDENTITY
        };
        let scene = Scene {
            // Child listed before its parent.
            nodes: vec![node("child", Some(1), t(1.0)), node("root", None, t(2.0))],
            ..Scene::default()
        };
        let worlds = Pose::rest(&scene).world_transforms(&scene);
        assert_eq!(worlds[0].w_axis.x, 3.0);
        assert_eq!(worlds[1].w_axis.x, 2.0);
    }

    #[test]
    fn trs_round_trips_through_a_matrix() {
        let trs = Trs {
            translation: Vec3::new(1.0, 2.0, 3.0),
            rotation: Quat::from_rotation_y(0.5),
            scale: Vec3::new(2.0, 2.0, 2.0),
        };
        let back = Trs::from_matrix(&trs.matrix());
        assert!((back.translation - trs.translation).length() < 1e-5);
        assert!(back.rotation.dot(trs.rotation).abs() > 1.0 - 1e-6);
        assert!((back.scale - trs.scale).length() < 1e-5);
    }
}
