//! Skins: joints and inverse bind matrices, and which skins deform which mesh (what bounds
//! the joint indices of a mesh's vertices).

use super::accessor::Accessors;
use super::{label, Ctx};
use crate::scene::{SceneError, Skin};
use glam::Mat4;
use gltf::json;

/// Most joints one skin may have: joint indices are stored as `u16`.
const MAX_JOINTS: usize = u16::MAX as usize + 1;

/// Reads `root.skins`: every joint and the skeleton root must be an existing node, and the
/// inverse bind matrices (FLOAT MAT4, identity when absent) must be one per joint.
pub(crate) fn skins(
    root: &json::Root,
    accessors: &Accessors,
    ctx: &Ctx,
) -> Result<Vec<Skin>, SceneError> {
    let nodes = root.nodes.len();
    let mut out = Vec::with_capacity(root.skins.len());
    for (s, skin) in root.skins.iter().enumerate() {
        let what = label("skin", s, skin.name.as_deref());
        if skin.joints.is_empty() {
            return Err(ctx.content(format!("{what}: joints is empty")));
        }
        if skin.joints.len() > MAX_JOINTS {
            return Err(ctx.content(format!(
                "{what}: {} joints, more than the {MAX_JOINTS} supported",
                skin.joints.len()
            )));
        }
        let mut joints = Vec::with_capacity(skin.joints.len());
        let mut seen = vec![false; nodes];
        for (k, joint) in skin.joints.iter().enumerate() {
            let j = joint.value();
            if j >= nodes {
                return Err(ctx.content(format!(
                    "{what}: joint {k} is node {j}, but the file has {nodes} nodes"
                )));
            }
            if std::mem::replace(&mut seen[j], true) {
                return Err(ctx.content(format!("{what}: joint {k} (node {j}) is listed twice")));
            }
            joints.push(j);
        }
        let skeleton = match skin.skeleton {
            Some(n) if n.value() >= nodes => {
                return Err(ctx.content(format!(
                    "{what}: skeleton is node {}, but the file has {nodes} nodes",
                    n.value()
                )))
            }
            Some(n) => Some(n.value()),
            None => None,
        };
        let inverse_bind = match skin.inverse_bind_matrices {
            Some(a) => {
                let role = format!("inverseBindMatrices of {what}");
                let matrices = accessors.mat4s(a.value(), &role, joints.len() as u64)?;
                if matrices.len() != joints.len() {
                    return Err(ctx.content(format!(
                        "accessor {} ({role}): count {} differs from the {} joints",
                        a.value(),
                        matrices.len(),
                        joints.len()
                    )));
                }
                matrices
            }
            None => vec![Mat4::IDENTITY; joints.len()],
        };
        out.push(Skin {
            name: skin.name.clone().unwrap_or_else(|| format!("skin {s}")),
            joints,
            inverse_bind,
            skeleton,
        });
    }
    Ok(out)
}

/// The skin of a node, checked to exist.
pub(crate) fn node_skin(
    root: &json::Root,
    node: usize,
    skins: &[Skin],
    ctx: &Ctx,
) -> Result<Option<usize>, SceneError> {
    let Some(n) = root.nodes.get(node) else {
        return Ok(None);
    };
    match n.skin.map(|s| s.value()) {
        Some(s) if s >= skins.len() => Err(ctx.content(format!(
            "{}: skin {s} does not exist (the file has {} skins)",
            label("node", node, n.name.as_deref()),
            skins.len()
        ))),
        other => Ok(other),
    }
}

/// For every glTF mesh, the joint count its vertices' joint indices must stay under: the
/// smallest joint count of the skins that deform it (with the skin's label), or `None` when
/// no node skins it.
pub(crate) fn joint_bounds(
    root: &json::Root,
    skins: &[Skin],
    ctx: &Ctx,
) -> Result<Vec<Option<(usize, String)>>, SceneError> {
    let mut bounds: Vec<Option<(usize, String)>> = vec![None; root.meshes.len()];
    for i in 0..root.nodes.len() {
        let (Some(mesh), Some(s)) = (root.nodes[i].mesh, node_skin(root, i, skins, ctx)?) else {
            continue;
        };
        let Some(slot) = bounds.get_mut(mesh.value()) else {
            continue; // A missing mesh is reported when the node is placed.
        };
        let count = skins[s].joints.len();
        if slot.as_ref().is_none_or(|(c, _)| count < *c) {
            let name = root.skins.get(s).and_then(|k| k.name.as_deref());
            *slot = Some((count, label("skin", s, name)));
        }
    }
    Ok(bounds)
}
