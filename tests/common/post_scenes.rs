//! Purpose-built scenes for the post-pass tests.
#![allow(dead_code)]

use glam::{Mat4, Vec3, Vec4};
use sumi_gbuffer::scene::{Aabb, Material, Primitive, ToonMaterial, ToonModel, Vertex};

/// A toon material of `model` with base colour `color`, outline colour `line` and outline
/// width `width` (pixels at 1080p).
pub fn toon(name: &str, model: ToonModel, color: Vec3, line: Vec3, width: f32) -> Material {
    let mut t = ToonMaterial::new(model);
    t.outline_color = line;
    t.outline_width = width;
    Material {
        name: name.into(),
        base_color_factor: color.extend(1.0),
        toon: Some(t),
        ..Material::default()
    }
}

/// An unlit material (colour shows as is), no outline.
pub fn unlit(name: &str, color: Vec3) -> Material {
    Material {
        name: name.into(),
        base_color_factor: Vec4::from((color, 1.0)),
        unlit: true,
        ..Material::default()
    }
}

fn primitive(name: &str, vertices: Vec<Vertex>, indices: Vec<u32>, material: usize) -> Primitive {
    let mut bounds = Aabb::EMPTY;
    for v in &vertices {
        bounds.add_point(Vec3::from(v.position));
    }
    Primitive {
        name: name.into(),
        vertices,
        indices,
        material,
        bounds,
        ..Primitive::default()
    }
}

/// A flat-shaded cube (24 vertices, one normal per face: split normals on every edge) of
/// half size `half`, transformed by `transform`.
pub fn cube(name: &str, half: f32, transform: Mat4, material: usize) -> Primitive {
    let faces = [
        (Vec3::X, Vec3::Y),
        (Vec3::NEG_X, Vec3::Y),
        (Vec3::Y, Vec3::Z),
        (Vec3::NEG_Y, Vec3::Z),
        (Vec3::Z, Vec3::Y),
        (Vec3::NEG_Z, Vec3::Y),
    ];
    let normal_matrix = glam::Mat3::from_mat4(transform).inverse().transpose();
    let mut vertices = Vec::new();
    let mut indices = Vec::new();
    for (n, up) in faces {
        let right = up.cross(n);
        let base = vertices.len() as u32;
        for (su, sv) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            let p = (n + right * su + up * sv) * half;
            vertices.push(Vertex {
                position: transform.transform_point3(p).to_array(),
                normal: (normal_matrix * n).normalize().to_array(),
                tangent: transform
                    .transform_vector3(right)
                    .normalize()
                    .extend(1.0)
                    .to_array(),
                uv0: [(su + 1.0) * 0.5, (1.0 - sv) * 0.5],
                uv1: [(su + 1.0) * 0.5, (1.0 - sv) * 0.5],
                color: [1.0; 4],
            });
        }
        indices.extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
    }
    primitive(name, vertices, indices, material)
}

/// A horizontal plane at height `y` spanning `half` around the origin in x and z, facing +Y.
pub fn floor(name: &str, y: f32, half: f32, material: usize) -> Primitive {
    let corners = [(-1.0, 1.0), (1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)];
    let vertices = corners
        .iter()
        .map(|&(sx, sz)| Vertex {
            position: [sx * half, y, sz * half],
            normal: [0.0, 1.0, 0.0],
            tangent: [1.0, 0.0, 0.0, 1.0],
            uv0: [(sx + 1.0) * 0.5, (sz + 1.0) * 0.5],
            uv1: [(sx + 1.0) * 0.5, (sz + 1.0) * 0.5],
            color: [1.0; 4],
        })
        .collect();
    primitive(name, vertices, vec![0, 1, 2, 0, 2, 3], material)
}

/// The convex hull (counter-clockwise) of 2D points.
pub fn convex_hull(mut points: Vec<(f32, f32)>) -> Vec<(f32, f32)> {
    points.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let cross = |o: (f32, f32), a: (f32, f32), b: (f32, f32)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut hull: Vec<(f32, f32)> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &(f32, f32)>> = if pass == 0 {
            Box::new(points.iter())
        } else {
            Box::new(points.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// Distance from `p` to the boundary of `polygon`, negative inside (convex, any winding).
pub fn polygon_distance(polygon: &[(f32, f32)], p: (f32, f32)) -> f32 {
    let mut best = f32::MAX;
    let mut inside = true;
    let mut sign = 0.0f32;
    for i in 0..polygon.len() {
        let a = polygon[i];
        let b = polygon[(i + 1) % polygon.len()];
        let (ex, ey) = (b.0 - a.0, b.1 - a.1);
        let (px, py) = (p.0 - a.0, p.1 - a.1);
        let t = ((px * ex + py * ey) / (ex * ex + ey * ey)).clamp(0.0, 1.0);
        let (dx, dy) = (px - ex * t, py - ey * t);
        best = best.min((dx * dx + dy * dy).sqrt());
        let c = ex * py - ey * px;
        if sign == 0.0 {
            sign = c.signum();
        } else if c.signum() != sign && c != 0.0 {
            inside = false;
        }
    }
    if inside {
        -best
    } else {
        best
    }
}

/// The perimeter of a polygon.
pub fn perimeter(polygon: &[(f32, f32)]) -> f32 {
    (0..polygon.len())
        .map(|i| {
            let a = polygon[i];
            let b = polygon[(i + 1) % polygon.len()];
            ((b.0 - a.0).powi(2) + (b.1 - a.1).powi(2)).sqrt()
        })
        .sum()
}
