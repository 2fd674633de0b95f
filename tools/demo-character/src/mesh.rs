//! Triangle meshes and the procedural builders the character is made of: parametric grids
//! (with smooth normals from the welded grid), swept tubes and ellipsoids.

use glam::{DQuat, DVec2, DVec3};

/// An indexed triangle mesh (counter-clockwise front faces), in `f64` until it is written.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<DVec3>,
    /// Unit vertex normals.
    pub normals: Vec<DVec3>,
    /// Texture coordinates (glTF convention: `(0, 0)` is the image's top-left).
    pub uvs: Vec<DVec2>,
    /// Three indices per triangle.
    pub indices: Vec<u32>,
}

impl Mesh {
    /// The number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// Appends `other`'s vertices and triangles.
    pub fn append(&mut self, other: &Mesh) {
        let base = self.positions.len() as u32;
        self.positions.extend_from_slice(&other.positions);
        self.normals.extend_from_slice(&other.normals);
        self.uvs.extend_from_slice(&other.uvs);
        self.indices.extend(other.indices.iter().map(|i| i + base));
    }

    /// The mesh rotated by `rotation`, then moved by `offset`.
    pub fn transformed(&self, rotation: DQuat, offset: DVec3) -> Mesh {
        Mesh {
            positions: self
                .positions
                .iter()
                .map(|&p| rotation * p + offset)
                .collect(),
            normals: self.normals.iter().map(|&n| rotation * n).collect(),
            uvs: self.uvs.clone(),
            indices: self.indices.clone(),
        }
    }

    /// The same surface seen from the other side: triangles reversed, normals negated.
    pub fn flipped(&self) -> Mesh {
        let mut m = self.clone();
        for n in &mut m.normals {
            *n = -*n;
        }
        for t in m.indices.chunks_exact_mut(3) {
            t.swap(1, 2);
        }
        m
    }

    /// Checks the invariants the writer relies on; `Err` names the problem.
    pub fn validate(&self) -> Result<(), String> {
        let n = self.positions.len();
        if self.normals.len() != n || self.uvs.len() != n {
            return Err("attribute counts differ".into());
        }
        if self.indices.len() % 3 != 0 {
            return Err("index count is not a multiple of 3".into());
        }
        if let Some(i) = self.indices.iter().find(|&&i| i as usize >= n) {
            return Err(format!("index {i} out of range ({n} vertices)"));
        }
        let finite = self
            .positions
            .iter()
            .chain(&self.normals)
            .all(|v| v.is_finite())
            && self.uvs.iter().all(|v| v.is_finite());
        if !finite {
            return Err("non-finite attribute".into());
        }
        Ok(())
    }
}

/// A parametric surface sampled on a `(cols + 1) x (rows + 1)` grid of points
/// `point(i, j)`, `i` along u (columns), `j` along v (rows). The triangles of quad `(i, j)`
/// are `(i,j) (i+1,j) (i+1,j+1)` and `(i,j) (i+1,j+1) (i,j+1)`, so the surface's front
/// side is the one from which u runs to the right and v runs up (choose the
/// parametrisation accordingly, or set `flip`).
pub struct Grid {
    /// Quads along u.
    pub cols: usize,
    /// Quads along v.
    pub rows: usize,
    /// Column `cols` is column 0 again (a closed surface around u): normals are welded
    /// across the seam (UVs are not).
    pub wrap_u: bool,
    /// Row 0 collapses to one point (a pole): its normals are welded, degenerate
    /// triangles skipped.
    pub pole_start: bool,
    /// Row `rows` collapses to one point.
    pub pole_end: bool,
    /// Reverse the triangles' winding (and normals).
    pub flip: bool,
}

