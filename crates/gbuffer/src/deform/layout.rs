//! What the deform pass reads, packed on the CPU once per scene: which instances are
//! deformed, where their posed vertices go, their skin influences and their morph targets
//! (sparse: per vertex, the targets that move it). Vulkan-free.

use crate::scene::{Primitive, Scene, MAX_INFLUENCES};

/// "None" in a job's optional offsets (matches `NONE` in `glsl/gbuffer/deform.comp`).
pub const NONE: u32 = u32::MAX;

/// One dispatch of the deform pass: one deformed instance (the shader's push constants).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(C)]
pub struct DeformJob {
    /// First rest vertex (in the scene's vertex buffer).
    pub src: u32,
    /// First posed vertex (in the posed vertex buffer).
    pub dst: u32,
    /// Vertex count.
    pub count: u32,
    /// First influence row, or [`NONE`] when not skinned.
    pub influence: u32,
    /// First morph offset, or [`NONE`] when not morphed.
    pub morph: u32,
    /// First morph weight in the per-frame weight buffer.
    pub weight: u32,
    /// First joint matrix in the per-frame joint buffer.
    pub joint: u32,
    /// Unused (keeps the block 32 bytes).
    pub pad: u32,
}

impl DeformJob {
    /// The job as push-constant bytes.
    pub fn bytes(&self) -> [u8; 32] {
        let words = [
            self.src,
            self.dst,
            self.count,
            self.influence,
            self.morph,
            self.weight,
            self.joint,
            self.pad,
        ];
        let mut out = [0u8; 32];
        for (chunk, w) in out.chunks_exact_mut(4).zip(words) {
            chunk.copy_from_slice(&w.to_le_bytes());
        }
        out
    }
}

/// A deformed instance: its job and what feeds its per-frame data.
#[derive(Debug, Clone, PartialEq)]
pub struct DeformedInstance {
    /// Index into `Scene::instances`.
    pub instance: usize,
    /// The dispatch.
    pub job: DeformJob,
    /// The skin whose joint matrices it reads (when skinned).
    pub skin: Option<usize>,
    /// The node whose morph weights it reads (when morphed), and how many.
    pub morph_node: Option<(usize, usize)>,
}

/// Everything the deform pass reads that does not change per frame.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct DeformLayout {
    /// The deformed instances, in `Scene::instances` order.
    pub instances: Vec<DeformedInstance>,
    /// Posed vertices in all.
    pub posed_vertices: u32,
    /// Influence rows (three `uvec4` per skinned vertex) as words.
    pub influences: Vec<u32>,
    /// Per morphed vertex its first entry, plus one end word per primitive.
    pub morph_offsets: Vec<u32>,
    /// Morph entries (three `vec4` each) as floats.
    pub morph_entries: Vec<f32>,
    /// Joint matrices per frame in all (skins in order, each once).
    pub joint_count: u32,
    /// First joint matrix of each skin.
    pub skin_first_joint: Vec<u32>,
    /// Morph weights per frame in all.
    pub weight_count: u32,
}

/// Whether instance `i` of `scene` is deformed: skinned (a skin and skin weights), or
/// morphed (targets and weights on its node).
pub fn is_deformed(scene: &Scene, i: usize) -> bool {
    let Some(inst) = scene.instances.get(i) else {
        return false;
    };
    let Some(p) = scene.primitives.get(inst.primitive) else {
        return false;
    };
    skinned(scene, inst.skin, p) || morph_count(scene, inst.node, p) > 0
}

fn skinned(scene: &Scene, skin: Option<usize>, p: &Primitive) -> bool {
    p.skin.is_some() && skin.is_some_and(|s| s < scene.skins.len())
}

fn morph_count(scene: &Scene, node: usize, p: &Primitive) -> usize {
    let weights = scene.nodes.get(node).map_or(0, |n| n.weights.len());
    if p.targets.iter().all(|t| t.is_empty()) {
        0
    } else {
        p.targets.len().min(weights)
    }
}

/// Packs the influence rows of `p` (joints two per word, then the weights' float bits). An
/// influence naming a joint beyond `joint_count` (the loader rejects those) gets weight 0,
/// so the shader never reads past the skin's matrices.
fn push_influences(out: &mut Vec<u32>, p: &Primitive, joint_count: usize) {
    let Some(skin) = &p.skin else {
        return;
    };
    for (joints, weights) in skin.joints.iter().zip(&skin.weights) {
        let joint = |k: usize| {
            if (joints[k] as usize) < joint_count {
                joints[k]
            } else {
                0
            }
        };
        let weight = |k: usize| {
            if (joints[k] as usize) < joint_count {
                weights[k]
            } else {
                0.0
            }
        };
        for k in (0..MAX_INFLUENCES).step_by(2) {
            out.push(u32::from(joint(k)) | u32::from(joint(k + 1)) << 16);
        }
        out.extend((0..MAX_INFLUENCES).map(|k| weight(k).to_bits()));
    }
}

