//! Separable Gaussian blur with mirrored edges.

use super::resample::Plane;

/// Blurs `plane` in place with a Gaussian of standard deviation `sigma` texels (radius
/// `ceil(3 sigma)`), separably. Edges are mirrored half-sample symmetrically (`.. 2 1 0 | 0 1
/// 2 ..`), which makes the blur matrix symmetric, so the plane's mean is kept exactly (up to
/// rounding). `sigma <= 0` leaves the plane alone.
pub(crate) fn gaussian_blur(plane: &mut Plane, sigma: f32) {
    if sigma <= 0.0 || plane.values.is_empty() {
        return;
    }
    let kernel = kernel(sigma);
    let (w, h) = (plane.width, plane.height);
    let mut line = Vec::with_capacity(w.max(h));
    let mut out = vec![0.0; w.max(h)];
    for row in plane.values.chunks_exact_mut(w) {
        line.clear();
        line.extend_from_slice(row);
        convolve(&line, &kernel, &mut out[..w]);
        row.copy_from_slice(&out[..w]);
    }
    for x in 0..w {
        line.clear();
        line.extend((0..h).map(|y| plane.values[y * w + x]));
        convolve(&line, &kernel, &mut out[..h]);
        for (y, &v) in out[..h].iter().enumerate() {
            plane.values[y * w + x] = v;
        }
    }
}

/// Normalised weights for offsets `-r..=r`.
fn kernel(sigma: f32) -> Vec<f64> {
    let sigma = f64::from(sigma);
    let radius = (3.0 * sigma).ceil() as isize;
    let weights: Vec<f64> = (-radius..=radius)
        .map(|i| (-(i * i) as f64 / (2.0 * sigma * sigma)).exp())
        .collect();
    let sum: f64 = weights.iter().sum();
    weights.into_iter().map(|w| w / sum).collect()
}

fn convolve(line: &[f32], kernel: &[f64], out: &mut [f32]) {
    let n = line.len() as isize;
    let radius = (kernel.len() / 2) as isize;
    for (i, o) in out.iter_mut().enumerate() {
        let mut acc = 0.0f64;
        for (k, &w) in kernel.iter().enumerate() {
            let j = mirror(i as isize + k as isize - radius, n);
            acc += w * f64::from(line[j]);
        }
        *o = acc as f32;
    }
}

/// Half-sample symmetric reflection of `j` into `0..n`, valid for any `j` (the pattern
/// repeats with period `2n`).
fn mirror(j: isize, n: isize) -> usize {
    let m = j.rem_euclid(2 * n);
    (if m < n { m } else { 2 * n - 1 - m }) as usize
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mirror_reflects_and_repeats() {
        let got: Vec<usize> = (-4..8).map(|j| mirror(j, 3)).collect();
        assert_eq!(got, [2, 2, 1, 0, 0, 1, 2, 2, 1, 0, 0, 1]);
    }

    #[test]
    fn constant_plane_stays_constant() {
        let mut p = Plane {
            width: 5,
            height: 3,
            values: vec![0.25; 15],
        };
        gaussian_blur(&mut p, 4.0);
        assert!(p.values.iter().all(|&v| (v - 0.25).abs() < 1e-6));
    }
}
