//! Evaluating a ramp row: the reference the atlas and the GPU tests are checked against.

use super::spec::RampRow;

/// The colour of `row` at `x` (the ramp's 0..1 domain), in linear light.
///
/// A stop means "from `pos` onwards the colour is this" (a stepped ramp):
///
/// - the colour starts as the first stop's colour, which also covers any `x` before the
///   first stop (so its `pos` and `feather` have no effect; write `pos = 0.0`);
/// - then, for each later stop `k` in order, `color = lerp(color, color_k, w_k(x))`, with
///   colours decoded from sRGB to linear light first, where
///   - `w_k(x) = 1` if `x >= pos_k`, else 0, for a feather `f_k` of 0 (a hard step: `x` at
///     the stop already has the new colour);
///   - `w_k(x) = smoothstep(pos_k - f_k / 2, pos_k + f_k / 2, x)` for `f_k > 0`: the previous
///     colour blends into the stop's over a band of width `f_k` centred on the stop, reaching
///     the half-way mix (in linear light) at `pos_k`.
///
/// When the feather bands of neighbouring stops do not overlap this is exactly "the
/// previous colour blends into the stop's colour"; where they overlap the blends compose in
/// stop order. `f_k` is the stop's own `feather`, or the row's.
pub fn evaluate(row: &RampRow, x: f32) -> [f32; 3] {
    let Some(first) = row.stops.first() else {
        return [0.0; 3];
    };
    let mut color = first.color.linear_vec();
    for stop in &row.stops[1..] {
        let f = stop.feather_in(row);
        let w = if f > 0.0 {
            smoothstep(stop.pos - 0.5 * f, stop.pos + 0.5 * f, x)
        } else if x >= stop.pos {
            1.0
        } else {
            0.0
        };
        if w > 0.0 {
            color = color.lerp(stop.color.linear_vec(), w);
        }
    }
    color.to_array()
}

fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}
