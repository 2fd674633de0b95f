//! The exact Euclidean distance transform (Felzenszwalb & Huttenlocher, "Distance Transforms
//! of Sampled Functions", 2012): the lower envelope of parabolas in 1D, applied separably
//! (columns, then rows), linear in the number of texels.
//!
//! Distances are measured between texel centres, in texels. The same envelope also gives the
//! nearest lit texel itself (the feature transform), which the mesh bakers use to fill the
//! texels no triangle covers.

use crate::mask::Mask;

/// For each texel, the Euclidean distance to the centre of the nearest lit ("inside")
/// texel of `mask`: 0 on lit texels, at least 1 elsewhere. Exact (not an approximation such
/// as a chamfer or jump-flood transform). Every value is [`f32::INFINITY`] when the mask has
/// no lit texel.
pub fn distance_transform(mask: &Mask) -> Vec<f32> {
    squared_distance_transform(mask)
        .into_iter()
        .map(|d| d.sqrt() as f32)
        .collect()
}

/// The signed distance field of `mask`, in texels, positive inside (lit), negative outside,
/// with the edge half-way between texel centres:
///
/// - on a lit texel: `distance to the nearest unlit texel - 0.5`;
/// - on an unlit texel: `-(distance to the nearest lit texel - 0.5)`.
///
/// So every value has a magnitude of at least 0.5, and a straight edge between columns `a-1`
/// (lit) and `a` (unlit) reads `a - (x + 0.5)` at the centre of column `x`, the signed
/// distance to the edge line `x = a` in texel-edge coordinates. A mask with no lit texel is
/// [`f32::NEG_INFINITY`] everywhere, one with no unlit texel [`f32::INFINITY`].
pub fn signed_distance_field(mask: &Mask) -> Vec<f32> {
    let to_lit = squared_distance_transform(mask);
    let to_unlit = squared_distance_transform(&mask.inverted());
    mask.lit()
        .iter()
        .zip(to_lit.iter().zip(&to_unlit))
        .map(|(&lit, (&dl, &du))| {
            if lit {
                (du.sqrt() - 0.5) as f32
            } else {
                -(dl.sqrt() - 0.5) as f32
            }
        })
        .collect()
}

/// Squared distances to the nearest lit texel, in f64 (integers, exact far beyond any image
/// size), `INFINITY` where there is none.
fn squared_distance_transform(mask: &Mask) -> Vec<f64> {
    let width = mask.width() as usize;
    let height = mask.height() as usize;
    let mut grid: Vec<f64> = mask
        .lit()
        .iter()
        .map(|&l| if l { 0.0 } else { f64::INFINITY })
        .collect();
    let n = width.max(height);
    let mut scratch = Envelope::with_capacity(n);
    let mut line = vec![0.0; n];

    // Columns.
    for x in 0..width {
        for y in 0..height {
            line[y] = grid[y * width + x];
        }
        scratch.transform(&line[..height], |y, _, d| grid[y * width + x] = d);
    }
    // Rows.
    for row in grid.chunks_exact_mut(width.max(1)) {
        line[..width].copy_from_slice(row);
        scratch.transform(&line[..width], |x, _, d| row[x] = d);
    }
    grid
}

/// For each texel, the row-major index of the lit texel of `mask` whose centre is nearest
/// (itself on lit texels), by exact Euclidean distance; `None` when the mask has no lit
/// texel. Linear in the number of texels. Ties go to the lit texel found first by the
/// envelope (a fixed, deterministic choice).
pub(crate) fn nearest_lit(mask: &Mask) -> Option<Vec<usize>> {
    let width = mask.width() as usize;
    let height = mask.height() as usize;
    if !mask.lit().contains(&true) {
        return None;
    }
    let n = width.max(height);
    let mut scratch = Envelope::with_capacity(n);
    let mut line = vec![0.0; n];
    // Per texel: the squared distance to the nearest lit texel of its column, and that
    // texel's row.
    let mut column_d = vec![f64::INFINITY; width * height];
    let mut column_row = vec![0usize; width * height];

    for x in 0..width {
        for (y, l) in line[..height].iter_mut().enumerate() {
            *l = if mask.lit()[y * width + x] {
                0.0
            } else {
                f64::INFINITY
            };
        }
        scratch.transform(&line[..height], |y, p, d| {
            column_d[y * width + x] = d;
            column_row[y * width + x] = p;
        });
    }
    let mut nearest = vec![0usize; width * height];
    for y in 0..height {
        let row = y * width..(y + 1) * width;
        line[..width].copy_from_slice(&column_d[row.clone()]);
        let (rows, out) = (&column_row[row.clone()], &mut nearest[row]);
        scratch.transform(&line[..width], |x, p, _| out[x] = rows[p] * width + p);
    }
    Some(nearest)
}

/// Scratch space for the 1D lower-envelope transform.
struct Envelope {
    /// Positions of the parabolas in the envelope.
    v: Vec<usize>,
    /// Boundaries between consecutive parabolas: parabola `v[k]` is lowest on
    /// `z[k]..z[k + 1]`.
    z: Vec<f64>,
}

impl Envelope {
    fn with_capacity(n: usize) -> Self {
        Self {
            v: Vec::with_capacity(n),
            z: Vec::with_capacity(n + 1),
        }
    }

    /// Calls `emit(q, p, d)` for every `q` in `0..f.len()`, in order, with
    /// `d = min_p (q - p)^2 + f[p]` over the finite samples `f[p]` and `p` the minimiser;
    /// `d = INFINITY` (and `p = 0`) everywhere when no sample is finite. Infinite samples are
    /// left out of the envelope instead of being stood in for by a large number, which keeps
    /// the arithmetic exact.
    fn transform(&mut self, f: &[f64], mut emit: impl FnMut(usize, usize, f64)) {
        let (v, z) = (&mut self.v, &mut self.z);
        v.clear();
        z.clear();
        for (q, &fq) in f.iter().enumerate() {
            if !fq.is_finite() {
                continue;
            }
            let qf = q as f64;
            let mut s = f64::NEG_INFINITY;
            while let Some(&p) = v.last() {
                let pf = p as f64;
                // Where the parabolas from q and p intersect.
                s = ((fq + qf * qf) - (f[p] + pf * pf)) / (2.0 * (qf - pf));
                if s <= z[v.len() - 1] {
                    v.pop();
                    z.pop();
                    s = f64::NEG_INFINITY;
                } else {
                    break;
                }
            }
            v.push(q);
            z.push(s);
        }
        if v.is_empty() {
            (0..f.len()).for_each(|q| emit(q, 0, f64::INFINITY));
            return;
        }
        z.push(f64::INFINITY);
        let mut k = 0;
        for q in 0..f.len() {
            let qf = q as f64;
            while z[k + 1] < qf {
                k += 1;
            }
            let p = v[k];
            let d = qf - p as f64;
            emit(q, p, d * d + f[p]);
        }
    }
}
