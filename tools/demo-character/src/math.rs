//! Deterministic elementary functions.
//!
//! The standard library's `sin`, `exp`, `atan2`... call the platform's libm, whose last-bit
//! results differ between C libraries and versions. The generator must write the same bytes
//! everywhere, so it uses these instead: range reduction and polynomials in `f64` built from
//! IEEE-754 basic operations (`+ - * /` and `sqrt`, which are correctly rounded on every
//! platform Rust supports), evaluated in a fixed order. Accuracy is about 1e-15, far more
//! than the geometry needs.

use std::f64::consts::{FRAC_PI_2, LN_2, PI};

/// `sin(x)` for `x` in radians.
pub fn sin(x: f64) -> f64 {
    let (r, k) = reduce_half_pi(x);
    match k {
        0 => sin_poly(r),
        1 => cos_poly(r),
        2 => -sin_poly(r),
        _ => -cos_poly(r),
    }
}

/// `cos(x)` for `x` in radians.
pub fn cos(x: f64) -> f64 {
    let (r, k) = reduce_half_pi(x);
    match k {
        0 => cos_poly(r),
        1 => -sin_poly(r),
        2 => -cos_poly(r),
        _ => sin_poly(r),
    }
}

/// `x = r + q * pi/2` with `|r| <= pi/4`; returns `(r, q mod 4)`.
fn reduce_half_pi(x: f64) -> (f64, u32) {
    let q = (x / FRAC_PI_2).round();
    // pi/2 split in two parts so that `q * PIO2_HI` is exact for the small `q` used here.
    const PIO2_HI: f64 = 1.570_796_326_734_125_6;
    const PIO2_LO: f64 = 6.077_100_506_506_192e-11;
    let r = (x - q * PIO2_HI) - q * PIO2_LO;
    (r, (q as i64).rem_euclid(4) as u32)
}

/// Taylor series of `sin` on `|r| <= pi/4` (terms to r^17).
fn sin_poly(r: f64) -> f64 {
    let r2 = r * r;
    let mut term = r;
    let mut sum = r;
    let mut n = 1.0;
    for _ in 0..8 {
        term = -term * r2 / ((n + 1.0) * (n + 2.0));
        sum += term;
        n += 2.0;
    }
    sum
}

/// Taylor series of `cos` on `|r| <= pi/4` (terms to r^18).
fn cos_poly(r: f64) -> f64 {
    let r2 = r * r;
    let mut term = 1.0;
    let mut sum = 1.0;
    let mut n = 0.0;
    for _ in 0..9 {
        term = -term * r2 / ((n + 1.0) * (n + 2.0));
        sum += term;
        n += 2.0;
    }
    sum
}

/// `e^x` (0 below -700, +inf above 700).
pub fn exp(x: f64) -> f64 {
    if x < -700.0 {
        return 0.0;
    }
    if x > 700.0 {
        return f64::INFINITY;
    }
    let k = (x / LN_2).round();
    const LN2_HI: f64 = 0.693_147_180_369_123_8;
    const LN2_LO: f64 = 1.908_214_929_270_587_7e-10;
    let r = (x - k * LN2_HI) - k * LN2_LO;
    let mut term = 1.0;
    let mut sum = 1.0;
    for n in 1..=16 {
        term = term * r / n as f64;
        sum += term;
    }
    sum * f64::from_bits(((k as i64 + 1023) as u64) << 52)
}

/// The natural logarithm of `x > 0`.
pub fn ln(x: f64) -> f64 {
    assert!(x > 0.0 && x.is_finite(), "ln of {x}");
    let bits = x.to_bits();
    let mut e = ((bits >> 52) & 0x7ff) as i64 - 1023;
    let mut m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | (1023u64 << 52));
    if m > std::f64::consts::SQRT_2 {
        m *= 0.5;
        e += 1;
    }
    // ln(m) = 2 atanh(s), s = (m - 1) / (m + 1), |s| < 0.172.
    let s = (m - 1.0) / (m + 1.0);
    let s2 = s * s;
    let mut term = s;
    let mut sum = s;
    for n in 1..=14 {
        term *= s2;
        sum += term / (2 * n + 1) as f64;
    }
    2.0 * sum + e as f64 * LN_2
}

/// `x^y` for `x > 0` (and `0^y = 0` for `y > 0`).
pub fn pow(x: f64, y: f64) -> f64 {
    if x == 0.0 && y > 0.0 {
        return 0.0;
    }
    exp(y * ln(x))
}

