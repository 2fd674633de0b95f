//! The light path of the face shadow map and the shading normal of a texel.

use std::f64::consts::PI;

use glam::DVec3;

/// The unit direction towards the light at sweep position `sweep`, in head space:
/// `-cos(pi s) F + sin(pi s) R = (sin(pi s), 0, -cos(pi s))`. Sweep 0 is straight behind the
/// head, 0.5 at its right side, 1 straight in front (the convention of
/// [`face_light`](crate::face_map::face_light)).
pub(crate) fn light_direction(sweep: f64) -> DVec3 {
    let a = PI * sweep;
    DVec3::new(a.sin(), 0.0, -a.cos())
}

/// The shading normal of a texel: `normalize(lerp(normalize(mesh), proxy, weight))`, the
/// interpolated mesh normal bent towards the proxy ellipsoid's unit normal. Zero when the
/// blend vanishes (a zero normal is never lit).
pub(crate) fn shading_normal(mesh: DVec3, proxy: DVec3, weight: f64) -> DVec3 {
    mesh.normalize_or_zero()
        .lerp(proxy, weight)
        .normalize_or_zero()
}

/// The exact sweep position at which a texel with the shading normal `n` (head space)
/// becomes lit under the face map's light path, where the light at sweep `s` is
/// `L = (sin(pi s), 0, -cos(pi s))` and a texel is lit when `dot(n, L) > 0`.
///
/// `dot(n, L) = nx sin(pi s) - nz cos(pi s) = rho sin(pi s - phi)` with
/// `phi = atan2(nz, nx)` and `rho = hypot(nx, nz)`: lit while `pi s` is in `(phi, phi + pi)`.
/// So
///
/// - `phi` in `0..=pi` (the normal faces forwards, or sideways): unlit until `s = phi / pi`,
///   lit from then on; `phi / pi` is returned. A normal facing `+R` gives 0, one facing `F`
///   0.5, one facing `-R` 1 (lit at most at the very end);
/// - `phi < 0` (the normal faces backwards): lit from `s = 0`, so 0 is returned. Such a
///   texel goes dark again at `s = 1 + phi / pi`, which a threshold map cannot express; the
///   baked map (from the lit masks) then holds the length of its unlit stretch instead, and
///   `FaceMap::report` counts it as non-monotone;
/// - `nx = nz = 0` (the normal points straight up or down, or is zero) or a component that
///   is not finite: never lit, 1 is returned.
///
/// The `y` component does not matter: the light moves in the horizontal plane.
pub fn analytic_threshold(n: [f32; 3]) -> f32 {
    let (nx, nz) = (f64::from(n[0]), f64::from(n[2]));
    if !(nx.is_finite() && nz.is_finite()) || (nx == 0.0 && nz == 0.0) {
        return 1.0;
    }
    // `+ 0.0` turns `-0.0` into `+0.0`: a normal facing `-R` exactly has `phi = pi` (never
    // lit), not `-pi`.
    let phi = (nz + 0.0).atan2(nx);
    (phi / PI).clamp(0.0, 1.0) as f32
}
