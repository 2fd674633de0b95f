//! Morph targets (blend shapes) and the glTF meshes that own them.

/// One morph target of a primitive: per-vertex displacements. An empty vector means the
/// target does not move that attribute; otherwise it has one entry per vertex.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct MorphTarget {
    /// Position displacements.
    pub positions: Vec<[f32; 3]>,
    /// Normal displacements.
    pub normals: Vec<[f32; 3]>,
    /// Tangent (xyz) displacements.
    pub tangents: Vec<[f32; 3]>,
}

impl MorphTarget {
    /// Whether the target moves nothing.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty() && self.normals.is_empty() && self.tangents.is_empty()
    }
}

/// A glTF mesh: its primitives and what they share (morph target count, names, weights).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Mesh {
    /// Name ("mesh N" when unnamed).
    pub name: String,
    /// Indices into `Scene::primitives`.
    pub primitives: Vec<usize>,
    /// Default morph weights (`mesh.weights`, zeros when absent); one per target, the same
    /// target count for every primitive (checked at load).
    pub weights: Vec<f32>,
    /// Target names (`mesh.extras.targetNames`), empty when the file has none.
    pub target_names: Vec<String>,
}
