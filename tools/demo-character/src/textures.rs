//! The character's textures, painted procedurally texel by texel (texel centres, analytic
//! anti-aliasing over about one texel), and the two baked maps: the face shadow map (from
//! lit masks made here, through `sumi_bake::face_map`) and the ramp atlas (from
//! `ramps.toml`, through `sumi_bake::ramp`). Every image is PNG-encoded with fixed settings.

use crate::body::{body_theta, collar_edge};
use crate::hair::{ALPHA_REF, RING_DEGREES};
use crate::head::{
    face_half_width, face_surface, face_uv_to_xy, FACE_UV_HALF, MOUTH_Y, NOSE_HEIGHT, NOSE_TIP,
    NOSE_TOP,
};
use crate::math::{cos, exp, gauss, hash01, lerp, pow, sin, smoothstep};
use anyhow::{Context, Result};
use glam::DVec2;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};
use image::{ExtendedColorType, ImageEncoder};
use std::f64::consts::PI;
use sumi_bake::face_map::{bake_face_map, FaceMap, FaceMapOptions, Mask};
use sumi_bake::ramp::{bake_ramps, RampAtlas, RampSpec};

/// An sRGB-encoded colour, channels in `0..=1`.
pub type Rgb = [f64; 3];

/// `#rrggbb` as an sRGB colour.
///
/// # Panics
///
/// On a malformed string (the generator's own constants).
pub fn hex(s: &str) -> Rgb {
    let s = s.strip_prefix('#').expect("#rrggbb");
    let c = |i: usize| u8::from_str_radix(&s[i..i + 2], 16).expect("hex digits") as f64 / 255.0;
    [c(0), c(2), c(4)]
}

/// `lerp` per channel.
pub fn mix(a: Rgb, b: Rgb, t: f64) -> Rgb {
    [
        lerp(a[0], b[0], t),
        lerp(a[1], b[1], t),
        lerp(a[2], b[2], t),
    ]
}

/// The IEC 61966-2-1 sRGB decoding, through the deterministic functions.
pub fn srgb_to_linear(c: f64) -> f64 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        pow((c + 0.055) / 1.055, 2.4)
    }
}

/// An sRGB colour in linear light.
pub fn linear(c: Rgb) -> Rgb {
    c.map(srgb_to_linear)
}

