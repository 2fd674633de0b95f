//! Vertex data and bounds.

use glam::{Mat4, Vec3};

/// One vertex as the base pass reads it (72 bytes, interleaved).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[repr(C)]
pub struct Vertex {
    /// Object-space position.
    pub position: [f32; 3],
    /// Object-space unit normal (generated from faces when the file has none).
    pub normal: [f32; 3],
    /// Object-space tangent, w = bitangent sign (generated when a normal map needs it).
    pub tangent: [f32; 4],
    /// First texture coordinate set.
    pub uv0: [f32; 2],
    /// Second texture coordinate set (copy of `uv0` when absent).
    pub uv1: [f32; 2],
    /// Linear vertex colour (white when absent).
    pub color: [f32; 4],
}

impl Vertex {
    /// The vertex as bytes, for upload.
    pub fn slice_bytes(vertices: &[Vertex]) -> &[u8] {
        // SAFETY: Vertex is repr(C), made of f32 only, with no padding.
        unsafe {
            std::slice::from_raw_parts(
                vertices.as_ptr().cast::<u8>(),
                std::mem::size_of_val(vertices),
            )
        }
    }
}

/// One drawable piece of geometry with one material (a glTF mesh primitive, triangles).
#[derive(Debug, Clone, Default)]
pub struct Primitive {
    /// Where it came from, e.g. "mesh 3 (Body) primitive 1".
    pub name: String,
    /// Vertices.
    pub vertices: Vec<Vertex>,
    /// Triangle-list indices into `vertices` (strips and fans are converted), all checked
    /// to be in range.
    pub indices: Vec<u32>,
    /// Index into `Scene::materials`.
    pub material: usize,
    /// Object-space bounds (rest pose).
    pub bounds: Aabb,
    /// Joint influences when the primitive is skinned (one per vertex).
    pub skin: Option<crate::scene::SkinWeights>,
    /// Morph targets (the same count for every primitive of a mesh).
    pub targets: Vec<crate::scene::MorphTarget>,
}

/// An axis-aligned box; empty when `min > max`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    /// Smallest corner.
    pub min: Vec3,
    /// Largest corner.
    pub max: Vec3,
}

impl Default for Aabb {
    fn default() -> Self {
        Aabb::EMPTY
    }
}

impl Aabb {
    /// The empty box.
    pub const EMPTY: Aabb = Aabb {
        min: Vec3::splat(f32::INFINITY),
        max: Vec3::splat(f32::NEG_INFINITY),
    };

    /// Whether it holds no point.
    pub fn is_empty(&self) -> bool {
        self.min.cmpgt(self.max).any()
    }

    /// Grows the box to hold `p`.
    pub fn add_point(&mut self, p: Vec3) {
        self.min = self.min.min(p);
        self.max = self.max.max(p);
    }

    /// The union of two boxes.
    pub fn union(&self, other: &Aabb) -> Aabb {
        Aabb {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }

    /// The box holding this one after `m`.
    pub fn transformed(&self, m: &Mat4) -> Aabb {
        let mut out = Aabb::EMPTY;
        if self.is_empty() {
            return out;
        }
        for i in 0..8 {
            let c = Vec3::new(
                if i & 1 == 0 { self.min.x } else { self.max.x },
                if i & 2 == 0 { self.min.y } else { self.max.y },
                if i & 4 == 0 { self.min.z } else { self.max.z },
            );
            out.add_point(m.transform_point3(c));
        }
        out
    }

    /// The centre.
    pub fn center(&self) -> Vec3 {
        (self.min + self.max) * 0.5
    }

    /// Half the diagonal.
    pub fn radius(&self) -> f32 {
        (self.max - self.min).length() * 0.5
    }
}
