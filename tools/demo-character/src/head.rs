//! The head, in the Head node's space (origin at the head centre, +Y up, the face towards
//! +Z, the character's right towards -X): the skull and face surface, the face UV layout,
//! the eyes and the eyebrows.
//!
//! The surface is a parametric "egg": in direction `(theta, phi)` (azimuth from +Z towards
//! +X, elevation) it is an ellipsoid per octant (crown `B_TOP` above the centre, chin
//! `B_LOW` below, `C_FRONT` to the face and `C_BACK` to the back of the skull), whose lower
//! half narrows into a pointed chin and moves forward, plus two local reliefs on the face: a
//! small pointed nose and shallow eye seats. Because `y` depends on `phi` only and `x` on
//! `theta` (for a given `phi`), the front half projects one-to-one onto the `xy` plane,
//! which is what the face UV layout uses.

use crate::math::{acos, atan2, cos, gauss, lerp, pow, sin, smoothstep};
use crate::mesh::{pole_safe, tube, Grid, Mesh, SpineSample};
use glam::{DVec2, DVec3};
use std::f64::consts::{FRAC_PI_2, PI};

/// World position of the Head node (the head centre), in metres.
pub const HEAD_CENTER: DVec3 = DVec3::new(0.0, 1.5, 0.0);
/// Half width of the head.
pub const A: f64 = 0.080;
/// Height of the crown above the head centre.
pub const B_TOP: f64 = 0.108;
/// Depth of the chin below the head centre.
pub const B_LOW: f64 = 0.114;
/// Depth from the centre to the face (before the reliefs).
pub const C_FRONT: f64 = 0.090;
/// Depth from the centre to the back of the skull.
pub const C_BACK: f64 = 0.100;
/// How much the lower half narrows towards the chin (0 = an ellipsoid).
const JAW_NARROW: f64 = 0.35;
/// How far the chin moves forward.
const CHIN_FORWARD: f64 = 0.05;

/// Half size of the square of the `xy` plane that the face UV layout maps to `[0, 1]^2`.
pub const FACE_UV_HALF: f64 = 0.125;
/// Height (head space) of the face UV layout's centre.
pub const FACE_UV_CENTER_Y: f64 = -0.012;

/// Top of the nose (where the bridge starts rising).
pub const NOSE_TOP: f64 = -0.004;
/// Height of the nose tip.
pub const NOSE_TIP: f64 = -0.044;
/// How far the nose tip stands out of the face.
pub const NOSE_HEIGHT: f64 = 0.011;
/// Height of the mouth line.
pub const MOUTH_Y: f64 = -0.076;
/// Horizontal distance of each eye's centre from the middle of the face.
pub const EYE_X: f64 = 0.031;
/// Height of the eyes' centres.
pub const EYE_Y: f64 = -0.012;
/// Half width and half height of an eye.
pub const EYE_RADII: DVec2 = DVec2::new(0.0135, 0.0165);

/// The face UV of a head-space point: a front planar projection,
/// `u = 0.5 + x / (2 FACE_UV_HALF)`, `v = 0.5 - (y - FACE_UV_CENTER_Y) / (2 FACE_UV_HALF)`.
/// Mirroring the face (`x -> -x`) maps `u` to `1 - u`, as the face shadow map requires.
pub fn face_uv(p: DVec3) -> DVec2 {
    DVec2::new(
        0.5 + p.x / (2.0 * FACE_UV_HALF),
        0.5 - (p.y - FACE_UV_CENTER_Y) / (2.0 * FACE_UV_HALF),
    )
}

/// The head-space `(x, y)` of a face UV (the inverse of [`face_uv`] on the plane).
pub fn face_uv_to_xy(uv: DVec2) -> DVec2 {
    DVec2::new(
        (uv.x - 0.5) * 2.0 * FACE_UV_HALF,
        FACE_UV_CENTER_Y - (uv.y - 0.5) * 2.0 * FACE_UV_HALF,
    )
}

