//! Rust twins of the post shaders, for tests and for host-side checks: the edge detector
//! and the line coverage ([`outline`]), eyebrows through hair and the hair shadow
//! ([`character`]). The output transform's twin is [`crate::output`].
//!
//! They run on read-back G-buffer data ([`FrameInputs`]) with the same push constants the
//! passes get, and follow the shaders operation by operation.

pub mod character;
pub mod outline;
#[cfg(test)]
mod tests;

use glam::{Mat4, Vec3, Vec4};
use sumi_gbuffer::gpu_types::{FrameUniforms, MaterialParams};
use sumi_gbuffer::GBuffer;

/// The read-back inputs of one frame that the twins use.
pub struct FrameInputs<'a> {
    /// Render width.
    pub width: u32,
    /// Render height.
    pub height: u32,
    /// The frame uniforms the passes read.
    pub frame: &'a FrameUniforms,
    /// The material table.
    pub materials: &'a [MaterialParams],
    /// Decoded G-buffer per pixel (row-major).
    pub gbuffer: &'a [GBuffer],
    /// Scene depth per pixel (the depth aspect).
    pub depth: &'a [f32],
    /// Eyebrow custom depth per pixel (1 = none), if read back.
    pub custom_depth: Option<&'a [f32]>,
    /// Hair depth per pixel (1 = none), if read back.
    pub hair_depth: Option<&'a [f32]>,
    /// Stencil per pixel (`STENCIL_*` bits), if read back.
    pub stencil: Option<&'a [u8]>,
}

impl FrameInputs<'_> {
    /// Row-major index of pixel (x, y).
    pub fn index(&self, x: i32, y: i32) -> usize {
        y as usize * self.width as usize + x as usize
    }

    /// Whether (x, y) is inside the image.
    pub fn inside(&self, x: i32, y: i32) -> bool {
        x >= 0 && y >= 0 && x < self.width as i32 && y < self.height as i32
    }
}

/// `linear_depth` of `post_common.glsl`: the view-axis distance of a depth-buffer value.
pub fn linear_depth(frame: &FrameUniforms, d: f32) -> f32 {
    let p = &frame.proj;
    let z = (p[3][2] - d * p[3][3]) / (d * p[2][3] - p[2][2]);
    -z
}

/// `world_position` of `post_common.glsl`.
pub fn world_position(frame: &FrameUniforms, x: i32, y: i32, d: f32) -> Vec3 {
    let ndc_x = (x as f32 + 0.5) * frame.viewport[2] * 2.0 - 1.0;
    let ndc_y = (y as f32 + 0.5) * frame.viewport[3] * 2.0 - 1.0;
    let w = Mat4::from_cols_array_2d(&frame.inv_view_proj) * Vec4::new(ndc_x, ndc_y, d, 1.0);
    w.truncate() / w.w
}

/// `pixels_per_unit` of `post_common.glsl`.
pub fn pixels_per_unit(frame: &FrameUniforms, clip_w: f32) -> f32 {
    0.5 * frame.viewport[1] * frame.proj[1][1].abs() / clip_w.max(1e-6)
}

/// `outline_pixels` of `post_common.glsl`: a material's outline width in output pixels at
/// depth-buffer value `d` (`w` >= 0: pixels at 1080p; `w` < 0: minus metres).
pub fn outline_pixels(frame: &FrameUniforms, w: f32, d: f32) -> f32 {
    if w >= 0.0 {
        return w * frame.params[2];
    }
    let clip_w = if frame.proj[2][3] != 0.0 {
        linear_depth(frame, d)
    } else {
        1.0
    };
    -w * pixels_per_unit(frame, clip_w)
}
