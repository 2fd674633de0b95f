//! The lights of a frame: a rig of directional, point and spot lights, the ambient term,
//! which light is the main one (it drives the ramp fully and owns the shadow map), and
//! their packing for the GPU.

use crate::gpu_types::{LightData, LightingParams, LIGHT_DIRECTIONAL, LIGHT_POINT, LIGHT_SPOT};
use crate::gpu_types::{OPTION_DIRECT_OVER_PI, OPTION_RIM_LIT_SIDE, OPTION_SHADOWS};
use glam::{Mat4, Vec3};
use sumi_gbuffer::scene::{Aabb, LightKind, Scene};

/// One light of the rig.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigLight {
    /// Kind (and spot cone angles).
    pub kind: LightKind,
    /// Linear colour.
    pub color: Vec3,
    /// Intensity (multiplies the colour; 1 = the seed formulas' unit light).
    pub intensity: f32,
    /// World position (point and spot).
    pub position: Vec3,
    /// Unit direction the light travels (directional and spot).
    pub direction: Vec3,
    /// Range (`None` = infinite).
    pub range: Option<f32>,
}

impl RigLight {
    /// A directional light of `intensity` travelling along `direction`.
    pub fn directional(direction: Vec3, color: Vec3, intensity: f32) -> RigLight {
        RigLight {
            kind: LightKind::Directional,
            color,
            intensity,
            position: Vec3::ZERO,
            direction: direction.normalize_or(Vec3::NEG_Z),
            range: None,
        }
    }

    /// The light as the GPU reads it.
    pub fn data(&self) -> LightData {
        let (kind, cone) = match self.kind {
            LightKind::Directional => (LIGHT_DIRECTIONAL, [0.0, 1.0, 0.0, 0.0]),
            LightKind::Point => (LIGHT_POINT, [0.0, 1.0, 0.0, 0.0]),
            LightKind::Spot {
                inner_cone,
                outer_cone,
            } => (LIGHT_SPOT, [outer_cone.cos(), inner_cone.cos(), 0.0, 0.0]),
        };
        let c = self.color * self.intensity;
        LightData {
            position_kind: self.position.extend(kind).to_array(),
            direction_range: self.direction.extend(self.range.unwrap_or(0.0)).to_array(),
            color: [c.x, c.y, c.z, 0.0],
            cone,
        }
    }
}

/// How the main light's received shadows look.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShadowSettings {
    /// Shadow map side in texels.
    pub resolution: u32,
    /// Half-width of the lit-fraction smoothstep (0 = a hard step; crisp toon edges want
    /// small values).
    pub edge: f32,
    /// Depth bias in shadow-map depth units.
    pub depth_bias: f32,
    /// Normal offset in shadow-map texels (keeps lit surfaces from shadowing themselves).
    pub normal_offset_texels: f32,
}

impl Default for ShadowSettings {
    fn default() -> Self {
        ShadowSettings {
            resolution: 2048,
            edge: 0.1,
            depth_bias: 0.002,
            normal_offset_texels: 1.5,
        }
    }
}

/// The lights of a frame and how they are combined.
#[derive(Debug, Clone, PartialEq)]
pub struct LightRig {
    /// The lights (at most [`crate::gpu_types::MAX_LIGHTS`] are used).
    pub lights: Vec<RigLight>,
    /// Ambient colour times intensity.
    pub ambient: Vec3,
    /// Index of the main light; `None` = the brightest directional light, else light 0.
    pub main: Option<usize>,
    /// Rim light only on the main light's lit side.
    pub rim_lit_side: bool,
    /// Received shadows from the main light (directional only), or none.
    pub shadows: Option<ShadowSettings>,
    /// The ambient's ground colour for MToon's direction-dependent GI; `None` = `ambient`
    /// (a uniform ambient, under which `giEqualizationFactor` changes nothing).
    pub ambient_ground: Option<Vec3>,
    /// MToon direct light divided by pi, as three.js r155+ does (for comparisons with it).
    pub direct_over_pi: bool,
}

impl Default for LightRig {
    fn default() -> Self {
        LightRig {
            lights: Vec::new(),
            ambient: Vec3::ZERO,
            main: None,
            rim_lit_side: false,
            shadows: None,
            ambient_ground: None,
            direct_over_pi: false,
        }
    }
}

impl LightRig {
    /// One directional light of unit intensity: the seed formulas' setting.
    pub fn single(direction: Vec3) -> LightRig {
        LightRig {
            lights: vec![RigLight::directional(direction, Vec3::ONE, 1.0)],
            ..LightRig::default()
        }
    }

    /// The default key / fill / rim rig for a character facing +Z: a warm key from the
    /// front-left above (with shadows), a cool weak fill from the right, a rim from behind,
    /// and a little ambient.
    pub fn key_fill_rim() -> LightRig {
        LightRig {
            lights: vec![
                RigLight::directional(
                    Vec3::new(0.5, -0.55, -0.65),
                    Vec3::new(1.0, 0.97, 0.92),
                    1.0,
                ),
                RigLight::directional(Vec3::new(-0.7, -0.2, -0.5), Vec3::new(0.8, 0.88, 1.0), 0.25),
                RigLight::directional(Vec3::new(0.2, -0.3, 0.9), Vec3::ONE, 0.35),
            ],
            ambient: Vec3::splat(0.08),
            main: Some(0),
            rim_lit_side: false,
            shadows: Some(ShadowSettings::default()),
            ..LightRig::default()
        }
    }

