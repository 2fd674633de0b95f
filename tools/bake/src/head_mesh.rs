//! The inputs of the mesh bakers: a triangle mesh in head space and the ellipsoid that
//! stands in for the head, with their validation.

use glam::DVec3;

use crate::uv_raster::UV_LIMIT;
use crate::BakeError;

/// Triangles of a face (or of the hair) in head space: `+x` = the head's right (`R`),
/// `+y` = up, `+z` = the head's front (`F`); metres.
///
/// Every vertex has a position, a normal and a texture coordinate. Texture coordinates
/// follow the glTF convention: `(0, 0)` is the top-left corner of the image, `v` grows
/// downwards, so `v = 0` is the top row. They may lie outside `0..=1` (as far as
/// `±65536`); only the part of a triangle inside the unit square is baked.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HeadSpaceMesh {
    /// Vertex positions in head space, metres.
    pub positions: Vec<[f32; 3]>,
    /// Vertex normals in head space, one per position; they need not be unit length.
    pub normals: Vec<[f32; 3]>,
    /// Vertex texture coordinates `(u, v)`, one per position, `v = 0` the top row.
    pub uvs: Vec<[f32; 2]>,
    /// Three vertex indices per triangle.
    pub indices: Vec<u32>,
}

/// An ellipsoid standing in for the head: its centre and semi-axes in head space, metres.
///
/// The face baker bends the face's normals towards the ellipsoid's (which gives the smooth,
/// nose-free shadow edge toon faces want); the hair baker measures polar angles from its
/// centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeadProxy {
    /// The centre in head space.
    pub centre: [f32; 3],
    /// The semi-axes along `x` (right), `y` (up) and `z` (front); each finite and `> 0`.
    pub radii: [f32; 3],
}

impl HeadProxy {
    /// A proxy from a face mesh's bounds (over all its positions): with `w` and `h` the
    /// width (along `x`) and height (along `y`) of the bounding box, the centre's `x` and `y`
    /// are the box's centre, its `z` is the box's front (`max z`) minus `w / 2`, and the
    /// radii are `(w / 2, h / 2, w / 2)`: a head as wide as the face and as deep as it is
    /// wide, whose front touches the face's front.
    ///
    /// `None` for a mesh without positions, with a position that is not finite, or whose
    /// width or height is 0.
    pub fn from_face_bounds(mesh: &HeadSpaceMesh) -> Option<HeadProxy> {
        let first = *mesh.positions.first()?;
        let (mut lo, mut hi) = (first, first);
        for p in &mesh.positions {
            if !p.iter().all(|c| c.is_finite()) {
                return None;
            }
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        let (w, h) = (hi[0] - lo[0], hi[1] - lo[1]);
        let proxy = HeadProxy {
            centre: [lo[0] + w / 2.0, lo[1] + h / 2.0, hi[2] - w / 2.0],
            radii: [w / 2.0, h / 2.0, w / 2.0],
        };
        proxy.check().is_ok().then_some(proxy)
    }

    /// The ellipsoid's outward unit normal at the level surface through `p`:
    /// `normalize((p - centre) / radii²)`; zero at the centre itself.
    pub fn normal_at(&self, p: [f32; 3]) -> [f32; 3] {
        self.normal_at_f64(dvec(p)).as_vec3().to_array()
    }

    pub(crate) fn normal_at_f64(&self, p: DVec3) -> DVec3 {
        let r = dvec(self.radii);
        ((p - dvec(self.centre)) / (r * r)).normalize_or_zero()
    }

    /// Errors unless the centre is finite and every radius finite and `> 0`.
    pub(crate) fn check(&self) -> Result<(), BakeError> {
        if !self.centre.iter().all(|c| c.is_finite()) {
            return Err(BakeError::mesh(
                PROXY,
                format!("centre {:?} is not finite", self.centre),
            ));
        }
        if !self.radii.iter().all(|r| r.is_finite() && *r > 0.0) {
            return Err(BakeError::mesh(
                PROXY,
                format!("radii {:?}: each must be a finite number > 0", self.radii),
            ));
        }
        Ok(())
    }
}

/// The name of the head proxy in error messages.
const PROXY: &str = "head proxy";

/// The vector of three `f32`s, in f64.
pub(crate) fn dvec(v: [f32; 3]) -> DVec3 {
    DVec3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2]))
}

/// Errors, naming `name` and the offending field and element, unless every vertex has a
/// normal and a texture coordinate, the index count is a multiple of 3, every index is in
/// range, every number is finite and every texture coordinate within `±65536`.
pub(crate) fn check_mesh(mesh: &HeadSpaceMesh, name: &str) -> Result<(), BakeError> {
    let count = mesh.positions.len();
    let bad = |message: String| Err(BakeError::mesh(name, message));
    if mesh.normals.len() != count {
        return bad(format!(
            "{} normals for {count} positions: need one normal per position",
            mesh.normals.len()
        ));
    }
    if mesh.uvs.len() != count {
        return bad(format!(
            "{} uvs for {count} positions: need one uv per position",
            mesh.uvs.len()
        ));
    }
    if mesh.indices.len() % 3 != 0 {
        return bad(format!(
            "{} indices is not a multiple of 3 (three per triangle)",
            mesh.indices.len()
        ));
    }
    if let Some((i, index)) = mesh
        .indices
        .iter()
        .enumerate()
        .find(|(_, &index)| index as usize >= count)
    {
        return bad(format!(
            "indices[{i}] = {index} is out of range: the mesh has {count} positions"
        ));
    }
    let not_finite = |v: &[f32]| !v.iter().all(|c| c.is_finite());
    if let Some(i) = mesh.positions.iter().position(|p| not_finite(p)) {
        return bad(format!(
            "positions[{i}] = {:?} is not finite",
            mesh.positions[i]
        ));
    }
    if let Some(i) = mesh.normals.iter().position(|n| not_finite(n)) {
        return bad(format!(
            "normals[{i}] = {:?} is not finite",
            mesh.normals[i]
        ));
    }
    if let Some(i) = mesh
        .uvs
        .iter()
        .position(|uv| not_finite(uv) || uv.iter().any(|c| c.abs() > UV_LIMIT))
    {
        return bad(format!(
            "uvs[{i}] = {:?}: each coordinate must be a finite number within ±{UV_LIMIT}",
            mesh.uvs[i]
        ));
    }
    Ok(())
}
