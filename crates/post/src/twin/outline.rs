//! Twin of the edge pass (`glsl/post/edges.frag`) and of the line coverage of the composite
//! pass (`lines()` in `glsl/post/composite.frag`).

use super::{linear_depth, FrameInputs};
use crate::gpu_types::{
    EdgeConstants, EDGE_EYEBROW, EDGE_INNER, EDGE_LINES, EDGE_OUTER, KIND_EYEBROW, KIND_INNER,
    KIND_LINES, KIND_OUTER, WIDTH_UNITS,
};
use glam::Vec2;
use sumi_gbuffer::encoding::FLAG_OUTLINE;

#[derive(Clone, Copy)]
struct Px {
    d: f32,
    z: f32,
    bg: bool,
    id: u8,
    flags: u8,
    material: u16,
    n: glam::Vec3,
    lines: f32,
    brow: bool,
    hidden_brow: bool,
}

fn fetch(f: &FrameInputs, c: &EdgeConstants, x: i32, y: i32) -> Px {
    let i = f.index(x, y);
    let d = f.depth[i];
    let bg = d >= 1.0;
    let z = if bg { 3.0e38 } else { linear_depth(f.frame, d) };
    let g = &f.gbuffer[i];
    let mut px = Px {
        d,
        z,
        bg,
        id: if bg { 0 } else { g.outline_id },
        flags: if bg { 0 } else { g.flags },
        material: g.material_index,
        n: g.normal,
        lines: if bg { 0.0 } else { g.lines_mask },
        brow: false,
        hidden_brow: false,
    };
    if c.flags[0] & EDGE_EYEBROW != 0 {
        let dc = f.custom_depth.map_or(1.0, |cd| cd[i]);
        px.brow = dc < 1.0;
        px.hidden_brow = px.brow && !bg && (linear_depth(f.frame, dc) - z).abs() >= c.thresholds[3];
    }
    px
}

fn side_error(f: &FrameInputs, d_near: f32, d_far: f32, z: f32) -> f32 {
    if d_far >= 1.0 {
        return -1.0;
    }
    let d_pred = 2.0 * d_near - d_far;
    if d_pred <= 0.0 || d_pred >= 1.0 {
        return -1.0;
    }
    let zp = linear_depth(f.frame, d_pred);
    (zp - z).abs() / zp.min(z).max(1e-6)
}

fn depth_edge(
    f: &FrameInputs,
    c: &EdgeConstants,
    a: &Px,
    b: &Px,
    da_out: f32,
    db_out: f32,
) -> bool {
    let t = c.thresholds[0];
    let plain = (a.z - b.z).abs() / a.z.min(b.z).max(1e-6);
    if c.flags[1] == 0 {
        return plain > t;
    }
    let eb = side_error(f, a.d, da_out, b.z);
    let ea = side_error(f, b.d, db_out, a.z);
    if eb < 0.0 && ea < 0.0 {
        return plain > t;
    }
    let e = (if eb < 0.0 { 3.0e38 } else { eb }).min(if ea < 0.0 { 3.0e38 } else { ea });
    e > t
}

fn segment_word(kind: u32, width: f32, material: u32) -> u32 {
    let w = (width * WIDTH_UNITS as f32).round().clamp(0.0, 255.0) as u32;
    if w == 0 {
        return 0;
    }
    (material & 0xffff) | (w << 16) | (kind << 24)
}

fn segment(f: &FrameInputs, c: &EdgeConstants, a: &Px, b: &Px, da_out: f32, db_out: f32) -> u32 {
    if a.bg && b.bg {
        return 0;
    }
    let scale = f.frame.params[2];
    if c.flags[0] & EDGE_EYEBROW != 0 && a.hidden_brow != b.hidden_brow && !(a.brow && b.brow) {
        return segment_word(KIND_EYEBROW, c.widths[3] * scale, 0);
    }
    let a_owns = a.z <= b.z;
    let owner = if a_owns { a } else { b };
    let material = u32::from(owner.material);
    let outlined = owner.flags & FLAG_OUTLINE != 0;
    let width = f
        .materials
        .get(material as usize)
        .map_or(0.0, |m| m.outline[3])
        * scale;
    if outlined
        && c.flags[0] & EDGE_OUTER != 0
        && (a.bg != b.bg || a.id != b.id || depth_edge(f, c, a, b, da_out, db_out))
    {
        return segment_word(KIND_OUTER, width * c.widths[0], material);
    }
    if c.flags[0] & EDGE_LINES != 0 && (a.lines - b.lines).abs() > c.thresholds[2] {
        return segment_word(KIND_LINES, width * c.widths[2], material);
    }
    if outlined && c.flags[0] & EDGE_INNER != 0 && !a.bg && !b.bg && a.n.dot(b.n) < c.thresholds[1]
    {
        return segment_word(KIND_INNER, width * c.widths[1], material);
    }
    0
}