/// The width profile of the row at elevation `phi` (`cp = cos phi`, `sp = sin phi`):
/// `x = A * width * sin(theta)`. The upper half is elliptical; the lower half keeps the
/// cheeks full and then runs in fairly straight jaw lines to a small pointed chin.
fn width_profile(cp: f64, sp: f64) -> f64 {
    if sp < 0.0 {
        let s = -sp;
        if s >= 1.0 {
            return 0.0;
        }
        (1.0 - pow(s, 2.6)).sqrt() * (1.0 - JAW_NARROW * s * s)
    } else {
        cp
    }
}

/// The half width of the head (as seen from the front) at height `y`, 0 above the crown
/// and below the chin. The face outline is `|x| = face_half_width(y)`.
pub fn face_half_width(y: f64) -> f64 {
    let b = if y < 0.0 { B_LOW } else { B_TOP };
    let sp = y / b;
    if sp.abs() >= 1.0 {
        return 0.0;
    }
    A * width_profile((1.0 - sp * sp).sqrt(), sp)
}

/// The face reliefs: the height added along +Z at head-space `(x, y)` (before the weight
/// that keeps them off the back of the head).
fn face_relief(x: f64, y: f64) -> f64 {
    // Nose: rises from the bridge to a pointed tip, then falls away quickly under it.
    let t = ((NOSE_TOP - y) / (NOSE_TOP - NOSE_TIP)).clamp(0.0, 1.0);
    let profile = if y >= NOSE_TIP {
        NOSE_HEIGHT * t * t.sqrt()
    } else {
        NOSE_HEIGHT * gauss(y - NOSE_TIP, 0.0055)
    };
    let nose = profile * gauss(x, 0.0035 + 0.0045 * t);
    // Shallow flat-bottomed seats under the eyes.
    let ex = (x.abs() - EYE_X) / EYE_RADII.x;
    let ey = (y - EYE_Y) / EYE_RADII.y;
    let seat = 0.0025 * (1.0 - smoothstep(0.9, 1.6, (ex * ex + ey * ey).sqrt()));
    nose - seat
}

/// The head surface point in direction `(theta, phi)` (with exact pole values `(cp, sp)`).
fn surface(theta: f64, cp: f64, sp: f64) -> DVec3 {
    let (st, ct) = (sin(theta), cos(theta));
    let b = if sp < 0.0 { B_LOW } else { B_TOP };
    let c = if ct >= 0.0 { C_FRONT } else { C_BACK };
    let s = if sp < 0.0 { -sp } else { 0.0 };
    let x = A * width_profile(cp, sp) * st;
    let y = b * sp;
    let mut z = c * cp * ct + CHIN_FORWARD * s * s;
    z += face_relief(x, y) * smoothstep(0.2, 0.6, ct * cp.max(0.3));
    DVec3::new(x, y, z)
}

/// The head surface point in direction `(theta, phi)`.
pub fn head_point(theta: f64, phi: f64) -> DVec3 {
    surface(theta, cos(phi), sin(phi))
}

/// `asin(x)` for `x` in `[-1, 1]` (clamped).
pub fn asin(x: f64) -> f64 {
    let x = x.clamp(-1.0, 1.0);
    atan2(x, (1.0 - x * x).sqrt())
}

/// The direction `(theta, phi)` of the front-half surface point above head-space `(x, y)`,
/// or `None` outside the face outline.
pub fn face_direction(x: f64, y: f64) -> Option<(f64, f64)> {
    let r = face_half_width(y);
    if r <= 0.0 || x.abs() > r {
        return None;
    }
    let b = if y < 0.0 { B_LOW } else { B_TOP };
    let phi = asin(y / b);
    Some((asin(x / r), phi))
}

/// The front surface point and its unit outward normal above head-space `(x, y)`, or
/// `None` outside the face outline.
pub fn face_surface(x: f64, y: f64) -> Option<(DVec3, DVec3)> {
    let (theta, phi) = face_direction(x, y)?;
    Some((head_point(theta, phi), head_normal(theta, phi)))
}