/// `atan(x)`.
pub fn atan(x: f64) -> f64 {
    if x < 0.0 {
        return -atan(-x);
    }
    if x > 1.0 {
        return FRAC_PI_2 - atan(1.0 / x);
    }
    // Two argument halvings: atan(x) = 2 atan(x / (1 + sqrt(1 + x^2))), |x| <= tan(pi/16).
    let x1 = x / (1.0 + (1.0 + x * x).sqrt());
    let x2 = x1 / (1.0 + (1.0 + x1 * x1).sqrt());
    let t2 = x2 * x2;
    let mut term = x2;
    let mut sum = x2;
    for n in 1..=16 {
        term = -term * t2;
        sum += term / (2 * n + 1) as f64;
    }
    4.0 * sum
}

/// `atan2(y, x)`, in `(-pi, pi]`; `atan2(0, 0) = 0`.
pub fn atan2(y: f64, x: f64) -> f64 {
    if x > 0.0 {
        atan(y / x)
    } else if x < 0.0 {
        if y >= 0.0 {
            atan(y / x) + PI
        } else {
            atan(y / x) - PI
        }
    } else if y > 0.0 {
        FRAC_PI_2
    } else if y < 0.0 {
        -FRAC_PI_2
    } else {
        0.0
    }
}

/// `acos(x)` for `x` in `[-1, 1]` (clamped).
pub fn acos(x: f64) -> f64 {
    let x = x.clamp(-1.0, 1.0);
    atan2((1.0 - x * x).sqrt(), x)
}

/// GLSL `smoothstep`.
pub fn smoothstep(e0: f64, e1: f64, x: f64) -> f64 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// `lerp(a, b, t) = a + (b - a) t`.
pub fn lerp(a: f64, b: f64, t: f64) -> f64 {
    a + (b - a) * t
}

/// A Gaussian bump `e^(-(x/s)^2)`.
pub fn gauss(x: f64, s: f64) -> f64 {
    let t = x / s;
    exp(-t * t)
}

/// A deterministic hash of integer coordinates to `[0, 1)` (for painted noise).
pub fn hash01(x: i64, y: i64, seed: u64) -> f64 {
    let mut h = seed ^ 0x9e37_79b9_7f4a_7c15;
    for v in [x as u64, y as u64] {
        h ^= v.wrapping_mul(0xbf58_476d_1ce4_e5b9);
        h = (h ^ (h >> 31)).wrapping_mul(0x94d0_49bb_1331_11eb);
        h ^= h >> 29;
    }
    (h >> 11) as f64 / (1u64 << 53) as f64
}

/// Smooth value noise on a lattice of period `cell` texels, in `[0, 1)`.
pub fn value_noise(x: f64, y: f64, cell: f64, seed: u64) -> f64 {
    let (fx, fy) = (x / cell, y / cell);
    let (ix, iy) = (fx.floor(), fy.floor());
    let (tx, ty) = (smoothstep(0.0, 1.0, fx - ix), smoothstep(0.0, 1.0, fy - iy));
    let (ix, iy) = (ix as i64, iy as i64);
    let a = hash01(ix, iy, seed);
    let b = hash01(ix + 1, iy, seed);
    let c = hash01(ix, iy + 1, seed);
    let d = hash01(ix + 1, iy + 1, seed);
    lerp(lerp(a, b, tx), lerp(c, d, tx), ty)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn matches_std_closely() {
        let mut x = -10.0;
        while x < 10.0 {
            assert!((sin(x) - x.sin()).abs() < 1e-14, "sin {x}");
            assert!((cos(x) - x.cos()).abs() < 1e-14, "cos {x}");
            assert!((atan(x) - x.atan()).abs() < 1e-14, "atan {x}");
            assert!(
                (exp(x) - x.exp()).abs() < 1e-13 * x.exp().max(1.0),
                "exp {x}"
            );
            if x > 0.0 {
                assert!((ln(x) - x.ln()).abs() < 1e-14, "ln {x}");
            }
            for y in [-2.0, -0.5, 0.0, 0.3, 4.0] {
                assert!((atan2(y, x) - y.atan2(x)).abs() < 1e-14, "atan2 {y} {x}");
            }
            x += 0.0137;
        }
        for x in [-1.0, -0.7, 0.0, 0.2, 1.0] {
            assert!((acos(x) - f64::acos(x)).abs() < 1e-14, "acos {x}");
        }
        assert!((pow(2.0, 0.5) - 2f64.sqrt()).abs() < 1e-15);
    }
}
