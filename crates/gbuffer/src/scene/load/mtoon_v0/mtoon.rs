//! One VRM 0.x `VRM/MToon` entry → [`MToonMaterial`] plus the glTF material's base colour,
//! normal map, emission, alpha and culling (the glTF material of a 0.x MToon is only a
//! fallback). Follows UniVRM's `MigrationMToonMaterial`; missing properties take the MToon
//! 0.x shader's defaults.

use super::super::Ctx;
use super::convert::{self, srgb_rgb, srgb_rgba};
use super::props::Entry;
use super::queue::{Group, QueueMap};
use crate::scene::{
    AlphaMode, MToonMaterial, MToonSource, Material, OutlineWidthMode, SceneError, TextureRef,
    TextureTransform,
};
use glam::{Vec2, Vec3};

/// 0.x `_BlendMode`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum RenderMode {
    /// 0: OPAQUE.
    Opaque,
    /// 1: MASK at `_Cutoff`.
    Cutout,
    /// 2: BLEND.
    Transparent,
    /// 3: BLEND with `transparentWithZWrite`.
    TransparentWithZWrite,
}

impl RenderMode {
    /// The entry's `_BlendMode` (0..3, default 0).
    pub fn of(entry: &Entry, ctx: &Ctx) -> Result<RenderMode, SceneError> {
        Ok(match entry.choice("_BlendMode", 0, 4, ctx)? {
            0 => RenderMode::Opaque,
            1 => RenderMode::Cutout,
            2 => RenderMode::Transparent,
            _ => RenderMode::TransparentWithZWrite,
        })
    }

    /// The render-queue group, for blended modes.
    pub fn group(self) -> Option<Group> {
        match self {
            RenderMode::Transparent => Some(Group::Transparent),
            RenderMode::TransparentWithZWrite => Some(Group::TransparentZWrite),
            _ => None,
        }
    }

    /// The queue a material of this mode is drawn in when `renderQueue` is absent (MToon
    /// 0.x's defaults).
    pub fn default_queue(self) -> i64 {
        match self {
            RenderMode::Opaque => 2000,
            RenderMode::Cutout => 2450,
            RenderMode::Transparent => 3000,
            RenderMode::TransparentWithZWrite => 2501,
        }
    }
}

/// MToon 0.x shader defaults for the colours read here.
const WHITE: [f32; 4] = [1.0, 1.0, 1.0, 1.0];
const SHADE: [f32; 4] = [0.97, 0.81, 0.86, 1.0];
const BLACK: [f32; 4] = [0.0, 0.0, 0.0, 1.0];

