//! Generated normals and tangents for primitives that lack them.

use crate::scene::Vertex;
use glam::{Vec2, Vec3};

/// Flat normals, as the glTF spec asks when NORMAL is absent: the primitive is un-indexed
/// (each triangle gets its own three vertices) and every vertex takes its face's normal.
/// Degenerate triangles get +Z.
pub(crate) fn flat_normals(vertices: &mut Vec<Vertex>, indices: &mut Vec<u32>) {
    let mut flat: Vec<Vertex> = indices
        .iter()
        .filter_map(|&i| vertices.get(i as usize).copied())
        .collect();
    for tri in flat.chunks_exact_mut(3) {
        let [a, b, c] = [0, 1, 2].map(|k| Vec3::from_array(tri[k].position));
        let n = (b - a).cross(c - a).normalize_or(Vec3::Z).to_array();
        for v in tri.iter_mut() {
            v.normal = n;
        }
    }
    *indices = (0..flat.len() as u32).collect();
    *vertices = flat;
}

fn uv(v: &Vertex, set: u32) -> Vec2 {
    Vec2::from_array(if set == 1 { v.uv1 } else { v.uv0 })
}

/// Tangents from UV derivatives (Lengyel's method), for a normal map on UV set `uv_set`.
///
/// For each triangle with edges `e1 = p1 - p0`, `e2 = p2 - p0` and UV deltas
/// `(du1, dv1)`, `(du2, dv2)`, the object-space derivatives `T = dp/du` and `dp/dv` solve
/// `e1 = du1 T + dv1 dp/dv`, `e2 = du2 T + dv2 dp/dv`:
/// `T = (dv2 e1 - dv1 e2) / det`, `dp/dv = (du1 e2 - du2 e1) / det`,
/// `det = du1 dv2 - du2 dv1`. glTF's v axis points down the image while a normal map's green
/// channel points up it, so the bitangent is `B = -dp/dv` (this matches MikkTSpace tangents
/// exported to glTF and the glTF sample viewer's derivative tangents: an upright, unmirrored
/// mapping gets `w = +1`). `T` and `B` are summed into the triangle's three vertices
/// (triangles with a degenerate UV mapping are skipped). Per vertex, `T` is then
/// Gram-Schmidt orthonormalised against the normal, and `w = sign(dot(cross(N, T), B))` is
/// the handedness, so that `bitangent = cross(N, T) * w` as glTF defines it. A vertex with no
/// usable tangent gets any unit vector orthogonal to its normal.
pub(crate) fn generate_tangents(vertices: &mut [Vertex], indices: &[u32], uv_set: u32) {
    let mut t_sum = vec![Vec3::ZERO; vertices.len()];
    let mut b_sum = vec![Vec3::ZERO; vertices.len()];
    for tri in indices.chunks_exact(3) {
        let [i0, i1, i2] = [tri[0], tri[1], tri[2]].map(|i| i as usize);
        let (Some(v0), Some(v1), Some(v2)) = (vertices.get(i0), vertices.get(i1), vertices.get(i2))
        else {
            continue;
        };
        let p0 = Vec3::from_array(v0.position);
        let e1 = Vec3::from_array(v1.position) - p0;
        let e2 = Vec3::from_array(v2.position) - p0;
        let d1 = uv(v1, uv_set) - uv(v0, uv_set);
        let d2 = uv(v2, uv_set) - uv(v0, uv_set);
        let det = d1.x * d2.y - d2.x * d1.y;
        if det.abs() < 1e-12 || !det.is_finite() {
            continue;
        }
        let t = (e1 * d2.y - e2 * d1.y) / det;
        // B = -dp/dv: towards the top of the image.
        let b = (e1 * d2.x - e2 * d1.x) / det;
        if !t.is_finite() || !b.is_finite() {
            continue;
        }
        for i in [i0, i1, i2] {
            t_sum[i] += t;
            b_sum[i] += b;
        }
    }
    for ((v, t), b) in vertices.iter_mut().zip(t_sum).zip(b_sum) {
        let n = Vec3::from_array(v.normal);
        let t = (t - n * n.dot(t)).normalize_or_zero();
        let t = if t == Vec3::ZERO {
            n.any_orthonormal_vector()
        } else {
            t
        };
        let w = if n.cross(t).dot(b) < 0.0 { -1.0 } else { 1.0 };
        v.tangent = [t.x, t.y, t.z, w];
    }
}

/// Any unit tangent orthogonal to each normal (w = 1), for primitives without a normal map,
/// so that no shader ever normalises a zero vector.
pub(crate) fn fallback_tangents(vertices: &mut [Vertex]) {
    for v in vertices {
        let t = Vec3::from_array(v.normal).any_orthonormal_vector();
        v.tangent = [t.x, t.y, t.z, 1.0];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn vertex(p: [f32; 3], uv: [f32; 2]) -> Vertex {
        Vertex {
            position: p,
            normal: [0.0, 0.0, 1.0],
            uv0: uv,
            uv1: uv,
            ..Vertex::default()
        }
    }

    #[test]
    fn tangent_follows_u_and_handedness_follows_v() {
        // An upright image: u grows along +X, v grows along -Y (glTF images are top-down),
        // so B = -dp/dv = +Y = cross(N, T) and w = +1.
        let mut v = vec![
            vertex([0.0, 0.0, 0.0], [0.0, 1.0]),
            vertex([1.0, 0.0, 0.0], [1.0, 1.0]),
            vertex([0.0, 1.0, 0.0], [0.0, 0.0]),
        ];
        generate_tangents(&mut v, &[0, 1, 2], 0);
        for v in &v {
            assert!((Vec3::from_slice(&v.tangent[..3]) - Vec3::X).length() < 1e-5);
            assert_eq!(v.tangent[3], 1.0);
        }
        // Mirrored v: w flips.
        let mut m = vec![
            vertex([0.0, 0.0, 0.0], [0.0, 0.0]),
            vertex([1.0, 0.0, 0.0], [1.0, 0.0]),
            vertex([0.0, 1.0, 0.0], [0.0, 1.0]),
        ];
        generate_tangents(&mut m, &[0, 1, 2], 1);
        assert_eq!(m[0].tangent[3], -1.0);
    }

    #[test]
    fn degenerate_uvs_still_give_unit_orthogonal_tangents() {
        let mut v = vec![
            vertex([0.0, 0.0, 0.0], [0.5, 0.5]),
            vertex([1.0, 0.0, 0.0], [0.5, 0.5]),
            vertex([0.0, 1.0, 0.0], [0.5, 0.5]),
        ];
        generate_tangents(&mut v, &[0, 1, 2], 0);
        for v in &v {
            let t = Vec3::from_slice(&v.tangent[..3]);
            assert!((t.length() - 1.0).abs() < 1e-5);
            assert!(t.dot(Vec3::Z).abs() < 1e-5);
        }
    }
}