impl Grid {
    /// Samples the surface and returns one mesh per part: `part(i, j)` assigns quad `(i, j)`
    /// to a part (`None` drops it). Smooth normals come from the whole grid (area-weighted
    /// triangle normals around each welded point), so parts that meet share normals.
    pub fn build(
        &self,
        parts: usize,
        point: impl Fn(usize, usize) -> DVec3,
        uv: impl Fn(usize, usize, DVec3) -> DVec2,
        part: impl Fn(usize, usize) -> Option<usize>,
    ) -> Vec<Mesh> {
        let (c, r) = (self.cols, self.rows);
        let stride = c + 1;
        let mut positions = Vec::with_capacity(stride * (r + 1));
        for j in 0..=r {
            for i in 0..=c {
                positions.push(point(i, j));
            }
        }
        // Welded key of each grid point, for the normals.
        let key = |i: usize, j: usize| -> usize {
            if (j == 0 && self.pole_start) || (j == r && self.pole_end) {
                return j * stride;
            }
            let i = if self.wrap_u && i == c { 0 } else { i };
            j * stride + i
        };
        let triangles = self.triangles();
        let mut accum = vec![DVec3::ZERO; positions.len()];
        for &(i, j, tri) in &triangles {
            let [a, b, d] = tri.map(|(di, dj)| (i + di, j + dj));
            let (pa, pb, pd) = (
                positions[a.1 * stride + a.0],
                positions[b.1 * stride + b.0],
                positions[d.1 * stride + d.0],
            );
            let n = (pb - pa).cross(pd - pa);
            for (x, y) in [a, b, d] {
                accum[key(x, y)] += n;
            }
        }
        let sign = if self.flip { -1.0 } else { 1.0 };
        let mut meshes = vec![Mesh::default(); parts];
        let mut remap = vec![vec![u32::MAX; positions.len()]; parts];
        for &(i, j, tri) in &triangles {
            let Some(p) = part(i, j) else { continue };
            let mesh = &mut meshes[p];
            let mut corner = [0u32; 3];
            for (k, &(di, dj)) in tri.iter().enumerate() {
                let (x, y) = (i + di, j + dj);
                let g = y * stride + x;
                if remap[p][g] == u32::MAX {
                    remap[p][g] = mesh.positions.len() as u32;
                    let pos = positions[g];
                    mesh.positions.push(pos);
                    mesh.normals
                        .push((accum[key(x, y)] * sign).normalize_or(DVec3::Y));
                    mesh.uvs.push(uv(x, y, pos));
                }
                corner[k] = remap[p][g];
            }
            if self.flip {
                corner.swap(1, 2);
            }
            mesh.indices.extend_from_slice(&corner);
        }
        meshes
    }

    /// Every non-degenerate triangle: quad `(i, j)` and its corners as offsets.
    #[allow(clippy::type_complexity)]
    fn triangles(&self) -> Vec<(usize, usize, [(usize, usize); 3])> {
        let mut out = Vec::with_capacity(self.cols * self.rows * 2);
        for j in 0..self.rows {
            for i in 0..self.cols {
                let lower = [(0, 0), (1, 0), (1, 1)];
                let upper = [(0, 0), (1, 1), (0, 1)];
                // At a pole the triangle with two corners on the pole row is degenerate.
                if !(j == 0 && self.pole_start) {
                    out.push((i, j, lower));
                }
                if !(j + 1 == self.rows && self.pole_end) {
                    out.push((i, j, upper));
                }
            }
        }
        out
    }

    /// [`build`](Self::build) with a single part holding every quad.
    pub fn build_one(
        &self,
        point: impl Fn(usize, usize) -> DVec3,
        uv: impl Fn(usize, usize, DVec3) -> DVec2,
    ) -> Mesh {
        self.build(1, point, uv, |_, _| Some(0)).remove(0)
    }
}

/// An ellipsoid of semi-axes `radii` at the origin, `cols` segments around Y and `rows`
/// from the bottom pole to the top one; UVs are a front (+Z) planar projection mapping the
/// ellipse `x/rx, y/ry` in `[-1, 1]` to `[0, 1]` (v down).
pub fn ellipsoid(radii: DVec3, cols: usize, rows: usize) -> Mesh {
    let grid = Grid {
        cols,
        rows,
        wrap_u: true,
        pole_start: true,
        pole_end: true,
        flip: false,
    };
    let point = |i: usize, j: usize| {
        let theta = std::f64::consts::TAU * i as f64 / cols as f64;
        let phi = -std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * j as f64 / rows as f64;
        let (cp, sp) = pole_safe(phi, j, rows);
        DVec3::new(
            radii.x * cp * crate::math::sin(theta),
            radii.y * sp,
            radii.z * cp * crate::math::cos(theta),
        )
    };
    grid.build_one(point, |_, _, p| {
        DVec2::new(0.5 + p.x / (2.0 * radii.x), 0.5 - p.y / (2.0 * radii.y))
    })
}

