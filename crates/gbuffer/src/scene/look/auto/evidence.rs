//! What the geometry says about each material: how much of it follows the head, where it
//! sits relative to the head, and the first-person annotations on its meshes.

use super::head_frame::HeadFrame;
use super::rest_geometry::{rest_vertices, used_vertices};
use crate::scene::{AlphaMode, AnnotationTarget, FirstPersonType, Instance, Scene};
use glam::Vec3;

/// The measured facts about one material.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Evidence {
    /// Vertices drawn with it (over all instances).
    pub vertices: usize,
    /// Share of its skin weight (or of its rigid vertices) on the head node and the nodes
    /// below it; `None` without a head frame.
    pub head_share: Option<f32>,
    /// Mean vertex position in head space (x right, y up, z front); `None` without a head
    /// frame or vertices.
    pub centroid: Option<Vec3>,
    /// A first-person annotation marks one of its meshes `thirdPersonOnly` (a head part
    /// hidden from a VR headset's own view).
    pub third_person_only: bool,
    /// The names of the meshes that draw it.
    pub mesh_names: Vec<String>,
    /// It is transparent (BLEND): drawn by the forward pass, outside the G-buffer.
    pub transparent: bool,
}

/// The evidence for every material of `scene`, in material order.
pub fn gather(scene: &Scene, head: Option<&HeadFrame>) -> Vec<Evidence> {
    let mut out: Vec<Evidence> = scene
        .materials
        .iter()
        .map(|m| Evidence {
            transparent: m.alpha_mode == AlphaMode::Blend,
            ..Evidence::default()
        })
        .collect();
    let under_head = head.map(|h| subtree(scene, h.node));
    let mut head_weight = vec![0.0f64; scene.materials.len()];
    let mut total_weight = vec![0.0f64; scene.materials.len()];
    let mut position_sum = vec![Vec3::ZERO; scene.materials.len()];
    for instance in &scene.instances {
        let primitive = &scene.primitives[instance.primitive];
        let m = primitive.material;
        let Some(e) = out.get_mut(m) else { continue };
        let used = used_vertices(primitive);
        e.vertices += used.iter().filter(|u| **u).count();
        if third_person_only(scene, instance) {
            e.third_person_only = true;
        }
        if let Some(mesh) = scene.nodes[instance.node].mesh {
            let name = &scene.meshes[mesh].name;
            if !e.mesh_names.contains(name) {
                e.mesh_names.push(name.clone());
            }
        }
        let (Some(head), Some(under_head)) = (head, &under_head) else {
            continue;
        };
        let (on_head, total) = head_weights(scene, instance, under_head, &used);
        head_weight[m] += on_head;
        total_weight[m] += total;
        let rest = rest_vertices(scene, instance);
        for ((p, _), _) in rest.into_iter().zip(&used).filter(|(_, u)| **u) {
            position_sum[m] += head.to_head_space(p);
        }
    }
    if head.is_some() {
        for (m, e) in out.iter_mut().enumerate() {
            if total_weight[m] > 0.0 {
                e.head_share = Some((head_weight[m] / total_weight[m]) as f32);
            }
            if e.vertices > 0 {
                e.centroid = Some(position_sum[m] / e.vertices as f32);
            }
        }
    }
    out
}

/// `true` for `root` and every node below it.
fn subtree(scene: &Scene, root: usize) -> Vec<bool> {
    let mut under = vec![false; scene.nodes.len()];
    for (i, flag) in under.iter_mut().enumerate() {
        let mut node = Some(i);
        // Parent chains are acyclic (checked at load); the step cap only bounds the walk.
        for _ in 0..=scene.nodes.len() {
            match node {
                Some(n) if n == root => {
                    *flag = true;
                    break;
                }
                Some(n) => node = scene.nodes[n].parent,
                None => break,
            }
        }
    }
    under
}

/// The skin weight of `instance` on head nodes, and its total weight (rigid vertices count
/// 1 each, on the head when the instance's node is).
fn head_weights(
    scene: &Scene,
    instance: &Instance,
    under_head: &[bool],
    used: &[bool],
) -> (f64, f64) {
    let primitive = &scene.primitives[instance.primitive];
    let skin = instance.skin.and_then(|s| scene.skins.get(s));
    match (skin, &primitive.skin) {
        (Some(skin), Some(weights)) => {
            let (mut head, mut total) = (0.0f64, 0.0f64);
            let vertices = weights.joints.iter().zip(&weights.weights).zip(used);
            for ((joints, ws), _) in vertices.filter(|(_, u)| **u) {
                for (j, w) in joints.iter().zip(ws) {
                    let w = f64::from(*w);
                    total += w;
                    let node = skin.joints.get(*j as usize).copied();
                    if node.is_some_and(|n| under_head[n]) {
                        head += w;
                    }
                }
            }
            (head, total)
        }
        _ => {
            let n = used.iter().filter(|u| **u).count() as f64;
            (if under_head[instance.node] { n } else { 0.0 }, n)
        }
    }
}

/// Whether a first-person annotation hides the instance's mesh from the first person.
fn third_person_only(scene: &Scene, instance: &Instance) -> bool {
    let Some(avatar) = &scene.avatar else {
        return false;
    };
    let mesh = scene.nodes[instance.node].mesh;
    avatar.first_person.annotations.iter().any(|a| {
        a.kind == FirstPersonType::ThirdPersonOnly
            && match a.target {
                AnnotationTarget::Node(n) => n == instance.node,
                AnnotationTarget::Mesh(m) => Some(m) == mesh,
            }
    })
}
