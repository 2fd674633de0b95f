//! Node constraints (`VRMC_node_constraint` 1.0): a node's rotation driven by another
//! node's. Evaluated by [`crate::scene::motion::apply_constraints`].

use super::names::VrmEnum;
use glam::Vec3;

/// One constraint on a destination node.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NodeConstraint {
    /// The node constrained.
    pub destination: usize,
    /// The node it follows (never the destination).
    pub source: usize,
    /// How much of the constrained rotation is applied (slerp from the rest rotation), 0..=1.
    pub weight: f32,
    /// What it does.
    pub kind: ConstraintKind,
}

/// The kind of a constraint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConstraintKind {
    /// Copies the source's rotation from its rest about one axis of the destination.
    Roll(RollAxis),
    /// Turns the destination's axis toward the source's world position.
    Aim(AimAxis),
    /// Copies the source's local rotation from its rest (local to local).
    Rotation,
}

/// The axis of a roll constraint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RollAxis {
    /// +X.
    X,
    /// +Y.
    Y,
    /// +Z.
    Z,
}

impl RollAxis {
    /// The axis as a unit vector.
    pub fn vector(self) -> Vec3 {
        match self {
            RollAxis::X => Vec3::X,
            RollAxis::Y => Vec3::Y,
            RollAxis::Z => Vec3::Z,
        }
    }
}

impl VrmEnum for RollAxis {
    const NAMES: &'static [(&'static str, Self)] =
        &[("X", RollAxis::X), ("Y", RollAxis::Y), ("Z", RollAxis::Z)];
}

/// The axis of an aim constraint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AimAxis {
    /// +X.
    PositiveX,
    /// −X.
    NegativeX,
    /// +Y.
    PositiveY,
    /// −Y.
    NegativeY,
    /// +Z.
    PositiveZ,
    /// −Z.
    NegativeZ,
}

impl AimAxis {
    /// The axis as a unit vector.
    pub fn vector(self) -> Vec3 {
        match self {
            AimAxis::PositiveX => Vec3::X,
            AimAxis::NegativeX => Vec3::NEG_X,
            AimAxis::PositiveY => Vec3::Y,
            AimAxis::NegativeY => Vec3::NEG_Y,
            AimAxis::PositiveZ => Vec3::Z,
            AimAxis::NegativeZ => Vec3::NEG_Z,
        }
    }
}

impl VrmEnum for AimAxis {
    const NAMES: &'static [(&'static str, Self)] = &[
        ("PositiveX", AimAxis::PositiveX),
        ("NegativeX", AimAxis::NegativeX),
        ("PositiveY", AimAxis::PositiveY),
        ("NegativeY", AimAxis::NegativeY),
        ("PositiveZ", AimAxis::PositiveZ),
        ("NegativeZ", AimAxis::NegativeZ),
    ];
}
