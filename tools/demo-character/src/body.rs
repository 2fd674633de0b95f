//! The body, in world space (the Body node sits at the origin): the neck, the torso (a
//! uniform top: a bust with rounded shoulders, cut off below the chest and closed by a
//! flat bottom), a collar with pointed lapels open at the front, and a ribbon bow.
//!
//! **Body UVs.** Torso, neck and collar share one convention: `u = (theta + pi) / 2pi`
//! around the body (`u = 0.5` at the front, `theta` measured from +Z towards +X) and `v`
//! from the top (the neck end) down.

use crate::head::HEAD_CENTER;
use crate::math::{cos, lerp, pow, sin, smoothstep};
use crate::mesh::{ellipsoid, Grid, Mesh};
use glam::{DQuat, DVec2, DVec3};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

const DEG: f64 = PI / 180.0;

/// Bottom of the bust.
pub const BUST_BOTTOM: f64 = 1.04;
/// Height where the shoulders start rounding towards the neck.
const SHOULDER_Y: f64 = 1.275;
/// Height of the neck hole.
pub const NECK_HOLE_Y: f64 = 1.346;
/// Radius of the neck hole.
const NECK_HOLE_R: f64 = 0.049;
/// Where along the torso's profile the shoulder arc starts.
const T_SHOULDER: f64 = 0.62;
/// Neck radius and centre (z).
const NECK_R: f64 = 0.036;
const NECK_Z: f64 = -0.008;
/// Neck ends (world heights): inside the torso and inside the head.
const NECK_BOTTOM: f64 = 1.27;
const NECK_TOP: f64 = 1.445;

/// Azimuth of body texture coordinate `u`.
pub fn body_theta(u: f64) -> f64 {
    -PI + TAU * u
}

/// `|x|^p` through the deterministic functions.
fn powabs(x: f64, p: f64) -> f64 {
    pow(x.abs(), p)
}

/// The radius of a superellipse of semi-axes `rx`, `rz` and exponent `n` in direction
/// `theta`.
fn superellipse(theta: f64, rx: f64, rz: f64, n: f64) -> f64 {
    let s = powabs(sin(theta) / rx, n) + powabs(cos(theta) / rz, n);
    pow(s, -1.0 / n)
}

/// The torso surface at azimuth `theta` and profile parameter `t` (0 at the bottom, 1 at the
/// neck hole).
pub fn torso_point(theta: f64, t: f64) -> DVec3 {
    let chest = |y: f64| {
        let k = smoothstep(BUST_BOTTOM, SHOULDER_Y, y);
        superellipse(theta, lerp(0.145, 0.180, k), lerp(0.088, 0.100, k), 2.6)
    };
    let (r, y) = if t <= T_SHOULDER {
        let y = lerp(BUST_BOTTOM, SHOULDER_Y, t / T_SHOULDER);
        (chest(y), y)
    } else {
        let g = (t - T_SHOULDER) / (1.0 - T_SHOULDER) * FRAC_PI_2;
        let p = 2.0 / 2.4;
        let r_s = chest(SHOULDER_Y);
        let (c, s) = if t >= 1.0 {
            (0.0, 1.0)
        } else {
            (cos(g), sin(g))
        };
        (
            NECK_HOLE_R + (r_s - NECK_HOLE_R) * powabs(c, p),
            SHOULDER_Y + (NECK_HOLE_Y - SHOULDER_Y) * powabs(s, p),
        )
    };
    DVec3::new(r * sin(theta), y, NECK_Z + r * cos(theta))
}

/// The torso's unit outward normal (central differences).
pub fn torso_normal(theta: f64, t: f64) -> DVec3 {
    let h = 1e-5;
    let t = t.clamp(2.0 * h, 1.0 - 2.0 * h);
    let dt = torso_point(theta + h, t) - torso_point(theta - h, t);
    let dv = torso_point(theta, t + h) - torso_point(theta, t - h);
    dt.cross(dv).normalize_or(DVec3::Y)
}

/// The torso and its flat bottom.
pub fn torso_mesh() -> Mesh {
    let (cols, rows) = (72, 36);
    let grid = Grid {
        cols,
        rows,
        wrap_u: true,
        pole_start: false,
        pole_end: false,
        flip: false,
    };
    let u = |i: usize| i as f64 / cols as f64;
    let t = |j: usize| j as f64 / rows as f64;
    let mut mesh = grid.build_one(
        |i, j| torso_point(body_theta(u(i)), t(j)),
        |i, j, _| DVec2::new(u(i), 1.0 - t(j)),
    );
    let bottom = Grid {
        cols,
        rows: 1,
        wrap_u: true,
        pole_start: true,
        pole_end: false,
        flip: false,
    };
    mesh.append(&bottom.build_one(
        |i, j| {
            if j == 0 {
                DVec3::new(0.0, BUST_BOTTOM, NECK_Z)
            } else {
                torso_point(body_theta(u(i)), 0.0)
            }
        },
        |i, _, _| DVec2::new(u(i), 0.995),
    ));
    mesh
}

/// The neck: a cylinder from inside the torso to inside the head, flaring a little at the
/// base; `v = 0` at the top (under the jaw), where the skin AO texture darkens it.
pub fn neck_mesh() -> Mesh {
    let (cols, rows) = (32, 8);
    let grid = Grid {
        cols,
        rows,
        wrap_u: true,
        pole_start: false,
        pole_end: false,
        flip: false,
    };
    let y = |j: usize| lerp(NECK_BOTTOM, NECK_TOP, j as f64 / rows as f64);
    grid.build_one(
        |i, j| {
            let theta = body_theta(i as f64 / cols as f64);
            let r = NECK_R + 0.004 * smoothstep(NECK_BOTTOM + 0.05, NECK_BOTTOM, y(j));
            DVec3::new(r * sin(theta), y(j), NECK_Z + r * cos(theta))
        },
        |i, j, _| DVec2::new(i as f64 / cols as f64, 1.0 - j as f64 / rows as f64),
    )
}

