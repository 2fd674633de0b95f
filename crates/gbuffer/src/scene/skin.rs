//! Skins: joints with inverse bind matrices, and the per-vertex influences of a skinned
//! primitive.

use glam::Mat4;

/// Most joint influences a vertex keeps (`JOINTS_0/1`, `WEIGHTS_0/1`).
pub const MAX_INFLUENCES: usize = 8;

/// A glTF skin.
#[derive(Debug, Clone, PartialEq)]
pub struct Skin {
    /// Name ("skin N" when unnamed).
    pub name: String,
    /// The joint nodes (indices into `Scene::nodes`), in the skin's order.
    pub joints: Vec<usize>,
    /// One inverse bind matrix per joint (identity when the file gives none).
    pub inverse_bind: Vec<Mat4>,
    /// The skeleton root node, if the file names one.
    pub skeleton: Option<usize>,
}

/// The joint influences of every vertex of a skinned primitive. Joint indices index the
/// skin's `joints`; unused slots have weight 0; the weights of a vertex sum to 1 (they are
/// renormalised at load).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SkinWeights {
    /// Joint indices, one set per vertex.
    pub joints: Vec<[u16; MAX_INFLUENCES]>,
    /// Weights, one set per vertex.
    pub weights: Vec<[f32; MAX_INFLUENCES]>,
}
