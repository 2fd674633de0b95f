//! The decoded G-buffer of one pixel and the shading-model IDs, in Rust. Twin of
//! `encode_gbuffer` / `decode_gbuffer` in `glsl/include/gbuffer.glsl`.

use crate::layout::FIELDS;
use crate::normal::{oct_decode, oct_encode};
use crate::pack::{pack, unpack, FieldValues, Texels};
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
}

fn index(name: &str) -> usize {
    FIELDS
        .iter()
        .position(|f| f.name == name)
        .unwrap_or(usize::MAX)
}

impl GBuffer {
    /// The field values of this pixel in table order.
    pub fn to_fields(&self) -> FieldValues {
        let mut v = [0.0; FIELDS.len()];
        let oct = oct_encode(self.normal);
        let set = |v: &mut FieldValues, name: &str, x: f32| {
            if let Some(slot) = v.get_mut(index(name)) {
                *slot = x;
            }
        };
        set(&mut v, "base_color_r", self.base_color.x);
        set(&mut v, "base_color_g", self.base_color.y);
        set(&mut v, "base_color_b", self.base_color.z);
        set(&mut v, "ao", self.ao);
        set(&mut v, "normal_oct_x", oct.x);
        set(&mut v, "normal_oct_y", oct.y);
        set(&mut v, "shading_model", f32::from(self.shading_model));
        set(&mut v, "flags", f32::from(self.flags));
        set(&mut v, "roughness", self.roughness);
        set(&mut v, "metallic", self.metallic);
        set(&mut v, "material_index", f32::from(self.material_index));
        set(&mut v, "shadow_mask", self.shadow_mask);
        set(&mut v, "face_sdf", self.face_sdf);
        set(&mut v, "face_sdf_mirrored", self.face_sdf_mirrored);
        set(&mut v, "highlight_mask", self.highlight_mask);
        set(&mut v, "outline_id", f32::from(self.outline_id));
        set(&mut v, "lines_mask", self.lines_mask);
        set(&mut v, "hair_mask", self.hair_mask);
        v
    }

    /// Rebuilds a pixel from field values in table order.
    pub fn from_fields(v: &FieldValues) -> GBuffer {
        let get = |name: &str| v.get(index(name)).copied().unwrap_or(0.0);
        GBuffer {
            base_color: Vec3::new(
                get("base_color_r"),
                get("base_color_g"),
                get("base_color_b"),
            ),
            ao: get("ao"),
            normal: oct_decode(Vec2::new(get("normal_oct_x"), get("normal_oct_y"))),
            shading_model: get("shading_model") as u8,
            flags: get("flags") as u8,
            roughness: get("roughness"),
            metallic: get("metallic"),
            material_index: get("material_index") as u16,
            shadow_mask: get("shadow_mask"),
            face_sdf: get("face_sdf"),
            face_sdf_mirrored: get("face_sdf_mirrored"),
            highlight_mask: get("highlight_mask"),
            outline_id: get("outline_id") as u8,
            lines_mask: get("lines_mask"),
            hair_mask: get("hair_mask"),
        }
    }

    /// Encodes into target texels (what the base pass writes).
    pub fn encode(&self) -> Texels {
        pack(&self.to_fields())
    }

    /// Decodes target texels (what the lighting and post passes read).
    pub fn decode(texels: &Texels) -> GBuffer {
        GBuffer::from_fields(&unpack(texels))
    }
}