fn depth_at(f: &FrameInputs, x: i32, y: i32) -> f32 {
    if f.inside(x, y) {
        f.depth[f.index(x, y)]
    } else {
        1.0
    }
}

/// The edge image: per pixel the segment words of the pairs (p, p+x) and (p, p+y).
pub fn edges(f: &FrameInputs, c: &EdgeConstants) -> Vec<[u32; 2]> {
    let (w, h) = (f.width as i32, f.height as i32);
    let mut out = vec![[0u32; 2]; (w * h) as usize];
    for y in 0..h {
        for x in 0..w {
            let p = fetch(f, c, x, y);
            let mut words = [0u32; 2];
            if x + 1 < w {
                let r = fetch(f, c, x + 1, y);
                words[0] = segment(f, c, &p, &r, depth_at(f, x - 1, y), depth_at(f, x + 2, y));
            }
            if y + 1 < h {
                let b = fetch(f, c, x, y + 1);
                words[1] = segment(f, c, &p, &b, depth_at(f, x, y - 1), depth_at(f, x, y + 2));
            }
            out[f.index(x, y)] = words;
        }
    }
    out
}

/// The kind (`KIND_*`) of a segment word (0 = none).
pub fn word_kind(word: u32) -> u32 {
    (word >> 24) & 7
}

/// The line width in pixels of a segment word.
pub fn word_width(word: u32) -> f32 {
    ((word >> 16) & 255) as f32 / WIDTH_UNITS as f32
}

/// The material index of a segment word.
pub fn word_material(word: u32) -> u32 {
    word & 0xffff
}

fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// The line coverage (before the opacity) of pixel (x, y) and the word of the segment
/// that owns it, as `lines()` of the composite computes it with search `reach`.
pub fn coverage(
    edges: &[[u32; 2]],
    width: u32,
    height: u32,
    reach: u32,
    x: i32,
    y: i32,
) -> Option<(f32, u32)> {
    let reach = reach as i32;
    let fit_radius = reach as f32 + 0.5;
    let (mut s0, mut s1, mut s2) = (0.0f32, Vec2::ZERO, [0.0f32; 3]);
    let (mut best, mut best_word) = (3.0e38f32, 0u32);
    let mut add = |word: u32, m: Vec2, dist: f32| {
        let half = 0.5 * word_width(word);
        let g = (1.0 - (dist * dist) / (fit_radius * fit_radius)).max(0.0);
        s0 += g;
        s1 += g * m;
        s2[0] += g * m.x * m.x;
        s2[1] += g * m.y * m.y;
        s2[2] += g * m.x * m.y;
        if dist - half < best {
            best = dist - half;
            best_word = word;
        }
    };
    for j in -reach - 1..=reach {
        for i in -reach - 1..=reach {
            let (qx, qy) = (x + i, y + j);
            if qx < 0 || qy < 0 || qx >= width as i32 || qy >= height as i32 {
                continue;
            }
            let e = edges[qy as usize * width as usize + qx as usize];
            if e[0] != 0 {
                let m = Vec2::new(i as f32 + 0.5, j as f32);
                let dist = Vec2::new(m.x, (m.y.abs() - 0.5).max(0.0)).length();
                add(e[0], m, dist);
            }
            if e[1] != 0 {
                let m = Vec2::new(i as f32, j as f32 + 0.5);
                let dist = Vec2::new((m.x.abs() - 0.5).max(0.0), m.y).length();
                add(e[1], m, dist);
            }
        }
    }
    if best_word == 0 {
        return None;
    }
    let half = 0.5 * word_width(best_word);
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
        let clamped = fitted.clamp(staircase - 0.6, staircase + 0.6);
        distance = staircase + (clamped - staircase) * confidence;
    }
    let c = (half + 0.5 - distance).clamp(0.0, 1.0);
    (c > 0.0).then_some((c, best_word))
}