/// The unit outward normal of the head surface at `(theta, phi)` (central differences).
pub fn head_normal(theta: f64, phi: f64) -> DVec3 {
    let h = 1e-5;
    let phi = phi.clamp(-FRAC_PI_2 + 2.0 * h, FRAC_PI_2 - 2.0 * h);
    let dt = head_point(theta + h, phi) - head_point(theta - h, phi);
    let dp = head_point(theta, phi + h) - head_point(theta, phi - h);
    dt.cross(dp).normalize_or(DVec3::Z)
}

/// Grid resolution of the head around (columns) and pole to pole (rows).
const HEAD_COLS: usize = 96;
const HEAD_ROWS: usize = 80;
/// Rows below this elevation belong to the skin (jaw underside), not to the face.
const PHI_JAW: f64 = -70.0 * PI / 180.0;

/// Azimuth of head grid column `i`: denser towards the face.
fn head_theta(i: usize) -> f64 {
    let t = 2.0 * i as f64 / HEAD_COLS as f64 - 1.0;
    let k = 1.2;
    PI * (t + k * t * t * t) / (1.0 + k)
}

/// Elevation of head grid row `j`: denser around the eyes and nose.
fn head_phi(j: usize) -> f64 {
    let s = j as f64 / HEAD_ROWS as f64;
    let a = 0.45;
    let h = s - a * sin(2.0 * PI * s) / (2.0 * PI);
    -FRAC_PI_2 + PI * h
}

/// The head's two skin meshes: the face (the front half down to the jaw, face UVs) and the
/// rest of the head (the back of the skull and the jaw's underside, with UVs on a white
/// texel of the skin AO texture).
pub fn head_meshes() -> (Mesh, Mesh) {
    let grid = Grid {
        cols: HEAD_COLS,
        rows: HEAD_ROWS,
        wrap_u: true,
        pole_start: true,
        pole_end: true,
        flip: false,
    };
    let point = |i: usize, j: usize| {
        let (cp, sp) = pole_safe(head_phi(j), j, HEAD_ROWS);
        surface(head_theta(i), cp, sp)
    };
    let part = |i: usize, j: usize| {
        let theta = 0.5 * (head_theta(i) + head_theta(i + 1));
        let phi = 0.5 * (head_phi(j) + head_phi(j + 1));
        Some(if theta.abs() < FRAC_PI_2 && phi > PHI_JAW {
            0
        } else {
            1
        })
    };
    let uv = |_: usize, _: usize, p: DVec3| face_uv(p);
    let mut meshes = grid.build(2, point, uv, part);
    let mut rest = meshes.pop().expect("two parts");
    let face = meshes.pop().expect("two parts");
    for uv in &mut rest.uvs {
        *uv = SKIN_WHITE_UV;
    }
    (face, rest)
}

/// A UV where the skin AO texture is white (used by skin that has no painted AO).
pub const SKIN_WHITE_UV: DVec2 = DVec2::new(0.5, 0.97);

/// How far the eyes stand off the face.
const EYE_LIFT: f64 = 0.0007;

/// One eye (`side` -1 for the character's right, at -X; +1 for the left): a patch of the
/// face surface over the eye's ellipse, lifted off it and gently domed, with planar UVs over
/// the ellipse (u to +X, v down), the same for both eyes so their highlights agree.
pub fn eye_mesh(side: f64) -> Mesh {
    let (rings, segments) = (8, 32);
    let grid = Grid {
        cols: segments,
        rows: rings,
        wrap_u: true,
        pole_start: true,
        pole_end: false,
        flip: true,
    };
    let center = DVec2::new(side * EYE_X, EYE_Y);
    let local = |i: usize, j: usize| {
        let a = 2.0 * PI * i as f64 / segments as f64;
        let rho = j as f64 / rings as f64;
        DVec2::new(cos(a), sin(a)) * rho
    };
    let point = |i: usize, j: usize| {
        let l = local(i, j);
        let q = center + l * EYE_RADII;
        let (p, n) = face_surface(q.x, q.y).expect("the eyes lie on the face");
        p + n * (EYE_LIFT + 0.0012 * (1.0 - l.length_squared()))
    };
    grid.build_one(point, |i, j, _| {
        let l = local(i, j);
        DVec2::new(0.5 + 0.5 * l.x, 0.5 - 0.5 * l.y)
    })
}

