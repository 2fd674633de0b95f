//! The view a frame is rendered from: matrices, position, render size; and the usual ways
//! to get one (a glTF camera, or framing a bounding box from yaw/pitch/distance).

use crate::gpu_types::FrameUniforms;
use crate::scene::{Aabb, Camera, Projection};
use glam::camera::rh::{proj::vulkan as proj, view as look};
use glam::{Mat4, Vec3};

/// A camera ready to render: Vulkan clip space (y down, depth 0..1), right-handed world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct View {
    /// World to view.
    pub view: Mat4,
    /// View to clip.
    pub proj: Mat4,
    /// Camera position.
    pub position: Vec3,
    /// Near plane.
    pub near: f32,
    /// Far plane (0 = infinite).
    pub far: f32,
    /// Render width in pixels.
    pub width: u32,
    /// Render height in pixels.
    pub height: u32,
    /// The frame's time in seconds (drives MToon UV animation).
    pub time: f32,
}

impl Default for View {
    fn default() -> Self {
        View::look_at(
            Vec3::new(0.0, 0.0, 3.0),
            Vec3::ZERO,
            45f32.to_radians(),
            1,
            1,
        )
    }
}

impl View {
    /// A perspective view from `eye` towards `target` (+Y up), vertical field of view `yfov`.
    pub fn look_at(eye: Vec3, target: Vec3, yfov: f32, width: u32, height: u32) -> View {
        let distance = (target - eye).length().max(1e-4);
        let near = (distance * 0.01).max(1e-3);
        let far = distance * 100.0;
        let up = if (target - eye).normalize_or(Vec3::Z).cross(Vec3::Y).length() < 1e-4 {
            Vec3::Z
        } else {
            Vec3::Y
        };
        let aspect = width.max(1) as f32 / height.max(1) as f32;
        View {
            view: look::look_at_mat4(eye, target, up),
            proj: proj::perspective(yfov, aspect, near, far),
            position: eye,
            near,
            far,
            width,
            height,
            time: 0.0,
        }
    }

    /// Frames `bounds` from direction (`yaw`, `pitch`) in radians (yaw 0 = from +Z, the
    /// front of a glTF character; positive pitch looks down), so the box's bounding sphere
    /// fills the vertical field of view `yfov` with `margin` (1.0 = touching).
    pub fn framing(
        bounds: &Aabb,
        yaw: f32,
        pitch: f32,
        yfov: f32,
        margin: f32,
        width: u32,
        height: u32,
    ) -> View {
        let (center, radius) = if bounds.is_empty() {
            (Vec3::ZERO, 1.0)
        } else {
            (bounds.center(), bounds.radius().max(1e-3))
        };
        let aspect = width.max(1) as f32 / height.max(1) as f32;
        let half = (yfov * 0.5).tan().min((yfov * 0.5).tan() * aspect).atan();
        let distance = radius * margin / half.sin();
        let dir = Vec3::new(
            yaw.sin() * pitch.cos(),
            pitch.sin(),
            yaw.cos() * pitch.cos(),
        );
        View::look_at(center + dir * distance, center, yfov, width, height)
    }

    /// The view of a glTF camera (its own aspect ratio is ignored: the render size wins).
    pub fn from_camera(camera: &Camera, width: u32, height: u32) -> View {
        let view = camera.world.inverse();
        let position = camera.world.w_axis.truncate();
        let aspect = width.max(1) as f32 / height.max(1) as f32;
        let (proj, near, far) = match camera.projection {
            Projection::Perspective {
                yfov, znear, zfar, ..
            } => match zfar {
                Some(f) => (proj::perspective(yfov, aspect, znear, f), znear, f),
                None => (proj::perspective_infinite(yfov, aspect, znear), znear, 0.0),
            },
            Projection::Orthographic {
                ymag, znear, zfar, ..
            } => {
                let xmag = ymag * aspect;
                (
                    proj::orthographic(-xmag, xmag, -ymag, ymag, znear, zfar),
                    znear,
                    zfar,
                )
            }
        };
        View {
            view,
            proj,
            position,
            near,
            far,
            width,
            height,
            time: 0.0,
        }
    }

    /// World to clip.
    pub fn view_proj(&self) -> Mat4 {
        self.proj * self.view
    }

    /// A copy for another render size (same camera, aspect updated for perspective).
    pub fn with_size(&self, width: u32, height: u32) -> View {
        let mut v = *self;
        let old = self.width.max(1) as f32 / self.height.max(1) as f32;
        let new = width.max(1) as f32 / height.max(1) as f32;
        v.proj.x_axis.x *= old / new;
        v.width = width;
        v.height = height;
        v
    }

    /// The frame uniforms of this view.
    pub fn uniforms(&self) -> FrameUniforms {
        let view_proj = self.view_proj();
        let (w, h) = (self.width.max(1) as f32, self.height.max(1) as f32);
        FrameUniforms {
            view: self.view.to_cols_array_2d(),
            proj: self.proj.to_cols_array_2d(),
            view_proj: view_proj.to_cols_array_2d(),
            inv_view_proj: view_proj.inverse().to_cols_array_2d(),
            camera_position: self.position.extend(1.0).to_array(),
            viewport: [w, h, 1.0 / w, 1.0 / h],
            params: [self.near, self.far, h / 1080.0, self.time],
        }
    }

