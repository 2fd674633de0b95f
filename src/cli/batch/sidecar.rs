//! The camera sidecar of one output (`docs/batch.md`, schema version 1): intrinsics K in
//! pixels, field of view, near and far, the world-to-camera matrix in the OpenCV and the
//! OpenGL conventions, the image size, the model's normalisation, the pose and the seed.

use glam::{Mat4, Vec4};
use serde::Serialize;
use sumi_gbuffer::camera::View;

/// Version of the sidecar schema.
pub const SIDECAR_VERSION: u32 = 1;

/// A row-major 4x4 matrix as nested arrays (how data-set tools read them).
fn rows(m: &Mat4) -> [[f32; 4]; 4] {
    m.transpose().to_cols_array_2d()
}

/// One view's sidecar.
#[derive(Serialize, Debug)]
pub struct Sidecar {
    /// Schema version.
    pub version: u32,
    /// The model file.
    pub model: String,
    /// Image width and height in pixels.
    pub size: [u32; 2],
    /// Vertical field of view, degrees.
    pub fov_y_degrees: f32,
    /// Near and far planes in the normalised frame's units.
    pub near: f32,
    /// Far plane.
    pub far: f32,
    /// Intrinsics (row-major 3x3), in pixels, integer coordinates at pixel centres (OpenCV):
    /// `[[f, 0, W/2 - 0.5], [0, f, H/2 - 0.5], [0, 0, 1]]`, `f = (H/2) / tan(fov/2)`.
    pub k: [[f32; 3]; 3],
    /// Normalised world to camera, OpenCV (x right, y down, z forward), row-major.
    pub world_to_camera_opencv: [[f32; 4]; 4],
    /// Normalised world to camera, OpenGL (x right, y up, looking down -z), row-major.
    pub world_to_camera_opengl: [[f32; 4]; 4],
    /// OpenGL projection (row-major; clip z -1..1, y up).
    pub projection_opengl: [[f32; 4]; 4],
    /// Model space to the normalised world the cameras are in (row-major; identity without
    /// `normalize`).
    pub normalization: [[f32; 4]; 4],
    /// The pose (`rest`, `tpose`, `apose` or the pose file).
    pub pose: String,
    /// The look: `authored` (the model's own materials), `auto` or the look file.
    pub look: String,
    /// The expression weights applied.
    pub expressions: std::collections::BTreeMap<String, f32>,
    /// The seed of a random view.
    pub seed: Option<u64>,
    /// Azimuth and elevation of the camera, degrees.
    pub yaw_pitch_degrees: [f32; 2],
}

/// What a sidecar describes besides the camera.
pub struct SidecarInputs<'a> {
    /// The model file.
    pub model: &'a str,
    /// Output size.
    pub size: [u32; 2],
    /// Vertical field of view, degrees.
    pub fov_degrees: f32,
    /// Model to normalised frame.
    pub normalization: Mat4,
    /// The pose's name.
    pub pose: &'a str,
    /// The look's name.
    pub look: &'a str,
    /// Expression weights.
    pub expressions: &'a std::collections::BTreeMap<String, f32>,
    /// Random view seed.
    pub seed: Option<u64>,
    /// Yaw and pitch, degrees.
    pub yaw_pitch: [f32; 2],
}

impl Sidecar {
    /// The sidecar of `view` (the render view, which maps model space through the
    /// normalisation).
    pub fn new(view: &View, inputs: &SidecarInputs<'_>) -> Sidecar {
        let [w, h] = inputs.size;
        let n = inputs.normalization;
        let gl = view.view * n.inverse();
        let flip = Mat4::from_diagonal(Vec4::new(1.0, -1.0, -1.0, 1.0));
        let fov = inputs.fov_degrees.to_radians();
        let f = (h as f32 / 2.0) / (fov / 2.0).tan();
        let (near, far) = (view.near, view.far);
        let aspect = w as f32 / h as f32;
        let t = 1.0 / (fov / 2.0).tan();
        let far_term = if far > 0.0 {
            [(far + near) / (near - far), 2.0 * far * near / (near - far)]
        } else {
            [-1.0, -2.0 * near]
        };
        let projection = Mat4::from_cols_array_2d(&[
            [t / aspect, 0.0, 0.0, 0.0],
            [0.0, t, 0.0, 0.0],
            [0.0, 0.0, far_term[0], -1.0],
            [0.0, 0.0, far_term[1], 0.0],
        ]);
        Sidecar {
            version: SIDECAR_VERSION,
            model: inputs.model.to_string(),
            size: inputs.size,
            fov_y_degrees: inputs.fov_degrees,
            near,
            far,
            k: [
                [f, 0.0, w as f32 / 2.0 - 0.5],
                [0.0, f, h as f32 / 2.0 - 0.5],
                [0.0, 0.0, 1.0],
            ],
            world_to_camera_opencv: rows(&(flip * gl)),
            world_to_camera_opengl: rows(&gl),
            projection_opengl: rows(&projection),
            normalization: rows(&n),
            pose: inputs.pose.to_string(),
            look: inputs.look.to_string(),
            expressions: inputs.expressions.clone(),
            seed: inputs.seed,
            yaw_pitch_degrees: inputs.yaw_pitch,
        }
    }
}
