//! What expression binds and annotations point at: meshes, their morph targets, materials.

use super::json::Obj;
use super::MAX_MORPH_WEIGHT;
use crate::scene::SceneError;
use gltf::json::Root;

/// The morph targets every primitive of mesh `mesh` has (the fewest over its primitives).
pub(crate) fn morph_count(root: &Root, mesh: usize) -> usize {
    root.meshes.get(mesh).map_or(0, |m| {
        m.primitives
            .iter()
            .map(|p| p.targets.as_ref().map_or(0, Vec::len))
            .min()
            .unwrap_or(0)
    })
}

/// The mesh of node `node`, if it has one.
pub(crate) fn node_mesh(root: &Root, node: usize) -> Option<usize> {
    root.nodes.get(node)?.mesh.map(|m| m.value())
}

/// The mesh of the node at `o.key` (an error when the node has none).
pub(crate) fn mesh_of_node(
    o: &Obj,
    key: &str,
    root: &Root,
    node: usize,
) -> Result<usize, SceneError> {
    node_mesh(root, node)
        .filter(|&m| m < root.meshes.len())
        .ok_or_else(|| o.fail(key, format!("node {node} has no mesh")))
}

/// The morph index at `o.key`, checked against mesh `mesh`'s targets.
pub(crate) fn morph_index(
    o: &Obj,
    key: &str,
    root: &Root,
    mesh: usize,
) -> Result<usize, SceneError> {
    let index: usize = o.req(key)?;
    let count = morph_count(root, mesh);
    if index >= count {
        return Err(o.fail(
            key,
            format!("morph target {index} does not exist (mesh {mesh} has {count} morph targets)"),
        ));
    }
    Ok(index)
}

/// A morph weight at `o.key`, already scaled to the nominal 0..1: finite and within
/// ±[`MAX_MORPH_WEIGHT`]; a value outside 0..1 is kept with a warning.
pub(crate) fn morph_weight(o: &Obj, key: &str, scale: f32) -> Result<f32, SceneError> {
    let raw: f32 = o.req(key)?;
    let w = raw * scale;
    if !w.is_finite() || w.abs() > MAX_MORPH_WEIGHT {
        return Err(o.fail(
            key,
            format!("weight {raw} is out of range (must be finite, at most {MAX_MORPH_WEIGHT} after scaling to 0..1)"),
        ));
    }
    if !(0.0..=1.0).contains(&w) {
        tracing::warn!("{}: weight {raw} is outside the nominal range", o.at(key));
    }
    Ok(w)
}
