//! VRM 0.x spring bones: `VRM.secondaryAnimation` (`boneGroups`, `colliderGroups`).
//!
//! 0.x values are in Unity's left-handed axes as UniVRM wrote them, which differ from
//! glTF's by the sign of Z (0.x avatars face −Z): collider offsets and gravity directions
//! get Z negated, as UniVRM's 0.x → 1.0 migration does. Each root in `bones` and all its
//! descendants become joints, each with its first child as tail, the leaves with a
//! virtual tail [`V0_TAIL_LENGTH`] beyond them (UniVRM 0.x).

use super::json::Obj;
use super::springs::{self, ParamKeys, Params, Taken};
use super::MAX_LIST;
use crate::scene::{
    Collider, ColliderGroup, ColliderShape, Node, SceneError, Spring, SpringBones, SpringJoint,
    SpringTail, V0_TAIL_LENGTH,
};
use glam::Vec3;

const KEYS: ParamKeys = ParamKeys {
    hit_radius: "hitRadius",
    stiffness: "stiffiness",
    drag_force: "dragForce",
};

/// Reads the `secondaryAnimation` object `s`.
pub(crate) fn read(s: &Obj, nodes: &[Node]) -> Result<SpringBones, SceneError> {
    let mut out = SpringBones::default();
    for g in s.list("colliderGroups", MAX_LIST)? {
        let node = g.index("node", nodes.len(), "node")?;
        let mut group = ColliderGroup::default();
        for c in g.list("colliders", MAX_LIST)? {
            group.colliders.push(out.colliders.len());
            out.colliders.push(Collider {
                node,
                shape: ColliderShape::Sphere {
                    offset: unity_xyz(&c, "offset", Vec3::ZERO)?,
                    radius: springs::radius(&c, "radius")?,
                    inside: false,
                },
            });
        }
        out.collider_groups.push(group);
    }
    let mut taken = Taken::new(nodes.len());
    for g in s.list("boneGroups", MAX_LIST)? {
        out.groups.push(g.opt("comment")?.unwrap_or_default());
        let group = out.groups.len() - 1;
        let params = || -> Result<Params, SceneError> {
            Ok(Params {
                hit_radius: g.num("hitRadius", 0.02)?,
                stiffness: g.num("stiffiness", 1.0)?,
                gravity_power: g.num("gravityPower", 0.0)?,
                gravity_dir: unity_xyz(&g, "gravityDir", Vec3::NEG_Y)?,
                drag_force: g.num("dragForce", 0.4)?,
            })
        };
        let collider_groups = springs::indices(
            &g,
            "colliderGroups",
            out.collider_groups.len(),
            "collider group",
        )?;
        let roots = springs::indices(&g, "bones", nodes.len(), "node")?;
        for (k, &root) in roots.iter().enumerate() {
            let mut joints = Vec::new();
            let mut stack = vec![root];
            while let Some(node) = stack.pop() {
                if taken.has(node) {
                    tracing::warn!(
                        "{}[{k}]: node {node} is a joint of another chain already; skipped",
                        g.at("bones")
                    );
                    continue;
                }
                taken.take(node).map_err(|p| g.too_large("bones", p))?;
                let tail = match nodes[node].children.first() {
                    Some(&child) => SpringTail::Node(child),
                    None => SpringTail::Local(leaf_tail(nodes, node)),
                };
                joints.push(springs::joint(&g, &KEYS, node, tail, params()?)?);
                stack.extend(nodes[node].children.iter().rev());
            }
            let center = center(&g, nodes, &joints)?;
            out.springs.push(Spring {
                group,
                joints,
                collider_groups: collider_groups.clone(),
                center,
            });
        }
    }
    Ok(out)
}

/// The `center` node of a bone group (`-1` or absent: none). One that is not the chain's
/// first joint or an ancestor of it is ignored with a warning.
fn center(g: &Obj, nodes: &[Node], joints: &[SpringJoint]) -> Result<Option<usize>, SceneError> {
    if matches!(g.opt::<i64>("center")?, None | Some(-1)) {
        return Ok(None);
    }
    let c = g.index("center", nodes.len(), "node")?;
    let Some(first) = joints.first().map(|j| j.node) else {
        return Ok(None);
    };
    if c != first && !springs::is_ancestor(nodes, c, first) {
        tracing::warn!(
            "{}: node {c} is not an ancestor of the chain's root {first}; evaluated in world space",
            g.at("center")
        );
        return Ok(None);
    }
    Ok(Some(c))
}

/// A 0.x `{x, y, z}` vector `key` of `o` in glTF axes (Z negated), or `default`.
fn unity_xyz(o: &Obj, key: &str, default: Vec3) -> Result<Vec3, SceneError> {
    let Some(v) = o.child(key)? else {
        return Ok(default);
    };
    Ok(Vec3::new(
        v.num("x", 0.0)?,
        v.num("y", 0.0)?,
        -v.num("z", 0.0)?,
    ))
}

/// The virtual tail of leaf `node` in its local space: [`V0_TAIL_LENGTH`] beyond it along
/// the direction from its parent in the rest pose (its local +Y when that is undefined).
fn leaf_tail(nodes: &[Node], node: usize) -> Vec3 {
    let world = nodes[node].world;
    let at = world.w_axis.truncate();
    let from = nodes[node]
        .parent
        .map_or(at, |p| nodes[p].world.w_axis.truncate());
    let dir = (at - from).try_normalize();
    let local = dir.and_then(|d| {
        let inv = world.inverse();
        let p = inv.transform_point3(at + d * V0_TAIL_LENGTH);
        p.is_finite().then_some(p)
    });
    local.unwrap_or(Vec3::Y * V0_TAIL_LENGTH)
}