    /// The pixel rectangle `(x, y, width, height)` that holds `bounds` on screen, grown by
    /// `margin` pixels and clamped to the image; the whole image when part of the box is
    /// behind the camera, and `None` when the box is empty or off screen.
    pub fn screen_rect(&self, bounds: &Aabb, margin: f32) -> Option<(u32, u32, u32, u32)> {
        if bounds.is_empty() {
            return None;
        }
        let (w, h) = (self.width as f32, self.height as f32);
        let (mut min, mut max) = (
            glam::Vec2::splat(f32::INFINITY),
            glam::Vec2::splat(f32::NEG_INFINITY),
        );
        for i in 0..8 {
            let c = Vec3::new(
                if i & 1 == 0 {
                    bounds.min.x
                } else {
                    bounds.max.x
                },
                if i & 2 == 0 {
                    bounds.min.y
                } else {
                    bounds.max.y
                },
                if i & 4 == 0 {
                    bounds.min.z
                } else {
                    bounds.max.z
                },
            );
            let clip = self.view_proj() * c.extend(1.0);
            if clip.w <= self.near * 0.5 {
                return Some((0, 0, self.width, self.height));
            }
            let (x, y, _) = self.project(c)?;
            min = min.min(glam::Vec2::new(x, y));
            max = max.max(glam::Vec2::new(x, y));
        }
        let x0 = (min.x - margin).floor().clamp(0.0, w);
        let y0 = (min.y - margin).floor().clamp(0.0, h);
        let x1 = (max.x + margin).ceil().clamp(0.0, w);
        let y1 = (max.y + margin).ceil().clamp(0.0, h);
        (x1 > x0 && y1 > y0).then_some((x0 as u32, y0 as u32, (x1 - x0) as u32, (y1 - y0) as u32))
    }

    /// Projects a world point to pixel coordinates (x right, y down) and depth (0..1).
    pub fn project(&self, p: Vec3) -> Option<(f32, f32, f32)> {
        let clip = self.view_proj() * p.extend(1.0);
        if clip.w <= 0.0 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        Some((
            (ndc.x * 0.5 + 0.5) * self.width as f32,
            (ndc.y * 0.5 + 0.5) * self.height as f32,
            ndc.z,
        ))
    }
}

/// Where a pass draws in an image (a screen area); the rest of its image keeps the clear
/// value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DrawArea {
    /// The whole image.
    Whole,
    /// Only this pixel rectangle (x, y, width, height), clamped to the image.
    Within((u32, u32, u32, u32)),
    /// Nowhere: the image is only cleared.
    Nowhere,
}

impl DrawArea {
    /// The rectangle (x, y, width, height) to draw in an image of `size`; `None` when
    /// nothing is left.
    pub fn clamped(self, size: (u32, u32)) -> Option<(u32, u32, u32, u32)> {
        let (x, y, w, h) = match self {
            DrawArea::Whole => (0, 0, size.0, size.1),
            DrawArea::Within(rect) => rect,
            DrawArea::Nowhere => return None,
        };
        let (x0, y0) = (x.min(size.0), y.min(size.1));
        let x1 = x.saturating_add(w).min(size.0);
        let y1 = y.saturating_add(h).min(size.1);
        (x1 > x0 && y1 > y0).then_some((x0, y0, x1 - x0, y1 - y0))
    }
}

#[cfg(test)]
mod tests {
    use super::View;

    #[test]
    fn a_draw_area_is_clamped_to_the_image() {
        use super::DrawArea;
        let size = (100, 50);
        assert_eq!(DrawArea::Whole.clamped(size), Some((0, 0, 100, 50)));
        assert_eq!(DrawArea::Nowhere.clamped(size), None);
        assert_eq!(
            DrawArea::Within((90, 40, 30, 30)).clamped(size),
            Some((90, 40, 10, 10))
        );
        assert_eq!(DrawArea::Within((100, 0, 5, 5)).clamped(size), None);
        assert_eq!(
            DrawArea::Within((u32::MAX, 0, u32::MAX, 5)).clamped(size),
            None,
            "no overflow"
        );
    }
    use crate::scene::Aabb;
    use glam::Vec3;

    #[test]
    fn screen_rect_holds_the_projected_box() {
        let view = View::look_at(Vec3::new(0.0, 0.0, 5.0), Vec3::ZERO, 0.8, 200, 100);
        let bounds = Aabb {
            min: Vec3::new(-0.5, -0.5, -0.5),
            max: Vec3::new(0.5, 0.5, 0.5),
        };
        let (x, y, w, h) = view.screen_rect(&bounds, 0.0).unwrap();
        let (cx, cy, _) = view.project(Vec3::ZERO).unwrap();
        assert!(x as f32 <= cx && cx <= (x + w) as f32 && y as f32 <= cy && cy <= (y + h) as f32);
        assert!(
            w < 200 && h < 100,
            "a small box is not the whole image: {w}x{h}"
        );
        let behind = Aabb {
            min: Vec3::new(-1.0, -1.0, 4.0),
            max: Vec3::new(1.0, 1.0, 6.0),
        };
        assert_eq!(view.screen_rect(&behind, 0.0), Some((0, 0, 200, 100)));
        assert_eq!(view.screen_rect(&Aabb::EMPTY, 0.0), None);
        let off = Aabb {
            min: Vec3::new(50.0, 0.0, 0.0),
            max: Vec3::new(51.0, 1.0, 1.0),
        };
        assert_eq!(view.screen_rect(&off, 0.0), None);
    }
}
