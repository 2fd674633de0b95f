//! The look file's TOML schema (documented in `docs/toon-materials.md`). Unknown keys are
//! errors.

use crate::scene::load::toon_ext::ModelName;
use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::Deserialize;
use std::fmt;

/// A whole look file.
#[derive(Deserialize, Debug, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct LookFile {
    #[serde(default)]
    pub heads: Vec<LookHead>,
    #[serde(default)]
    pub materials: Vec<LookMaterial>,
    #[serde(default)]
    pub outlines: Vec<LookOutline>,
}

/// A `model` value: one of sumi's toon models, or `authored` (the material keeps what the
/// model file gives it: its MToon or glTF look, or its glTF toon data).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum LookModel {
    Toon(ModelName),
    Authored,
}

impl<'de> Deserialize<'de> for LookModel {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(rename_all = "lowercase")]
        enum Name {
            Body,
            Face,
            Hair,
            Eyebrow,
            Authored,
        }
        Ok(match Name::deserialize(d)? {
            Name::Body => LookModel::Toon(ModelName::Body),
            Name::Face => LookModel::Toon(ModelName::Face),
            Name::Hair => LookModel::Toon(ModelName::Hair),
            Name::Eyebrow => LookModel::Toon(ModelName::Eyebrow),
            Name::Authored => LookModel::Authored,
        })
    }
}

/// An outline style as written in look files.
#[derive(Deserialize, Debug, Clone, Copy)]
#[serde(rename_all = "lowercase")]
pub(super) enum StyleName {
    None,
    Post,
    Hull,
    Both,
}

/// A hull width mode as written in look files.
#[derive(Deserialize, Debug, Clone, Copy)]
#[serde(rename_all = "lowercase")]
pub(super) enum WidthModeName {
    World,
    Screen,
}

/// An `[[outlines]]` entry: a material glob, its outline style and hull values.
#[derive(Deserialize, Debug, Clone)]
#[serde(deny_unknown_fields)]
pub(super) struct LookOutline {
    #[serde(rename = "match")]
    pub pattern: String,
    pub style: StyleName,
    pub width_mode: Option<WidthModeName>,
    pub width: Option<f32>,
    pub color: Option<[f32; 3]>,
}

/// A `[[heads]]` entry.
#[derive(Deserialize, Debug)]
#[serde(deny_unknown_fields)]
pub(super) struct LookHead {
    pub name: Option<String>,
    pub node: String,
    pub front: Option<[f32; 3]>,
    pub right: Option<[f32; 3]>,
}

/// An image of the look, with the UV set that reads it.
#[derive(Debug, Clone)]
pub(super) struct LookTexture {
    pub image: String,
    pub tex_coord: u32,
}

/// A ramp image of the look, with the row to use.
#[derive(Debug, Clone)]
pub(super) struct LookRamp {
    pub image: String,
    pub row: u32,
    pub rows: u32,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TextureTable {
    image: String,
    #[serde(default)]
    tex_coord: u32,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RampTable {
    image: String,
    #[serde(default)]
    row: u32,
    #[serde(default = "one")]
    rows: u32,
}

fn one() -> u32 {
    1
}

/// Deserialises `"path"` or a table with `$table`'s keys into `$ty`.
macro_rules! path_or_table {
    ($ty:ident, $table:ident, $expecting:literal, $path:expr, $convert:expr) => {
        impl<'de> Deserialize<'de> for $ty {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                struct V;
                impl<'de> Visitor<'de> for V {
                    type Value = $ty;
                    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                        f.write_str($expecting)
                    }
                    fn visit_str<E: de::Error>(self, v: &str) -> Result<$ty, E> {
                        Ok($path(v.to_string()))
                    }
                    fn visit_map<A: MapAccess<'de>>(self, map: A) -> Result<$ty, A::Error> {
                        let table =
                            $table::deserialize(de::value::MapAccessDeserializer::new(map))?;
                        Ok($convert(table))
                    }
                }
                d.deserialize_any(V)
            }
        }
    };
}

path_or_table!(
    LookTexture,
    TextureTable,
    "an image path or a table { image = \"...\", tex_coord = 0 }",
    |image| LookTexture {
        image,
        tex_coord: 0
    },
    |t: TextureTable| LookTexture {
        image: t.image,
        tex_coord: t.tex_coord
    }
);

path_or_table!(
    LookRamp,
    RampTable,
    "an image path or a table { image = \"...\", row = 0, rows = 1 }",
    |image| LookRamp {
        image,
        row: 0,
        rows: 1
    },
    |t: RampTable| LookRamp {
        image: t.image,
        row: t.row,
        rows: t.rows
    }
);

/// `face_shadow_projection = { centre = [x, y, z], half_size = s }`: the face shadow map
/// is read through the head projection (head space, metres) instead of the face's UVs.
#[derive(Deserialize, Debug, Clone, Copy)]
#[serde(deny_unknown_fields)]
pub(super) struct ProjectionTable {
    pub centre: [f32; 3],
    pub half_size: f32,
}

/// A `[[materials]]` entry: a glob and the toon keys it sets.
#[derive(Deserialize, Debug, Clone, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct LookMaterial {
    #[serde(rename = "match")]
    pub pattern: String,
    pub model: Option<LookModel>,
    pub ramp: Option<LookRamp>,
    pub shadow_mask: Option<LookTexture>,
    pub shadow_mask_alpha: Option<f32>,
    pub ao: Option<LookTexture>,
    pub ao_intensity: Option<f32>,
    pub face_shadow_map: Option<LookTexture>,
    pub face_shadow_smoothing: Option<f32>,
    pub face_shadow_projection: Option<ProjectionTable>,
    pub head: Option<String>,
    pub highlight_mask: Option<LookTexture>,
    pub highlight_intensity: Option<f32>,
    pub shininess: Option<f32>,
    pub highlight_edges: Option<[f32; 2]>,
    pub rim_color: Option<[f32; 3]>,
    pub rim_exponent: Option<f32>,
    pub rim_threshold: Option<f32>,
    pub outline_color: Option<[f32; 3]>,
    pub outline_width: Option<f32>,
    pub outline: Option<bool>,
    pub lines_mask: Option<LookTexture>,
    pub hair_mask: Option<bool>,
    pub receives_hair_shadow: Option<bool>,
    pub receives_shadows: Option<bool>,
}

impl LookMaterial {
    /// Lays `later` over `self`: every key `later` sets wins.
    pub fn overlay(&mut self, later: &LookMaterial) {
        macro_rules! over {
            ($($field:ident),*) => {
                $(if later.$field.is_some() {
                    self.$field = later.$field.clone();
                })*
            };
        }
        over!(
            model,
            ramp,
            shadow_mask,
            shadow_mask_alpha,
            ao,
            ao_intensity,
            face_shadow_map,
            face_shadow_smoothing,
            face_shadow_projection,
            head,
            highlight_mask,
            highlight_intensity,
            shininess,
            highlight_edges,
            rim_color,
            rim_exponent,
            rim_threshold,
            outline_color,
            outline_width,
            outline,
            lines_mask,
            hair_mask,
            receives_hair_shadow,
            receives_shadows
        );
    }
}
