//! Ramps for the automatic look made from each MToon material's own shading: its shade
//! colour, shading shift and toony window, so sumi's toon models keep the avatar's shadow
//! colours and terminator. One atlas image, one row per material.

use std::collections::HashMap;
use sumi_gbuffer::pack::srgb_encode;
use sumi_gbuffer::scene::auto::{AutoLook, Role};
use sumi_gbuffer::scene::Scene;
use sumi_toon::twin::mtoon::shade_main;

/// Texels per ramp row.
pub const RAMP_WIDTH: u32 = 256;

/// The linear colour of an MToon-derived ramp at toon value `t` (the half-Lambert shading
/// value the toon models feed the ramp): MToon's `lerp(shade, lit, shade_main(N.L))` with
/// `N.L = 2t - 1`, divided by the lit colour so that the toon model's `base * ramp` gives
/// MToon's shade colour in shadow. `dark` is `shade / lit` per channel.
pub fn ramp_value(dark: [f32; 3], shift: f32, toony: f32, t: f32) -> [f32; 3] {
    let s = shade_main(2.0 * t - 1.0, shift, toony, 1.0);
    dark.map(|d| d + (1.0 - d) * s)
}

/// The ramp atlas of `auto`'s materials that have MToon data and no toon data of their own
/// and get a ramp-reading model (every role but hair): the RGBA8 sRGB pixels
/// (`RAMP_WIDTH` x rows) and each material's row.
pub fn mtoon_ramps(scene: &Scene, auto: &AutoLook) -> Option<(Vec<u8>, u32, HashMap<usize, u32>)> {
    let mut rows = HashMap::new();
    let mut pixels = Vec::new();
    for m in &auto.materials {
        let material = &scene.materials[m.material];
        let (Some(role), Some(mtoon), None) = (m.role, &material.mtoon, &material.toon) else {
            continue;
        };
        if role == Role::Hair {
            continue;
        }
        let lit = material.base_color_factor.truncate().to_array();
        let shade = mtoon.shade_color.to_array();
        let dark: [f32; 3] = std::array::from_fn(|c| {
            let ratio = if lit[c] > 1e-4 {
                shade[c] / lit[c]
            } else {
                1.0
            };
            if ratio.is_finite() {
                ratio.clamp(0.0, 1.0)
            } else {
                1.0
            }
        });
        let (shift, toony) = (mtoon.shading_shift, mtoon.shading_toony);
        for x in 0..RAMP_WIDTH {
            let t = (x as f32 + 0.5) / RAMP_WIDTH as f32;
            let v = ramp_value(dark, shift, toony, t);
            for c in v {
                pixels.push((srgb_encode(c.clamp(0.0, 1.0)) * 255.0).round() as u8);
            }
            pixels.push(255);
        }
        rows.insert(m.material, rows.len() as u32);
    }
    let count = rows.len() as u32;
    (count > 0).then_some((pixels, count, rows))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_ramp_goes_from_mtoons_shade_to_lit_through_its_toony_window() {
        let dark = [0.2, 0.5, 1.0];
        let at = |t: f32| ramp_value(dark, 0.0, 0.9, t);
        assert_eq!(
            at(0.0),
            dark,
            "fully shaded: the shade colour over the lit colour"
        );
        assert_eq!(at(1.0), [1.0; 3], "fully lit");
        // toony 0.9: the window is N.L in -0.1..0.1, so t in 0.45..0.55.
        assert_eq!(at(0.44), dark);
        assert_eq!(at(0.56), [1.0; 3]);
        let mid = at(0.5);
        assert!((mid[0] - 0.6).abs() < 1e-6, "{mid:?}");
        // A positive shift lights more: the window moves towards t = 0.
        assert_eq!(ramp_value(dark, 0.5, 0.9, 0.3), [1.0; 3]);
    }
}
