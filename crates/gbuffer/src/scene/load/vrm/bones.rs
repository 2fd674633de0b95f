//! Humanoid validation shared by both versions: unique nodes, required bones, parents
//! present where needed, the bone chain consistent with the node hierarchy, positive scale,
//! and the rest pose from the placed nodes.

use super::json::Obj;
use crate::scene::{BoneRest, HumanBone, Humanoid, Node, SceneError};

/// One bone as read: the bone, its node (already checked in range) and the node field's
/// path for messages.
pub(crate) struct Entry {
    pub bone: HumanBone,
    pub node: usize,
    pub path: String,
}

/// Builds the humanoid from `entries`; `bones` is the `humanBones` field's owner (for
/// messages), `v0` picks 0.x's required list.
pub(crate) fn humanoid(
    mut entries: Vec<Entry>,
    nodes: &[Node],
    humanoid: &Obj,
    v0: bool,
) -> Result<Humanoid, SceneError> {
    entries.sort_by_key(|e| e.bone);
    let fail = |e: &Entry, problem: String| humanoid.fail_at(&e.path, problem);
    for pair in entries.windows(2) {
        if pair[0].bone == pair[1].bone {
            return Err(fail(
                &pair[1],
                format!("bone {} is given twice", pair[1].bone.name()),
            ));
        }
    }
    for (i, e) in entries.iter().enumerate() {
        if let Some(other) = entries[..i].iter().find(|o| o.node == e.node) {
            return Err(fail(
                e,
                format!(
                    "node {} is already bone {}; bones need distinct nodes",
                    e.node,
                    other.bone.name()
                ),
            ));
        }
    }
    let find = |b: HumanBone| entries.iter().find(|e| e.bone == b);
    for bone in HumanBone::all() {
        if bone.required(v0) && find(bone).is_none() {
            return Err(humanoid.fail(
                "humanBones",
                format!("required bone {} is missing", bone.name()),
            ));
        }
    }
    let mut bones = Vec::with_capacity(entries.len());
    for e in &entries {
        if e.bone.needs_parent() {
            if let Some(p) = e.bone.parent().filter(|p| find(*p).is_none()) {
                return Err(fail(
                    e,
                    format!(
                        "bone {} needs its parent bone {}, which is missing",
                        e.bone.name(),
                        p.name()
                    ),
                ));
            }
        }
        // The nearest present bone above this one must be a node ancestor of it.
        let mut above = e.bone.parent();
        while let Some(p) = above {
            if let Some(pe) = find(p) {
                if !is_ancestor(nodes, pe.node, e.node) {
                    return Err(fail(
                        e,
                        format!(
                            "node {} (bone {}) is not below node {} of its parent bone {}: the bone \
                             chain contradicts the node hierarchy",
                            e.node,
                            e.bone.name(),
                            pe.node,
                            p.name()
                        ),
                    ));
                }
                break;
            }
            above = p.parent();
        }
        let Some(node) = nodes.get(e.node) else {
            return Err(fail(e, format!("node {} does not exist", e.node)));
        };
        let rest = BoneRest::new(e.bone, e.node, node.local, node.world);
        if !(rest.scale.cmpgt(glam::Vec3::ZERO).all() && rest.scale.is_finite()) {
            return Err(fail(
                e,
                format!(
                    "node {} has scale {:?}; humanoid bones need positive scale",
                    e.node,
                    rest.scale.to_array()
                ),
            ));
        }
        bones.push(rest);
    }
    Ok(Humanoid { bones })
}

/// Whether `ancestor` is a strict ancestor of `node` (the hierarchy is acyclic, checked at
/// placement; the walk is bounded by the node count anyway).
fn is_ancestor(nodes: &[Node], ancestor: usize, node: usize) -> bool {
    let mut at = nodes.get(node).and_then(|n| n.parent);
    for _ in 0..nodes.len() {
        match at {
            Some(p) if p == ancestor => return true,
            Some(p) => at = nodes.get(p).and_then(|n| n.parent),
            None => return false,
        }
    }
    false
}
