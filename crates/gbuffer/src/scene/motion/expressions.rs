//! Expressions applied to a pose: weights by name, `isBinary`, the override rules of
//! `VRMC_vrm-1.0/expressions.md` (with three-vrm's `VRMExpressionManager` arithmetic), then
//! morph-target, material-colour and texture-transform binds.
//!
//! Every morph target, material colour and texture transform that any expression binds is
//! owned by the expressions: it is reset (morph weights to 0, colours and transforms to the
//! material's own value) and then each expression adds `weight × (bind − base)`. A morph
//! weight is the sum of its binds, not clamped (as in three-vrm).

use super::{MaterialColorValue, MotionError, Pose, TextureTransformValue};
use crate::scene::{
    Avatar, Expression, ExpressionOverride, ExpressionPreset, MaterialColorType, Scene,
};
use glam::{Vec2, Vec4};

/// What [`apply_expressions`] did: the applied weights and the override multipliers.
#[derive(Debug, Clone, PartialEq)]
pub struct AppliedExpressions {
    /// Every expression's applied weight (after `isBinary` and overrides), by VRM 1.0 key,
    /// in the avatar's order.
    pub weights: Vec<(String, f32)>,
    /// What the blink expressions were multiplied by (1 = not overridden).
    pub blink: f32,
    /// What the lookUp/Down/Left/Right expressions were multiplied by.
    pub look_at: f32,
    /// What the mouth expressions (aa ih ou ee oh) were multiplied by.
    pub mouth: f32,
}

/// Finds the avatar's expression for `key`: a VRM 1.0 key (preset or custom name), a 0.x
/// preset name (`joy`, `blink_l`...) or a 0.x group name. `None` when it has none.
pub fn find_expression(avatar: &Avatar, key: &str) -> Option<usize> {
    let found = avatar.expressions.iter().position(|e| e.key() == key);
    found
        .or_else(|| {
            let preset = ExpressionPreset::from_v0_name(key)?;
            avatar
                .expressions
                .iter()
                .position(|e| e.preset == Some(preset))
        })
        .or_else(|| avatar.expressions.iter().position(|e| e.name == key))
}

/// Sets the expression weights `values` (name, weight) on `pose`; expressions not named
/// are at weight 0. Weights are clamped to 0..1 (NaN counts as 0); a name given twice takes
/// the last value. An unknown name is an error listing the avatar's expressions.
pub fn apply_expressions(
    scene: &Scene,
    values: &[(String, f32)],
    pose: &mut Pose,
) -> Result<AppliedExpressions, MotionError> {
    let avatar = scene
        .avatar
        .as_ref()
        .ok_or_else(|| MotionError::NotAnAvatar {
            path: scene.source.clone(),
        })?;
    let mut weights = vec![0.0f32; avatar.expressions.len()];
    for (name, value) in values {
        let i = find_expression(avatar, name).ok_or_else(|| MotionError::UnknownExpression {
            name: name.clone(),
            available: avatar
                .expressions
                .iter()
                .map(|e| e.key().to_string())
                .collect(),
        })?;
        let value = if value.is_nan() { 0.0 } else { *value };
        weights[i] = value.clamp(0.0, 1.0);
    }
    for (w, e) in weights.iter_mut().zip(&avatar.expressions) {
        if e.is_binary {
            *w = if *w > 0.5 { 1.0 } else { 0.0 };
        }
    }
    let multiplier = |kind: fn(&Expression) -> ExpressionOverride| -> f32 {
        avatar
            .expressions
            .iter()
            .zip(&weights)
            .map(|(e, &w)| 1.0 - override_amount(kind(e), w))
            .product()
    };
    let blink = multiplier(|e| e.override_blink);
    let look_at = multiplier(|e| e.override_look_at);
    let mouth = multiplier(|e| e.override_mouth);
    for (w, e) in weights.iter_mut().zip(&avatar.expressions) {
        match e.preset.map(group) {
            Some(Group::Blink) => *w *= blink,
            Some(Group::LookAt) => *w *= look_at,
            Some(Group::Mouth) => *w *= mouth,
            _ => {}
        }
    }
    apply_binds(scene, avatar, &weights, pose);
    Ok(AppliedExpressions {
        weights: avatar
            .expressions
            .iter()
            .zip(&weights)
            .map(|(e, &w)| (e.key().to_string(), w))
            .collect(),
        blink,
        look_at,
        mouth,
    })
}

/// How much an expression at (binary-snapped) weight `w` overrides: `block` fully while it
/// is on at all, `blend` by its weight.
fn override_amount(kind: ExpressionOverride, w: f32) -> f32 {
    match kind {
        ExpressionOverride::None => 0.0,
        ExpressionOverride::Block => {
            if w > 0.0 {
                1.0
            } else {
                0.0
            }
        }
        ExpressionOverride::Blend => w,
    }
}

/// The procedural group a preset belongs to (what overrides act on).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Group {
    Blink,
    LookAt,
    Mouth,
    Other,
}

