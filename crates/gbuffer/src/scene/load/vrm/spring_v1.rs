//! VRM 1.0 spring bones: the `VRMC_springBone` root extension and the
//! `VRMC_springBone_extended_collider` extension of its colliders.

use super::json::Obj;
use super::springs::{self, ParamKeys, Params, Taken};
use super::MAX_LIST;
use crate::scene::{
    Collider, ColliderGroup, ColliderShape, Node, SceneError, Spring, SpringBones, SpringTail,
};
use glam::Vec3;

/// The extension's name.
pub(crate) const EXTENSION: &str = "VRMC_springBone";
/// The collider extension's name.
const EXTENDED: &str = "VRMC_springBone_extended_collider";

const KEYS: ParamKeys = ParamKeys {
    hit_radius: "hitRadius",
    stiffness: "stiffness",
    drag_force: "dragForce",
};

/// Reads the `VRMC_springBone` object `ext`.
pub(crate) fn read(ext: &Obj, nodes: &[Node]) -> Result<SpringBones, SceneError> {
    let mut out = SpringBones::default();
    for c in ext.list("colliders", MAX_LIST)? {
        out.colliders.push(collider(&c, nodes)?);
    }
    for g in ext.list("colliderGroups", MAX_LIST)? {
        out.collider_groups.push(ColliderGroup {
            name: g.opt("name")?.unwrap_or_default(),
            colliders: springs::indices(&g, "colliders", out.colliders.len(), "collider")?,
        });
    }
    let mut taken = Taken::new(nodes.len());
    for s in ext.list("springs", MAX_LIST)? {
        out.groups.push(s.opt("name")?.unwrap_or_default());
        let group = out.groups.len() - 1;
        let spring = spring(&s, nodes, group, out.collider_groups.len(), &mut taken)?;
        out.springs.push(spring);
    }
    Ok(out)
}

fn spring(
    s: &Obj,
    nodes: &[Node],
    group: usize,
    collider_groups: usize,
    taken: &mut Taken,
) -> Result<Spring, SceneError> {
    let items = s.list("joints", MAX_LIST)?;
    let mut heads = Vec::with_capacity(items.len());
    for j in &items {
        let node = j.index("node", nodes.len(), "node")?;
        if taken.has(node) || heads.contains(&node) {
            return Err(j.fail(
                "node",
                format!("node {node} is a joint of another spring already"),
            ));
        }
        heads.push(node);
    }
    let mut joints = Vec::new();
    for (n, pair) in heads.windows(2).enumerate() {
        let (head, tail) = (pair[0], pair[1]);
        let j = &items[n];
        if !springs::is_ancestor(nodes, head, tail) {
            return Err(items[n + 1].fail(
                "node",
                format!("node {tail} is not a descendant of the previous joint's node {head}"),
            ));
        }
        taken.take(head).map_err(|p| j.too_large("node", p))?;
        let params = Params {
            hit_radius: j.num("hitRadius", 0.0)?,
            stiffness: j.num("stiffness", 1.0)?,
            gravity_power: j.num("gravityPower", 0.0)?,
            gravity_dir: Vec3::from_array(j.nums::<3>("gravityDir")?.unwrap_or([0.0, -1.0, 0.0])),
            drag_force: j.num("dragForce", 0.5)?,
        };
        joints.push(springs::joint(
            j,
            &KEYS,
            head,
            SpringTail::Node(tail),
            params,
        )?);
    }
    if let Some(&last) = heads.last() {
        taken.take(last).map_err(|p| s.too_large("joints", p))?;
    }
    let center = s.opt_index("center", nodes.len(), "node")?;
    if let (Some(c), Some(&first)) = (center, heads.first()) {
        if c != first && !springs::is_ancestor(nodes, c, first) {
            return Err(s.fail(
                "center",
                format!("node {c} is neither the first joint {first} nor one of its ancestors"),
            ));
        }
    }
    Ok(Spring {
        group,
        joints,
        collider_groups: springs::indices(s, "colliderGroups", collider_groups, "collider group")?,
        center,
    })
}

fn collider(c: &Obj, nodes: &[Node]) -> Result<Collider, SceneError> {
    let node = c.index("node", nodes.len(), "node")?;
    let extended = match c.child("extensions")? {
        Some(e) => e
            .child(EXTENDED)?
            .map(|x| x.child("shape"))
            .transpose()?
            .flatten(),
        None => None,
    };
    // The base shape is checked even when the extended one replaces it (it is the
    // fallback other readers use).
    let base = base_shape(&c.req_child("shape")?)?;
    let shape = match extended {
        Some(shape) => extended_shape(&shape)?,
        None => base,
    };
    Ok(Collider { node, shape })
}

fn vec3(o: &Obj, key: &str, default: Vec3) -> Result<Vec3, SceneError> {
    Ok(o.nums::<3>(key)?.map_or(default, Vec3::from_array))
}

fn sphere(s: &Obj) -> Result<ColliderShape, SceneError> {
    Ok(ColliderShape::Sphere {
        offset: vec3(s, "offset", Vec3::ZERO)?,
        radius: springs::radius(s, "radius")?,
        inside: s.flag("inside")?,
    })
}

fn capsule(s: &Obj) -> Result<ColliderShape, SceneError> {
    Ok(ColliderShape::Capsule {
        offset: vec3(s, "offset", Vec3::ZERO)?,
        tail: vec3(s, "tail", Vec3::ZERO)?,
        radius: springs::radius(s, "radius")?,
        inside: s.flag("inside")?,
    })
}

/// `VRMC_springBone`'s shape: exactly one of `sphere` and `capsule` (`inside` is not a
/// field there, so it reads as false).
fn base_shape(shape: &Obj) -> Result<ColliderShape, SceneError> {
    match (shape.child("sphere")?, shape.child("capsule")?) {
        (Some(_), Some(_)) => Err(shape.fail_here("has both sphere and capsule; expected one")),
        (Some(s), None) => sphere(&s),
        (None, Some(c)) => capsule(&c),
        (None, None) => Err(shape.fail_here("has neither sphere nor capsule")),
    }
}

/// The extended collider's shape: exactly one of `sphere`, `capsule` and `plane`.
fn extended_shape(shape: &Obj) -> Result<ColliderShape, SceneError> {
    let sphere_shape = shape.child("sphere")?;
    let capsule_shape = shape.child("capsule")?;
    let plane = shape.child("plane")?;
    let p = match (sphere_shape, capsule_shape, plane) {
        (Some(s), None, None) => return sphere(&s),
        (None, Some(c), None) => return capsule(&c),
        (None, None, Some(p)) => p,
        _ => return Err(shape.fail_here("needs exactly one of sphere, capsule and plane")),
    };
    let normal = vec3(&p, "normal", Vec3::Z)?;
    let Some(normal) = normal.try_normalize() else {
        return Err(p.fail("normal", "is the zero vector"));
    };
    Ok(ColliderShape::Plane {
        offset: vec3(&p, "offset", Vec3::ZERO)?,
        normal,
    })
}