/// `(cos phi, sin phi)` with exact values at the poles (`j == 0` or `j == rows`), so pole
/// rows collapse to a single point.
pub fn pole_safe(phi: f64, j: usize, rows: usize) -> (f64, f64) {
    if j == 0 {
        (0.0, -1.0)
    } else if j == rows {
        (0.0, 1.0)
    } else {
        (crate::math::cos(phi), crate::math::sin(phi))
    }
}

/// One sample of a swept tube's spine.
#[derive(Clone, Copy, Debug)]
pub struct SpineSample {
    /// Centre of the cross-section.
    pub center: DVec3,
    /// Unit direction of the cross-section's width (the tube's flat side spans it).
    pub side: DVec3,
    /// Unit direction of the cross-section's thickness.
    pub up: DVec3,
    /// Full width.
    pub width: f64,
    /// Full thickness.
    pub thickness: f64,
    /// Texture coordinate v of this ring.
    pub v: f64,
}

/// A tube with an elliptical cross-section swept along `spine` (at least 2 samples), closed
/// by a point at each end (the first and last samples' centres). `segments` points around;
/// u runs from `u0` to `u0 + du` around the section (starting at `+side`, turning towards
/// `+up`). The front side faces outwards when `side x up` points along the spine.
pub fn tube(spine: &[SpineSample], segments: usize, u0: f64, du: f64) -> Mesh {
    assert!(spine.len() >= 2 && segments >= 3);
    // Rows: start pole, the spine rings, end pole.
    let rows = spine.len() + 1;
    let grid = Grid {
        cols: segments,
        rows,
        wrap_u: true,
        pole_start: true,
        pole_end: true,
        flip: false,
    };
    let ring = |i: usize, s: &SpineSample| {
        let a = std::f64::consts::TAU * i as f64 / segments as f64;
        s.center
            + s.side * (0.5 * s.width * crate::math::cos(a))
            + s.up * (0.5 * s.thickness * crate::math::sin(a))
    };
    let point = |i: usize, j: usize| {
        if j == 0 {
            spine[0].center
        } else if j == rows {
            spine[spine.len() - 1].center
        } else {
            ring(i, &spine[j - 1])
        }
    };
    let v_of = |j: usize| spine[j.saturating_sub(1).min(spine.len() - 1)].v;
    grid.build_one(point, |i, j, _| {
        DVec2::new(u0 + du * i as f64 / segments as f64, v_of(j))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ellipsoid_normals_point_out_and_triangles_face_out() {
        let m = ellipsoid(DVec3::new(1.0, 2.0, 0.5), 16, 8);
        m.validate().unwrap();
        for (p, n) in m.positions.iter().zip(&m.normals) {
            assert!(p.dot(*n) > 0.0, "normal at {p} points in");
        }
        for t in m.indices.chunks_exact(3) {
            let [a, b, c] = [0, 1, 2].map(|k| m.positions[t[k] as usize]);
            let n = (b - a).cross(c - a);
            assert!(n.length() > 0.0, "degenerate triangle");
            assert!(n.dot((a + b + c) / 3.0) > 0.0, "triangle faces in");
        }
        // 16 * 8 quads, minus one triangle per quad on each pole row.
        assert_eq!(m.triangle_count(), 16 * 8 * 2 - 2 * 16);
    }

    #[test]
    fn tube_faces_out() {
        let spine: Vec<SpineSample> = (0..5)
            .map(|k| SpineSample {
                center: DVec3::new(0.0, -(k as f64), 0.0),
                side: DVec3::X,
                up: DVec3::Z,
                width: 1.0,
                thickness: 0.5,
                v: k as f64 / 4.0,
            })
            .collect();
        let m = tube(&spine, 8, 0.0, 1.0);
        m.validate().unwrap();
        for t in m.indices.chunks_exact(3) {
            let [a, b, c] = [0, 1, 2].map(|k| m.positions[t[k] as usize]);
            let n = (b - a).cross(c - a);
            let centre = (a + b + c) / 3.0;
            let axis = DVec3::new(0.0, centre.y, 0.0);
            if n.length() > 1e-12 && (centre - axis).length() > 1e-9 {
                assert!(n.dot(centre - axis) >= 0.0, "triangle faces in at {centre}");
            }
        }
    }
}
