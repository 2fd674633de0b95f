//! The output transform: scene-linear HDR to display sRGB for PNG and previews (EXR output
//! stays scene-linear). `display = srgb_encode(clamp(tonemap(max(hdr, 0) * 2^exposure)
//! [+ (1 - alpha) * background]))`, alpha clamped (1 over a background). The functions here are the Rust twin of `glsl/post/display.frag`.

use crate::gpu_types::{DisplayConstants, TONEMAP_ACES_FITTED, TONEMAP_AGX, TONEMAP_NONE};
use crate::outline::READ_MARGIN;
use crate::pipelines::{PostPipelines, DISPLAY_FORMAT};
use crate::settings::{OutputParams, Tonemap};
use crate::shaders::display_frag as b;
use glam::{Mat3, Vec3, Vec4};
use sumi_core::graph::{ClearValue, ImageHandle, LoadOp, PassKind, RenderGraph, TransientImage};
use sumi_gbuffer::camera::DrawArea;
use sumi_gbuffer::scene::Aabb;
use sumi_gbuffer::upload::GpuScene;

/// Name of the display pass.
pub const OUTPUT_PASS: &str = "output transform";

/// The display pass's push constants for `params`.
pub fn display_constants(params: &OutputParams) -> DisplayConstants {
    let mode = match params.tonemap {
        Tonemap::None => TONEMAP_NONE,
        Tonemap::AcesFitted => TONEMAP_ACES_FITTED,
        Tonemap::AgX => TONEMAP_AGX,
    };
    let bg = params.background.unwrap_or(Vec3::ZERO);
    DisplayConstants {
        mode: [mode, u32::from(params.background.is_some()), 0, 0],
        params: [params.exposure.exp2(), bg.x, bg.y, bg.z],
    }
}

/// Adds the display pass: `input` (scene-linear HDR) into a new [`DISPLAY_FORMAT`] image of
/// `width` x `height` (the input's size). `None` when `params.enabled` is false. `lit` is
/// where `input` can differ from 0 (such as [`lit_area`]): only there does the
/// shader run, the rest of the image is cleared to the transform of 0
/// ([`display_bytes`], the background colour or transparent black).
pub fn add_output_transform_pass<'a>(
    graph: &mut RenderGraph<'a>,
    pipelines: &'a PostPipelines,
    input: &ImageHandle,
    (width, height): (u32, u32),
    lit: DrawArea,
    params: &OutputParams,
) -> Option<ImageHandle> {
    if !params.enabled {
        return None;
    }
    let constants = display_constants(params);
    let load = match lit {
        DrawArea::Whole => LoadOp::DontCare,
        _ => {
            let zero = display_bytes(Vec4::ZERO, params).map(|b| f32::from(b) / 255.0);
            LoadOp::Clear(ClearValue::Color(zero))
        }
    };
    let mut out = graph.create_image(
        "display (sRGB)",
        TransientImage {
            format: DISPLAY_FORMAT,
            width,
            height,
        },
    );
    let mut pass = graph.add_pass(OUTPUT_PASS, PassKind::Raster);
    pass.bind_sampled_with(b::U_INPUT, input, pipelines.nearest.raw)
        .color(&mut out, load);
    let pipeline = &pipelines.display[constants.mode[0] as usize];
    pass.execute(move |ctx| {
        let Some((x, y, w, h)) = lit.clamped((width, height)) else {
            return Ok(());
        };
        ctx.set_scissor(x, y, w, h);
        ctx.bind_pipeline(pipeline)?;
        ctx.push_constants(pipeline, constants.as_bytes())?;
        ctx.draw(3);
        Ok(())
    });
    Some(out)
}

/// Where a frame's lit image of `scene` can differ from 0 (the lighting, the forward passes
/// and the post passes write nothing else): the screen rectangle of the scene's posed
/// bounds grown by the widest hull outline (in metres, and in image heights), by the reach
/// of the post lines and by two pixels for rounding.
pub fn lit_area(scene: &GpuScene) -> DrawArea {
    let (mut metres, mut heights) = (0.0f32, 0.0f32);
    for m in &scene.material_params {
        // The hull shader extrudes by metres in world mode (1), else by a fraction of the
        // image height, times a width texture of at most 1.
        let width = m.hull[1].abs();
        if m.hull[0] > 0.5 && m.hull[0] < 1.5 {
            metres = metres.max(width);
        } else {
            heights = heights.max(width);
        }
    }
    let b = &scene.bounds;
    if b.is_empty() {
        return DrawArea::Nowhere;
    }
    let grown = Aabb {
        min: b.min - Vec3::splat(metres),
        max: b.max + Vec3::splat(metres),
    };
    let margin = 2.0 + heights * scene.view.height as f32 + READ_MARGIN as f32;
    match scene.view.screen_rect(&grown, margin) {
        Some(rect) => DrawArea::Within(rect),
        None => DrawArea::Nowhere,
    }
}

