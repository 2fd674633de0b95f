//! Nodes, instances, cameras, lights and head frames.

use glam::{Mat4, Vec3};

/// A node of the hierarchy.
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    /// Name ("node N" when unnamed).
    pub name: String,
    /// Parent node, if any.
    pub parent: Option<usize>,
    /// Local transform.
    pub local: Mat4,
    /// World transform (parents applied), in the rest pose.
    pub world: Mat4,
    /// The local transform as translation, rotation and scale (what animations drive).
    pub rest: crate::scene::Trs,
    /// The glTF mesh it places (index into `Scene::meshes`), if any.
    pub mesh: Option<usize>,
    /// The skin that deforms its mesh (index into `Scene::skins`), if any.
    pub skin: Option<usize>,
    /// Default morph weights of its mesh (`node.weights`, else `mesh.weights`); empty when
    /// the mesh has no morph targets.
    pub weights: Vec<f32>,
    /// Child nodes.
    pub children: Vec<usize>,
}

impl Node {
    /// A node with local transform `rest` under `parent`, placing nothing, with no
    /// children listed and an identity world transform (what code that builds a scene by
    /// hand starts from; `Pose::world_transforms` gives the real world transforms).
    pub fn new(name: impl Into<String>, parent: Option<usize>, rest: crate::scene::Trs) -> Node {
        Node {
            name: name.into(),
            parent,
            local: rest.matrix(),
            world: Mat4::IDENTITY,
            rest,
            mesh: None,
            skin: None,
            weights: Vec::new(),
            children: Vec::new(),
        }
    }
}

/// One draw: a primitive under a node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Instance {
    /// Index into `Scene::primitives`.
    pub primitive: usize,
    /// Index into `Scene::nodes`.
    pub node: usize,
    /// The node's world transform (in the rest pose).
    pub world: Mat4,
    /// The skin that deforms it (index into `Scene::skins`): its vertices are skinned into
    /// world space and `world` is not applied (glTF ignores a skinned node's transform).
    pub skin: Option<usize>,
}

/// A camera's projection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Projection {
    /// Perspective.
    Perspective {
        /// Vertical field of view, radians.
        yfov: f32,
        /// Aspect ratio, if the file fixes one.
        aspect: Option<f32>,
        /// Near plane.
        znear: f32,
        /// Far plane (`None` = infinite).
        zfar: Option<f32>,
    },
    /// Orthographic.
    Orthographic {
        /// Half width.
        xmag: f32,
        /// Half height.
        ymag: f32,
        /// Near plane.
        znear: f32,
        /// Far plane.
        zfar: f32,
    },
}

/// A camera placed by a node (looks down its local -Z, +Y up).
#[derive(Debug, Clone, PartialEq)]
pub struct Camera {
    /// Name of the camera ("camera N" when unnamed).
    pub name: String,
    /// The node that places it.
    pub node: usize,
    /// Camera-to-world transform.
    pub world: Mat4,
    /// Projection.
    pub projection: Projection,
}

/// Kind of punctual light.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LightKind {
    /// Infinitely far, along the node's -Z.
    Directional,
    /// Omnidirectional from the node's position.
    Point,
    /// A cone along the node's -Z.
    Spot {
        /// Inner cone angle, radians.
        inner_cone: f32,
        /// Outer cone angle, radians.
        outer_cone: f32,
    },
}

/// A `KHR_lights_punctual` light placed by a node.
#[derive(Debug, Clone, PartialEq)]
pub struct Light {
    /// Name ("light N" when unnamed).
    pub name: String,
    /// Kind and cone.
    pub kind: LightKind,
    /// Linear colour.
    pub color: Vec3,
    /// Intensity (lux for directional, candela for point/spot).
    pub intensity: f32,
    /// Range (`None` = infinite).
    pub range: Option<f32>,
    /// World position.
    pub position: Vec3,
    /// World direction the light travels (the node's -Z).
    pub direction: Vec3,
}

/// A head frame for toon faces: front and right vectors that follow a node.
#[derive(Debug, Clone, PartialEq)]
pub struct Head {
    /// Name of the head (the look's key, or the node's name).
    pub name: String,
    /// The node it follows (e.g. the head bone).
    pub node: usize,
    /// Front vector in the node's local space (the way the face looks).
    pub local_front: Vec3,
    /// Right vector in the node's local space (the character's right).
    pub local_right: Vec3,
}

impl Head {
    /// World-space unit front and right vectors under the node transform `world`.
    pub fn world_vectors(&self, world: &Mat4) -> (Vec3, Vec3) {
        let front = world
            .transform_vector3(self.local_front)
            .normalize_or(Vec3::Z);
        let right = world
            .transform_vector3(self.local_right)
            .normalize_or(Vec3::NEG_X);
        (front, right)
    }
}
