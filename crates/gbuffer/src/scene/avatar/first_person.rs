//! First-person annotations: which meshes a first-person (VR) camera hides or shows.

use super::names::VrmEnum;
use glam::Vec3;

/// How a mesh is shown to first- and third-person cameras.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum FirstPersonType {
    /// `auto`: split into head-weighted triangles (third person only) and the rest (both).
    #[default]
    Auto,
    /// `both`: every camera.
    Both,
    /// `thirdPersonOnly`: hidden from the first-person camera.
    ThirdPersonOnly,
    /// `firstPersonOnly`: only the first-person camera.
    FirstPersonOnly,
}

impl VrmEnum for FirstPersonType {
    const NAMES: &'static [(&'static str, Self)] = &[
        ("auto", FirstPersonType::Auto),
        ("both", FirstPersonType::Both),
        ("thirdPersonOnly", FirstPersonType::ThirdPersonOnly),
        ("firstPersonOnly", FirstPersonType::FirstPersonOnly),
    ];
}

impl FirstPersonType {
    /// The value of a 0.x `firstPersonFlag` (`Auto`, `Both`, `ThirdPersonOnly`,
    /// `FirstPersonOnly`).
    pub fn from_v0_name(name: &str) -> Option<FirstPersonType> {
        Some(match name {
            "Auto" => FirstPersonType::Auto,
            "Both" => FirstPersonType::Both,
            "ThirdPersonOnly" => FirstPersonType::ThirdPersonOnly,
            "FirstPersonOnly" => FirstPersonType::FirstPersonOnly,
            _ => return None,
        })
    }
}

/// What an annotation names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AnnotationTarget {
    /// A node with a mesh (1.0).
    Node(usize),
    /// A glTF mesh, wherever it is instanced (0.x).
    Mesh(usize),
}

/// One mesh annotation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshAnnotation {
    /// The node or mesh.
    pub target: AnnotationTarget,
    /// How it is shown.
    pub kind: FirstPersonType,
}

/// The first-person settings.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FirstPerson {
    /// The annotations as written (meshes not named are `auto`).
    pub annotations: Vec<MeshAnnotation>,
    /// 0.x `firstPersonBone`: the node hidden in first person (usually the head).
    pub first_person_bone: Option<usize>,
    /// 0.x `firstPersonBoneOffset`: the headset position from that bone.
    pub first_person_bone_offset: Option<Vec3>,
}
