//! Morph targets: per-primitive displacements (FLOAT VEC3, sparse included), and the glTF
//! meshes that share a target count, default weights and target names.

use super::accessor::{Accept, Accessors};
use super::{label, Ctx};
use crate::scene::{Mesh, MorphTarget, Primitive, SceneError};
use gltf::json::{self, accessor::Type};

/// Reads the morph targets of `primitive` (`count` vertices) named `what`. `used` counts the
/// displacement values of all primitives so far, against `Limits::max_morph_values`.
pub(crate) fn read(
    accessors: &Accessors,
    primitive: &json::mesh::Primitive,
    what: &str,
    count: usize,
    used: &mut u64,
) -> Result<Vec<MorphTarget>, SceneError> {
    let ctx = accessors.ctx;
    let Some(targets) = &primitive.targets else {
        return Ok(Vec::new());
    };
    let mut out = Vec::with_capacity(targets.len().min(1024));
    for (t, target) in targets.iter().enumerate() {
        let mut attribute = |index: Option<json::Index<json::Accessor>>, name: &str| {
            let Some(index) = index.map(|i| i.value()) else {
                return Ok(Vec::new());
            };
            let role = format!("target {t} {name} of {what}");
            let values = (count as u64).saturating_mul(3);
            let cap = ctx.limits.max_morph_values;
            if used.saturating_add(values) > cap {
                return Err(ctx.too_large(format!(
                    "accessor {index} ({role}): {} morph displacement values in all, the \
                     limit (max_morph_values) is {cap}",
                    used.saturating_add(values)
                )));
            }
            *used += values;
            let (_, d) =
                accessors.floats(index, &role, &[Type::Vec3], Accept::Float, count as u64)?;
            if d.len() / 3 != count {
                return Err(ctx.content(format!(
                    "accessor {index} ({role}): count {} differs from POSITION's {count}",
                    d.len() / 3
                )));
            }
            // A displacement of zeros moves nothing: kept as "no displacement".
            if d.iter().all(|&v| v == 0.0) {
                return Ok(Vec::new());
            }
            Ok(d.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect())
        };
        out.push(MorphTarget {
            positions: attribute(target.positions, "POSITION")?,
            normals: attribute(target.normals, "NORMAL")?,
            tangents: attribute(target.tangents, "TANGENT")?,
        });
    }
    Ok(out)
}

/// The targets after the primitive is un-indexed for flat normals: vertex `k` becomes old
/// vertex `order[k]`. Normal displacements are dropped (flat normals are recomputed from
/// faces, not displaced).
pub(crate) fn remap(targets: Vec<MorphTarget>, order: &[u32]) -> Vec<MorphTarget> {
    let pick = |d: &[[f32; 3]]| -> Vec<[f32; 3]> {
        if d.is_empty() {
            return Vec::new();
        }
        order
            .iter()
            .filter_map(|&i| d.get(i as usize).copied())
            .collect()
    };
    targets
        .into_iter()
        .map(|t| MorphTarget {
            positions: pick(&t.positions),
            normals: Vec::new(),
            tangents: pick(&t.tangents),
        })
        .collect()
}

