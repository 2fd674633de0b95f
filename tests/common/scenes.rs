//! Small scenes built in code for the G-buffer tests.
#![allow(dead_code)]

use glam::{Mat4, Vec3};
use sumi_gbuffer::scene::{
    Aabb, ImageData, Instance, Material, Node, Primitive, SamplerInfo, Scene, Texture, Trs, Vertex,
};

/// An axis-aligned quad facing +Z (counter-clockwise seen from +Z), centred at `center`
/// with half sizes `half`, UV (0,0) at its top-left.
pub fn quad(name: &str, center: Vec3, half: [f32; 2], material: usize) -> Primitive {
    let corners = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)];
    let mut bounds = Aabb::EMPTY;
    let vertices = corners
        .iter()
        .map(|&(sx, sy)| {
            let p = center + Vec3::new(sx * half[0], sy * half[1], 0.0);
            bounds.add_point(p);
            Vertex {
                position: p.to_array(),
                normal: [0.0, 0.0, 1.0],
                tangent: [1.0, 0.0, 0.0, 1.0],
                uv0: [(sx + 1.0) * 0.5, 1.0 - (sy + 1.0) * 0.5],
                uv1: [(sx + 1.0) * 0.5, 1.0 - (sy + 1.0) * 0.5],
                color: [1.0; 4],
            }
        })
        .collect();
    Primitive {
        name: name.into(),
        vertices,
        indices: vec![0, 1, 2, 0, 2, 3],
        material,
        bounds,
        ..Primitive::default()
    }
}

/// A scene of `primitives` under one identity node, with `materials` and `images` (one
/// texture per image, default sampler).
pub fn scene_of(
    primitives: Vec<Primitive>,
    materials: Vec<Material>,
    images: Vec<ImageData>,
) -> Scene {
    let node = Node {
        name: "root".into(),
        parent: None,
        local: Mat4::IDENTITY,
        world: Mat4::IDENTITY,
        rest: Trs::IDENTITY,
        mesh: None,
        skin: None,
        weights: Vec::new(),
        children: Vec::new(),
    };
    let bounds = primitives
        .iter()
        .fold(Aabb::EMPTY, |b, p| b.union(&p.bounds));
    Scene {
        instances: (0..primitives.len())
            .map(|primitive| Instance {
                primitive,
                node: 0,
                world: Mat4::IDENTITY,
                skin: None,
            })
            .collect(),
        primitives,
        nodes: vec![node],
        materials,
        textures: (0..images.len())
            .map(|image| Texture {
                image,
                sampler: SamplerInfo::default(),
            })
            .collect(),
        images,
        bounds,
        ..Scene::default()
    }
}

/// A `width` x `height` image whose red channel is a left-to-right ramp 0..255.
pub fn horizontal_ramp(name: &str, width: u32, height: u32) -> ImageData {
    let rgba8 = (0..height)
        .flat_map(|_| {
            (0..width).flat_map(move |x| {
                let v = (x * 255 / (width - 1).max(1)) as u8;
                [v, v, v, 255]
            })
        })
        .collect();
    ImageData {
        name: name.into(),
        width,
        height,
        rgba8,
    }
}

/// A UV sphere of `radius` at `center` (`rings` x `segments`), outward normals, UVs with
/// u around (0 at -Z... increasing counter-clockwise seen from +Y) and v from the top.
pub fn sphere(
    name: &str,
    center: Vec3,
    radius: f32,
    rings: u32,
    segments: u32,
    material: usize,
) -> Primitive {
    let mut vertices = Vec::new();
    let mut bounds = Aabb::EMPTY;
    for r in 0..=rings {
        let theta = std::f32::consts::PI * r as f32 / rings as f32;
        for s in 0..=segments {
            let phi = std::f32::consts::TAU * s as f32 / segments as f32;
            let n = Vec3::new(
                theta.sin() * phi.sin(),
                theta.cos(),
                theta.sin() * phi.cos(),
            );
            let p = center + n * radius;
            bounds.add_point(p);
            let tangent = Vec3::new(phi.cos(), 0.0, -phi.sin());
            vertices.push(Vertex {
                position: p.to_array(),
                normal: n.to_array(),
                tangent: tangent.extend(1.0).to_array(),
                uv0: [s as f32 / segments as f32, r as f32 / rings as f32],
                uv1: [s as f32 / segments as f32, r as f32 / rings as f32],
                color: [1.0; 4],
            });
        }
    }
    let mut indices = Vec::new();
    let row = segments + 1;
    for r in 0..rings {
        for s in 0..segments {
            let (a, b) = (r * row + s, (r + 1) * row + s);
            indices.extend_from_slice(&[a, b, b + 1, a, b + 1, a + 1]);
        }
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
