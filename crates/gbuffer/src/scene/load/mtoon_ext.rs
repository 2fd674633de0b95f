//! `VRMC_materials_mtoon` 1.0 on a material, read into [`MToonMaterial`], and
//! `VRMC_materials_hdr_emissiveMultiplier`. Every field is read on its own so an error names
//! the material, the extension and the field; numbers must be finite. See
//! `docs/mtoon-import.md`.

use super::{material, Ctx};
use crate::scene::{
    AlphaMode, MToonMaterial, MToonSource, OutlineWidthMode, SceneError, TextureRef,
};
use glam::{Vec2, Vec3};
use serde::Deserialize;
use serde_json::{Map, Value};

/// The MToon extension's name (on materials).
pub(crate) const EXTENSION: &str = "VRMC_materials_mtoon";

/// The archived HDR emissive multiplier extension's name (on materials).
pub(crate) const EMISSIVE_MULTIPLIER: &str = "VRMC_materials_hdr_emissiveMultiplier";

/// A texture info as written in the extension (`shadingShiftTexture` adds `scale`).
#[derive(Deserialize)]
#[serde(rename_all = "camelCase")]
struct InfoJson {
    index: usize,
    tex_coord: Option<u32>,
    scale: Option<f32>,
    extensions: Option<Map<String, Value>>,
}

/// `outlineWidthMode` as written in files.
#[derive(Deserialize)]
#[serde(rename_all = "camelCase")]
enum WidthModeJson {
    None,
    WorldCoordinates,
    ScreenCoordinates,
}

/// The fields of one extension object, each read with an error that names it.
struct Fields<'a> {
    obj: &'a Map<String, Value>,
    what: &'a str,
    texture_count: usize,
    ctx: &'a Ctx<'a>,
}

impl Fields<'_> {
    fn error(&self, key: &str, problem: impl std::fmt::Display) -> SceneError {
        self.ctx
            .content(format!("{} {EXTENSION}.{key}: {problem}", self.what))
    }

    fn get<'v, T: Deserialize<'v>>(&'v self, key: &str) -> Result<Option<T>, SceneError> {
        match self.obj.get(key) {
            None => Ok(None),
            Some(v) => T::deserialize(v).map(Some).map_err(|e| self.error(key, e)),
        }
    }

    fn number(&self, key: &str) -> Result<Option<f32>, SceneError> {
        let v: Option<f32> = self.get(key)?;
        if let Some(x) = v.filter(|x| !x.is_finite()) {
            return Err(self.error(key, format!("{x} is not a finite number")));
        }
        Ok(v)
    }

    fn color(&self, key: &str) -> Result<Option<Vec3>, SceneError> {
        let v: Option<[f32; 3]> = self.get(key)?;
        if v.is_some_and(|c| c.iter().any(|x| !x.is_finite())) {
            return Err(self.error(key, "components must be finite numbers"));
        }
        Ok(v.map(Vec3::from_array))
    }

    /// A texture info, checked; returns the reference and the info's `scale`.
    fn texture(&self, key: &str) -> Result<Option<(TextureRef, Option<f32>)>, SceneError> {
        let Some(info) = self.get::<InfoJson>(key)? else {
            return Ok(None);
        };
        if info.scale.is_some_and(|s| !s.is_finite()) {
            return Err(self.error(key, "scale is not a finite number"));
        }
        let slot = format!("{} {EXTENSION}.{key}", self.what);
        let transform = material::raw_transform(info.extensions.as_ref(), &slot, self.ctx)?;
        let r = material::texture_ref(
            info.index,
            info.tex_coord.unwrap_or(0),
            transform,
            &slot,
            self.texture_count,
            self.ctx,
        )?;
        Ok(Some((r, info.scale)))
    }

    fn texture_ref(&self, key: &str) -> Result<Option<TextureRef>, SceneError> {
        Ok(self.texture(key)?.map(|(r, _)| r))
    }
}

/// Sets `slot` when `value` is given.
fn set<T>(slot: &mut T, value: Option<T>) {
    if let Some(v) = value {
        *slot = v;
    }
}

/// The `renderQueueOffsetNumber` range the spec allows for an alpha mode.
pub(crate) fn queue_range(alpha_mode: AlphaMode, z_write: bool) -> (i32, i32) {
    match (alpha_mode, z_write) {
        (AlphaMode::Blend, true) => (0, 9),
        (AlphaMode::Blend, false) => (-9, 0),
        _ => (0, 0),
    }
}

