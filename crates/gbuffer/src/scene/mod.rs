//! The scene a frame draws: geometry, materials, textures, nodes, cameras and lights,
//! loaded from glTF 2.0 / GLB (and VRM, which is GLB) plus an optional look file, then
//! uploaded to the GPU once (see [`crate::upload`]).
//!
//! Loading is all CPU work and never trusts its input: every index, range and size is
//! checked, URIs may not leave the model's folder, and sizes are capped by [`Limits`].

mod animation;
mod avatar;
mod error;
mod geometry;
mod load;
mod look;
mod material;
mod morph;
pub mod motion;
mod mtoon;
mod nodes;
mod outline_style;
mod skin;
mod texture;
mod toon;
mod transparency;

pub use animation::{Animation, Channel, ChannelPath, Interpolation, Playback};
pub use avatar::{
    AimAxis, AllowedUser, AnnotationTarget, Avatar, AvatarPermission, BoneRest, Collider,
    ColliderGroup, ColliderShape, CommercialUsage, ConstraintKind, CreditNotation, Expression,
    ExpressionOverride, ExpressionPreset, FirstPerson, FirstPersonType, HumanBone, Humanoid,
    Licence, LicenceV0, LicenceV1, LicenseName, LookAt, LookAtType, MaterialColorBind,
    MaterialColorType, MeshAnnotation, Meta, Modification, MorphTargetBind, NodeConstraint,
    RangeMap, RollAxis, Spring, SpringBones, SpringJoint, SpringTail, TextureTransformBind, Usage,
    VrmEnum, VrmVersion, MAX_SPRING_FORCE, V0_TAIL_LENGTH,
};
pub use error::SceneError;
pub use geometry::{Aabb, Primitive, Vertex};
pub use load::{load, load_vrma};
pub use look::{apply_look, auto};
pub use material::{AlphaMode, Material, TextureRef, TextureTransform};
pub use morph::{Mesh, MorphTarget};
pub use motion::{Pose, Trs};
pub use mtoon::{MToonMaterial, MToonSource, OutlineWidthMode};
pub use nodes::{Camera, Head, Instance, Light, LightKind, Node, Projection};
pub use outline_style::{HullOutline, OutlineOverride, OutlineStyle};
pub use skin::{Skin, SkinWeights, MAX_INFLUENCES};
pub use texture::{Filter, ImageData, SamplerInfo, Texture, Wrap};
pub use toon::{RampRef, ToonMaterial, ToonModel, ToonNumber};
pub use transparency::{MAX_QUEUE_OFFSET, QUEUE_TRANSPARENT, QUEUE_TRANSPARENT_WITH_Z_WRITE};

use std::path::PathBuf;

/// Caps that keep a hostile file from exhausting memory.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Largest model, buffer or image file read, in bytes.
    pub max_file_bytes: u64,
    /// Largest decoded image side, in texels.
    pub max_image_side: u32,
    /// Most decoded image bytes (RGBA8) of all images together, look images included: one
    /// compressed image named by many image entries must not decode without bound.
    pub max_image_bytes: u64,
    /// Most vertices in all primitives together.
    pub max_vertices: u64,
    /// Most indices in all primitives together.
    pub max_indices: u64,
    /// Most morph-target displacement values (floats, three per displaced vertex attribute)
    /// of all primitives together: sparse accessors cost no bytes in the file, so without
    /// this cap a few lines of JSON could ask for gigabytes of zeros.
    pub max_morph_values: u64,
    /// Most animation key values (floats: key times plus output values) of all animations
    /// together, for the same reason.
    pub max_animation_values: u64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_file_bytes: 512 << 20,
            max_image_side: 8192,
            max_image_bytes: 2 << 30,
            max_vertices: 16 << 20,
            max_indices: 64 << 20,
            max_morph_values: 128 << 20,
            max_animation_values: 64 << 20,
        }
    }
}

/// A loaded scene, ready for upload. Indices between its vectors are checked at load.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The file it came from.
    pub source: PathBuf,
    /// Geometry, one entry per glTF mesh primitive.
    pub primitives: Vec<Primitive>,
    /// What to draw: a primitive under a node's world transform.
    pub instances: Vec<Instance>,
    /// The node hierarchy with resolved world transforms.
    pub nodes: Vec<Node>,
    /// glTF meshes: which primitives each holds, morph target names and default weights.
    pub meshes: Vec<Mesh>,
    /// Skins.
    pub skins: Vec<Skin>,
    /// Animations (clips).
    pub animations: Vec<Animation>,
    /// Materials, in glTF order, plus a default material last when a primitive has none.
    pub materials: Vec<Material>,
    /// Textures: an image and how to sample it.
    pub textures: Vec<Texture>,
    /// Decoded images (RGBA8). Whether one is sRGB depends on which slot uses it.
    pub images: Vec<ImageData>,
    /// Cameras placed by nodes.
    pub cameras: Vec<Camera>,
    /// Punctual lights placed by nodes (`KHR_lights_punctual`).
    pub lights: Vec<Light>,
    /// Head frames for toon faces (from the toon extension or the look file).
    pub heads: Vec<Head>,
    /// World-space bounds of every instance.
    pub bounds: Aabb,
    /// The way the model faces: +Z for glTF (and VRM 1.0), -Z for VRM 0.x avatars.
    pub front: glam::Vec3,
    /// The VRM avatar (`VRM` 0.x or `VRMC_vrm` 1.0 extension), if the file is one.
    pub avatar: Option<Avatar>,
    /// Spring bones (VRM 0.x `secondaryAnimation` or `VRMC_springBone`; empty when none).
    pub spring_bones: SpringBones,
    /// Node constraints (`VRMC_node_constraint`), in an order where each comes after the
    /// constraints it depends on.
    pub node_constraints: Vec<NodeConstraint>,
    /// `extensionsUsed` entries this loader does not read (logged as warnings at load).
    pub ignored_extensions: Vec<String>,
}

impl Default for Scene {
    fn default() -> Self {
        Scene {
            source: PathBuf::new(),
            primitives: Vec::new(),
            instances: Vec::new(),
            nodes: Vec::new(),
            meshes: Vec::new(),
            skins: Vec::new(),
            animations: Vec::new(),
            materials: Vec::new(),
            textures: Vec::new(),
            images: Vec::new(),
            cameras: Vec::new(),
            lights: Vec::new(),
            heads: Vec::new(),
            bounds: Aabb::EMPTY,
            front: glam::Vec3::Z,
            avatar: None,
            spring_bones: SpringBones::default(),
            node_constraints: Vec::new(),
            ignored_extensions: Vec::new(),
        }
    }
}

impl Scene {
    /// The material named `name`, if any.
    pub fn material_by_name(&self, name: &str) -> Option<usize> {
        self.materials.iter().position(|m| m.name == name)
    }

    /// The node named `name`, if any.
    pub fn node_by_name(&self, name: &str) -> Option<usize> {
        self.nodes.iter().position(|n| n.name == name)
    }
}
