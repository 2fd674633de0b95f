//! The options of the face-mesh baker and their limits.

use crate::BakeError;

/// The largest map side [`bake_face_from_mesh`](super::bake_face_from_mesh) accepts.
pub const MAX_SIZE: u32 = crate::uv_raster::MAX_SIZE;

/// The most lit masks [`bake_face_from_mesh`](super::bake_face_from_mesh) accepts.
pub const MAX_STEPS: u32 = 256;

/// The most mask texels (`size * size * steps`) one bake may hold: 2^30, a gibibyte of
/// lit flags (e.g. a 4096 map with 64 masks, a 2048 map with 256).
pub const MAX_MASK_TEXELS: u64 = 1 << 30;

/// Options of [`bake_face_from_mesh`](super::bake_face_from_mesh).
#[derive(Clone, Debug, PartialEq)]
pub struct FaceMeshOptions {
    /// The map's side in texels (the map is square), `1..=MAX_SIZE`; default 512.
    pub size: u32,
    /// How many lit masks to render along the sweep, at `s_i = i / (steps - 1)`,
    /// `2..=MAX_STEPS`; default 33. More steps follow the shadow edge more closely.
    pub steps: u32,
    /// How far the shading normal is bent from the mesh's normal (0) to the proxy
    /// ellipsoid's (1), in `0..=1`; default 0.85. High values give the smooth, round shadow
    /// edge of toon faces, free of the nose's and the lips' shadows.
    pub proxy_weight: f32,
    /// The standard deviation, in texels, of a Gaussian blur of the final map (see
    /// [`FaceMapOptions::blur_sigma`](crate::face_map::FaceMapOptions::blur_sigma)); 0 for
    /// none, the default.
    pub blur_sigma: f32,
}

impl Default for FaceMeshOptions {
    fn default() -> Self {
        Self {
            size: 512,
            steps: 33,
            proxy_weight: 0.85,
            blur_sigma: 0.0,
        }
    }
}

impl FaceMeshOptions {
    /// Errors naming the option unless every option is within its range.
    pub(crate) fn check(&self) -> Result<(), BakeError> {
        let bad = |message: String| Err(BakeError::InvalidOptions(message));
        if self.size == 0 || self.size > MAX_SIZE {
            return bad(format!(
                "size {}: the face map's side must be 1..={MAX_SIZE}",
                self.size
            ));
        }
        if !(2..=MAX_STEPS).contains(&self.steps) {
            return bad(format!(
                "steps {}: the number of lit masks must be 2..={MAX_STEPS}",
                self.steps
            ));
        }
        let texels = u64::from(self.size).pow(2) * u64::from(self.steps);
        if texels > MAX_MASK_TEXELS {
            return bad(format!(
                "size {} with steps {}: {texels} mask texels, more than {MAX_MASK_TEXELS}; \
                 lower the size or the steps",
                self.size, self.steps
            ));
        }
        if !(self.proxy_weight.is_finite() && (0.0..=1.0).contains(&self.proxy_weight)) {
            return bad(format!(
                "proxy_weight {}: must be a number in 0..=1",
                self.proxy_weight
            ));
        }
        if !(self.blur_sigma.is_finite() && self.blur_sigma >= 0.0) {
            return bad(format!(
                "blur_sigma {}: must be a finite number >= 0",
                self.blur_sigma
            ));
        }
        Ok(())
    }
}
