//! A material's triangles in the rest pose (skinning applied, morphs at zero), in world or
//! head space: what the role inference measures and the face and hair bakers rasterise.

use super::head_frame::HeadFrame;
use crate::scene::{Instance, Scene};
use glam::{Mat4, Vec3};

/// Triangles of one material: positions and normals in head space, the first UV set.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct HeadSpaceTriangles {
    /// Positions: +x the head's right, +y up, +z the head's front (metres).
    pub positions: Vec<[f32; 3]>,
    /// Unit normals, same axes.
    pub normals: Vec<[f32; 3]>,
    /// UV set 0 (v down, as glTF).
    pub uvs: Vec<[f32; 2]>,
    /// Triangle list.
    pub indices: Vec<u32>,
}

/// Which vertices of `primitive` its indices use.
pub(super) fn used_vertices(primitive: &crate::scene::Primitive) -> Vec<bool> {
    let mut used = vec![false; primitive.vertices.len()];
    for &i in &primitive.indices {
        if let Some(u) = used.get_mut(i as usize) {
            *u = true;
        }
    }
    used
}

/// The rest-pose world position and normal of every vertex of `instance`.
pub fn rest_vertices(scene: &Scene, instance: &Instance) -> Vec<(Vec3, Vec3)> {
    let primitive = &scene.primitives[instance.primitive];
    let skin = instance
        .skin
        .and_then(|s| scene.skins.get(s))
        .zip(primitive.skin.as_ref());
    match skin {
        Some((skin, weights)) => {
            let joints: Vec<Mat4> = skin
                .joints
                .iter()
                .zip(&skin.inverse_bind)
                .map(|(&node, ibm)| scene.nodes[node].world * *ibm)
                .collect();
            primitive
                .vertices
                .iter()
                .enumerate()
                .map(|(i, v)| {
                    let mut m = Mat4::ZERO;
                    for (j, w) in weights.joints[i].iter().zip(weights.weights[i]) {
                        if let Some(joint) = joints.get(*j as usize) {
                            m += *joint * w;
                        }
                    }
                    transform(&m, v.position, v.normal)
                })
                .collect()
        }
        None => primitive
            .vertices
            .iter()
            .map(|v| transform(&instance.world, v.position, v.normal))
            .collect(),
    }
}

fn transform(m: &Mat4, position: [f32; 3], normal: [f32; 3]) -> (Vec3, Vec3) {
    let p = m.transform_point3(Vec3::from(position));
    let n = m
        .inverse()
        .transpose()
        .transform_vector3(Vec3::from(normal))
        .normalize_or_zero();
    (p, n)
}

/// Every triangle drawn with `material`, in the rest pose, in the head space of `head`.
pub fn head_space_triangles(
    scene: &Scene,
    material: usize,
    head: &HeadFrame,
) -> HeadSpaceTriangles {
    let mut out = HeadSpaceTriangles::default();
    for instance in &scene.instances {
        let primitive = &scene.primitives[instance.primitive];
        if primitive.material != material {
            continue;
        }
        // Primitives may share one vertex buffer: keep only the vertices the indices use.
        let mut remap = vec![u32::MAX; primitive.vertices.len()];
        let rest = rest_vertices(scene, instance);
        for &i in &primitive.indices {
            let Some(slot) = remap.get_mut(i as usize) else {
                continue;
            };
            if *slot == u32::MAX {
                *slot = out.positions.len() as u32;
                let (p, n) = rest[i as usize];
                out.positions.push(head.to_head_space(p).to_array());
                out.normals.push(head.dir_to_head_space(n).to_array());
                out.uvs.push(primitive.vertices[i as usize].uv0);
            }
            out.indices.push(*slot);
        }
    }
    out
}
