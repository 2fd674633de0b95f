//! A triangle rasteriser in UV space, exact and watertight.
//!
//! The image is `size x size` texels; texel `(x, y)` has its centre at
//! `u = (x + 0.5) / size`, `v = (y + 0.5) / size`, so row `y = 0` is `v = 0` (the glTF
//! convention: `v = 0` is the top row of the image). Vertices are snapped to 1/256 of a
//! texel and the edge functions evaluated in integers, so a texel centre on an edge shared by
//! two triangles goes to exactly one of them (the top-left rule of Direct3D and Vulkan), and
//! a texel that two triangles cover really is covered twice (overlapping or mirrored UVs).
//! UVs outside `0..=1` are neither wrapped nor clamped: the texels they would reach lie
//! outside the image and are skipped.

use glam::DVec3;

use crate::head_mesh::dvec;

/// The largest image side the mesh bakers accept.
pub(crate) const MAX_SIZE: u32 = 4096;

/// The largest magnitude of a texture coordinate the mesh bakers accept: far beyond any
/// UDIM layout, small enough that snapped coordinates and edge functions cannot overflow.
pub(crate) const UV_LIMIT: f32 = 65536.0;

/// Sub-texel precision of the snapped vertices, in bits.
const SUBTEXEL_BITS: u32 = 8;
const ONE: i64 = 1 << SUBTEXEL_BITS;
const HALF: i64 = ONE / 2;

/// Where a texel centre lies in a triangle.
pub(crate) struct Hit {
    /// The triangle's vertex indices.
    pub vertices: [usize; 3],
    /// The barycentric weights of the vertices at the texel centre (they sum to 1).
    pub weights: [f64; 3],
}

impl Hit {
    /// The vertex attribute `values` interpolated at the texel centre.
    pub fn interpolate(&self, values: &[[f32; 3]]) -> DVec3 {
        self.vertices
            .iter()
            .zip(self.weights)
            .map(|(&i, w)| dvec(values[i]) * w)
            .sum()
    }
}

/// The rasterised image: for each texel, what the first triangle covering it gave.
pub(crate) struct Raster<T> {
    /// Row-major, `size * size` texels; `None` where no triangle covers the texel.
    pub texels: Vec<Option<T>>,
    /// Texels covered by at least one triangle.
    pub covered: usize,
    /// Texels covered by two triangles or more.
    pub overlapping: usize,
    /// Triangles with no area in UV space (after snapping), which cover nothing.
    pub degenerate: usize,
}

/// Rasterises the triangles `indices` (three per triangle) of the texture coordinates `uvs`
/// into a `size x size` image. At each covered texel the first triangle covering it (in
/// index order) is kept: `shade` is called once with where the texel centre lies in it.
///
/// The caller has checked the mesh (indices in range, every uv finite and within
/// [`UV_LIMIT`]) and that `size` is `1..=MAX_SIZE`.
pub(crate) fn rasterise<T>(
    uvs: &[[f32; 2]],
    indices: &[u32],
    size: u32,
    mut shade: impl FnMut(&Hit) -> T,
) -> Raster<T> {
    let side = size as usize;
    let mut raster = Raster {
        texels: (0..side * side).map(|_| None).collect(),
        covered: 0,
        overlapping: 0,
        degenerate: 0,
    };
    let mut hits = vec![0u8; side * side];
    let scale = f64::from(size) * ONE as f64;
    let snap = |uv: [f32; 2]| uv.map(|c| (f64::from(c) * scale).round() as i64);

    for triangle in indices.chunks_exact(3) {
        let mut vertices = [0, 1, 2].map(|k| triangle[k] as usize);
        let mut p = vertices.map(|i| snap(uvs[i]));
        let mut area = edge(p[0], p[1], p[2]);
        if area == 0 {
            raster.degenerate += 1;
            continue;
        }
        if area < 0 {
            vertices.swap(1, 2);
            p.swap(1, 2);
            area = -area;
        }
        let Some((xs, ys)) = texel_bounds(&p, side) else {
            continue;
        };
        let area = area as f64;
        for y in ys {
            for x in xs.clone() {
                let c = [x as i64 * ONE + HALF, y as i64 * ONE + HALF];
                let w = [
                    edge(p[1], p[2], c),
                    edge(p[2], p[0], c),
                    edge(p[0], p[1], c),
                ];
                let inside = (0..3)
                    .all(|k| w[k] > 0 || (w[k] == 0 && owns_edge(p[(k + 1) % 3], p[(k + 2) % 3])));
                if !inside {
                    continue;
                }
                let t = y * side + x;
                match hits[t] {
                    0 => {
                        let hit = Hit {
                            vertices,
                            weights: w.map(|w| w as f64 / area),
                        };
                        raster.texels[t] = Some(shade(&hit));
                        raster.covered += 1;
                    }
                    1 => raster.overlapping += 1,
                    _ => {}
                }
                hits[t] = hits[t].saturating_add(1);
            }
        }
    }
    raster
}

/// The texel columns and rows whose centres may lie in the triangle `p`, clipped to the
/// image; `None` when there are none.
fn texel_bounds(
    p: &[[i64; 2]; 3],
    side: usize,
) -> Option<(std::ops::Range<usize>, std::ops::Range<usize>)> {
    let axis = |k: usize| {
        let lo = p.iter().map(|q| q[k]).min().unwrap_or(0);
        let hi = p.iter().map(|q| q[k]).max().unwrap_or(0);
        // Centres `i * ONE + HALF` within `lo..=hi`.
        let first = (lo - HALF).div_euclid(ONE) + i64::from((lo - HALF).rem_euclid(ONE) != 0);
        let last = (hi - HALF).div_euclid(ONE);
        let first = first.max(0);
        let last = last.min(side as i64 - 1);
        (first <= last).then(|| first as usize..last as usize + 1)
    };
    Some((axis(0)?, axis(1)?))
}

/// Twice the signed area of `(a, b, c)`: positive when `c` is on the left of `a -> b` in a
/// frame whose `y` axis points down (clockwise on screen). Exact: the snapped coordinates
/// are below 2^37 in magnitude, their products below 2^75.
fn edge(a: [i64; 2], b: [i64; 2], c: [i64; 2]) -> i128 {
    let (bx, by) = (i128::from(b[0] - a[0]), i128::from(b[1] - a[1]));
    let (cx, cy) = (i128::from(c[0] - a[0]), i128::from(c[1] - a[1]));
    bx * cy - by * cx
}

/// Whether texel centres exactly on the edge `a -> b` of a positively oriented triangle
/// belong to it: the top-left rule (a left edge goes up, a top edge goes right). Of two
/// triangles sharing an edge, which they traverse in opposite directions, exactly one owns
/// it.
fn owns_edge(a: [i64; 2], b: [i64; 2]) -> bool {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    dy < 0 || (dy == 0 && dx > 0)
}
