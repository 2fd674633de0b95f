//! The decoded G-buffer of one pixel and the shading-model IDs, in Rust. Twin of
//! `encode_gbuffer` / `decode_gbuffer` in `glsl/include/gbuffer.glsl`.

use crate::layout::FIELDS;
use crate::normal::{oct_decode, oct_encode};
use crate::pack::{pack, unpack, unpack_targets, FieldValues, Texels};
use glam::{Vec2, Vec3};

/// The shading models (4-bit IDs written in the G-buffer).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum ShadingModel {
    /// Base colour only.
    Unlit = 0,
    /// Metallic-roughness PBR.
    DefaultLit = 1,
    /// Toon body: half-Lambert, shadow mask, AO, ramp.
    ToonBody = 2,
    /// Toon face: SDF face shadow, then the ramp.
    ToonFace = 3,
    /// Toon hair: Blinn-Phong with a masked highlight band.
    ToonHair = 4,
    /// MToon (VRM).
    MToon = 5,
}

impl ShadingModel {
    /// The model with this ID, if any.
    pub fn from_id(id: u8) -> Option<ShadingModel> {
        use ShadingModel::*;
        [Unlit, DefaultLit, ToonBody, ToonFace, ToonHair, MToon]
            .into_iter()
            .find(|m| *m as u8 == id)
    }
}

/// Flag: the pixel belongs to an eyebrow.
pub const FLAG_EYEBROW: u8 = 1;
/// Flag: the pixel receives the hair shadow (faces).
pub const FLAG_RECEIVES_HAIR_SHADOW: u8 = 2;
/// Flag: the pixel casts the hair shadow (hair).
pub const FLAG_CASTS_HAIR_SHADOW: u8 = 4;
/// Flag: the pixel's material draws outlines.
pub const FLAG_OUTLINE: u8 = 8;

/// Everything the G-buffer holds for one pixel, decoded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GBuffer {
    /// Linear base colour.
    pub base_color: Vec3,
    /// Ambient occlusion (1 = none).
    pub ao: f32,
    /// Unit world-space normal.
    pub normal: Vec3,
    /// Shading-model ID (0..16).
    pub shading_model: u8,
    /// Flags (0..16).
    pub flags: u8,
    /// Perceptual roughness.
    pub roughness: f32,
    /// Metallic.
    pub metallic: f32,
    /// Row of the material table.
    pub material_index: u16,
    /// Shadow-mask sample.
    pub shadow_mask: f32,
    /// Face shadow map at u.
    pub face_sdf: f32,
    /// Face shadow map at 1 - u.
    pub face_sdf_mirrored: f32,
    /// Hair highlight mask.
    pub highlight_mask: f32,
    /// Silhouette / outline ID.
    pub outline_id: u8,
    /// Extra-lines mask.
    pub lines_mask: f32,
    /// Hair mask.
    pub hair_mask: f32,
    /// Emissive texture sample (linear; 1 where the material has no emissive texture).
    pub emission: Vec3,
}

/// Index of the field `name` in [`FIELDS`] (`usize::MAX` when there is none), evaluated at
/// compile time where it is used (`field!`), so decoding a pixel looks no name up.
const fn index(name: &str) -> usize {
    let mut i = 0;
    while i < FIELDS.len() {
        if same_name(FIELDS[i].name, name) {
            return i;
        }
        i += 1;
    }
    usize::MAX
}