fn quantize(c: f64) -> u8 {
    (c.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// PNG-encodes raw texels with fixed settings (best compression, adaptive filters), which
/// gives the same bytes for the same texels.
pub fn encode_png(
    width: u32,
    height: u32,
    texels: &[u8],
    kind: ExtendedColorType,
) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    PngEncoder::new_with_quality(&mut out, CompressionType::Best, FilterType::Adaptive)
        .write_image(texels, width, height, kind)
        .context("encoding a PNG")?;
    Ok(out)
}

/// Texel centres as UVs, row by row from the top.
fn texel_uvs(width: u32, height: u32) -> impl Iterator<Item = DVec2> {
    (0..height).flat_map(move |y| {
        (0..width).map(move |x| {
            DVec2::new(
                (x as f64 + 0.5) / width as f64,
                (y as f64 + 0.5) / height as f64,
            )
        })
    })
}

/// An RGB8 PNG painted by `f(uv)`.
pub fn paint_rgb(size: u32, f: impl Fn(DVec2) -> Rgb) -> Result<Vec<u8>> {
    let texels: Vec<u8> = texel_uvs(size, size)
        .flat_map(|uv| f(uv).map(quantize))
        .collect();
    encode_png(size, size, &texels, ExtendedColorType::Rgb8)
}

/// An 8-bit grayscale PNG painted by `f(uv)`.
pub fn paint_gray(size: u32, f: impl Fn(DVec2) -> f64) -> Result<Vec<u8>> {
    let texels: Vec<u8> = texel_uvs(size, size).map(|uv| quantize(f(uv))).collect();
    encode_png(size, size, &texels, ExtendedColorType::L8)
}

/// Coverage of a band `|d| < half` with edges anti-aliased over `aa`.
fn band(d: f64, half: f64, aa: f64) -> f64 {
    1.0 - smoothstep(half - aa, half + aa, d.abs())
}

/// Smooth periodic value noise along `x` in `[0, 1)`, `cells` lattice cells per period.
fn periodic_noise(x: f64, cells: i64, seed: u64) -> f64 {
    let f = x.rem_euclid(1.0) * cells as f64;
    let i = f.floor();
    let t = smoothstep(0.0, 1.0, f - i);
    let i = i as i64;
    lerp(
        hash01(i.rem_euclid(cells), 0, seed),
        hash01((i + 1).rem_euclid(cells), 0, seed),
        t,
    )
}

/// Smooth value noise over `[0, 1)^2`, periodic in `u`, `cells` lattice cells along `u`
/// and `v`.
fn periodic_noise2(uv: DVec2, cells: (i64, i64), seed: u64) -> f64 {
    let (fx, fy) = (uv.x.rem_euclid(1.0) * cells.0 as f64, uv.y * cells.1 as f64);
    let (ix, iy) = (fx.floor(), fy.floor());
    let (tx, ty) = (smoothstep(0.0, 1.0, fx - ix), smoothstep(0.0, 1.0, fy - iy));
    let (ix, iy) = (ix as i64, iy as i64);
    let h = |x: i64, y: i64| hash01(x.rem_euclid(cells.0), y, seed);
    lerp(
        lerp(h(ix, iy), h(ix + 1, iy), tx),
        lerp(h(ix, iy + 1), h(ix + 1, iy + 1), tx),
        ty,
    )
}

// ---------------------------------------------------------------------------------------
// Face (face UV layout, see `head::face_uv`)

/// Size of the face's base colour and lines mask.
pub const FACE_TEXTURE_SIZE: u32 = 512;
/// Size of the lit masks the face shadow map is baked from.
pub const FACE_MASK_SIZE: u32 = 512;
/// Size of the baked face shadow map and of the face shadow mask.
pub const FACE_MAP_SIZE: u32 = 256;
/// Number of lit masks (light angles from behind the head, 180°, to the front, 0°).
pub const FACE_MASK_COUNT: usize = 9;

/// The mouth: coverage of its line at head-space `xy`, with anti-aliasing width `aa`.
fn mouth(xy: DVec2, aa: f64) -> f64 {
    let half_len = 0.0095;
    let k = xy.x / half_len;
    let center = MOUTH_Y + 0.0025 * k * k;
    band(xy.y - center, 0.0007, aa) * smoothstep(half_len, half_len - 0.0015, xy.x.abs())
}

/// The little line under the nose tip.
fn nose_line(xy: DVec2, aa: f64) -> f64 {
    band(xy.y - (NOSE_TIP - 0.0045), 0.0005, aa) * smoothstep(0.0028, 0.0018, xy.x.abs())
}

/// The face's base colour (sRGB) at face UV `uv`: skin, blush with hatching, the mouth.
pub fn face_color(uv: DVec2) -> Rgb {
    let xy = face_uv_to_xy(uv);
    let aa = 2.0 * FACE_UV_HALF / FACE_TEXTURE_SIZE as f64;
    let mut c = hex("#ffe9df");
    // Blush, an ellipse on each cheek, and three hatch strokes in it.
    let (bx, by) = ((xy.x.abs() - 0.043) / 0.017, (xy.y + 0.052) / 0.0085);
    let blush = 1.0 - smoothstep(0.25, 1.0, bx * bx + by * by);
    c = mix(c, hex("#ffb3b0"), 0.6 * blush);
    let dir = DVec2::new(0.33, 1.0).normalize();
    let mut hatch: f64 = 0.0;
    for k in 0..3 {
        let center = DVec2::new(0.0365 + 0.0065 * k as f64, -0.0515);
        let d = DVec2::new(xy.x.abs(), xy.y) - center;
        let along = d.dot(dir);
        let across = d.perp_dot(dir);
        hatch = hatch.max(band(across, 0.0006, aa) * smoothstep(0.0052, 0.004, along.abs()));
    }
    c = mix(c, hex("#ef8a8f"), 0.75 * hatch);
    // A faint pink on the nose tip.
    c = mix(
        c,
        hex("#ffd0c8"),
        0.5 * gauss(xy.x, 0.004) * gauss(xy.y - NOSE_TIP, 0.004),
    );
    c = mix(c, hex("#c0606c"), mouth(xy, aa));
    c
}

/// The face's extra-lines mask (for the colour lines): the mouth and a mark under the nose.
pub fn face_lines(uv: DVec2) -> f64 {
    let xy = face_uv_to_xy(uv);
    let aa = 2.0 * FACE_UV_HALF / FACE_TEXTURE_SIZE as f64;
    mouth(xy, aa).max(nose_line(xy, aa))
}

/// The face's shadow mask: 1 on the face, falling to 0 where the surface faces the floor
/// (under the jaw), which no light from above should light.
pub fn face_shadow_mask(uv: DVec2) -> f64 {
    let xy = face_uv_to_xy(uv);
    match face_surface(xy.x, xy.y) {
        Some((_, n)) => smoothstep(-0.9, -0.65, n.y),
        None => 1.0,
    }
}

/// The nose profile's height at `y` (on the nose's ridge).
fn nose_height(y: f64) -> f64 {
    let t = ((NOSE_TOP - y) / (NOSE_TOP - NOSE_TIP)).clamp(0.0, 1.0);
    if y >= NOSE_TIP {
        NOSE_HEIGHT * t * t.sqrt()
    } else {
        NOSE_HEIGHT * gauss(y - NOSE_TIP, 0.0055)
    }
}

/// Whether head-space `xy` of the face is lit with the light at `sweep` (0 behind the
/// head, 0.5 at the side, 1 in front) coming from the head's `+right` side (the
/// character's right, -X), as the face shadow map's masks are painted.
///
/// The shape is drawn, not simulated: the shadow edge is the face outline scaled towards
/// the middle (`x / face_half_width(y) < cos(angle)`, a vertical line that follows the
/// cheeks and the pointed chin and sweeps across the face as the light comes round), minus
/// the nose's cast shadow, a sharp triangle on the far side of the nose that shrinks as the
/// light reaches the front. Lit regions only grow with `sweep`, so the masks are monotone.
pub fn face_lit(xy: DVec2, sweep: f64) -> bool {
    let angle = PI * (1.0 - sweep);
    let r = face_half_width(xy.y).max(1e-4);
    if xy.x / r >= cos(angle) {
        return false;
    }
    // The nose's shadow, cast across the face's middle onto the far (+X) side.
    if xy.x > 0.0 && angle < PI / 2.0 {
        let reach = (nose_height(xy.y) * sin(angle) / cos(angle)).min(0.022);
        if xy.x < reach {
            return false;
        }
    }
    true
}

/// The lit masks, from the least lit (the light behind the head) to the most lit (in front),
/// at equal steps of the light's angle, `FACE_MASK_SIZE` square over the face UV layout.
pub fn face_masks() -> Vec<Mask> {
    (0..FACE_MASK_COUNT)
        .map(|i| {
            let sweep = i as f64 / (FACE_MASK_COUNT - 1) as f64;
            let n = FACE_MASK_SIZE;
            Mask::from_fn(n, n, format!("face lit mask {i}"), |x, y| {
                let uv = DVec2::new((x as f64 + 0.5) / n as f64, (y as f64 + 0.5) / n as f64);
                face_lit(face_uv_to_xy(uv), sweep)
            })
        })
        .collect()
}

/// The face shadow map baked from [`face_masks`] (`FACE_MAP_SIZE` square, no blur: the
/// bilinear resampling of the masks' distance fields already smooths it).
pub fn face_shadow_map() -> Result<FaceMap> {
    let opts = FaceMapOptions {
        size: Some((FACE_MAP_SIZE, FACE_MAP_SIZE)),
        blur_sigma: 0.0,
        sweep_positions: None,
    };
    bake_face_map(&face_masks(), &opts).context("baking the face shadow map")
}

/// A mask as an 8-bit grayscale PNG (white = lit), for artists to look at.
pub fn mask_png(mask: &Mask) -> Result<Vec<u8>> {
    let texels: Vec<u8> = mask
        .lit()
        .iter()
        .map(|&l| if l { 255 } else { 0 })
        .collect();
    encode_png(mask.width(), mask.height(), &texels, ExtendedColorType::L8)
}

/// The face shadow map as a 16-bit grayscale PNG (`round(v * 65535)`).
pub fn face_map_png(map: &FaceMap) -> Result<Vec<u8>> {
    let mut out = Vec::new();
    // Through the image buffer, which hands the encoder its samples in the byte order it
    // expects.
    map.to_image16()
        .write_with_encoder(PngEncoder::new_with_quality(
            &mut out,
            CompressionType::Best,
            FilterType::Adaptive,
        ))
        .context("encoding the face shadow map")?;
    Ok(out)
}

// ---------------------------------------------------------------------------------------
// Eyes (eye UVs: the eye's ellipse mapped to [0, 1]^2, v down)

/// Size of the eye texture.
pub const EYE_TEXTURE_SIZE: u32 = 128;

/// The eye's base colour: sclera, a large iris darker at the top, pupil, two highlights,
/// the upper lash line and a light lower one.
pub fn eye_color(uv: DVec2) -> Rgb {
    let aa = 1.5 / EYE_TEXTURE_SIZE as f64;
    let ell = |c: DVec2, r: DVec2| {
        let d = (uv - c) / r;
        d.length()
    };
    let inside = |d: f64, r: f64| 1.0 - smoothstep(1.0 - aa / r, 1.0 + aa / r, d);
    let mut c = hex("#f7f5fb");
    let di = ell(DVec2::new(0.5, 0.53), DVec2::new(0.38, 0.43));
    let mut iris = mix(hex("#27357e"), hex("#6cc0ef"), smoothstep(0.25, 0.95, uv.y));
    iris = mix(iris, hex("#1c2260"), smoothstep(0.82, 1.0, di));
    c = mix(c, iris, inside(di, 0.4));
    let dp = ell(DVec2::new(0.5, 0.55), DVec2::new(0.13, 0.2));
    c = mix(c, hex("#161433"), inside(dp, 0.16));
    let h1 = ell(DVec2::new(0.36, 0.34), DVec2::new(0.1, 0.085));
    c = mix(c, [1.0; 3], inside(h1, 0.09));
    let h2 = ell(DVec2::new(0.64, 0.72), DVec2::new(0.05, 0.04));
    c = mix(c, [1.0; 3], 0.9 * inside(h2, 0.045));
    let rim = ell(DVec2::splat(0.5), DVec2::splat(0.5));
    let upper = smoothstep(0.78, 0.84, rim) * smoothstep(0.56, 0.44, uv.y);
    c = mix(c, hex("#2a1f33"), upper.max(smoothstep(0.16, 0.12, uv.y)));
    let lower = smoothstep(0.9, 0.95, rim) * smoothstep(0.7, 0.8, uv.y);
    c = mix(c, hex("#7a5566"), 0.8 * lower);
    c
}

// ---------------------------------------------------------------------------------------
// Hair (hair UVs, see `hair`)

/// Size of the hair textures.
pub const HAIR_TEXTURE_SIZE: u32 = 256;

/// The hair's base colour: violet-black with streaks along the strands, lighter to the tips.
pub fn hair_color(uv: DVec2) -> Rgb {
    let streak = 0.6 * periodic_noise(uv.x, 24, 11) + 0.4 * periodic_noise(uv.x, 9, 12);
    let base = mix(
        hex("#4a3b70"),
        hex("#65548c"),
        smoothstep(0.45, 0.95, uv.y) * 0.6,
    );
    base.map(|c| c * (0.9 + 0.16 * streak))
}

/// The highlight mask: one band at the ring's polar angles with a jagged lower edge, so the
/// highlight reads as strands (the "angel ring").
pub fn hair_highlight(uv: DVec2) -> f64 {
    let aa = 1.0 / HAIR_TEXTURE_SIZE as f64;
    let (top, bottom) = (
        RING_DEGREES.0 * PI / 180.0 / ALPHA_REF,
        RING_DEGREES.1 * PI / 180.0 / ALPHA_REF,
    );
    let wobble = periodic_noise(uv.x, 16, 21) - 0.5;
    let teeth = {
        let f = (uv.x * 24.0 + 0.6 * periodic_noise(uv.x, 12, 22)).rem_euclid(1.0);
        (f - 0.5).abs() * 2.0
    };
    let top = top + 0.008 * wobble;
    let bottom = bottom - 0.025 + 0.04 * teeth + 0.01 * wobble;
    smoothstep(top - aa, top + aa, uv.y) * (1.0 - smoothstep(bottom - aa, bottom + aa, uv.y))
}

// ---------------------------------------------------------------------------------------
// Body (body UVs, see `body`)

/// Size of the cloth textures.
pub const CLOTH_TEXTURE_SIZE: u32 = 256;
/// Size of the neck's AO texture.
pub const SKIN_AO_SIZE: u32 = 64;

/// The top's base colour: navy with a faint weave and a seam down the front.
pub fn cloth_color(uv: DVec2) -> Rgb {
    // Cells about 2 cm square on the body (u runs round ~1 m, v down ~0.35 m).
    let weave = periodic_noise2(uv, (48, 17), 31);
    let mut c = hex("#2f3759").map(|v| v * (0.97 + 0.06 * weave));
    let aa = 1.0 / CLOTH_TEXTURE_SIZE as f64;
    let seam = band(uv.x - 0.5, 0.7 / CLOTH_TEXTURE_SIZE as f64, aa) * smoothstep(0.3, 0.34, uv.y);
    c = mix(c, hex("#20263f"), seam);
    c
}

/// The top's AO: dark under the collar around the neck and where the arms would meet it.
pub fn cloth_ao(uv: DVec2) -> f64 {
    let neck = 0.42 * exp(-uv.y / 0.05);
    let arm = |u0: f64| 0.25 * gauss(uv.x - u0, 0.05) * gauss(uv.y - 0.42, 0.08);
    1.0 - neck - arm(0.25) - arm(0.75)
}

/// The top's shadow mask (used with a small alpha): 0.5 is neutral, lower is shadow-prone
/// (the band under the collar's edge), higher catches light (the shoulders).
pub fn cloth_shadow_mask(uv: DVec2) -> f64 {
    let edge_v = 1.0 - collar_edge(body_theta(uv.x));
    let aa = 1.0 / CLOTH_TEXTURE_SIZE as f64;
    let under = smoothstep(edge_v - aa, edge_v + aa, uv.y)
        * (1.0 - smoothstep(edge_v + 0.045, edge_v + 0.07, uv.y));
    let theta = body_theta(uv.x);
    let shoulder = sin(theta).abs() * smoothstep(0.14, 0.2, uv.y) * smoothstep(0.4, 0.3, uv.y);
    0.5 - 0.4 * under + 0.15 * shoulder
}

/// The collar's colour: white with a navy stripe along its outer edge.
pub fn collar_color(uv: DVec2) -> Rgb {
    let aa = 1.0 / CLOTH_TEXTURE_SIZE as f64;
    let stripe = band(uv.y - 0.16, 0.06, aa);
    mix(hex("#f6f6fb"), hex("#2f3759"), stripe)
}

/// The skin AO (neck UVs): dark at the top of the neck under the jaw, white from the
/// middle down (and at `head::SKIN_WHITE_UV`).
pub fn skin_ao(uv: DVec2) -> f64 {
    let theta = body_theta(uv.x);
    let front = 0.8 + 0.2 * cos(theta);
    1.0 - 0.6 * front * (1.0 - smoothstep(0.0, 0.55, uv.y))
}

// ---------------------------------------------------------------------------------------
// Ramps

/// The ramp atlas source (TOML, the `sumi_bake::ramp` format).
pub const RAMPS_TOML: &str = include_str!("ramps.toml");

/// The ramp rows, top to bottom, as materials refer to them.
pub const RAMP_ROWS: [&str; 4] = ["skin", "hair", "cloth", "eye"];

/// The ramp atlas baked from [`RAMPS_TOML`].
pub fn ramp_atlas() -> Result<RampAtlas> {
    let spec = RampSpec::from_toml_str_named(RAMPS_TOML, "ramps.toml")
        .context("parsing the ramp source")?;
    let atlas = bake_ramps(&spec).context("baking the ramps")?;
    anyhow::ensure!(
        atlas.names == RAMP_ROWS,
        "ramp rows {:?}, expected {:?}",
        atlas.names,
        RAMP_ROWS
    );
    Ok(atlas)
}

/// The ramp atlas as an RGBA8 PNG.
pub fn ramp_png(atlas: &RampAtlas) -> Result<Vec<u8>> {
    encode_png(
        atlas.width,
        atlas.height(),
        &atlas.rgba8,
        ExtendedColorType::Rgba8,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn masks_are_monotone_and_span_the_sweep() {
        let masks = face_masks();
        let map = face_shadow_map().unwrap();
        assert!(map.report.is_monotone(), "{:?}", map.report);
        assert_eq!(masks.len(), FACE_MASK_COUNT);
        // On the face: nothing lit with the light behind, everything in front.
        let on_face = |x: u32, y: u32| {
            let n = FACE_MASK_SIZE as f64;
            let xy = face_uv_to_xy(DVec2::new((x as f64 + 0.5) / n, (y as f64 + 0.5) / n));
            face_half_width(xy.y) > xy.x.abs() * 1.02
        };
        for y in 0..FACE_MASK_SIZE {
            for x in 0..FACE_MASK_SIZE {
                if on_face(x, y) {
                    assert!(!masks[0].is_lit(x, y));
                    assert!(masks[FACE_MASK_COUNT - 1].is_lit(x, y));
                }
            }
        }
    }

    #[test]
    fn nose_casts_a_shadow_across_the_middle() {
        // Light 45 degrees from the front on the +R side: the face is lit past the middle,
        // except just beyond the nose.
        let sweep = 0.75;
        assert!(face_lit(DVec2::new(0.02, 0.03), sweep));
        assert!(!face_lit(DVec2::new(0.004, NOSE_TIP + 0.002), sweep));
        assert!(face_lit(DVec2::new(-0.004, NOSE_TIP + 0.002), sweep));
        assert!(face_lit(DVec2::new(0.004, 0.03), sweep));
    }
}
