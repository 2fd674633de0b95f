//! The `SUMI_materials_toon` extension: toon inputs on a material, head frames at the root.
//! The schema is documented in `docs/toon-materials.md`; unknown keys are errors.

use super::{label, material, Ctx};
use crate::scene::{Head, RampRef, SceneError, TextureRef, ToonMaterial, ToonModel};
use glam::Vec3;
use gltf::json;
use serde::Deserialize;
use serde_json::{Map, Value};

/// The extension's name, on materials and on the document.
pub(crate) const EXTENSION: &str = "SUMI_materials_toon";

/// A toon model as written in files (`"body"`, `"face"`, `"hair"`, `"eyebrow"`).
#[derive(Deserialize, Clone, Copy, Debug, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub(crate) enum ModelName {
    Body,
    Face,
    Hair,
    Eyebrow,
}

impl From<ModelName> for ToonModel {
    fn from(m: ModelName) -> ToonModel {
        match m {
            ModelName::Body => ToonModel::Body,
            ModelName::Face => ToonModel::Face,
            ModelName::Hair => ToonModel::Hair,
            ModelName::Eyebrow => ToonModel::Eyebrow,
        }
    }
}

/// Checks a ramp's row against its row count.
pub(crate) fn check_ramp(row: u32, rows: u32) -> Result<(), String> {
    if rows == 0 {
        return Err("ramp rows must be at least 1".into());
    }
    if row >= rows {
        return Err(format!("ramp row {row} is out of range (rows = {rows})"));
    }
    Ok(())
}

