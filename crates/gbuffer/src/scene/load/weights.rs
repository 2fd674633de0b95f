//! Skin weights of a primitive: `JOINTS_0/1` and `WEIGHTS_0/1` into eight influences per
//! vertex, checked against the skins that deform the mesh and renormalised.
//!
//! Rules:
//! - `JOINTS_n` and `WEIGHTS_n` come in pairs; a set without its partner is an error.
//! - Negative weights are clamped to 0. A slot of weight 0 gets joint 0, whatever the file
//!   says (it moves nothing, and no index past the skin may reach the GPU).
//! - A joint index of non-zero weight must be below the joint count of every skin that
//!   deforms the mesh, else the load fails naming the accessor.
//! - Weights are divided by their sum; a vertex whose weights are all 0 gets weight 1 on
//!   joint 0 (it follows the skin's first joint).
//! - A mesh that no node skins keeps no weights (it is drawn unskinned), with a warning.

use super::accessor::{Accept, Accessors};
use crate::scene::{SceneError, SkinWeights, MAX_INFLUENCES};
use gltf::json::{self, accessor::Type, mesh::Semantic, validation::Checked};

/// Influence sets read (`JOINTS_0/1`, `WEIGHTS_0/1`): four influences each.
const SETS: u32 = (MAX_INFLUENCES / 4) as u32;

/// Reads the skin weights of `primitive` (`count` vertices) named `what`. `bound` is the
/// joint count (and label) of the smallest skin deforming its mesh, `None` when none does.
pub(crate) fn read(
    accessors: &Accessors,
    primitive: &json::mesh::Primitive,
    what: &str,
    count: usize,
    bound: Option<&(usize, String)>,
) -> Result<Option<SkinWeights>, SceneError> {
    let ctx = accessors.ctx;
    let attribute = |s: Semantic| {
        primitive
            .attributes
            .get(&Checked::Valid(s))
            .map(|i| i.value())
    };
    let mut sets = Vec::new();
    for set in 0..SETS {
        match (
            attribute(Semantic::Joints(set)),
            attribute(Semantic::Weights(set)),
        ) {
            (Some(j), Some(w)) => sets.push((set, j, w)),
            (None, None) => break,
            (Some(_), None) => {
                return Err(ctx.content(format!(
                    "{what}: JOINTS_{set} has no matching WEIGHTS_{set}"
                )))
            }
            (None, Some(_)) => {
                return Err(ctx.content(format!(
                    "{what}: WEIGHTS_{set} has no matching JOINTS_{set}"
                )))
            }
        }
    }
    if sets.is_empty() {
        return Ok(None);
    }
    if attribute(Semantic::Joints(SETS)).is_some() {
        tracing::warn!(
            "{}: {what}: more than {MAX_INFLUENCES} joint influences; JOINTS_{SETS} and \
             later are ignored",
            ctx.path.display()
        );
    }
    let Some((joint_count, skin)) = bound else {
        tracing::warn!(
            "{}: {what}: has JOINTS_0 but no node gives its mesh a skin; drawn unskinned",
            ctx.path.display()
        );
        return Ok(None);
    };
    let mut out = SkinWeights {
        joints: vec![[0; MAX_INFLUENCES]; count],
        weights: vec![[0.0; MAX_INFLUENCES]; count],
    };
    for &(set, j, w) in &sets {
        let jrole = format!("JOINTS_{set} of {what}");
        let wrole = format!("WEIGHTS_{set} of {what}");
        let joints = accessors.joints(j, &jrole, count as u64)?;
        let (_, weights) =
            accessors.floats(w, &wrole, &[Type::Vec4], Accept::FloatOrUnorm, count as u64)?;
        for (index, role, n) in [(j, &jrole, joints.len()), (w, &wrole, weights.len() / 4)] {
            if n != count {
                return Err(ctx.content(format!(
                    "accessor {index} ({role}): count {n} differs from POSITION's {count}"
                )));
            }
        }
        let base = set as usize * 4;
        for (v, (js, ws)) in joints.iter().zip(weights.chunks_exact(4)).enumerate() {
            for k in 0..4 {
                let weight = ws[k].max(0.0);
                if weight == 0.0 {
                    continue;
                }
                if usize::from(js[k]) >= *joint_count {
                    return Err(ctx.content(format!(
                        "accessor {j} ({jrole}): vertex {v} uses joint {}, but {skin} has \
                         {joint_count} joints",
                        js[k]
                    )));
                }
                out.joints[v][base + k] = js[k];
                out.weights[v][base + k] = weight;
            }
        }
    }
    for weights in &mut out.weights {
        normalise(weights);
    }
    Ok(Some(out))
}

/// Divides the weights by their sum; all zero becomes weight 1 on slot 0 (whose joint is
/// then 0, as every zero-weight slot's is).
fn normalise(weights: &mut [f32; MAX_INFLUENCES]) {
    let sum: f32 = weights.iter().sum();
    if sum > 0.0 && sum.is_finite() {
        for w in weights.iter_mut() {
            *w /= sum;
        }
    } else {
        *weights = [0.0; MAX_INFLUENCES];
        weights[0] = 1.0;
    }
}

/// The weights after the primitive is un-indexed: vertex `k` becomes old vertex
/// `order[k]` (see `tangents::flat_normals`).
pub(crate) fn remap(weights: SkinWeights, order: &[u32]) -> SkinWeights {
    let pick = |i: &u32| *i as usize;
    SkinWeights {
        joints: order
            .iter()
            .filter_map(|i| weights.joints.get(pick(i)).copied())
            .collect(),
        weights: order
            .iter()
            .filter_map(|i| weights.weights.get(pick(i)).copied())
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_are_renormalised_and_all_zero_goes_to_joint_0() {
        let mut w = [0.2, 0.2, 0.0, 0.0, 0.1, 0.0, 0.0, 0.0];
        normalise(&mut w);
        assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-6);
        assert!((w[0] - 0.4).abs() < 1e-6 && (w[4] - 0.2).abs() < 1e-6);
        let mut z = [0.0; MAX_INFLUENCES];
        normalise(&mut z);
        assert_eq!(z, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    }
}
