//! The views of a batch job expanded to cameras: fixed, orbit rings and seeded random views,
//! in the model's normalised frame (`Normalization`), deterministic for a given job.

use super::job::ViewEntry;
use glam::{Mat4, Vec3};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::scene::Aabb;

/// One camera of the job, before a model is known.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraSpec {
    /// Azimuth, degrees, relative to the model's front.
    pub yaw: f32,
    /// Elevation, degrees (positive: from above).
    pub pitch: f32,
    /// Distance from the centre in normalised units (0 = fit the model).
    pub distance: f32,
    /// Vertical field of view, degrees.
    pub fov: f32,
    /// The seed that drew it (random views).
    pub seed: Option<u64>,
}

/// SplitMix64: a tiny, well-known deterministic generator (the job's random views must be
/// the same on every machine and every shard).
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `range` (inclusive start).
    fn in_range(&mut self, range: [f32; 2]) -> f32 {
        let unit = (self.next() >> 40) as f32 / (1u64 << 24) as f32;
        range[0] + (range[1] - range[0]) * unit
    }
}

/// Number of cameras `views` expand to.
pub fn count(views: &[ViewEntry]) -> usize {
    views
        .iter()
        .map(|v| {
            v.orbit
                .map(|o| o.count)
                .or(v.random.map(|r| r.count))
                .unwrap_or(1) as usize
        })
        .sum()
}

/// The cameras of `views`, in order.
pub fn cameras(views: &[ViewEntry]) -> Vec<CameraSpec> {
    let mut out = Vec::new();
    for v in views {
        if let Some(f) = v.fixed {
            out.push(CameraSpec {
                yaw: f.yaw,
                pitch: f.pitch,
                distance: f.distance,
                fov: f.fov,
                seed: None,
            });
        }
        if let Some(o) = v.orbit {
            for k in 0..o.count {
                out.push(CameraSpec {
                    yaw: 360.0 * k as f32 / o.count as f32,
                    pitch: o.elevation,
                    distance: o.distance,
                    fov: o.fov,
                    seed: None,
                });
            }
        }
        if let Some(r) = v.random {
            let mut rng = SplitMix(r.seed);
            for _ in 0..r.count {
                out.push(CameraSpec {
                    yaw: rng.in_range(r.yaw),
                    pitch: rng.in_range(r.pitch),
                    distance: rng.in_range(r.distance),
                    fov: rng.in_range(r.fov),
                    seed: Some(r.seed),
                });
            }
        }
    }
    out
}

/// Model to normalised frame: scale and move so `bounds` fits the unit cube centred at the
/// origin (identity when `on` is false or the bounds are empty).
pub fn normalization(bounds: &Aabb, on: bool) -> Mat4 {
    if !on || bounds.is_empty() {
        return Mat4::IDENTITY;
    }
    let extent = (bounds.max - bounds.min).max_element().max(1e-6);
    let scale = 1.0 / extent;
    Mat4::from_scale(Vec3::splat(scale)) * Mat4::from_translation(-bounds.center())
}

/// The render view of `camera` for a model with world `bounds`, front yaw `front_yaw`
/// (degrees) and normalisation `n`: the camera is placed in the normalised frame, and the
/// returned view maps model space through `n` (so the images, the depth and the near and far
/// planes are those of the normalised model).
pub fn view(
    camera: &CameraSpec,
    bounds: &Aabb,
    front_yaw: f32,
    n: Mat4,
    width: u32,
    height: u32,
) -> View {
    let normalised = Aabb {
        min: n.transform_point3(bounds.min),
        max: n.transform_point3(bounds.max),
    };
    let yaw = (camera.yaw + front_yaw).to_radians();
    let pitch = camera.pitch.to_radians();
    let fov = camera.fov.to_radians();
    let mut v = View::framing(&normalised, yaw, pitch, fov, 1.05, width, height);
    if camera.distance > 0.0 {
        let center = normalised.center();
        let dir = (v.position - center).normalize_or(Vec3::Z);
        v = View::look_at(center + dir * camera.distance, center, fov, width, height);
    }
    // View space stays the normalised frame's (so near, far and depth are in its units).
    View {
        view: v.view * n,
        position: n.inverse().transform_point3(v.position),
        ..v
    }
}