/// Reads the material's `VRMC_materials_mtoon`, if any. `alpha_mode` is the glTF
/// material's (it bounds `renderQueueOffsetNumber`); `what` names the material.
pub(crate) fn material(
    extensions: Option<&Map<String, Value>>,
    alpha_mode: AlphaMode,
    what: &str,
    texture_count: usize,
    ctx: &Ctx,
) -> Result<Option<MToonMaterial>, SceneError> {
    let Some(value) = extensions.and_then(|e| e.get(EXTENSION)) else {
        return Ok(None);
    };
    let Some(obj) = value.as_object() else {
        return Err(ctx.content(format!("{what} {EXTENSION}: expected an object")));
    };
    let f = Fields {
        obj,
        what,
        texture_count,
        ctx,
    };
    let file = ctx.path.display();
    match f.get::<String>("specVersion")?.as_deref() {
        Some("1.0") => {}
        Some(v) => {
            tracing::warn!("{file}: {what} {EXTENSION}: specVersion {v:?}, reading it as 1.0")
        }
        None => tracing::warn!("{file}: {what} {EXTENSION}: no specVersion, reading it as 1.0"),
    }
    if obj.contains_key("giIntensityFactor") && !obj.contains_key("giEqualizationFactor") {
        tracing::warn!(
            "{file}: {what} {EXTENSION}: giIntensityFactor is a pre-release name that 1.0 \
             readers ignore; using the default giEqualizationFactor"
        );
    }
    let mut m = MToonMaterial {
        source: MToonSource::Vrm1,
        ..MToonMaterial::default()
    };
    set(
        &mut m.transparent_with_z_write,
        f.get("transparentWithZWrite")?,
    );
    let offset: i32 = f.get("renderQueueOffsetNumber")?.unwrap_or(0);
    let (lo, hi) = queue_range(alpha_mode, m.transparent_with_z_write);
    m.render_queue_offset = offset.clamp(lo, hi);
    if m.render_queue_offset != offset {
        tracing::warn!(
            "{file}: {what} {EXTENSION}: renderQueueOffsetNumber {offset} is outside \
             {lo}..={hi} for alphaMode {alpha_mode:?} (transparentWithZWrite {}); using {}",
            m.transparent_with_z_write,
            m.render_queue_offset
        );
    }
    set(&mut m.shade_color, f.color("shadeColorFactor")?);
    m.shade_multiply_texture = f.texture_ref("shadeMultiplyTexture")?;
    set(&mut m.shading_shift, f.number("shadingShiftFactor")?);
    if let Some((r, scale)) = f.texture("shadingShiftTexture")? {
        m.shading_shift_texture = Some(r);
        set(&mut m.shading_shift_texture_scale, scale);
    }
    set(&mut m.shading_toony, f.number("shadingToonyFactor")?);
    set(&mut m.gi_equalization, f.number("giEqualizationFactor")?);
    set(&mut m.matcap_factor, f.color("matcapFactor")?);
    m.matcap_texture = f.texture_ref("matcapTexture")?;
    set(&mut m.rim_color, f.color("parametricRimColorFactor")?);
    set(
        &mut m.rim_fresnel_power,
        f.number("parametricRimFresnelPowerFactor")?,
    );
    set(&mut m.rim_lift, f.number("parametricRimLiftFactor")?);
    m.rim_multiply_texture = f.texture_ref("rimMultiplyTexture")?;
    set(&mut m.rim_lighting_mix, f.number("rimLightingMixFactor")?);
    if let Some(mode) = f.get::<WidthModeJson>("outlineWidthMode")? {
        m.outline_width_mode = match mode {
            WidthModeJson::None => OutlineWidthMode::None,
            WidthModeJson::WorldCoordinates => OutlineWidthMode::WorldCoordinates,
            WidthModeJson::ScreenCoordinates => OutlineWidthMode::ScreenCoordinates,
        };
    }
    set(&mut m.outline_width, f.number("outlineWidthFactor")?);
    m.outline_width_texture = f.texture_ref("outlineWidthMultiplyTexture")?;
    set(&mut m.outline_color, f.color("outlineColorFactor")?);
    set(
        &mut m.outline_lighting_mix,
        f.number("outlineLightingMixFactor")?,
    );
    m.uv_animation_mask_texture = f.texture_ref("uvAnimationMaskTexture")?;
    m.uv_scroll_speed = Vec2::new(
        f.number("uvAnimationScrollXSpeedFactor")?.unwrap_or(0.0),
        f.number("uvAnimationScrollYSpeedFactor")?.unwrap_or(0.0),
    );
    set(
        &mut m.uv_rotation_speed,
        f.number("uvAnimationRotationSpeedFactor")?,
    );
    Ok(Some(m))
}

/// The material's `VRMC_materials_hdr_emissiveMultiplier.emissiveMultiplier` (1 when absent).
pub(crate) fn emissive_multiplier(
    extensions: Option<&Map<String, Value>>,
    what: &str,
    ctx: &Ctx,
) -> Result<f32, SceneError> {
    let Some(value) = extensions.and_then(|e| e.get(EMISSIVE_MULTIPLIER)) else {
        return Ok(1.0);
    };
    #[derive(Deserialize)]
    #[serde(rename_all = "camelCase")]
    struct Json {
        emissive_multiplier: f32,
    }
    let j = Json::deserialize(value)
        .map_err(|e| ctx.content(format!("{what} {EMISSIVE_MULTIPLIER}: {e}")))?;
    if !j.emissive_multiplier.is_finite() {
        return Err(ctx.content(format!(
            "{what} {EMISSIVE_MULTIPLIER}.emissiveMultiplier: {} is not a finite number",
            j.emissive_multiplier
        )));
    }
    Ok(j.emissive_multiplier)
}