const ACES_INPUT: [f32; 9] = [
    0.59719, 0.07600, 0.02840, 0.35458, 0.90834, 0.13383, 0.04823, 0.01566, 0.83777,
];
const ACES_OUTPUT: [f32; 9] = [
    1.60475, -0.10208, -0.00327, -0.53108, 1.10813, -0.07276, -0.07367, -0.00605, 1.07602,
];
const AGX_INSET: [f64; 9] = [
    0.842479062253094,
    0.0423282422610123,
    0.0423756549057051,
    0.0784335999999992,
    0.878468636469772,
    0.0784336,
    0.0792237451477643,
    0.0791661274605434,
    0.879142973793104,
];
const AGX_OUTSET: [f64; 9] = [
    1.19687900512017,
    -0.0528968517574562,
    -0.0529716355144438,
    -0.0980208811401368,
    1.15190312990417,
    -0.0980434501171241,
    -0.0990297440797205,
    -0.0989611768448433,
    1.15107367264116,
];
const AGX_MIN_EV: f32 = -12.47393;
const AGX_MAX_EV: f32 = 4.026069;

/// A column-major matrix of f64 literals, rounded to f32 as glslang rounds them.
fn mat3(m: &[f64; 9]) -> Mat3 {
    Mat3::from_cols_array(&m.map(|v| v as f32))
}

/// Stephen Hill's fit of the ACES RRT + sRGB ODT (linear sRGB in and out).
pub fn aces_fitted(c: Vec3) -> Vec3 {
    let v = Mat3::from_cols_array(&ACES_INPUT) * c;
    let a = v * (v + 0.0245786) - 0.000090537;
    let b = v * (0.983729 * v + 0.432951) + 0.238081;
    Mat3::from_cols_array(&ACES_OUTPUT) * (a / b)
}

/// AgX, base look, minimal form (inset, log2 over [-12.47393, 4.026069] EV, polynomial
/// sigmoid, outset, 2.2 power back to linear).
pub fn agx(c: Vec3) -> Vec3 {
    let v = mat3(&AGX_INSET) * c;
    let v = v.max(Vec3::splat(1e-10)).to_array().map(|x| {
        let e = x.log2().clamp(AGX_MIN_EV, AGX_MAX_EV);
        let x = (e - AGX_MIN_EV) / (AGX_MAX_EV - AGX_MIN_EV);
        let x2 = x * x;
        let x4 = x2 * x2;
        15.5 * x4 * x2 - 40.14 * x4 * x + 31.96 * x4 - 6.868 * x2 * x + 0.4298 * x2 + 0.1191 * x
            - 0.00232
    });
    let v = mat3(&AGX_OUTSET) * Vec3::from_array(v);
    v.max(Vec3::ZERO).powf(2.2)
}

/// The display curve `tonemap` of linear `c`.
pub fn tonemap(c: Vec3, tonemap: Tonemap) -> Vec3 {
    match tonemap {
        Tonemap::None => c,
        Tonemap::AcesFitted => aces_fitted(c),
        Tonemap::AgX => agx(c),
    }
}

/// The sRGB transfer function (IEC 61966-2-1) of a 0..1 linear value.
pub fn srgb_encode(c: f32) -> f32 {
    if c <= 0.0031308 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    }
}

/// The display value (sRGB-encoded, 0..1) of a scene-linear HDR pixel.
pub fn display_transform(hdr: Vec4, params: &OutputParams) -> Vec4 {
    let exposure = params.exposure.exp2();
    let mut linear = tonemap(hdr.truncate().max(Vec3::ZERO) * exposure, params.tonemap);
    let mut alpha = hdr.w.clamp(0.0, 1.0);
    if let Some(bg) = params.background {
        linear += (1.0 - alpha) * bg;
        alpha = 1.0;
    }
    let c = linear
        .clamp(Vec3::ZERO, Vec3::ONE)
        .to_array()
        .map(srgb_encode);
    Vec4::new(c[0], c[1], c[2], alpha)
}

/// The RGBA8 bytes the display pass writes for a scene-linear HDR pixel (UNORM rounding).
pub fn display_bytes(hdr: Vec4, params: &OutputParams) -> [u8; 4] {
    display_transform(hdr, params)
        .to_array()
        .map(|v| (v * 255.0).round() as u8)
}
