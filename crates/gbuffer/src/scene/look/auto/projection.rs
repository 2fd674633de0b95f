//! The head projection: a UV set made by projecting a face's rest-pose vertices along the
//! head's front axis. It is left-right symmetric by construction (u -> 1 - u is x -> -x),
//! so a face shadow map baked in it mirrors correctly for light from the other side even
//! when the face's own UVs are mirrored (both halves on the same texels) or asymmetric.

use crate::scene::{Material, TextureRef};

/// Where the projection's square sits in head space: its centre (x right, y up, z front;
/// only x and y are used) and its half side, in metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FaceProjection {
    /// Centre of the square in head space.
    pub centre: [f32; 3],
    /// Half its side.
    pub half_size: f32,
}

impl FaceProjection {
    /// The square that holds a face's head-space `positions` (centred on the head's
    /// mid-plane, x = 0), with a 2% margin; `None` when the face has no extent.
    pub fn fit(positions: &[[f32; 3]]) -> Option<FaceProjection> {
        let (mut half_x, mut min_y, mut max_y) = (0.0f32, f32::INFINITY, f32::NEG_INFINITY);
        for p in positions {
            half_x = half_x.max(p[0].abs());
            min_y = min_y.min(p[1]);
            max_y = max_y.max(p[1]);
        }
        // Rounded as look files write them, so a written look reproduces the bake exactly.
        let round = |x: f32| (x * 1e6).round() / 1e6;
        let half = round(half_x.max((max_y - min_y) * 0.5) * 1.02);
        (half.is_finite() && half > 0.0).then_some(FaceProjection {
            centre: [0.0, round((min_y + max_y) * 0.5), 0.0],
            half_size: half,
        })
    }

    /// The UV of a head-space position (v down, as glTF).
    pub fn uv(&self, p: [f32; 3]) -> [f32; 2] {
        let s = 0.5 / self.half_size;
        [
            0.5 + (p[0] - self.centre[0]) * s,
            0.5 - (p[1] - self.centre[1]) * s,
        ]
    }

    /// Checks the numbers a look file gives.
    pub fn check(&self) -> Result<(), String> {
        if !self
            .centre
            .iter()
            .all(|c| c.is_finite() && c.abs() <= 1.0e3)
        {
            return Err("face_shadow_projection.centre must be finite, within 1000 m".into());
        }
        if !(self.half_size.is_finite() && self.half_size > 1.0e-5 && self.half_size <= 1.0e3) {
            return Err("face_shadow_projection.half_size must be in 0.00001..=1000".into());
        }
        Ok(())
    }
}

/// The first texture slot of `material`, other than the face map, that reads UV set 1 (which
/// the head projection would overwrite).
pub fn uv_set_1_user(material: &Material) -> Option<&'static str> {
    let on_set_1 = |t: &Option<TextureRef>| t.as_ref().is_some_and(|t| t.tex_coord == 1);
    let mut slots = vec![
        ("base colour texture", &material.base_color_texture),
        (
            "metallic-roughness texture",
            &material.metallic_roughness_texture,
        ),
        ("normal texture", &material.normal_texture),
        ("occlusion texture", &material.occlusion_texture),
        ("emissive texture", &material.emissive_texture),
    ];
    if let Some(t) = &material.toon {
        slots.extend([
            ("shadow mask", &t.shadow_mask),
            ("AO texture", &t.ao),
            ("lines mask", &t.lines_mask),
        ]);
    }
    slots
        .into_iter()
        .find(|(_, t)| on_set_1(t))
        .map(|(name, _)| name)
}
