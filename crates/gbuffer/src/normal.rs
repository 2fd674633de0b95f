//! Octahedral normal encoding (Rust twin of `oct_encode` / `oct_decode` in
//! `glsl/include/gbuffer.glsl`).
//!
//! A unit vector is projected onto the octahedron |x| + |y| + |z| = 1, the lower half folded
//! over the upper, giving two coordinates in -1..1 that are stored as 12-bit unorms.

use glam::{Vec2, Vec3};

fn sign_not_zero(v: Vec2) -> Vec2 {
    Vec2::new(
        if v.x >= 0.0 { 1.0 } else { -1.0 },
        if v.y >= 0.0 { 1.0 } else { -1.0 },
    )
}

/// Unit normal -> octahedral coordinates in 0..1.
pub fn oct_encode(n: Vec3) -> Vec2 {
    let n = n / (n.x.abs() + n.y.abs() + n.z.abs());
    let mut p = Vec2::new(n.x, n.y);
    if n.z < 0.0 {
        p = (Vec2::ONE - Vec2::new(p.y.abs(), p.x.abs())) * sign_not_zero(p);
    }
    p * 0.5 + 0.5
}

/// Octahedral coordinates in 0..1 -> unit normal.
pub fn oct_decode(e: Vec2) -> Vec3 {
    let f = e * 2.0 - 1.0;
    let mut n = Vec3::new(f.x, f.y, 1.0 - f.x.abs() - f.y.abs());
    let t = (-n.z).max(0.0);
    n.x += if n.x >= 0.0 { -t } else { t };
    n.y += if n.y >= 0.0 { -t } else { t };
    n.normalize()
}
