//! Skinning and morph targets on the GPU: a compute pass that writes the posed vertices of
//! every deformed instance into one vertex buffer, which every pass that draws the scene
//! (base pass, depth-only passes, shadow map) binds for those instances.
//!
//! The CPU evaluates the pose (`scene::motion`); per frame only the joint matrices and
//! morph weights are written (host-visible buffers, rewritten in place: no per-frame
//! allocation). Rust twin of the shader: `scene::motion::deform`.

mod layout;
mod pass;

pub use layout::{is_deformed, DeformJob, DeformLayout, DeformedInstance, NONE};
pub use pass::{add_deform_pass, DeformPipeline, SceneGeometry};

use crate::error::Result;
use crate::scene::{Pose, Scene};
use sumi_core::vk;
use sumi_core::{Buffer, BufferDesc, Device, MemoryLocation};

/// The deform pass's buffers for one scene.
pub struct GpuDeform {
    /// What is deformed and where it goes.
    pub layout: DeformLayout,
    /// The posed vertices (72-byte `Vertex`), written by the pass, read as a vertex buffer.
    pub posed: Buffer,
    /// Influence rows.
    pub influences: Buffer,
    /// Per-vertex first morph entry.
    pub morph_offsets: Buffer,
    /// Morph entries.
    pub morph_entries: Buffer,
    /// Joint matrices of the current pose (host-visible).
    pub joints: Buffer,
    /// Morph weights of the current pose (host-visible).
    pub weights: Buffer,
}

/// Words padded to at least four (an empty storage buffer is still bindable).
fn padded_words(words: impl Iterator<Item = u32>) -> Vec<u8> {
    let mut bytes: Vec<u8> = words.flat_map(u32::to_le_bytes).collect();
    bytes.resize(bytes.len().max(16), 0);
    bytes
}

fn host(device: &Device, name: &str, bytes: u64) -> Result<Buffer> {
    Ok(Buffer::new(
        device,
        name,
        BufferDesc {
            size: bytes.max(16),
            usage: vk::BufferUsageFlags::STORAGE_BUFFER,
            location: MemoryLocation::CpuToGpu,
        },
    )?)
}

impl GpuDeform {
    /// The deform buffers of `scene` for its `layout` (see [`DeformLayout::build`]), or
    /// `None` when nothing in it deforms.
    pub fn new(device: &Device, scene: &Scene, layout: DeformLayout) -> Result<Option<GpuDeform>> {
        if layout.instances.is_empty() {
            return Ok(None);
        }
        let storage = vk::BufferUsageFlags::STORAGE_BUFFER;
        let posed = Buffer::new(
            device,
            "posed vertices",
            BufferDesc {
                size: u64::from(layout.posed_vertices.max(1))
                    * std::mem::size_of::<crate::scene::Vertex>() as u64,
                usage: storage
                    | vk::BufferUsageFlags::VERTEX_BUFFER
                    | vk::BufferUsageFlags::TRANSFER_SRC,
                location: MemoryLocation::GpuOnly,
            },
        )?;
        let static_buffer =
            |name: &str, bytes: Vec<u8>| Buffer::with_data(device, name, storage, &bytes);
        let influences = static_buffer(
            "skin influences",
            padded_words(layout.influences.iter().copied()),
        )?;
        let morph_offsets = static_buffer(
            "morph offsets",
            padded_words(layout.morph_offsets.iter().copied()),
        )?;
        let morph_entries = static_buffer(
            "morph entries",
            padded_words(layout.morph_entries.iter().map(|f| f.to_bits())),
        )?;
        let joints = host(device, "joint matrices", u64::from(layout.joint_count) * 64)?;
        let weights = host(device, "morph weights", u64::from(layout.weight_count) * 4)?;
        let mut deform = GpuDeform {
            layout,
            posed,
            influences,
            morph_offsets,
            morph_entries,
            joints,
            weights,
        };
        let rest = Pose::rest(scene);
        deform.write_pose(scene, &rest, &rest.world_transforms(scene))?;
        Ok(Some(deform))
    }

    /// Writes the joint matrices and morph weights of `pose` (node world transforms
    /// `worlds`). Call between frames.
    pub fn write_pose(&mut self, scene: &Scene, pose: &Pose, worlds: &[glam::Mat4]) -> Result<()> {
        let (joints, weights) = self.layout.frame_data(scene, pose, worlds);
        if !joints.is_empty() {
            let bytes: Vec<u8> = joints
                .iter()
                .flat_map(|m| m.to_cols_array())
                .flat_map(f32::to_le_bytes)
                .collect();
            self.joints.write(0, &bytes)?;
        }
        if !weights.is_empty() {
            let bytes: Vec<u8> = weights.iter().flat_map(|w| w.to_le_bytes()).collect();
            self.weights.write(0, &bytes)?;
        }
        Ok(())
    }
}