/// Packs the sparse morph entries of the first `targets` targets of `p`: per vertex the
/// targets that move it. Returns the first offset row.
fn push_morphs(layout: &mut DeformLayout, p: &Primitive, targets: usize) -> u32 {
    let first = layout.morph_offsets.len() as u32;
    let delta = |v: &Vec<[f32; 3]>, i: usize| v.get(i).copied().unwrap_or([0.0; 3]);
    for i in 0..p.vertices.len() {
        layout
            .morph_offsets
            .push((layout.morph_entries.len() / 12) as u32);
        for (k, t) in p.targets.iter().take(targets).enumerate() {
            let (dp, dn, dt) = (
                delta(&t.positions, i),
                delta(&t.normals, i),
                delta(&t.tangents, i),
            );
            if [dp, dn, dt].iter().flatten().all(|&x| x == 0.0) {
                continue;
            }
            layout.morph_entries.extend([dp[0], dp[1], dp[2], k as f32]);
            layout.morph_entries.extend([dn[0], dn[1], dn[2], 0.0]);
            layout.morph_entries.extend([dt[0], dt[1], dt[2], 0.0]);
        }
    }
    layout
        .morph_offsets
        .push((layout.morph_entries.len() / 12) as u32);
    first
}

impl DeformLayout {
    /// The layout of `scene`'s deformed instances; `first_vertex[p]` is primitive `p`'s first
    /// vertex in the scene's vertex buffer.
    pub fn build(scene: &Scene, first_vertex: &[u32]) -> DeformLayout {
        let mut layout = DeformLayout::default();
        for skin in &scene.skins {
            layout.skin_first_joint.push(layout.joint_count);
            layout.joint_count += skin.joints.len() as u32;
        }
        // Influence rows and morph entries are per primitive, shared by its instances.
        let mut influence_row: Vec<Option<u32>> = vec![None; scene.primitives.len()];
        let mut morph_row: Vec<Option<(u32, usize)>> = vec![None; scene.primitives.len()];
        for (i, inst) in scene.instances.iter().enumerate() {
            let (Some(p), Some(&src)) = (
                scene.primitives.get(inst.primitive),
                first_vertex.get(inst.primitive),
            ) else {
                continue;
            };
            if !is_deformed(scene, i) {
                continue;
            }
            let skin = inst.skin.filter(|_| skinned(scene, inst.skin, p));
            let influence = match skin {
                Some(s) => *influence_row[inst.primitive].get_or_insert_with(|| {
                    let row = (layout.influences.len() / 12) as u32;
                    push_influences(&mut layout.influences, p, scene.skins[s].joints.len());
                    row
                }),
                None => NONE,
            };
            let targets = morph_count(scene, inst.node, p);
            let morph = if targets > 0 {
                let known = morph_row[inst.primitive].filter(|&(_, t)| t == targets);
                match known {
                    Some((row, _)) => row,
                    None => {
                        let row = push_morphs(&mut layout, p, targets);
                        morph_row[inst.primitive] = Some((row, targets));
                        row
                    }
                }
            } else {
                NONE
            };
            let job = DeformJob {
                src,
                dst: layout.posed_vertices,
                count: p.vertices.len() as u32,
                influence,
                morph,
                weight: layout.weight_count,
                joint: skin.map_or(0, |s| layout.skin_first_joint[s]),
                pad: 0,
            };
            layout.posed_vertices += job.count;
            layout.weight_count += targets as u32;
            layout.instances.push(DeformedInstance {
                instance: i,
                job,
                skin,
                morph_node: (targets > 0).then_some((inst.node, targets)),
            });
        }
        layout
    }

    /// The per-frame joint matrices and morph weights of `pose` (world transforms
    /// `worlds`), in the layout's order, as the shader reads them.
    pub fn frame_data(
        &self,
        scene: &Scene,
        pose: &crate::scene::Pose,
        worlds: &[glam::Mat4],
    ) -> (Vec<glam::Mat4>, Vec<f32>) {
        let mut joints = Vec::with_capacity(self.joint_count as usize);
        for s in 0..scene.skins.len() {
            joints.extend(crate::scene::Pose::joint_matrices(scene, s, worlds));
        }
        joints.resize(self.joint_count as usize, glam::Mat4::IDENTITY);
        let mut weights = vec![0.0f32; self.weight_count as usize];
        for d in &self.instances {
            if let Some((node, count)) = d.morph_node {
                let from = pose.weights.get(node).map_or(&[][..], |w| &w[..]);
                let at = d.job.weight as usize;
                for (k, w) in weights[at..at + count].iter_mut().enumerate() {
                    *w = from.get(k).copied().unwrap_or(0.0);
                }
            }
        }
        (joints, weights)
    }
}
