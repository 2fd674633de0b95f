//! Spring bones (VRM 0.x `secondaryAnimation`, VRM 1.0 `VRMC_springBone` with
//! `VRMC_springBone_extended_collider`): chains of joints that sway under inertia,
//! stiffness and gravity and are pushed out of colliders. This is the data only; the
//! simulation is [`crate::scene::motion::spring`].
//!
//! Everything is in glTF's axes (0.x offsets and gravity directions were converted at
//! load) and every index was checked against the scene.

use glam::Vec3;

/// Largest stiffness and gravity power kept; larger values are clamped at load (they only
/// snap the tail to its target in one step, and bigger numbers would lose precision).
pub const MAX_SPRING_FORCE: f32 = 1.0e4;

/// Length of the virtual tail that VRM 0.x gives a chain's last joint, in metres.
pub const V0_TAIL_LENGTH: f32 = 0.07;

/// All the spring bones of a scene.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SpringBones {
    /// The groups as declared (0.x `boneGroups`, 1.0 `springs`), by name (0.x `comment`,
    /// 1.0 `name`; empty when absent). A 0.x group with several root bones gives one
    /// [`Spring`] per root, all with the same [`Spring::group`].
    pub groups: Vec<String>,
    /// The chains.
    pub springs: Vec<Spring>,
    /// Every collider.
    pub colliders: Vec<Collider>,
    /// Named sets of colliders that springs refer to.
    pub collider_groups: Vec<ColliderGroup>,
}

impl SpringBones {
    /// How many spring groups were declared (0.x `boneGroups`, 1.0 `springs`).
    pub fn group_count(&self) -> usize {
        self.groups.len()
    }

    /// How many joints (head–tail pairs that rotate) all springs have together.
    pub fn joint_count(&self) -> usize {
        self.springs.iter().map(|s| s.joints.len()).sum()
    }

    /// True when there is nothing to simulate.
    pub fn is_empty(&self) -> bool {
        self.joint_count() == 0
    }
}

/// One chain of joints.
#[derive(Debug, Clone, PartialEq)]
pub struct Spring {
    /// Index into [`SpringBones::groups`].
    pub group: usize,
    /// The joints, root first; each one's tail is the next one's head or a descendant.
    pub joints: Vec<SpringJoint>,
    /// Indices into [`SpringBones::collider_groups`] this chain collides with.
    pub collider_groups: Vec<usize>,
    /// The node whose space inertia is evaluated in (`None`: world space). It is the first
    /// joint or one of its ancestors.
    pub center: Option<usize>,
}

/// Where a joint's tail is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SpringTail {
    /// A descendant node of the joint (1.0: the next joint; 0.x: the first child).
    Node(usize),
    /// A point fixed in the joint's local space (0.x: a chain's last joint, whose tail is
    /// [`V0_TAIL_LENGTH`] beyond it along its parent-to-joint direction in the rest pose).
    Local(Vec3),
}

/// A joint: a node that the simulation rotates so that its tail follows a simulated point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringJoint {
    /// The node rotated.
    pub node: usize,
    /// Its tail.
    pub tail: SpringTail,
    /// Radius of the tail's collision sphere, metres (≥ 0).
    pub hit_radius: f32,
    /// Force back to the rest direction (0..=[`MAX_SPRING_FORCE`]).
    pub stiffness: f32,
    /// Gravity strength (clamped to ±[`MAX_SPRING_FORCE`]).
    pub gravity_power: f32,
    /// Gravity direction in world space (unit length, or zero when the file gave zero).
    pub gravity_dir: Vec3,
    /// Velocity damping per step (0..=1).
    pub drag_force: f32,
}

/// A collider: a shape attached to a node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Collider {
    /// The node whose local space the shape is in.
    pub node: usize,
    /// The shape.
    pub shape: ColliderShape,
}

/// A collider shape, in its node's local space. Radii are not scaled by the node's world
/// scale (as three-vrm and the test files expect).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ColliderShape {
    /// A sphere; `inside` keeps tails inside it instead of outside.
    Sphere {
        /// Centre.
        offset: Vec3,
        /// Radius (≥ 0).
        radius: f32,
        /// Keep tails inside (extended collider).
        inside: bool,
    },
    /// A capsule from `offset` to `tail`; `inside` keeps tails inside it.
    Capsule {
        /// Centre of the head end.
        offset: Vec3,
        /// Centre of the tail end.
        tail: Vec3,
        /// Radius (≥ 0).
        radius: f32,
        /// Keep tails inside (extended collider).
        inside: bool,
    },
    /// An infinite plane (extended collider): tails stay on the side its normal points to.
    Plane {
        /// A point of the plane.
        offset: Vec3,
        /// Unit normal.
        normal: Vec3,
    },
}

/// A named set of colliders.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ColliderGroup {
    /// Name (empty when absent).
    pub name: String,
    /// Indices into [`SpringBones::colliders`].
    pub colliders: Vec<usize>,
}