const fn same_name(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

/// The compile-time index of a field by name (a name not in [`FIELDS`] does not compile).
macro_rules! field {
    ($name:literal) => {
        const {
            let i = index($name);
            assert!(i != usize::MAX, "not a G-buffer field");
            i
        }
    };
}

/// The largest rim term an MToon material can produce, per channel: the matcap factor (when
/// it has a matcap texture) plus the parametric rim colour (textures and the fresnel term
/// are at most 1). The G-buffer stores the rim divided by this bound.
pub fn mtoon_rim_bound(matcap_factor: Vec3, has_matcap: bool, rim_color: Vec3) -> Vec3 {
    let matcap = if has_matcap {
        matcap_factor
    } else {
        Vec3::ZERO
    };
    (matcap.max(Vec3::ZERO) + rim_color.max(Vec3::ZERO)).max(Vec3::splat(1e-6))
}

impl GBuffer {
    /// The field values of this pixel in table order.
    pub fn to_fields(&self) -> FieldValues {
        let mut v = [0.0; FIELDS.len()];
        let oct = oct_encode(self.normal);
        let set = |v: &mut FieldValues, index: usize, x: f32| {
            if let Some(slot) = v.get_mut(index) {
                *slot = x;
            }
        };
        set(&mut v, field!("base_color_r"), self.base_color.x);
        set(&mut v, field!("base_color_g"), self.base_color.y);
        set(&mut v, field!("base_color_b"), self.base_color.z);
        set(&mut v, field!("ao"), self.ao);
        set(&mut v, field!("normal_oct_x"), oct.x);
        set(&mut v, field!("normal_oct_y"), oct.y);
        set(
            &mut v,
            field!("shading_model"),
            f32::from(self.shading_model),
        );
        set(&mut v, field!("flags"), f32::from(self.flags));
        set(&mut v, field!("roughness"), self.roughness);
        set(&mut v, field!("metallic"), self.metallic);
        set(
            &mut v,
            field!("material_index"),
            f32::from(self.material_index),
        );
        set(&mut v, field!("shadow_mask"), self.shadow_mask);
        set(&mut v, field!("face_sdf"), self.face_sdf);
        set(&mut v, field!("face_sdf_mirrored"), self.face_sdf_mirrored);
        set(&mut v, field!("highlight_mask"), self.highlight_mask);
        set(&mut v, field!("outline_id"), f32::from(self.outline_id));
        set(&mut v, field!("lines_mask"), self.lines_mask);
        set(&mut v, field!("hair_mask"), self.hair_mask);
        set(&mut v, field!("emission_r"), self.emission.x);
        set(&mut v, field!("emission_g"), self.emission.y);
        set(&mut v, field!("emission_b"), self.emission.z);
        v
    }

    /// Rebuilds a pixel from field values in table order.
    pub fn from_fields(v: &FieldValues) -> GBuffer {
        let get = |index: usize| v.get(index).copied().unwrap_or(0.0);
        GBuffer {
            base_color: Vec3::new(
                get(field!("base_color_r")),
                get(field!("base_color_g")),
                get(field!("base_color_b")),
            ),
            ao: get(field!("ao")),
            normal: oct_decode(Vec2::new(
                get(field!("normal_oct_x")),
                get(field!("normal_oct_y")),
            )),
            shading_model: get(field!("shading_model")) as u8,
            flags: get(field!("flags")) as u8,
            roughness: get(field!("roughness")),
            metallic: get(field!("metallic")),
            material_index: get(field!("material_index")) as u16,
            shadow_mask: get(field!("shadow_mask")),
            face_sdf: get(field!("face_sdf")),
            face_sdf_mirrored: get(field!("face_sdf_mirrored")),
            highlight_mask: get(field!("highlight_mask")),
            outline_id: get(field!("outline_id")) as u8,
            lines_mask: get(field!("lines_mask")),
            hair_mask: get(field!("hair_mask")),
            emission: Vec3::new(
                get(field!("emission_r")),
                get(field!("emission_g")),
                get(field!("emission_b")),
            ),
        }
    }

    /// MToon: the shade colour term (`shadeColorFactor` x shade-multiply texture), stored
    /// square-root encoded in the toon channels.
    pub fn mtoon_shade(&self) -> Vec3 {
        let s = Vec3::new(self.shadow_mask, self.face_sdf, self.face_sdf_mirrored);
        s * s
    }

    /// MToon: the shading-shift texture sample (R), in the highlight-mask channel.
    pub fn mtoon_shift_sample(&self) -> f32 {
        self.highlight_mask
    }

    /// MToon: the rim term before lighting (matcap + parametric rim, times the rim-multiply
    /// texture) divided per channel by `bound` ([`mtoon_rim_bound`]), stored square-root
    /// encoded in the roughness, metallic and AO channels.
    pub fn mtoon_rim(&self, bound: Vec3) -> Vec3 {
        let s = Vec3::new(self.roughness, self.metallic, self.ao);
        s * s * bound
    }

    /// MToon: stores a shade colour and a shift sample (the base pass's encoding).
    pub fn set_mtoon_shade(&mut self, shade: Vec3, shift_sample: f32) {
        let s = shade.clamp(Vec3::ZERO, Vec3::ONE);
        self.shadow_mask = s.x.sqrt();
        self.face_sdf = s.y.sqrt();
        self.face_sdf_mirrored = s.z.sqrt();
        self.highlight_mask = shift_sample;
    }

    /// MToon: stores a rim term divided per channel by `bound` (the base pass's encoding).
    pub fn set_mtoon_rim(&mut self, rim: Vec3, bound: Vec3) {
        let r = (rim / bound.max(Vec3::splat(1e-6))).clamp(Vec3::ZERO, Vec3::ONE);
        self.roughness = r.x.sqrt();
        self.metallic = r.y.sqrt();
        self.ao = r.z.sqrt();
    }

    /// Encodes into target texels (what the base pass writes).
    pub fn encode(&self) -> Texels {
        pack(&self.to_fields())
    }

    /// Decodes target texels (what the lighting and post passes read).
    pub fn decode(texels: &Texels) -> GBuffer {
        GBuffer::from_fields(&unpack(texels))
    }

    /// [`GBuffer::decode`] of the targets in `targets` (bit i = target i) alone, the others
    /// taken as zero texels: for a readback that holds only some targets.
    pub fn decode_targets(texels: &Texels, targets: u32) -> GBuffer {
        GBuffer::from_fields(&unpack_targets(texels, targets))
    }
}
