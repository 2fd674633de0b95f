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

/// One light as it reaches a pixel: the direction towards it, its attenuation there, the
/// received-shadow visibility (1 but for the main light) and whether it is the main light.
#[derive(Debug, Clone, Copy)]
pub struct ArrivingLight {
    /// Unit direction towards the light.
    pub l: Vec3,
    /// Attenuation at the pixel (1 for a directional light).
    pub attenuation: f32,
    /// Received-shadow visibility: the shadow map's, weighted by the material's `receives`,
    /// for the main light; 1 for the others.
    pub visibility: f32,
    /// The light's colour times intensity (`LightData::color`).
    pub color: Vec3,
    /// The main light.
    pub main: bool,
}

/// The lights reaching `p` (normal `n`) in the GLSL's order of summation: the main light
/// first (always, with its shadow), then every other light whose attenuation is above 0,
/// unless `inputs.main_only`. `receives` weights the main light's received shadow.
pub fn arriving_lights<'i>(
    inputs: &'i LightingInputs<'_>,
    p: Vec3,
    n: Vec3,
    receives: f32,
) -> impl Iterator<Item = ArrivingLight> + 'i {
    let params = inputs.params;
    let count = (params.counts[0] as usize).min(inputs.lights.len());
    let main_light = params.counts[1] as usize;
    let main = inputs.lights[..count].get(main_light).map(|light| {
        let (l, attenuation) = light_direction_attenuation(light, p);
        let shadow = shadow_visibility(inputs.shadow_map.as_ref(), params, p, n);
        ArrivingLight {
            l,
            attenuation,
            visibility: 1.0 + (shadow - 1.0) * receives,
            color: v3(&light.color),
            main: true,
        }
    });
    let others = inputs.lights[..count]
        .iter()
        .enumerate()
        .filter(move |&(i, _)| !inputs.main_only && i != main_light)
        .map(move |(_, light)| (light_direction_attenuation(light, p), light))
        .filter(|&((_, attenuation), _)| attenuation > 0.0)
        .map(|((l, attenuation), light)| ArrivingLight {
            l,
            attenuation,
            visibility: 1.0,
            color: v3(&light.color),
            main: false,
        });
    main.into_iter().chain(others)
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
    for light in arriving_lights(inputs, p, g.normal, receives) {
        if light.main {
            main_l = light.l;
        }
        total += term(
            light.l,
            light.color * light.attenuation,
            light.visibility,
            light.main,
        );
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
