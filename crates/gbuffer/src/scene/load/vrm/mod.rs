//! The VRM root extensions: `VRMC_vrm` (VRM 1.0, [`v1`]) or `VRM` (VRM 0.x, [`v0`]), read
//! into one [`Avatar`]. Every index is checked against the document and every number for
//! range; errors are content errors naming the extension and the field path.

mod bones;
mod constraint;
mod json;
mod spring_v0;
mod spring_v1;
mod springs;
mod targets;
mod v0;
mod v0_expressions;
mod v1;
mod v1_expressions;

use super::Ctx;
use crate::scene::{Avatar, Node, NodeConstraint, SceneError, SpringBones};
use gltf::json::Root;

/// Most expressions an avatar may declare.
pub(crate) const MAX_EXPRESSIONS: usize = 4096;
/// Most binds (morph target, material colour, texture transform) of all expressions.
pub(crate) const MAX_BINDS: usize = 65536;
/// Most entries of any other list (humanoid bones, mesh annotations).
pub(crate) const MAX_LIST: usize = 65536;
/// Largest morph weight magnitude accepted (after 0.x's /100); 0..1 is nominal.
pub(crate) const MAX_MORPH_WEIGHT: f32 = 100.0;

/// The avatar of the document's `VRMC_vrm` or `VRM` extension, if it has one. `nodes` are
/// the placed nodes (for the hierarchy and the rest pose).
pub(crate) fn avatar(root: &Root, nodes: &[Node], ctx: &Ctx) -> Result<Option<Avatar>, SceneError> {
    let Some(others) = root.extensions.as_ref().map(|e| &e.others) else {
        return Ok(None);
    };
    if let Some(value) = others.get(v1::EXTENSION) {
        if others.contains_key(v0::EXTENSION) {
            tracing::warn!(
                "{}: both VRMC_vrm and VRM are present; reading VRMC_vrm (VRM 1.0)",
                ctx.path.display()
            );
        }
        return v1::read(value, root, nodes, ctx).map(Some);
    }
    if let Some(value) = others.get(v0::EXTENSION) {
        return v0::read(value, root, nodes, ctx).map(Some);
    }
    Ok(None)
}

/// The spring bones: `VRMC_springBone`, else the 0.x avatar's `secondaryAnimation`.
pub(crate) fn spring_bones(
    root: &Root,
    nodes: &[Node],
    avatar: Option<&Avatar>,
    ctx: &Ctx,
) -> Result<SpringBones, SceneError> {
    springs::read(root, nodes, avatar, ctx)
}

/// The `VRMC_node_constraint` extensions of the nodes, in evaluation order.
pub(crate) fn constraints(
    root: &Root,
    nodes: &[Node],
    ctx: &Ctx,
) -> Result<Vec<NodeConstraint>, SceneError> {
    constraint::read(root, nodes, ctx)
}

/// Counts the expressions and binds read so far against [`MAX_EXPRESSIONS`] and
/// [`MAX_BINDS`].
#[derive(Default)]
pub(crate) struct Budget {
    expressions: usize,
    binds: usize,
}

impl Budget {
    /// Adds one expression with `binds` binds; `Err` with a message past a cap.
    pub fn take(&mut self, binds: usize) -> Result<(), String> {
        self.expressions += 1;
        self.binds += binds;
        if self.expressions > MAX_EXPRESSIONS {
            return Err(format!(
                "more than the cap of {MAX_EXPRESSIONS} expressions"
            ));
        }
        if self.binds > MAX_BINDS {
            return Err(format!(
                "more than the cap of {MAX_BINDS} binds in all expressions"
            ));
        }
        Ok(())
    }
}