    /// The glTF file's `KHR_lights_punctual` lights (intensities taken as they are).
    pub fn from_scene(scene: &Scene) -> LightRig {
        LightRig {
            lights: scene
                .lights
                .iter()
                .map(|l| RigLight {
                    kind: l.kind,
                    color: l.color,
                    intensity: l.intensity,
                    position: l.position,
                    direction: l.direction,
                    range: l.range,
                })
                .collect(),
            ..LightRig::default()
        }
    }

    /// The main light: `main` if valid, else the brightest directional light, else 0.
    pub fn main_light(&self) -> Option<usize> {
        if let Some(i) = self.main.filter(|&i| i < self.lights.len()) {
            return Some(i);
        }
        let brightness = |l: &RigLight| l.intensity * l.color.max_element();
        self.lights
            .iter()
            .enumerate()
            .filter(|(_, l)| l.kind == LightKind::Directional)
            .max_by(|a, b| brightness(a.1).total_cmp(&brightness(b.1)))
            .map(|(i, _)| i)
            .or((!self.lights.is_empty()).then_some(0))
    }

    /// The rig without the point and spot lights whose range cannot reach `bounds` (range
    /// sphere against the box), the main light kept and re-indexed. Lights without a range
    /// are kept.
    pub fn culled(&self, bounds: &Aabb) -> LightRig {
        let main = self.main_light();
        let reaches = |l: &RigLight| match (l.kind, l.range) {
            (LightKind::Directional, _) | (_, None) => true,
            (_, Some(range)) => {
                bounds.is_empty()
                    || l.position
                        .clamp(bounds.min, bounds.max)
                        .distance(l.position)
                        <= range
            }
        };
        let mut out = LightRig {
            lights: Vec::with_capacity(self.lights.len()),
            main: None,
            ..self.clone()
        };
        for (i, l) in self.lights.iter().enumerate() {
            if Some(i) == main {
                out.main = Some(out.lights.len());
                out.lights.push(*l);
            } else if reaches(l) {
                out.lights.push(*l);
            }
        }
        out
    }

    /// The lights as the GPU reads them (at most `MAX_LIGHTS`): the main light first, then
    /// the others in the rig's order. The shaders' loop over the other lights starts after
    /// it, so it never runs an iteration for the main light (on a CPU rasteriser even a
    /// skipped iteration costs what a lit one does).
    pub fn light_data(&self) -> Vec<LightData> {
        let main = self.main_light();
        let others = self
            .lights
            .iter()
            .enumerate()
            .filter(|&(i, _)| Some(i) != main)
            .map(|(_, l)| l);
        main.map(|i| &self.lights[i])
            .into_iter()
            .chain(others)
            .take(crate::gpu_types::MAX_LIGHTS)
            .map(RigLight::data)
            .collect()
    }

    /// Whether the GPU's light list holds lights after the main one ([`LightRig::light_data`]),
    /// so the shaders' loop over the others runs.
    pub fn has_lights_beyond_main(&self) -> bool {
        self.light_data().len() > usize::from(self.main_light().is_some())
    }

    /// Whether the main light casts a shadow map (shadows on and it is directional).
    pub fn casts_shadow_map(&self) -> bool {
        self.shadows.is_some()
            && self
                .main_light()
                .is_some_and(|i| self.lights[i].kind == LightKind::Directional)
    }

    /// The world-to-shadow-clip transform of the main light fitted around `bounds`, and the
    /// world size of one shadow-map texel.
    pub fn shadow_view_proj(&self, bounds: &Aabb) -> (Mat4, f32) {
        let resolution = self.shadows.map_or(2048, |s| s.resolution).max(1);
        let direction = self
            .main_light()
            .map_or(Vec3::NEG_Z, |i| self.lights[i].direction);
        let (center, radius) = if bounds.is_empty() {
            (Vec3::ZERO, 1.0)
        } else {
            (bounds.center(), bounds.radius().max(1e-3) * 1.02)
        };
        let eye = center - direction * radius * 2.0;
        let up = if direction.cross(Vec3::Y).length() < 1e-3 {
            Vec3::Z
        } else {
            Vec3::Y
        };
        let view = glam::camera::rh::view::look_at_mat4(eye, center, up);
        let proj = glam::camera::rh::proj::vulkan::orthographic(
            -radius,
            radius,
            -radius,
            radius,
            radius * 0.5,
            radius * 3.5,
        );
        (proj * view, 2.0 * radius / resolution as f32)
    }

    /// The lighting settings as the GPU reads them, with the shadow transform of `bounds`.
    pub fn params(&self, bounds: &Aabb) -> LightingParams {
        let count = self.lights.len().min(crate::gpu_types::MAX_LIGHTS) as u32;
        let mut options = 0;
        if self.rim_lit_side {
            options |= OPTION_RIM_LIT_SIDE;
        }
        if self.direct_over_pi {
            options |= OPTION_DIRECT_OVER_PI;
        }
        let shadows = self.casts_shadow_map();
        if shadows {
            options |= OPTION_SHADOWS;
        }
        let s = self.shadows.unwrap_or_default();
        let (view_proj, texel) = self.shadow_view_proj(bounds);
        LightingParams {
            counts: [
                count,
                // `light_data` puts the main light first.
                self.main_light().map_or(u32::MAX, |_| 0),
                options,
                0,
            ],
            ambient: self.ambient.extend(0.0).to_array(),
            ambient_ground: self
                .ambient_ground
                .unwrap_or(self.ambient)
                .extend(0.0)
                .to_array(),
            shadow: [s.edge, s.depth_bias, s.normal_offset_texels * texel, texel],
            shadow_view_proj: view_proj.to_cols_array_2d(),
        }
    }
}