/// Checks a head's front/right pair and returns them as vectors.
pub(crate) fn check_head_vectors(front: [f32; 3], right: [f32; 3]) -> Result<(Vec3, Vec3), String> {
    let (f, r) = (Vec3::from_array(front), Vec3::from_array(right));
    if !f.is_finite() || !r.is_finite() || f.length() < 1e-6 || r.length() < 1e-6 {
        return Err("front and right must be finite, non-zero vectors".into());
    }
    if f.normalize().cross(r.normalize()).length() < 1e-3 {
        return Err("front and right are parallel".into());
    }
    Ok((f, r))
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
struct InfoJson {
    index: usize,
    tex_coord: Option<u32>,
    extensions: Option<Map<String, Value>>,
    #[allow(dead_code)]
    extras: Option<Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
struct RampJson {
    index: usize,
    row: Option<u32>,
    rows: Option<u32>,
    #[allow(dead_code)]
    extensions: Option<Value>,
    #[allow(dead_code)]
    extras: Option<Value>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
struct ToonJson {
    model: ModelName,
    ramp: Option<RampJson>,
    shadow_mask: Option<InfoJson>,
    shadow_mask_alpha: Option<f32>,
    ao_texture: Option<InfoJson>,
    ao_intensity: Option<f32>,
    face_shadow_map: Option<InfoJson>,
    face_shadow_smoothing: Option<f32>,
    head: Option<String>,
    highlight_mask: Option<InfoJson>,
    highlight_intensity: Option<f32>,
    shininess: Option<f32>,
    highlight_edges: Option<[f32; 2]>,
    rim_color: Option<[f32; 3]>,
    rim_exponent: Option<f32>,
    rim_threshold: Option<f32>,
    outline_color: Option<[f32; 3]>,
    outline_width: Option<f32>,
    outline: Option<bool>,
    lines_mask: Option<InfoJson>,
    hair_mask: Option<bool>,
    receives_hair_shadow: Option<bool>,
    receives_shadows: Option<bool>,
    #[allow(dead_code)]
    extensions: Option<Value>,
    #[allow(dead_code)]
    extras: Option<Value>,
}

/// Sets `slot` when `value` is given.
fn set<T>(slot: &mut T, value: Option<T>) {
    if let Some(v) = value {
        *slot = v;
    }
}

/// Reads a material's `SUMI_materials_toon` object; `what` names the material.
pub(crate) fn material(
    value: &Value,
    what: &str,
    texture_count: usize,
    ctx: &Ctx,
) -> Result<ToonMaterial, SceneError> {
    let err = |problem: String| ctx.content(format!("{what}: {EXTENSION}: {problem}"));
    let j = ToonJson::deserialize(value).map_err(|e| err(e.to_string()))?;
    let texture = |info: Option<InfoJson>, key: &str| -> Result<Option<TextureRef>, SceneError> {
        let Some(info) = info else {
            return Ok(None);
        };
        let slot = format!("{what} {EXTENSION}.{key}");
        let transform = material::raw_transform(info.extensions.as_ref(), &slot, ctx)?;
        material::texture_ref(
            info.index,
            info.tex_coord.unwrap_or(0),
            transform,
            &slot,
            texture_count,
            ctx,
        )
        .map(Some)
    };
    let mut t = ToonMaterial::new(j.model.into());
    if let Some(ramp) = j.ramp {
        if ramp.index >= texture_count {
            return Err(err(format!(
                "ramp: texture {} does not exist ({texture_count} textures)",
                ramp.index
            )));
        }
        let (row, rows) = (ramp.row.unwrap_or(0), ramp.rows.unwrap_or(1));
        check_ramp(row, rows).map_err(err)?;
        t.ramp = Some(RampRef {
            texture: ramp.index,
            row,
            rows,
        });
    }
    t.shadow_mask = texture(j.shadow_mask, "shadowMask")?;
    set(&mut t.shadow_mask_alpha, j.shadow_mask_alpha);
    t.ao = texture(j.ao_texture, "aoTexture")?;
    set(&mut t.ao_intensity, j.ao_intensity);
    t.face_sdf = texture(j.face_shadow_map, "faceShadowMap")?;
    set(&mut t.sdf_smoothing, j.face_shadow_smoothing);
    t.head = j.head;
    t.highlight_mask = texture(j.highlight_mask, "highlightMask")?;
    set(&mut t.highlight_intensity, j.highlight_intensity);
    set(&mut t.shininess, j.shininess);
    set(&mut t.highlight_edges, j.highlight_edges);
    set(&mut t.rim_color, j.rim_color.map(Vec3::from_array));
    set(&mut t.rim_exponent, j.rim_exponent);
    set(&mut t.rim_threshold, j.rim_threshold);
    set(&mut t.outline_color, j.outline_color.map(Vec3::from_array));
    set(&mut t.outline_width, j.outline_width);
    set(&mut t.outline, j.outline);
    t.lines_mask = texture(j.lines_mask, "linesMask")?;
    set(&mut t.hair_mask, j.hair_mask);
    set(&mut t.receives_hair_shadow, j.receives_hair_shadow);
    set(&mut t.receives_shadows, j.receives_shadows);
    t.check_numbers(true).map_err(err)?;
    Ok(t)
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct HeadJson {
    name: Option<String>,
    node: usize,
    front: Option<[f32; 3]>,
    right: Option<[f32; 3]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RootJson {
    #[serde(default)]
    heads: Vec<HeadJson>,
    #[allow(dead_code)]
    extensions: Option<Value>,
    #[allow(dead_code)]
    extras: Option<Value>,
}

/// The head frames of the document-level `SUMI_materials_toon` object.
pub(crate) fn heads(root: &json::Root, ctx: &Ctx) -> Result<Vec<Head>, SceneError> {
    let Some(value) = root
        .extensions
        .as_ref()
        .and_then(|e| e.others.get(EXTENSION))
    else {
        return Ok(Vec::new());
    };
    let err = |problem: String| ctx.content(format!("document {EXTENSION}: {problem}"));
    let parsed = RootJson::deserialize(value).map_err(|e| err(e.to_string()))?;
    let mut out: Vec<Head> = Vec::with_capacity(parsed.heads.len());
    // Names seen so far: a set, so that many heads cost linear time, not quadratic.
    let mut names = std::collections::HashSet::with_capacity(parsed.heads.len());
    for (i, h) in parsed.heads.into_iter().enumerate() {
        let node = root.nodes.get(h.node).ok_or_else(|| {
            err(format!(
                "heads[{i}]: node {} does not exist ({} nodes)",
                h.node,
                root.nodes.len()
            ))
        })?;
        let name = h
            .name
            .or_else(|| node.name.clone())
            .unwrap_or_else(|| label("node", h.node, None));
        if !names.insert(name.clone()) {
            return Err(err(format!("heads[{i}]: a second head named {name:?}")));
        }
        let (local_front, local_right) = check_head_vectors(
            h.front.unwrap_or([0.0, 0.0, 1.0]),
            h.right.unwrap_or([-1.0, 0.0, 0.0]),
        )
        .map_err(|p| err(format!("heads[{i}] ({name}): {p}")))?;
        out.push(Head {
            name,
            node: h.node,
            local_front,
            local_right,
        });
    }
    Ok(out)
}
