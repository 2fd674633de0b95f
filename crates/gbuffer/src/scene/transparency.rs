//! How a BLEND material is drawn by the forward transparent pass: its render queue (the
//! order between materials, as UniVRM's MToon assigns Unity render queues) and whether it
//! writes depth (`transparentWithZWrite`).

use super::material::{AlphaMode, Material};

/// Unity's transparent render queue, where MToon's plain transparent materials go.
pub const QUEUE_TRANSPARENT: i32 = 3000;
/// The render queue of MToon's `transparentWithZWrite` materials (Unity's `AlphaTest + 51`,
/// "GeometryLast + 1"): drawn before every plain transparent material.
pub const QUEUE_TRANSPARENT_WITH_Z_WRITE: i32 = 2501;
/// Most a `renderQueueOffsetNumber` moves a material from its queue (the spec's range is
/// -9..0 for transparent and 0..+9 for transparent with z-write).
pub const MAX_QUEUE_OFFSET: i32 = 9;

impl Material {
    /// Whether the material is drawn by the transparent pass (glTF `alphaMode` BLEND).
    pub fn is_transparent(&self) -> bool {
        self.alpha_mode == AlphaMode::Blend
    }

    /// Whether a transparent material writes depth: MToon's `transparentWithZWrite`.
    pub fn transparent_z_write(&self) -> bool {
        self.is_transparent()
            && self
                .mtoon
                .as_ref()
                .is_some_and(|m| m.transparent_with_z_write)
    }

    /// The render queue of a transparent material: lower queues draw first; within a queue
    /// draws go back to front. Offsets are clamped to the spec's range of the material's
    /// mode, as UniVRM does.
    pub fn render_queue(&self) -> i32 {
        let offset = self.mtoon.as_ref().map_or(0, |m| m.render_queue_offset);
        if self.transparent_z_write() {
            QUEUE_TRANSPARENT_WITH_Z_WRITE + offset.clamp(0, MAX_QUEUE_OFFSET)
        } else {
            QUEUE_TRANSPARENT + offset.clamp(-MAX_QUEUE_OFFSET, 0)
        }
    }
}
