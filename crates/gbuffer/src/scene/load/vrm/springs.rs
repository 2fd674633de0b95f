//! Spring bones of either version: which extension to read, and the checks and clamps both
//! loaders share (joint parameters, index lists, the hierarchy of chains and centres).

use super::json::{check_index, Obj};
use super::{spring_v0, spring_v1, MAX_LIST};
use crate::scene::load::Ctx;
use crate::scene::{
    Avatar, Node, SceneError, SpringBones, SpringJoint, SpringTail, VrmVersion, MAX_SPRING_FORCE,
};
use glam::Vec3;
use gltf::json::Root;

/// The spring bones of the document: `VRMC_springBone` when present (it needs no
/// `VRMC_vrm`), else a VRM 0.x avatar's `secondaryAnimation`, else none.
pub(crate) fn read(
    root: &Root,
    nodes: &[Node],
    avatar: Option<&Avatar>,
    ctx: &Ctx,
) -> Result<SpringBones, SceneError> {
    let others = root.extensions.as_ref().map(|e| &e.others);
    if let Some(value) = others.and_then(|o| o.get(spring_v1::EXTENSION)) {
        return spring_v1::read(&Obj::new(value, spring_v1::EXTENSION.into(), ctx)?, nodes);
    }
    let v0 = avatar.is_some_and(|a| matches!(a.version, VrmVersion::V0 { .. }));
    if let (true, Some(value)) = (v0, others.and_then(|o| o.get("VRM"))) {
        let ext = Obj::new(value, "VRM".into(), ctx)?;
        if let Some(s) = ext.child("secondaryAnimation")? {
            return spring_v0::read(&s, nodes);
        }
    }
    Ok(SpringBones::default())
}

/// Joint parameters as read, before checks.
pub(crate) struct Params {
    pub hit_radius: f32,
    pub stiffness: f32,
    pub gravity_power: f32,
    pub gravity_dir: Vec3,
    pub drag_force: f32,
}

/// The field names of [`Params`] in the file (0.x spells stiffness `stiffiness`).
pub(crate) struct ParamKeys {
    pub hit_radius: &'static str,
    pub stiffness: &'static str,
    pub drag_force: &'static str,
}

/// A joint on `node` with tail `tail` and the parameters `p` read from `o`: a negative hit
/// radius or stiffness is an error; stiffness and gravity power are clamped to
/// [`MAX_SPRING_FORCE`], drag to 0..=1, and the gravity direction normalised (zero stays
/// zero). Values are already finite ([`Obj::num`] refuses others).
pub(crate) fn joint(
    o: &Obj,
    keys: &ParamKeys,
    node: usize,
    tail: SpringTail,
    p: Params,
) -> Result<SpringJoint, SceneError> {
    if p.hit_radius < 0.0 {
        return Err(o.fail(
            keys.hit_radius,
            format!("{} must be at least 0", p.hit_radius),
        ));
    }
    if p.stiffness < 0.0 {
        return Err(o.fail(
            keys.stiffness,
            format!("{} must be at least 0", p.stiffness),
        ));
    }
    if !(0.0..=1.0).contains(&p.drag_force) {
        tracing::warn!(
            "{}: {} is clamped to 0..1",
            o.at(keys.drag_force),
            p.drag_force
        );
    }
    Ok(SpringJoint {
        node,
        tail,
        hit_radius: p.hit_radius,
        stiffness: p.stiffness.min(MAX_SPRING_FORCE),
        gravity_power: p.gravity_power.clamp(-MAX_SPRING_FORCE, MAX_SPRING_FORCE),
        gravity_dir: p.gravity_dir.normalize_or_zero(),
        drag_force: p.drag_force.clamp(0.0, 1.0),
    })
}

/// A radius `key` of `o` (default 0): finite and at least 0.
pub(crate) fn radius(o: &Obj, key: &str) -> Result<f32, SceneError> {
    let r = o.num(key, 0.0)?;
    if r < 0.0 {
        return Err(o.fail(key, format!("{r} must be at least 0")));
    }
    Ok(r)
}

/// The index list `key` of `o` (empty when absent), each below `count`.
pub(crate) fn indices(
    o: &Obj,
    key: &str,
    count: usize,
    what: &str,
) -> Result<Vec<usize>, SceneError> {
    let list: Vec<usize> = o.opt(key)?.unwrap_or_default();
    if list.len() > MAX_LIST {
        return Err(o.too_large(key, format!("more than the cap of {MAX_LIST} entries")));
    }
    for (k, &i) in list.iter().enumerate() {
        check_index(i, count, what).map_err(|p| o.fail_at(&format!("{}[{k}]", o.at(key)), p))?;
    }
    Ok(list)
}

/// True when `a` is a strict ancestor of `b`.
pub(crate) fn is_ancestor(nodes: &[Node], a: usize, b: usize) -> bool {
    let mut at = nodes[b].parent;
    // The hierarchy is acyclic (checked at load); the bound only guards the loop.
    for _ in 0..nodes.len() {
        match at {
            Some(p) if p == a => return true,
            Some(p) => at = nodes[p].parent,
            None => return false,
        }
    }
    false
}

/// Counts joints of all springs against [`MAX_LIST`] and records which nodes are joints
/// already (a node may be a joint of one chain only).
pub(crate) struct Taken {
    joints: usize,
    nodes: Vec<bool>,
}

impl Taken {
    /// Nothing taken in a scene of `nodes` nodes.
    pub fn new(nodes: usize) -> Taken {
        Taken {
            joints: 0,
            nodes: vec![false; nodes],
        }
    }

    /// Whether `node` is a joint already.
    pub fn has(&self, node: usize) -> bool {
        self.nodes[node]
    }

    /// Takes `node` as a joint; `Err` past the cap.
    pub fn take(&mut self, node: usize) -> Result<(), String> {
        self.nodes[node] = true;
        self.joints += 1;
        if self.joints > MAX_LIST {
            return Err(format!(
                "more than the cap of {MAX_LIST} joints in all springs"
            ));
        }
        Ok(())
    }
}
