//! Sphere patches in head space, the test meshes of the mesh bakers.

use sumi_bake::face_mesh::HeadSpaceMesh;
use sumi_bake::BakeError;

/// The message of a mesh bake that must fail on bad input (a mesh or an options error).
pub fn bake_error<T>(result: Result<T, BakeError>) -> String {
    match result {
        Ok(_) => panic!("baked a bad input"),
        Err(e) => {
            assert!(
                matches!(e, BakeError::Mesh { .. } | BakeError::InvalidOptions(_)),
                "{e:?}"
            );
            e.to_string()
        }
    }
}

/// A patch of the sphere of radius `radius` centred at the origin, around the pole `pole`,
/// out to the polar angle `max_polar_deg`, on a grid of `rings` rings of `segments` vertices
/// (plus the pole). A point at polar angle `a` and azimuth `phi` is
/// `radius * (sin a cos phi * east + sin a sin phi * north + cos a * pole)`; the normals are
/// the sphere's, the uvs `uv(position)`.
pub struct Patch {
    pub pole: [f64; 3],
    pub east: [f64; 3],
    pub north: [f64; 3],
    pub radius: f64,
    pub max_polar_deg: f64,
    pub rings: u32,
    pub segments: u32,
}

impl Patch {
    pub fn mesh(&self, uv: impl Fn([f64; 3]) -> [f64; 2]) -> HeadSpaceMesh {
        let mut mesh = HeadSpaceMesh::default();
        let mut push = |dir: [f64; 3]| {
            let p = dir.map(|c| c * self.radius);
            mesh.positions.push(p.map(|c| c as f32));
            mesh.normals.push(dir.map(|c| c as f32));
            mesh.uvs.push(uv(p).map(|c| c as f32));
        };
        push(self.pole);
        for j in 1..=self.rings {
            let a = (self.max_polar_deg * f64::from(j) / f64::from(self.rings)).to_radians();
            for k in 0..self.segments {
                let phi = std::f64::consts::TAU * f64::from(k) / f64::from(self.segments);
                let (e, n, p) = (a.sin() * phi.cos(), a.sin() * phi.sin(), a.cos());
                push([0, 1, 2].map(|i| e * self.east[i] + n * self.north[i] + p * self.pole[i]));
            }
        }
        let s = self.segments;
        let v = |j: u32, k: u32| 1 + (j - 1) * s + k % s;
        for k in 0..s {
            mesh.indices.extend([0, v(1, k), v(1, k + 1)]);
            for j in 1..self.rings {
                let (a, b, c, d) = (v(j, k), v(j + 1, k), v(j + 1, k + 1), v(j, k + 1));
                mesh.indices.extend([a, b, c, a, c, d]);
            }
        }
        mesh
    }
}

/// The mesh mirrored in `x` (positions and normals), with the same uvs and triangles.
pub fn mirrored_x(mesh: &HeadSpaceMesh) -> HeadSpaceMesh {
    let flip = |v: &[f32; 3]| [-v[0], v[1], v[2]];
    HeadSpaceMesh {
        positions: mesh.positions.iter().map(flip).collect(),
        normals: mesh.normals.iter().map(flip).collect(),
        uvs: mesh.uvs.clone(),
        indices: mesh.indices.clone(),
    }
}

/// The centre of texel `(x, y)` of a `size x size` image in uv space.
pub fn texel_uv(x: u32, y: u32, size: u32) -> (f64, f64) {
    (
        (f64::from(x) + 0.5) / f64::from(size),
        (f64::from(y) + 0.5) / f64::from(size),
    )
}