/// The glTF meshes: every primitive of a mesh must have the same target count, and
/// `mesh.weights`, when present, one weight per target. `names` are the target names read
/// by [`target_names`].
pub(crate) fn meshes(
    root: &json::Root,
    by_mesh: &[Vec<usize>],
    primitives: &[Primitive],
    mut names: Vec<Vec<String>>,
    ctx: &Ctx,
) -> Result<Vec<Mesh>, SceneError> {
    let mut out = Vec::with_capacity(root.meshes.len());
    for (m, (mesh, prims)) in root.meshes.iter().zip(by_mesh).enumerate() {
        let what = label("mesh", m, mesh.name.as_deref());
        let counts: Vec<usize> = prims
            .iter()
            .map(|&p| primitives.get(p).map_or(0, |p| p.targets.len()))
            .collect();
        let targets = counts.first().copied().unwrap_or(0);
        if let Some(p) = counts.iter().position(|&c| c != targets) {
            return Err(ctx.content(format!(
                "{what}: primitive {p} has {} morph targets, primitive 0 has {targets}: every \
                 primitive of a mesh must have the same target count",
                counts[p]
            )));
        }
        let weights = match &mesh.weights {
            Some(w) if w.len() != targets => {
                return Err(ctx.content(format!(
                    "{what}: weights has {} entries, but the mesh has {targets} morph targets",
                    w.len()
                )))
            }
            Some(w) if w.iter().any(|v| !v.is_finite()) => {
                return Err(ctx.content(format!("{what}: weights holds a non-finite value")))
            }
            Some(w) => w.clone(),
            None => vec![0.0; targets],
        };
        let mut target_names = names.get_mut(m).map(std::mem::take).unwrap_or_default();
        if !target_names.is_empty() && target_names.len() != targets {
            tracing::warn!(
                "{}: {what}: {} target names for {targets} morph targets; names ignored",
                ctx.path.display(),
                target_names.len()
            );
            target_names.clear();
        }
        out.push(Mesh {
            name: mesh.name.clone().unwrap_or_else(|| format!("mesh {m}")),
            primitives: prims.clone(),
            weights,
            target_names,
        });
    }
    Ok(out)
}

/// The morph weights of node `node` placing `mesh`: `node.weights` (checked to have one
/// weight per target) else the mesh's default weights.
pub(crate) fn node_weights(
    root: &json::Root,
    node: usize,
    mesh: &Mesh,
    ctx: &Ctx,
) -> Result<Vec<f32>, SceneError> {
    let Some(n) = root.nodes.get(node) else {
        return Ok(mesh.weights.clone());
    };
    match &n.weights {
        Some(w) if w.len() != mesh.weights.len() => Err(ctx.content(format!(
            "{}: weights has {} entries, but its mesh {:?} has {} morph targets",
            label("node", node, n.name.as_deref()),
            w.len(),
            mesh.name,
            mesh.weights.len()
        ))),
        Some(w) if w.iter().any(|v| !v.is_finite()) => Err(ctx.content(format!(
            "{}: weights holds a non-finite value",
            label("node", node, n.name.as_deref())
        ))),
        Some(w) => Ok(w.clone()),
        None => Ok(mesh.weights.clone()),
    }
}

/// Target names per mesh from the JSON: `meshes[m].extras.targetNames`, else (as VRM 0.x
/// exporters write them) `meshes[m].primitives[0].extras.targetNames`. Names that are not
/// an array of strings are ignored; a document that does not parse gives none.
pub(crate) fn target_names(json_bytes: &[u8]) -> Vec<Vec<String>> {
    #[derive(serde::Deserialize)]
    struct Doc {
        #[serde(default)]
        meshes: Vec<MeshExtras>,
    }
    #[derive(serde::Deserialize)]
    struct MeshExtras {
        #[serde(default)]
        extras: serde_json::Value,
        #[serde(default)]
        primitives: Vec<PrimitiveExtras>,
    }
    #[derive(serde::Deserialize)]
    struct PrimitiveExtras {
        #[serde(default)]
        extras: serde_json::Value,
    }
    let names = |extras: &serde_json::Value| -> Option<Vec<String>> {
        extras
            .get("targetNames")?
            .as_array()?
            .iter()
            .map(|n| n.as_str().map(str::to_owned))
            .collect()
    };
    let bytes = json_bytes
        .strip_prefix(b"\xEF\xBB\xBF")
        .unwrap_or(json_bytes);
    let Ok(doc) = serde_json::from_slice::<Doc>(bytes) else {
        return Vec::new();
    };
    doc.meshes
        .iter()
        .map(|m| {
            names(&m.extras)
                .or_else(|| m.primitives.first().and_then(|p| names(&p.extras)))
                .unwrap_or_default()
        })
        .collect()
}
