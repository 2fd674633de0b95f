//! Twin of the edge pass (`glsl/post/edges.frag`) and of the line coverage of the line
//! pass (`coverage()` in `glsl/post/lines.frag`).

use super::{linear_depth, FrameInputs};
use crate::gpu_types::{EdgeConstants, SEGMENT_HIDDEN_BROW, WIDTH_UNITS};
use crate::gpu_types::{EDGE_EYEBROW, EDGE_INNER, EDGE_LINES, EDGE_OUTER};
use crate::gpu_types::{KIND_EYEBROW, KIND_INNER, KIND_LINES, KIND_OUTER};
use glam::Vec2;
use sumi_gbuffer::encoding::{ShadingModel, FLAG_OUTLINE};
use sumi_gbuffer::gpu_types::STENCIL_TOON;

#[derive(Clone, Copy)]
struct Px {
    d: f32,
    q: f32,
    bg: bool,
    id: u8,
    flags: u8,
    n: glam::Vec3,
    lines: f32,
}

const LINE_KINDS: u32 = EDGE_OUTER | EDGE_INNER | EDGE_LINES;
const DIRECTIONS: [(i32, i32); 4] = [(-1, 0), (1, 0), (0, -1), (0, 1)];

fn px_at(f: &FrameInputs, c: &EdgeConstants, x: i32, y: i32, d: f32) -> Px {
    let bg = d >= 1.0;
    let g = &f.gbuffer[f.index(x, y)];
    Px {
        d,
        q: c.depth[0] * d + c.depth[1],
        bg,
        id: if bg { 0 } else { g.outline_id },
        flags: if bg { 0 } else { g.flags },
        n: g.normal,
        lines: if bg { 0.0 } else { g.lines_mask },
    }
}

fn side_fails(c: &EdgeConstants, d_near: f32, d_far: f32, q_other: f32) -> bool {
    let d_pred = 2.0 * d_near - d_far;
    if d_far >= 1.0 || d_pred <= 0.0 || d_pred >= 1.0 {
        return true;
    }
    let q_pred = c.depth[0] * d_pred + c.depth[1];
    (q_pred - q_other).abs() > c.thresholds[0] * q_pred.min(q_other)
}

fn depth_edge(c: &EdgeConstants, a: &Px, b: &Px, a_out: f32, b_out: f32) -> bool {
    let plain = (a.q - b.q).abs() > c.thresholds[0] * a.q.min(b.q);
    let corrected =
        c.flags[1] == 0 || (side_fails(c, a.d, a_out, b.q) && side_fails(c, b.d, b_out, a.q));
    plain && corrected
}

fn pair_kind(c: &EdgeConstants, a: &Px, b: &Px, a_out: f32, b_out: f32, flags: u8) -> u32 {
    let outlined = flags & FLAG_OUTLINE != 0;
    if outlined
        && c.flags[0] & EDGE_OUTER != 0
        && (a.bg != b.bg || a.id != b.id || depth_edge(c, a, b, a_out, b_out))
    {
        return KIND_OUTER;
    }
    if c.flags[0] & EDGE_LINES != 0 && (a.lines - b.lines).abs() > c.thresholds[2] {
        return KIND_LINES;
    }
    if outlined && c.flags[0] & EDGE_INNER != 0 && !a.bg && !b.bg && a.n.dot(b.n) < c.thresholds[1]
    {
        return KIND_INNER;
    }
    0
}

fn width_code(width: f32) -> u32 {
    (width * WIDTH_UNITS as f32).round().clamp(0.0, 255.0) as u32
}

/// Whether the edge pass runs on pixel `i` (a toon pixel: the stencil's TOON bit, or the
/// shading model when no stencil was read back).
fn is_toon(f: &FrameInputs, i: usize) -> bool {
    match f.stencil {
        Some(s) => u32::from(s[i]) & STENCIL_TOON != 0,
        None => f.gbuffer[i].shading_model >= ShadingModel::ToonBody as u8,
    }
}