/// Migrates `entry` (shader `VRM/MToon`) onto `m`.
pub(super) fn migrate(
    entry: &Entry,
    mode: RenderMode,
    queues: &QueueMap,
    m: &mut Material,
    ctx: &Ctx,
) -> Result<(), SceneError> {
    // `_MainTex`'s scale/offset applies to every UV-mapped texture, when there is a main
    // texture (UniVRM); the matcap is sampled at view-space normals and keeps none.
    let main = entry.texture("_MainTex");
    let st = match main {
        Some(_) => entry
            .vec4("_MainTex", ctx)?
            .map(convert::main_tex_transform),
        None => None,
    };
    let tex = |key: &str| entry.texture(key).map(|t| texture(t, st));

    // Rendering.
    m.alpha_mode = match mode {
        RenderMode::Opaque => AlphaMode::Opaque,
        RenderMode::Cutout => AlphaMode::Mask,
        _ => AlphaMode::Blend,
    };
    m.alpha_cutoff = match mode {
        RenderMode::Cutout => entry.float("_Cutoff", 0.5),
        _ => 0.5,
    };
    // `_CullMode` 0 Off, 1 Front (not expressible in glTF: UniVRM draws both), 2 Back.
    m.double_sided = entry.choice("_CullMode", 2, 3, ctx)? != 2;
    m.unlit = false;

    // Colours and textures of the glTF material.
    m.base_color_factor = srgb_rgba(entry.color("_Color", WHITE, ctx)?);
    m.base_color_texture = main.map(|t| texture(t, st));
    m.normal_texture = tex("_BumpMap");
    m.normal_scale = entry.float("_BumpScale", 1.0);
    m.emissive_factor = Vec3::from_slice(&entry.color("_EmissionColor", BLACK, ctx)?[..3]);
    m.emissive_texture = tex("_EmissionMap");

    let toony0 = entry.float("_ShadeToony", 0.9);
    let shift0 = entry.float("_ShadeShift", 0.0);
    let width_mode = match entry.float("_OutlineWidthMode", 0.0) {
        1.0 => OutlineWidthMode::WorldCoordinates,
        2.0 => OutlineWidthMode::ScreenCoordinates,
        x => {
            if x != 0.0 {
                tracing::warn!(
                    "{}: {}.floatProperties._OutlineWidthMode {x} is not 0, 1 or 2; no outline \
                     (as UniVRM)",
                    ctx.path.display(),
                    entry.label
                );
            }
            OutlineWidthMode::None
        }
    };
    let outline_lighting_mix = match entry.choice("_OutlineColorMode", 0, 2, ctx)? {
        0 => 0.0,
        _ => entry.float("_OutlineLightingMix", 1.0),
    };
    let sphere = entry.texture("_SphereAdd");
    let render_queue_offset = match mode.group() {
        Some(group) => queues.offset(group, entry.render_queue.unwrap_or(mode.default_queue())),
        None => 0,
    };
    m.mtoon = Some(MToonMaterial {
        source: MToonSource::Vrm0Migrated,
        transparent_with_z_write: mode == RenderMode::TransparentWithZWrite,
        render_queue_offset,
        shade_color: srgb_rgb(entry.color("_ShadeColor", SHADE, ctx)?),
        // UniVRM's destructive migration: no shade texture → the lit texture.
        shade_multiply_texture: tex("_ShadeTexture").or(m.base_color_texture),
        shading_shift: convert::shading_shift(toony0, shift0),
        shading_shift_texture: None,
        shading_shift_texture_scale: 1.0,
        shading_toony: convert::shading_toony(toony0, shift0),
        gi_equalization: convert::gi_equalization(entry.float("_IndirectLightIntensity", 0.1)),
        matcap_factor: if sphere.is_some() {
            Vec3::ONE
        } else {
            Vec3::ZERO
        },
        matcap_texture: sphere.map(|t| texture(t, None)),
        rim_color: srgb_rgb(entry.color("_RimColor", BLACK, ctx)?),
        rim_fresnel_power: entry.float("_RimFresnelPower", 1.0),
        rim_lift: entry.float("_RimLift", 0.0),
        rim_multiply_texture: tex("_RimTexture"),
        // UniVRM sets 1 whatever `_RimLightingMix` says (1.0 also mixes the matcap).
        rim_lighting_mix: 1.0,
        outline_width_mode: width_mode,
        outline_width: convert::outline_width(width_mode, entry.float("_OutlineWidth", 0.5)),
        outline_width_texture: tex("_OutlineWidthTexture"),
        outline_color: srgb_rgb(entry.color("_OutlineColor", BLACK, ctx)?),
        outline_lighting_mix,
        uv_animation_mask_texture: tex("_UvAnimMaskTexture"),
        uv_scroll_speed: Vec2::new(
            entry.float("_UvAnimScrollX", 0.0),
            -entry.float("_UvAnimScrollY", 0.0),
        ),
        uv_rotation_speed: convert::uv_rotation_speed(entry.float("_UvAnimRotation", 0.0)),
    });
    Ok(())
}

/// A texture reference on UV set 0 with the `_MainTex` transform, if any.
fn texture(index: usize, transform: Option<TextureTransform>) -> TextureRef {
    TextureRef {
        texture: index,
        tex_coord: 0,
        transform: transform.unwrap_or_default(),
    }
}
