//! Rust twin of `glsl/include/toon_shade.glsl`: one G-buffer pixel lit by every light.

use super::brdf::{body_shade, default_lit, face_shade, hair_light, half_lambert, rim_light};
use super::brdf::{FaceInputs, HairInputs};
use super::lights::{light_direction_attenuation, shadow_visibility, ShadowMapView};
use crate::gpu_types::{LightData, LightingParams, OPTION_RIM_LIT_SIDE};
use glam::{Vec2, Vec3};
use sumi_gbuffer::gpu_types::MaterialParams;
use sumi_gbuffer::upload::RampAtlas;
use sumi_gbuffer::{GBuffer, ShadingModel};

fn v3(a: &[f32; 4]) -> Vec3 {
    Vec3::new(a[0], a[1], a[2])
}

/// What a pixel is lit with: the lights, the settings, the ramp atlas and the shadow map.
#[derive(Debug, Clone, Copy)]
pub struct LightingInputs<'a> {
    /// The lights.
    pub lights: &'a [LightData],
    /// The settings (light count, main light, ambient, shadows).
    pub params: &'a LightingParams,
    /// The ramp atlas.
    pub ramp: &'a RampAtlas,
    /// The main light's shadow map, if shadows are on.
    pub shadow_map: Option<ShadowMapView<'a>>,
    /// Light by the main light alone (MToon's outline pass; GLSL `main_only`).
    pub main_only: bool,
}

/// The toon shading value of the pixel's model for one light.
pub fn toon_value(g: &GBuffer, m: &MaterialParams, l: Vec3, visibility: f32) -> f32 {
    if g.shading_model == ShadingModel::ToonFace as u8 {
        let face = FaceInputs {
            sdf: g.face_sdf,
            sdf_mirrored: g.face_sdf_mirrored,
            front: v3(&m.head_front),
            right: v3(&m.head_right),
            smoothing: m.toon[2],
            shadow_mask: g.shadow_mask,
            mask_alpha: m.toon[0],
        };
        return face_shade(&face, l, visibility);
    }
    body_shade(
        half_lambert(g.normal, l),
        g.ao,
        g.shadow_mask,
        m.toon[0],
        visibility,
    )
}

/// Twin of `shade_pixel`: the lit colour of a pixel at world position `p` seen along `v`
/// (unit, towards the camera).
pub fn shade_pixel(
    g: &GBuffer,
    m: &MaterialParams,
    p: Vec3,
    v: Vec3,
    inputs: &LightingInputs<'_>,
) -> Vec3 {
    let base = g.base_color;
    let model = g.shading_model;
    let emission = v3(&m.emissive_cutoff) * g.emission;
    if model == ShadingModel::Unlit as u8 {
        return base + emission;
    }
    if model == ShadingModel::MToon as u8 {
        return super::mtoon::shade_mtoon(g, m, p, inputs) + emission;
    }
    let params = inputs.params;
    let count = (params.counts[0] as usize).min(inputs.lights.len());
    let main_light = params.counts[1] as usize;
    let mut total = v3(&params.ambient) * base * g.ao;
    let receives = m.rim_params[1];
    let rows = inputs.ramp.rows;
    let row = ((m.toon[3] * rows as f32) as u32).min(rows.saturating_sub(1));
    let ramp_floor = inputs.ramp.sample(row, 0.0);
    let mut main_l = Vec3::ZERO;
    let term = |l: Vec3, radiance: Vec3, visibility: f32, main: bool| -> Vec3 {
        if model == ShadingModel::DefaultLit as u8 {
            return default_lit(base, g.metallic, g.roughness, g.normal, v, l)
                * radiance
                * visibility;
        }
        if model == ShadingModel::ToonHair as u8 {
            let hair = HairInputs {
                mask: g.highlight_mask,
                intensity: m.hair[0],
                shininess: m.hair[1],
                edges: Vec2::new(m.hair[2], m.hair[3]),
            };
            return hair_light(base, g.normal, l, v, &hair, visibility) * radiance;
        }
        let ramp = inputs.ramp.sample(row, toon_value(g, m, l, visibility));
        let band = if main {
            ramp
        } else {
            (ramp - ramp_floor).max(Vec3::ZERO)
        };
        base * band * radiance
    };
    // The main light first, then the others in order (the GLSL's order of summation).
    if let Some(light) = inputs.lights[..count].get(main_light) {
        let (l, att) = light_direction_attenuation(light, p);
        main_l = l;
        let shadow = shadow_visibility(inputs.shadow_map.as_ref(), params, p, g.normal);
        let visibility = 1.0 + (shadow - 1.0) * receives;
        total += term(l, v3(&light.color) * att, visibility, true);
    }
    for (i, light) in inputs.lights[..count].iter().enumerate() {
        if inputs.main_only || i == main_light {
            continue;
        }
        let (l, att) = light_direction_attenuation(light, p);
        if att <= 0.0 {
            continue;
        }
        total += term(l, v3(&light.color) * att, 1.0, false);
    }
    if model >= ShadingModel::ToonBody as u8 {
        let mut rim = rim_light(g.normal, v, v3(&m.rim), m.rim[3], m.rim_params[0]);
        if params.counts[2] & OPTION_RIM_LIT_SIDE != 0 && g.normal.dot(main_l) <= 0.0 {
            rim = Vec3::ZERO;
        }
        total += rim;
    }
    total + emission
}