/// One eyebrow (`side` as in [`eye_mesh`]): a thin arched tube lying on the brow, thick at
/// the inner end and thinning to the tail.
pub fn eyebrow_mesh(side: f64) -> Mesh {
    let samples = 14;
    let centers: Vec<(DVec3, DVec3, f64)> = (0..samples)
        .map(|k| {
            let t = k as f64 / (samples - 1) as f64;
            let x = lerp(0.0135, 0.050, t);
            let y = 0.0255 + 0.0062 * sin(PI * t.powf_det(0.8)) - 0.0045 * t;
            let (p, n) = face_surface(side * x, y).expect("the brows lie on the face");
            (p + n * 0.0016, n, t)
        })
        .collect();
    let spine: Vec<SpineSample> = (0..samples)
        .map(|k| {
            let (c, n, t) = centers[k];
            let prev = centers[k.saturating_sub(1)].0;
            let next = centers[(k + 1).min(samples - 1)].0;
            let tangent = (next - prev).normalize();
            let tangent = (tangent - n * tangent.dot(n)).normalize();
            SpineSample {
                center: c,
                side: n.cross(tangent).normalize(),
                up: n,
                width: lerp(0.0042, 0.0016, t * t),
                thickness: 0.0012,
                v: t,
            }
        })
        .collect();
    tube(&spine, 8, 0.0, 1.0)
}

/// `powf` through the deterministic functions, for `f64`.
trait PowDet {
    fn powf_det(self, y: f64) -> f64;
}

impl PowDet for f64 {
    fn powf_det(self, y: f64) -> f64 {
        crate::math::pow(self, y)
    }
}

/// The polar angle (from +Y, radians) of a head-space point seen from the head centre.
pub fn polar_angle(p: DVec3) -> f64 {
    let len = p.length();
    if len == 0.0 {
        0.0
    } else {
        acos(p.y / len)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn face_uv_round_trips_and_mirrors() {
        let p = DVec3::new(0.03, -0.02, 0.08);
        let uv = face_uv(p);
        let xy = face_uv_to_xy(uv);
        assert!((xy - DVec2::new(p.x, p.y)).length() < 1e-12);
        let m = face_uv(DVec3::new(-p.x, p.y, p.z));
        assert!((m.x - (1.0 - uv.x)).abs() < 1e-12 && (m.y - uv.y).abs() < 1e-12);
    }

    #[test]
    fn face_surface_inverts_the_projection() {
        for &(x, y) in &[(0.0, 0.0), (0.03, -0.05), (-0.05, 0.04), (0.002, NOSE_TIP)] {
            let (p, n) = face_surface(x, y).unwrap();
            assert!(
                (p.x - x).abs() < 1e-9 && (p.y - y).abs() < 1e-9,
                "{p} for {x} {y}"
            );
            assert!(p.z > 0.0 && n.z > 0.0);
        }
        assert!(face_surface(0.09, 0.0).is_none());
    }

    #[test]
    fn the_nose_stands_out() {
        let tip = face_surface(0.0, NOSE_TIP).unwrap().0.z;
        let cheek = face_surface(0.015, NOSE_TIP).unwrap().0.z;
        assert!(tip - cheek > 0.8 * NOSE_HEIGHT, "tip {tip} cheek {cheek}");
    }

    #[test]
    fn head_is_mirror_symmetric() {
        let (face, _) = head_meshes();
        for (p, uv) in face.positions.iter().zip(&face.uvs) {
            let mirrored = DVec3::new(-p.x, p.y, p.z);
            let found = face.positions.iter().zip(&face.uvs).any(|(q, w)| {
                (*q - mirrored).length() < 1e-12 && (w.x - (1.0 - uv.x)).abs() < 1e-9
            });
            assert!(found, "no mirror image of {p}");
        }
    }
}
