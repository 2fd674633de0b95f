//! VRM 1.0 expressions: `VRMC_vrm.expressions.preset` and `.custom`.

use super::json::Obj;
use super::{targets, Budget, MAX_EXPRESSIONS};
use crate::scene::{
    Expression, ExpressionPreset, MaterialColorBind, MaterialColorType, MorphTargetBind,
    SceneError, TextureTransformBind, VrmEnum,
};
use glam::{Vec2, Vec4};
use gltf::json::Root;

/// Reads the `expressions` object `e`.
pub(crate) fn read(e: &Obj, root: &Root) -> Result<Vec<Expression>, SceneError> {
    let mut budget = Budget::default();
    let mut out = Vec::new();
    for (name, x) in e.entries("preset", MAX_EXPRESSIONS)? {
        let Some(preset) = ExpressionPreset::from_vrm_name(name) else {
            return Err(e.fail(
                "preset",
                format!(
                    "unknown preset {name:?} (expected one of: {})",
                    ExpressionPreset::expected()
                ),
            ));
        };
        out.push(expression(&x, name, Some(preset), root, &mut budget, e)?);
    }
    for (name, x) in e.entries("custom", MAX_EXPRESSIONS)? {
        if ExpressionPreset::from_vrm_name(name).is_some() {
            return Err(e.fail(
                "custom",
                format!("custom expression {name:?} has a preset's name"),
            ));
        }
        out.push(expression(&x, name, None, root, &mut budget, e)?);
    }
    Ok(out)
}

fn expression(
    x: &Obj,
    name: &str,
    preset: Option<ExpressionPreset>,
    root: &Root,
    budget: &mut Budget,
    e: &Obj,
) -> Result<Expression, SceneError> {
    let mut out = Expression::new(name, preset);
    for b in x.list("morphTargetBinds", super::MAX_BINDS)? {
        let node = b.index("node", root.nodes.len(), "node")?;
        let mesh = targets::mesh_of_node(&b, "node", root, node)?;
        out.morph_target_binds.push(MorphTargetBind {
            mesh,
            node: Some(node),
            index: targets::morph_index(&b, "index", root, mesh)?,
            weight: targets::morph_weight(&b, "weight", 1.0)?,
        });
    }
    for b in x.list("materialColorBinds", super::MAX_BINDS)? {
        let material = b.index("material", root.materials.len(), "material")?;
        let kind: MaterialColorType = b
            .name("type")?
            .ok_or_else(|| b.fail("type", "missing (required)"))?;
        let target = b
            .nums::<4>("targetValue")?
            .ok_or_else(|| b.fail("targetValue", "missing (required)"))?;
        out.material_color_binds.push(MaterialColorBind {
            material,
            kind,
            target: Vec4::from_array(target),
        });
    }
    for b in x.list("textureTransformBinds", super::MAX_BINDS)? {
        let material = b.index("material", root.materials.len(), "material")?;
        out.texture_transform_binds.push(TextureTransformBind {
            material,
            scale: Vec2::from_array(b.nums::<2>("scale")?.unwrap_or([1.0, 1.0])),
            offset: Vec2::from_array(b.nums::<2>("offset")?.unwrap_or([0.0, 0.0])),
        });
    }
    out.is_binary = x.flag("isBinary")?;
    out.override_blink = x.name("overrideBlink")?.unwrap_or_default();
    out.override_look_at = x.name("overrideLookAt")?.unwrap_or_default();
    out.override_mouth = x.name("overrideMouth")?.unwrap_or_default();
    budget
        .take(out.bind_count())
        .map_err(|p| e.too_large(if preset.is_some() { "preset" } else { "custom" }, p))?;
    Ok(out)
}