fn group(preset: ExpressionPreset) -> Group {
    use ExpressionPreset::*;
    match preset {
        Blink | BlinkLeft | BlinkRight => Group::Blink,
        LookUp | LookDown | LookLeft | LookRight => Group::LookAt,
        Aa | Ih | Ou | Ee | Oh => Group::Mouth,
        _ => Group::Other,
    }
}

/// Resets everything the expressions bind, then adds every expression's binds at `weights`.
fn apply_binds(scene: &Scene, avatar: &Avatar, weights: &[f32], pose: &mut Pose) {
    let nodes_of = |bind: &crate::scene::MorphTargetBind| -> Vec<usize> {
        match bind.node {
            Some(node) => vec![node],
            None => (0..scene.nodes.len())
                .filter(|&n| scene.nodes[n].mesh == Some(bind.mesh))
                .collect(),
        }
    };
    let mut colors: Vec<MaterialColorValue> = Vec::new();
    let mut transforms: Vec<TextureTransformValue> = Vec::new();
    for e in &avatar.expressions {
        for bind in &e.morph_target_binds {
            for node in nodes_of(bind) {
                if let Some(w) = morph_slot(pose, node, bind.index) {
                    *w = 0.0;
                }
            }
        }
        for bind in &e.material_color_binds {
            if !colors
                .iter()
                .any(|c| c.material == bind.material && c.kind == bind.kind)
            {
                colors.push(MaterialColorValue {
                    material: bind.material,
                    kind: bind.kind,
                    value: base_color(scene, bind.material, bind.kind),
                });
            }
        }
        for bind in &e.texture_transform_binds {
            if !transforms.iter().any(|t| t.material == bind.material) {
                let (offset, scale) = base_transform(scene, bind.material);
                transforms.push(TextureTransformValue {
                    material: bind.material,
                    scale,
                    offset,
                });
            }
        }
    }
    for (e, &w) in avatar.expressions.iter().zip(weights) {
        if w == 0.0 {
            continue;
        }
        for bind in &e.morph_target_binds {
            for node in nodes_of(bind) {
                if let Some(slot) = morph_slot(pose, node, bind.index) {
                    *slot += w * bind.weight;
                }
            }
        }
        for bind in &e.material_color_binds {
            let base = base_color(scene, bind.material, bind.kind);
            let target = match bind.kind {
                MaterialColorType::Color => bind.target,
                _ => bind.target.truncate().extend(base.w),
            };
            if let Some(c) = colors
                .iter_mut()
                .find(|c| c.material == bind.material && c.kind == bind.kind)
            {
                c.value += (target - base) * w;
            }
        }
        for bind in &e.texture_transform_binds {
            let (offset, scale) = base_transform(scene, bind.material);
            if let Some(t) = transforms.iter_mut().find(|t| t.material == bind.material) {
                t.offset += (bind.offset - offset) * w;
                t.scale += (bind.scale - scale) * w;
            }
        }
    }
    pose.material_colors.retain(|v| {
        !colors
            .iter()
            .any(|c| c.material == v.material && c.kind == v.kind)
    });
    pose.material_colors.extend(colors);
    pose.texture_transforms
        .retain(|v| !transforms.iter().any(|t| t.material == v.material));
    pose.texture_transforms.extend(transforms);
}

/// The pose's weight of morph target `index` on `node`, when the node has that many.
fn morph_slot(pose: &mut Pose, node: usize, index: usize) -> Option<&mut f32> {
    pose.weights.get_mut(node)?.get_mut(index)
}

/// The material's own value of colour `kind` (linear RGBA; RGB colours get alpha 1). A
/// material without MToon has black MToon colours.
pub fn base_color(scene: &Scene, material: usize, kind: MaterialColorType) -> Vec4 {
    let Some(m) = scene.materials.get(material) else {
        return Vec4::ZERO;
    };
    let mtoon = m.mtoon.as_ref();
    let rgb = |v: Option<glam::Vec3>| v.unwrap_or(glam::Vec3::ZERO).extend(1.0);
    match kind {
        MaterialColorType::Color => m.base_color_factor,
        MaterialColorType::EmissionColor => m.emissive_factor.extend(1.0),
        MaterialColorType::ShadeColor => rgb(mtoon.map(|t| t.shade_color)),
        MaterialColorType::MatcapColor => rgb(mtoon.map(|t| t.matcap_factor)),
        MaterialColorType::RimColor => rgb(mtoon.map(|t| t.rim_color)),
        MaterialColorType::OutlineColor => rgb(mtoon.map(|t| t.outline_color)),
    }
}

/// The material's own UV offset and scale: its base-colour texture's transform (the
/// identity when it has none).
fn base_transform(scene: &Scene, material: usize) -> (Vec2, Vec2) {
    scene
        .materials
        .get(material)
        .and_then(|m| m.base_color_texture.as_ref())
        .map_or((Vec2::ZERO, Vec2::ONE), |t| {
            (t.transform.offset, t.transform.scale)
        })
}
