//! A VRM avatar (VRM 0.x `VRM` or VRM 1.0 `VRMC_vrm`), read into one typed, validated
//! description: meta and licence, humanoid bones with their rest pose, expressions, lookAt
//! and first-person annotations. Spring bones and node constraints are modelled here too
//! but live on the [`crate::scene::Scene`]: `VRMC_springBone` and `VRMC_node_constraint`
//! do not need a `VRMC_vrm` avatar. Every index in it was checked against the scene at load.
//!
//! Names follow VRM 1.0; VRM 0.x values are mapped on load (see `docs/vrm-avatar.md`).

mod constraint;
mod expressions;
mod first_person;
mod human_bone;
mod humanoid;
mod look_at;
mod meta;
mod names;
mod spring;

pub use constraint::{AimAxis, ConstraintKind, NodeConstraint, RollAxis};
pub use expressions::{
    Expression, ExpressionOverride, ExpressionPreset, MaterialColorBind, MaterialColorType,
    MorphTargetBind, TextureTransformBind,
};
pub use first_person::{AnnotationTarget, FirstPerson, FirstPersonType, MeshAnnotation};
pub use human_bone::HumanBone;
pub use humanoid::{BoneRest, Humanoid};
pub use look_at::{LookAt, LookAtType, RangeMap};
pub use meta::{
    AllowedUser, AvatarPermission, CommercialUsage, CreditNotation, Licence, LicenceV0, LicenceV1,
    LicenseName, Meta, Modification, Usage,
};
pub use names::VrmEnum;
pub use spring::{
    Collider, ColliderGroup, ColliderShape, Spring, SpringBones, SpringJoint, SpringTail,
    MAX_SPRING_FORCE, V0_TAIL_LENGTH,
};

/// Which VRM version an avatar was read from.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum VrmVersion {
    /// VRM 0.x (the `VRM` extension), with its `specVersion` string (e.g. `"0.0"`).
    V0 {
        /// `VRM.specVersion` as written (empty when absent).
        spec_version: String,
    },
    /// VRM 1.0 (the `VRMC_vrm` extension).
    V1,
}

impl VrmVersion {
    /// The root extension the avatar came from: `"VRM"` or `"VRMC_vrm"`.
    pub fn extension(&self) -> &'static str {
        match self {
            VrmVersion::V0 { .. } => "VRM",
            VrmVersion::V1 => "VRMC_vrm",
        }
    }
}

/// A VRM avatar: everything of the VRM root extension this loader reads.
#[derive(Debug, Clone, PartialEq)]
pub struct Avatar {
    /// The version it was read from.
    pub version: VrmVersion,
    /// Name, authors, licence.
    pub meta: Meta,
    /// Humanoid bones and their rest pose.
    pub humanoid: Humanoid,
    /// Expressions (1.0 presets and custom ones; 0.x blend-shape groups mapped to them).
    pub expressions: Vec<Expression>,
    /// How the eyes follow a target.
    pub look_at: LookAt,
    /// First-person rendering annotations.
    pub first_person: FirstPerson,
}

impl Avatar {
    /// The expression whose 1.0 name (preset name or custom name) is `key`, if any.
    pub fn expression(&self, key: &str) -> Option<&Expression> {
        self.expressions.iter().find(|e| e.key() == key)
    }

    /// The expression of preset `preset`, if any.
    pub fn preset(&self, preset: ExpressionPreset) -> Option<&Expression> {
        self.expressions.iter().find(|e| e.preset == Some(preset))
    }
}
