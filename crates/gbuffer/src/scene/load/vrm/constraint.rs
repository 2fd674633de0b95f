//! `VRMC_node_constraint` 1.0: one constraint per node extension, checked (source in range
//! and not the node itself, weight finite and clamped to 0..=1) and put in evaluation order,
//! each after the constraints it depends on; a circular dependency is an error.

use super::json::Obj;
use super::springs::is_ancestor;
use crate::scene::load::Ctx;
use crate::scene::{ConstraintKind, Node, NodeConstraint, SceneError};
use gltf::json::Root;

/// The extension's name.
const EXTENSION: &str = "VRMC_node_constraint";

/// Reads every node's constraint and orders them.
pub(crate) fn read(
    root: &Root,
    nodes: &[Node],
    ctx: &Ctx,
) -> Result<Vec<NodeConstraint>, SceneError> {
    let mut found = Vec::new();
    for (i, node) in root.nodes.iter().enumerate() {
        let Some(value) = node
            .extensions
            .as_ref()
            .and_then(|e| e.others.get(EXTENSION))
        else {
            continue;
        };
        let ext = Obj::new(value, format!("nodes[{i}].extensions.{EXTENSION}"), ctx)?;
        let c = one(&ext.req_child("constraint")?, i, nodes.len())?;
        found.push((c, ext.at("constraint")));
    }
    order(found, nodes, ctx)
}

/// The constraint object `c` of node `destination`.
fn one(c: &Obj, destination: usize, count: usize) -> Result<NodeConstraint, SceneError> {
    let (key, body) = match (c.child("roll")?, c.child("aim")?, c.child("rotation")?) {
        (Some(r), None, None) => ("roll", r),
        (None, Some(a), None) => ("aim", a),
        (None, None, Some(r)) => ("rotation", r),
        _ => return Err(c.fail_here("needs exactly one of roll, aim and rotation")),
    };
    let kind = match key {
        "roll" => ConstraintKind::Roll(
            body.name("rollAxis")?
                .ok_or_else(|| body.fail("rollAxis", "missing (required)"))?,
        ),
        "aim" => ConstraintKind::Aim(
            body.name("aimAxis")?
                .ok_or_else(|| body.fail("aimAxis", "missing (required)"))?,
        ),
        _ => ConstraintKind::Rotation,
    };
    let source = body.index("source", count, "node")?;
    if source == destination {
        return Err(body.fail(
            "source",
            format!("node {source} is the constrained node itself"),
        ));
    }
    let weight = body.num("weight", 1.0)?;
    if !(0.0..=1.0).contains(&weight) {
        tracing::warn!("{}: {weight} is clamped to 0..1", body.at("weight"));
    }
    Ok(NodeConstraint {
        destination,
        source,
        weight: weight.clamp(0.0, 1.0),
        kind,
    })
}

/// Whether `c` reads the transform that constraint `on` writes: the source's local rotation
/// (roll, rotation), or for aim also world positions (source and the destination's parent).
fn depends(c: &NodeConstraint, on: &NodeConstraint, nodes: &[Node]) -> bool {
    let d = on.destination;
    if d == c.source {
        return true;
    }
    matches!(c.kind, ConstraintKind::Aim(_))
        && (is_ancestor(nodes, d, c.source) || is_ancestor(nodes, d, c.destination))
}

/// Depth-first topological order of `found` (file order among independent ones).
fn order(
    found: Vec<(NodeConstraint, String)>,
    nodes: &[Node],
    ctx: &Ctx,
) -> Result<Vec<NodeConstraint>, SceneError> {
    #[derive(Clone, Copy, PartialEq)]
    enum Mark {
        New,
        Pending,
        Done,
    }
    let n = found.len();
    let deps: Vec<Vec<usize>> = found
        .iter()
        .map(|(c, _)| (0..n).filter(|&k| depends(c, &found[k].0, nodes)).collect())
        .collect();
    let mut mark = vec![Mark::New; n];
    let mut out = Vec::with_capacity(n);
    for start in 0..n {
        if mark[start] != Mark::New {
            continue;
        }
        // Explicit stack of (constraint, next dependency to visit).
        let mut stack = vec![(start, 0usize)];
        mark[start] = Mark::Pending;
        while let Some(&mut (at, ref mut next)) = stack.last_mut() {
            if let Some(&dep) = deps[at].get(*next) {
                *next += 1;
                match mark[dep] {
                    Mark::Done => {}
                    Mark::New => {
                        mark[dep] = Mark::Pending;
                        stack.push((dep, 0));
                    }
                    Mark::Pending => {
                        let from = stack.iter().position(|&(k, _)| k == dep).unwrap_or(0);
                        let cycle: Vec<String> = stack[from..]
                            .iter()
                            .map(|&(k, _)| found[k].0.destination.to_string())
                            .chain(std::iter::once(found[dep].0.destination.to_string()))
                            .collect();
                        return Err(ctx.content(format!(
                            "{}: circular dependency between constraints of nodes {}",
                            found[dep].1,
                            cycle.join(" -> ")
                        )));
                    }
                }
            } else {
                mark[at] = Mark::Done;
                out.push(found[at].0);
                stack.pop();
            }
        }
    }
    Ok(out)
}
