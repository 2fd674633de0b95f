//! The hair, in the Head node's space: a cap (a shell over the skull that falls straight
//! down into a bob at the sides and back) and strands (tapered tubes with a lens-shaped
//! section) that lie on the cap and hang over the forehead (the fringe), by the cheeks (side
//! locks) and over the bob's edge at the back.
//!
//! **Hair UVs.** `v` is the polar angle of the point seen from the head centre (0 at the
//! crown) divided by [`ALPHA_REF`], on the cap and on every strand alike, so a band of the
//! highlight mask between two values of `v` is one ring around the head across cap and
//! strands (the "angel ring"). `u` runs around the head on the cap (four repeats of the
//! texture) and around each strand's section (each strand on its own stretch of `u`).

use crate::head::{polar_angle, A, B_TOP, C_BACK, C_FRONT};
use crate::math::{cos, lerp, pow, sin, smoothstep};
use crate::mesh::{tube, Grid, Mesh, SpineSample};
use glam::{DVec2, DVec3};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

/// The polar angle (radians) that hair `v = 1` stands for.
pub const ALPHA_REF: f64 = 150.0 * PI / 180.0;
/// The angel ring's band, as polar angles in degrees (top edge, bottom edge).
pub const RING_DEGREES: (f64, f64) = (47.0, 59.0);

const DEG: f64 = PI / 180.0;

/// The hair `v` of a head-space point.
pub fn hair_v(p: DVec3) -> f64 {
    polar_angle(p) / ALPHA_REF
}

/// The skull (the head surface without the face reliefs) at azimuth `theta` and polar
/// angle `alpha` (from the crown) in the upper half.
fn skull(theta: f64, alpha: f64) -> DVec3 {
    let (cp, sp) = (sin(alpha), cos(alpha));
    let (st, ct) = (sin(theta), cos(theta));
    let c = if ct >= 0.0 { C_FRONT } else { C_BACK };
    DVec3::new(A * cp * st, B_TOP * sp, c * cp * ct)
}

/// The hair surface at `offset` above the skull: the skull pushed out radially above the
/// equator; below it, a bob that falls straight down (flaring slightly), joined smoothly at
/// the equator.
pub fn hair_point(theta: f64, alpha: f64, offset: f64) -> DVec3 {
    let lift = |p: DVec3| p * (1.0 + offset / p.length());
    if alpha <= FRAC_PI_2 {
        return lift(skull(theta, alpha));
    }
    let eq = lift(skull(theta, FRAC_PI_2));
    let k = (alpha - FRAC_PI_2) / FRAC_PI_2;
    let flare = 1.0 + 0.10 * k * k;
    let drop = B_TOP * (1.0 + offset / skull(theta, FRAC_PI_2).length());
    DVec3::new(eq.x * flare, -drop * (alpha - FRAC_PI_2), eq.z * flare)
}

/// The cap's thickness over the skull at polar angle `alpha`: more volume on top.
fn cap_offset(alpha: f64) -> f64 {
    let c = cos(alpha.min(FRAC_PI_2));
    0.010 + 0.008 * c * c
}

/// The hairline: the polar angle (radians) where the cap ends at azimuth `theta` (the
/// forehead at the front, falling steeply at the temples to below the ears, the nape at
/// the back).
pub fn hairline(theta: f64) -> f64 {
    let t = theta.abs() / DEG;
    (lerp(40.0, 46.0, smoothstep(0.0, 40.0, t))
        + 72.0 * smoothstep(38.0, 88.0, t)
        + 22.0 * smoothstep(88.0, 180.0, t))
        * DEG
}

/// The cap mesh.
pub fn cap_mesh() -> Mesh {
    let (cols, rows) = (96, 36);
    let grid = Grid {
        cols,
        rows,
        wrap_u: true,
        pole_start: true,
        pole_end: false,
        flip: true,
    };
    let theta = |i: usize| -PI + TAU * i as f64 / cols as f64;
    let point = |i: usize, j: usize| {
        let th = theta(i);
        let alpha = hairline(th) * j as f64 / rows as f64;
        hair_point(th, alpha, cap_offset(alpha))
    };
    grid.build_one(point, |i, _, p| {
        DVec2::new(4.0 * i as f64 / cols as f64, hair_v(p))
    })
}

/// One strand: where it grows from and hangs to, and its size.
#[derive(Clone, Copy, Debug)]
pub struct Strand {
    /// Azimuth of the root, degrees (0 = the middle of the forehead, + towards +X).
    pub theta_root: f64,
    /// Azimuth of the tip, degrees.
    pub theta_tip: f64,
    /// Polar angle of the root, degrees.
    pub alpha_root: f64,
    /// Polar angle of the tip, degrees.
    pub alpha_tip: f64,
    /// Largest width, metres.
    pub width: f64,
    /// Largest thickness, metres.
    pub thickness: f64,
    /// Height of the strand's centre above the skull at the root, metres.
    pub lift: f64,
}