/// The edge pass's two images (segment word, width word per pixel).
pub fn edges(f: &FrameInputs, c: &EdgeConstants) -> Vec<[u32; 2]> {
    let (w, h) = (f.width as i32, f.height as i32);
    let mut out = vec![[0u32; 2]; (w * h) as usize];
    let lines = c.flags[0] & LINE_KINDS != 0;
    let eyebrow = c.flags[0] & EDGE_EYEBROW != 0;
    for y in 0..h {
        for x in 0..w {
            let i = f.index(x, y);
            if !is_toon(f, i) {
                continue;
            }
            let d = f.depth[i];
            let me = px_at(f, c, x, y, d);
            let mut near_d = [2.0f32; 4];
            let mut far_d = [1.0f32; 4];
            for (k, &(dx, dy)) in DIRECTIONS.iter().enumerate() {
                if f.inside(x + dx, y + dy) {
                    near_d[k] = f.depth[f.index(x + dx, y + dy)];
                }
                if f.inside(x + 2 * dx, y + 2 * dy) {
                    far_d[k] = f.depth[f.index(x + 2 * dx, y + 2 * dy)];
                }
            }
            let mut hidden_brow = false;
            if eyebrow {
                let dc = f.custom_depth.map_or(1.0, |cd| cd[i]);
                hidden_brow = dc < 1.0
                    && (linear_depth(f.frame, dc) - linear_depth(f.frame, d)).abs()
                        >= c.thresholds[3];
            }
            let mut kinds = 0u32;
            for (k, &(dx, dy)) in DIRECTIONS.iter().enumerate() {
                let dq = near_d[k];
                if dq > 1.0 {
                    continue;
                }
                let (qx, qy) = (x + dx, y + dy);
                let mut kind = 0;
                if lines {
                    let first = k & 1 == 1;
                    let owns = dq >= 1.0 || d < dq || (d == dq && first);
                    if owns {
                        let other = px_at(f, c, qx, qy, dq);
                        let beyond_me = near_d[k ^ 1].min(1.0);
                        kind = if first {
                            pair_kind(c, &me, &other, beyond_me, far_d[k], me.flags)
                        } else {
                            pair_kind(c, &other, &me, far_d[k], beyond_me, me.flags)
                        };
                    }
                }
                let brow_q = f.custom_depth.is_some_and(|cd| cd[f.index(qx, qy)] < 1.0);
                if eyebrow && hidden_brow && !brow_q {
                    kind = KIND_EYEBROW;
                }
                kinds |= kind << (16 + 3 * k as u32);
            }
            if kinds != 0 || hidden_brow {
                let g = &f.gbuffer[i];
                let material = u32::from(g.material_index);
                let width = f
                    .materials
                    .get(material as usize)
                    .map_or(0.0, |m| m.outline[3]);
                let wpx = super::outline_pixels(f.frame, width, f.depth[i]);
                out[i] = [
                    (material & 0xffff) | kinds | if hidden_brow { SEGMENT_HIDDEN_BROW } else { 0 },
                    width_code(wpx * c.widths[0])
                        | width_code(wpx * c.widths[1]) << 8
                        | width_code(wpx * c.widths[2]) << 16,
                ];
            }
        }
    }
    out
}

/// The kind (`KIND_*`, 0 = none) of the segment on side `side` (0 left, 1 right, 2 up,
/// 3 down) of a segment word.
pub fn side_kind(word: u32, side: u32) -> u32 {
    (word >> (16 + 3 * side)) & 7
}

/// The material index of a segment word.
pub fn word_material(word: u32) -> u32 {
    word & 0xffff
}

/// The width in pixels of a line of `kind` in a width word.
pub fn kind_width(widths: u32, kind: u32) -> f32 {
    ((widths >> (8 * (kind - 1))) & 255) as f32 / WIDTH_UNITS as f32
}

fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The line coverage (before the opacity) of pixel (x, y) and its owner (material |
/// kind << 24), as `coverage()` of the line pass computes it from the edge images with
/// search `reach`; `eyebrow_width` is the eyebrow outline's width in pixels.
pub fn coverage(
    edges: &[[u32; 2]],
    width: u32,
    height: u32,
    reach: u32,
    eyebrow_width: f32,
    x: i32,
    y: i32,
) -> Option<(f32, u32)> {
    let reach = reach as i32;
    let fit_radius = reach as f32 + 0.5;
    let inv_r2 = 1.0 / (fit_radius * fit_radius);
    let (mut s0, mut s1, mut s2) = (0.0f32, Vec2::ZERO, [0.0f32; 3]);
    let (mut best, mut best_half, mut best_word) = (3.0e38f32, 0.0f32, 0u32);
    for j in -reach..=reach {
        for i in -reach..=reach {
            let (qx, qy) = (x + i, y + j);
            if qx < 0 || qy < 0 || qx >= width as i32 || qy >= height as i32 {
                continue;
            }
            let [word, widths] = edges[qy as usize * width as usize + qx as usize];
            let kind = [0, 1, 2, 3].map(|side| side_kind(word, side));
            let present = kind.map(|k| if k != 0 { 1.0f32 } else { 0.0 });
            let c = Vec2::new(i as f32, j as f32);
            let across = (c.abs() - 0.5).max(Vec2::ZERO);
            let d2 = [
                (c.x - 0.5) * (c.x - 0.5) + across.y * across.y,
                (c.x + 0.5) * (c.x + 0.5) + across.y * across.y,
                (c.y - 0.5) * (c.y - 0.5) + across.x * across.x,
                (c.y + 0.5) * (c.y + 0.5) + across.x * across.x,
            ];
            let d2: [f32; 4] = std::array::from_fn(|k| if kind[k] != 0 { d2[k] } else { 3.0e38 });
            let (m01, k01) = if d2[0] <= d2[1] {
                (d2[0], kind[0])
            } else {
                (d2[1], kind[1])
            };
            let (m23, k23) = if d2[2] <= d2[3] {
                (d2[2], kind[2])
            } else {
                (d2[3], kind[3])
            };
            let nearest2 = m01.min(m23);
            let k = if m01 <= m23 { k01 } else { k23 };
            if k != 0 {
                let w = if k == KIND_EYEBROW {
                    eyebrow_width
                } else {
                    kind_width(widths, k)
                };
                let key = nearest2.sqrt() - 0.5 * w;
                if key < best {
                    best = key;
                    best_half = 0.5 * w;
                    best_word = (word & 0xffff) | (k << 24);
                }
            }
            let g = (1.0 - c.dot(c) * inv_r2).max(0.0);
            let n: f32 = present.iter().sum();
            let dx = present[1] - present[0];
            let dy = present[3] - present[2];
            s0 += g * n;
            s1 += g * (n * c + 0.5 * Vec2::new(dx, dy));
            s2[0] += g * (n * c.x * c.x + c.x * dx + 0.25 * (present[0] + present[1]));
            s2[1] += g * (n * c.y * c.y + c.y * dy + 0.25 * (present[2] + present[3]));
            s2[2] += g * (n * c.x * c.y + 0.5 * (c.x * dy + c.y * dx));
        }
    }
    if best_word == 0 {
        return None;
    }
    let half = best_half;
    let staircase = best + half;
    let mut distance = staircase;
    if s0 > 1e-4 {
        let mean = s1 / s0;
        let cxx = s2[0] / s0 - mean.x * mean.x;
        let cyy = s2[1] / s0 - mean.y * mean.y;
        let cxy = s2[2] / s0 - mean.x * mean.y;
        let h = 0.5 * (cxx + cyy);
        let r = (0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy).sqrt();
        let spread = (h - r).max(0.0);
        let dxy = cxx - cyy;
        let angle = if cxy.abs() + dxy.abs() > 1e-8 {
            0.5 * (2.0 * cxy).atan2(dxy)
        } else {
            0.0
        };
        let normal = Vec2::new(-angle.sin(), angle.cos());
        let fitted = mean.dot(normal).abs();
        let confidence = (1.0 - smoothstep(0.1, 0.25, spread)) * smoothstep(1.5, 3.0, s0);
        let clamped = fitted.clamp(staircase - 0.5, staircase + 0.5);
        distance = staircase + (clamped - staircase) * confidence;
    }
    let c = (half + 0.5 - distance).clamp(0.0, 1.0);
    (c > 0.0).then_some((c, best_word))
}