/// The head-space top of the neck (it must end inside the head).
pub fn neck_top_in_head() -> DVec3 {
    DVec3::new(0.0, NECK_TOP, NECK_Z) - HEAD_CENTER
}

/// Half the angle of the collar's opening at the front.
const COLLAR_OPEN: f64 = 10.0 * DEG;
/// How far the collar lies off the torso.
const COLLAR_LIFT: f64 = 0.004;
/// The part of the collar's `v` that lies on the shoulders (the rest stands up the neck).
const COLLAR_FOLD: f64 = 0.72;

/// Where the collar's outer edge lies on the torso's profile at azimuth `theta` (any
/// turn): around the neck, dropping to pointed lapels at the front opening.
pub fn collar_edge(theta: f64) -> f64 {
    let a = theta.rem_euclid(TAU);
    let from_front = a.min(TAU - a);
    0.845 - 0.19 * smoothstep(55.0 * DEG, 12.0 * DEG, from_front)
}

/// The collar: `v = 0` at its outer edge on the shoulders, up to the fold at the neck hole,
/// then standing up the neck to `v = 1`; `u` as on the torso.
pub fn collar_mesh() -> Mesh {
    let (cols, rows) = (96, 14);
    let grid = Grid {
        cols,
        rows,
        wrap_u: false,
        pole_start: false,
        pole_end: false,
        flip: false,
    };
    // From the front opening's left edge (+X side) round the back to its right edge,
    // unwrapped (past pi) so that u stays continuous; sin and cos do not mind.
    let theta = |i: usize| COLLAR_OPEN + (TAU - 2.0 * COLLAR_OPEN) * i as f64 / cols as f64;
    let point = |i: usize, j: usize| {
        let th = theta(i);
        let s = j as f64 / rows as f64;
        if s <= COLLAR_FOLD {
            let t = lerp(collar_edge(th), 1.0, s / COLLAR_FOLD);
            torso_point(th, t) + torso_normal(th, t) * COLLAR_LIFT
        } else {
            let k = (s - COLLAR_FOLD) / (1.0 - COLLAR_FOLD);
            let r = lerp(
                NECK_HOLE_R + COLLAR_LIFT,
                NECK_R + 0.006,
                smoothstep(0.0, 1.0, k),
            );
            let y = NECK_HOLE_Y + 0.02 * k;
            DVec3::new(r * sin(th), y, NECK_Z + r * cos(th))
        }
    };
    grid.build_one(point, |i, j, _| {
        let th = theta(i);
        DVec2::new((th + PI) / TAU, j as f64 / rows as f64)
    })
}

/// A quaternion for a rotation of `angle` radians about `axis` (unit), through the
/// deterministic functions.
pub fn axis_angle(axis: DVec3, angle: f64) -> DQuat {
    let (s, c) = (sin(0.5 * angle), cos(0.5 * angle));
    DQuat::from_xyzw(axis.x * s, axis.y * s, axis.z * s, c)
}

/// The rotation that turns +Z towards unit `n` (`n` not opposite to +Z).
pub fn facing(n: DVec3) -> DQuat {
    let c = DVec3::Z.cross(n);
    DQuat::from_xyzw(c.x, c.y, c.z, 1.0 + DVec3::Z.dot(n)).normalize()
}

/// The ribbon bow at the collar's opening: a knot, two loops and two tails.
pub fn ribbon_mesh() -> Mesh {
    let t = 0.80;
    let n = torso_normal(0.0, t);
    let base = torso_point(0.0, t) + n * 0.011;
    let face = facing(n);
    let mut mesh = Mesh::default();
    let mut add = |radii: DVec3, offset: DVec2, roll: f64| {
        let m = ellipsoid(radii, 20, 10);
        let rot = face * axis_angle(DVec3::Z, roll);
        mesh.append(&m.transformed(rot, base + face * offset.extend(-0.002)));
    };
    add(DVec3::new(0.009, 0.010, 0.0065), DVec2::ZERO, 0.0);
    for side in [-1.0, 1.0] {
        add(
            DVec3::new(0.024, 0.012, 0.0055),
            DVec2::new(side * 0.025, 0.004),
            side * 18.0 * DEG,
        );
        add(
            DVec3::new(0.0075, 0.028, 0.004),
            DVec2::new(side * 0.011, -0.028),
            side * 14.0 * DEG,
        );
    }
    mesh
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torso_is_closed_at_the_neck_hole_and_faces_out() {
        let p = torso_point(0.3, 1.0);
        let r = ((p.x * p.x) + (p.z - NECK_Z) * (p.z - NECK_Z)).sqrt();
        assert!((r - NECK_HOLE_R).abs() < 1e-9 && (p.y - NECK_HOLE_Y).abs() < 1e-9);
        for &(theta, t) in &[(0.0, 0.3), (1.5, 0.5), (3.0, 0.8), (-1.0, 0.95)] {
            let p = torso_point(theta, t);
            let n = torso_normal(theta, t);
            let axis = DVec3::new(0.0, p.y, NECK_Z);
            assert!(n.dot(p - axis) > 0.0, "normal at {theta} {t}");
        }
    }
}