/// The strands: fringe (front), side locks and the back.
pub fn strands() -> Vec<Strand> {
    let s = |theta_root, theta_tip, alpha_tip, width| Strand {
        theta_root,
        theta_tip,
        alpha_root: 16.0,
        alpha_tip,
        width,
        thickness: 0.006,
        lift: 0.021,
    };
    let mut out = vec![s(0.0, 1.5, 79.0, 0.027)];
    // Mirrored pairs across the forehead, lengths chosen so the fringe covers the inner and
    // outer ends of the brows and leaves their middles in sight. Neighbours lie at
    // alternating heights so that where they overlap one is clearly on top.
    for (k, &(root, tip, alpha, width)) in [
        (13.0, 9.0, 94.0, 0.028),
        (27.0, 25.0, 71.0, 0.025),
        (41.0, 38.0, 95.0, 0.028),
        (55.0, 53.0, 96.0, 0.025),
        (69.0, 69.0, 106.0, 0.026),
    ]
    .iter()
    .enumerate()
    {
        let lift = if k % 2 == 0 { 0.0175 } else { 0.021 };
        for sign in [-1.0, 1.0] {
            out.push(Strand {
                lift,
                ..s(sign * root, sign * tip, alpha, width)
            });
        }
    }
    // Side locks in front of the ears, down past the chin.
    for sign in [-1.0, 1.0] {
        out.push(Strand {
            theta_root: sign * 80.0,
            theta_tip: sign * 79.0,
            alpha_root: 24.0,
            alpha_tip: 152.0,
            width: 0.030,
            thickness: 0.008,
            lift: 0.015,
        });
    }
    // The back: a jagged edge over the bob.
    for (k, &theta) in [-150.0, -125.0, -100.0, 100.0, 125.0, 150.0, 180.0]
        .iter()
        .enumerate()
    {
        out.push(Strand {
            theta_root: theta,
            theta_tip: theta * 0.98,
            alpha_root: 30.0,
            alpha_tip: 146.0 + 4.0 * sin(theta * DEG * 3.0),
            width: 0.045,
            thickness: 0.008,
            lift: if k % 2 == 0 { 0.014 } else { 0.018 },
        });
    }
    out
}

/// The mesh of strand number `index` (its `u` stretch is `[index / 16, (index + 0.9) / 16)`).
pub fn strand_mesh(strand: &Strand, index: usize) -> Mesh {
    let samples = 24;
    let centers: Vec<(DVec3, f64)> = (0..samples)
        .map(|k| {
            let t = k as f64 / (samples - 1) as f64;
            let theta = lerp(strand.theta_root, strand.theta_tip, smoothstep(0.0, 1.0, t)) * DEG;
            let alpha = lerp(strand.alpha_root, strand.alpha_tip, t) * DEG;
            // Grows out of the cap (the root is sunk in it, so the roots' crowding at the
            // crown stays hidden), lies high on it and settles a little towards the tip,
            // staying well in front of the brows (the eyebrow pass needs about 1 cm of depth
            // between them).
            let rise = smoothstep(0.0, 0.22, t);
            let offset = lerp(cap_offset(alpha) - 0.004, strand.lift, rise) * (1.0 - 0.15 * t * t);
            (hair_point(theta, alpha, offset), t)
        })
        .collect();
    let spine: Vec<SpineSample> = (0..samples)
        .map(|k| {
            let (c, t) = centers[k];
            let prev = centers[k.saturating_sub(1)].0;
            let next = centers[(k + 1).min(samples - 1)].0;
            let tangent = (next - prev).normalize();
            // Outward: away from the head's vertical axis below the equator, radial above.
            let radial = if c.y < 0.0 {
                DVec3::new(c.x, 0.0, c.z)
            } else {
                c
            }
            .normalize();
            let up = (radial - tangent * radial.dot(tangent)).normalize();
            let grow = 0.55 + 0.45 * smoothstep(0.0, 0.3, t);
            SpineSample {
                center: c,
                side: up.cross(tangent).normalize(),
                up,
                width: strand.width * grow * pow(1.0 - t, 0.55) + 0.0006,
                thickness: strand.thickness * (1.0 - 0.7 * t) + 0.0004,
                v: hair_v(c),
            }
        })
        .collect();
    let u0 = index as f64 / 16.0;
    tube(&spine, 10, u0, 0.9 / 16.0)
}

/// All strands in one mesh.
pub fn strands_mesh() -> Mesh {
    let mut mesh = Mesh::default();
    for (i, s) in strands().iter().enumerate() {
        mesh.append(&strand_mesh(s, i));
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hair_surface_is_continuous_at_the_equator() {
        for &theta in &[0.0, 1.0, 2.5, -2.0] {
            let a = hair_point(theta, FRAC_PI_2 - 1e-7, 0.01);
            let b = hair_point(theta, FRAC_PI_2 + 1e-7, 0.01);
            assert!((a - b).length() < 1e-6);
        }
    }

    #[test]
    fn cap_normals_point_out() {
        let cap = cap_mesh();
        cap.validate().unwrap();
        let out = cap
            .positions
            .iter()
            .zip(&cap.normals)
            .filter(|(p, n)| p.dot(**n) > 0.0)
            .count();
        assert_eq!(out, cap.positions.len());
    }
}
