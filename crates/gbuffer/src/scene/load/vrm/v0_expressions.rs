//! VRM 0.x blend-shape groups (`VRM.blendShapeMaster.blendShapeGroups`) as VRM 1.0
//! expressions: presets mapped to 1.0 names, weights 0..100 scaled to 0..1, material values
//! by material name and Unity property name mapped to colour or texture-transform binds.

use super::json::Obj;
use super::{targets, Budget, MAX_EXPRESSIONS};
use crate::scene::{
    Expression, ExpressionPreset, MaterialColorBind, MaterialColorType, MorphTargetBind,
    SceneError, TextureTransformBind,
};
use glam::{Vec2, Vec4};
use gltf::json::Root;
use std::collections::HashMap;

/// The colour bind of a 0.x MToon property name.
fn color_type(property: &str) -> Option<MaterialColorType> {
    Some(match property {
        "_Color" => MaterialColorType::Color,
        "_ShadeColor" => MaterialColorType::ShadeColor,
        "_EmissionColor" => MaterialColorType::EmissionColor,
        "_RimColor" => MaterialColorType::RimColor,
        "_OutlineColor" => MaterialColorType::OutlineColor,
        _ => return None,
    })
}

/// Reads the `blendShapeMaster` object `b`.
pub(crate) fn read(b: &Obj, root: &Root) -> Result<Vec<Expression>, SceneError> {
    let mut budget = Budget::default();
    let mut out: Vec<Expression> = Vec::new();
    // The first material of each name, looked up once per bind: linear, not quadratic.
    let mut material_by_name: HashMap<&str, usize> = HashMap::with_capacity(root.materials.len());
    for (i, m) in root.materials.iter().enumerate() {
        if let Some(name) = m.name.as_deref() {
            material_by_name.entry(name).or_insert(i);
        }
    }
    for g in b.list("blendShapeGroups", MAX_EXPRESSIONS)? {
        let name: String = g.opt("name")?.unwrap_or_default();
        let preset = match g.opt::<String>("presetName")? {
            None => None,
            Some(p) if p.eq_ignore_ascii_case("unknown") || p.is_empty() => None,
            Some(p) => Some(
                ExpressionPreset::from_v0_name(&p)
                    .ok_or_else(|| g.fail("presetName", format!("unknown preset {p:?}")))?,
            ),
        };
        if preset.is_none() && name.is_empty() {
            return Err(g.fail("name", "a group without a preset needs a name"));
        }
        let mut x = Expression::new(name, preset);
        // 0.x identifies a group by its preset, or by its upper-cased name when it has none.
        if let Some(dup) = out.iter().find(|o| match (o.preset, x.preset) {
            (Some(a), Some(b)) => a == b,
            (None, None) => o.name.eq_ignore_ascii_case(&x.name),
            _ => false,
        }) {
            return Err(g.fail_here(format!("a second group for {:?}", dup.key())));
        }
        for bind in g.list("binds", super::MAX_BINDS)? {
            let mesh = bind.index("mesh", root.meshes.len(), "mesh")?;
            x.morph_target_binds.push(MorphTargetBind {
                mesh,
                node: None,
                index: targets::morph_index(&bind, "index", root, mesh)?,
                weight: targets::morph_weight(&bind, "weight", 0.01)?,
            });
        }
        for v in g.list("materialValues", super::MAX_BINDS)? {
            let material_name: String = v.req("materialName")?;
            let material = material_by_name
                .get(material_name.as_str())
                .copied()
                .ok_or_else(|| {
                    v.fail(
                        "materialName",
                        format!("no material is named {material_name:?}"),
                    )
                })?;
            let property: String = v.req("propertyName")?;
            let target = v
                .nums::<4>("targetValue")?
                .ok_or_else(|| v.fail("targetValue", "missing (required)"))?;
            if property == "_MainTex_ST" {
                x.texture_transform_binds.push(TextureTransformBind {
                    material,
                    scale: Vec2::new(target[0], target[1]),
                    offset: Vec2::new(target[2], target[3]),
                });
            } else if let Some(kind) = color_type(&property) {
                x.material_color_binds.push(MaterialColorBind {
                    material,
                    kind,
                    target: Vec4::from_array(target),
                });
            } else {
                tracing::warn!(
                    "{}: property {property:?} has no VRM 1.0 equivalent; the bind is not read",
                    v.at("propertyName")
                );
            }
        }
        x.is_binary = g.flag("isBinary")?;
        budget
            .take(x.bind_count())
            .map_err(|p| b.too_large("blendShapeGroups", p))?;
        out.push(x);
    }
    Ok(out)
}
