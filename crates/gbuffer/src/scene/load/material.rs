//! glTF materials (metallic-roughness, normal/occlusion/emissive, alpha, unlit, emissive
//! strength, texture transforms), textures and samplers.

use super::{label, mtoon_ext, mtoon_v0, toon_ext, Ctx};
use crate::scene::{
    AlphaMode, Filter, Material, SamplerInfo, SceneError, Texture, TextureRef, TextureTransform,
    Wrap,
};
use glam::{Vec2, Vec3, Vec4};
use gltf::json::{self, texture as jt, validation::Checked};
use serde::Deserialize;
use serde_json::Value;

/// The sampler of a texture without one: linear, linear mips, repeat.
pub(crate) fn default_sampler() -> SamplerInfo {
    SamplerInfo {
        mag: Filter::Linear,
        min: Filter::Linear,
        mipmap: Some(Filter::Linear),
        wrap_u: Wrap::Repeat,
        wrap_v: Wrap::Repeat,
    }
}

fn wrap(w: &Checked<jt::WrappingMode>) -> Wrap {
    match w {
        Checked::Valid(jt::WrappingMode::ClampToEdge) => Wrap::ClampToEdge,
        Checked::Valid(jt::WrappingMode::MirroredRepeat) => Wrap::MirroredRepeat,
        _ => Wrap::Repeat,
    }
}

fn sampler_info(s: &jt::Sampler) -> SamplerInfo {
    let mag = match s.mag_filter {
        Some(Checked::Valid(jt::MagFilter::Nearest)) => Filter::Nearest,
        _ => Filter::Linear,
    };
    let (min, mipmap) = match s.min_filter {
        Some(Checked::Valid(f)) => match f {
            jt::MinFilter::Nearest => (Filter::Nearest, None),
            jt::MinFilter::Linear => (Filter::Linear, None),
            jt::MinFilter::NearestMipmapNearest => (Filter::Nearest, Some(Filter::Nearest)),
            jt::MinFilter::LinearMipmapNearest => (Filter::Linear, Some(Filter::Nearest)),
            jt::MinFilter::NearestMipmapLinear => (Filter::Nearest, Some(Filter::Linear)),
            jt::MinFilter::LinearMipmapLinear => (Filter::Linear, Some(Filter::Linear)),
        },
        _ => (Filter::Linear, Some(Filter::Linear)),
    };
    SamplerInfo {
        mag,
        min,
        mipmap,
        wrap_u: wrap(&s.wrap_s),
        wrap_v: wrap(&s.wrap_t),
    }
}

/// The textures of the document, with their images and samplers checked to exist.
pub(crate) fn textures(root: &json::Root, ctx: &Ctx) -> Result<Vec<Texture>, SceneError> {
    root.textures
        .iter()
        .enumerate()
        .map(|(i, t)| {
            let what = label("texture", i, t.name.as_deref());
            let image = t.source.value();
            if image >= root.images.len() {
                return Err(ctx.content(format!(
                    "{what}: source {image} is out of range ({} images)",
                    root.images.len()
                )));
            }
            let sampler = match t.sampler {
                None => default_sampler(),
                Some(s) => sampler_info(root.samplers.get(s.value()).ok_or_else(|| {
                    ctx.content(format!("{what}: sampler {} does not exist", s.value()))
                })?),
            };
            Ok(Texture { image, sampler })
        })
        .collect()
}

/// `KHR_texture_transform` as raw JSON (on normal, occlusion and toon texture infos).
#[derive(Deserialize, Default)]
#[serde(rename_all = "camelCase")]
struct RawTransform {
    offset: Option<[f32; 2]>,
    rotation: Option<f32>,
    scale: Option<[f32; 2]>,
    tex_coord: Option<u32>,
}

/// A transform and its texCoord override.
pub(crate) type Transform = (TextureTransform, Option<u32>);

/// Reads `KHR_texture_transform` from a texture info's raw `extensions` object.
pub(crate) fn raw_transform(
    extensions: Option<&serde_json::Map<String, Value>>,
    what: &str,
    ctx: &Ctx,
) -> Result<Option<Transform>, SceneError> {
    let Some(value) = extensions.and_then(|e| e.get("KHR_texture_transform")) else {
        return Ok(None);
    };
    let raw = RawTransform::deserialize(value)
        .map_err(|e| ctx.content(format!("{what}: KHR_texture_transform: {e}")))?;
    Ok(Some((
        TextureTransform {
            offset: Vec2::from_array(raw.offset.unwrap_or([0.0, 0.0])),
            rotation: raw.rotation.unwrap_or(0.0),
            scale: Vec2::from_array(raw.scale.unwrap_or([1.0, 1.0])),
        },
        raw.tex_coord,
    )))
}

/// A checked texture reference: the texture exists, the UV set is 0 or 1.
pub(crate) fn texture_ref(
    index: usize,
    tex_coord: u32,
    transform: Option<Transform>,
    what: &str,
    texture_count: usize,
    ctx: &Ctx,
) -> Result<TextureRef, SceneError> {
    if index >= texture_count {
        return Err(ctx.content(format!(
            "{what}: texture {index} does not exist ({texture_count} textures)"
        )));
    }
    let (transform, override_) = transform.unwrap_or_default();
    let mut tex_coord = override_.unwrap_or(tex_coord);
    if tex_coord > 1 {
        tracing::warn!(
            "{}: {what} uses TEXCOORD_{tex_coord}; only sets 0 and 1 are loaded, using 0",
            ctx.path.display()
        );
        tex_coord = 0;
    }
    Ok(TextureRef {
        texture: index,
        tex_coord,
        transform,
    })
}

fn info_ref(
    info: &Option<jt::Info>,
    what: &str,
    texture_count: usize,
    ctx: &Ctx,
) -> Result<Option<TextureRef>, SceneError> {
    let Some(info) = info else {
        return Ok(None);
    };
    let transform = info
        .extensions
        .as_ref()
        .and_then(|e| e.texture_transform.as_ref())
        .map(|t| {
            (
                TextureTransform {
                    offset: Vec2::from_array(t.offset.0),
                    rotation: t.rotation.0,
                    scale: Vec2::from_array(t.scale.0),
                },
                t.tex_coord,
            )
        });
    texture_ref(
        info.index.value(),
        info.tex_coord,
        transform,
        what,
        texture_count,
        ctx,
    )
    .map(Some)
}

/// The materials of the document, in order.
pub(crate) fn materials(root: &json::Root, ctx: &Ctx) -> Result<Vec<Material>, SceneError> {
    let count = root.textures.len();
    let mut out = Vec::with_capacity(root.materials.len());
    for (i, m) in root.materials.iter().enumerate() {
        let what = label("material", i, m.name.as_deref());
        let slot = |s: &str| format!("{what} {s}");
        let pbr = &m.pbr_metallic_roughness;
        let ext = m.extensions.as_ref();
        let normal_texture = match &m.normal_texture {
            None => None,
            Some(n) => {
                let t = raw_transform(n.extensions.as_ref().map(|e| &e.others), &what, ctx)?;
                let r = texture_ref(
                    n.index.value(),
                    n.tex_coord,
                    t,
                    &slot("normalTexture"),
                    count,
                    ctx,
                )?;
                Some(r)
            }
        };
        let occlusion_texture = match &m.occlusion_texture {
            None => None,
            Some(o) => {
                let t = raw_transform(o.extensions.as_ref().map(|e| &e.others), &what, ctx)?;
                let r = texture_ref(
                    o.index.value(),
                    o.tex_coord,
                    t,
                    &slot("occlusionTexture"),
                    count,
                    ctx,
                )?;
                Some(r)
            }
        };
        let alpha_mode = match m.alpha_mode {
            Checked::Valid(json::material::AlphaMode::Opaque) => AlphaMode::Opaque,
            Checked::Valid(json::material::AlphaMode::Mask) => AlphaMode::Mask,
            Checked::Valid(json::material::AlphaMode::Blend) => AlphaMode::Blend,
            Checked::Invalid => return Err(ctx.content(format!("{what}: invalid alphaMode"))),
        };
        let emissive_strength = ext
            .and_then(|e| e.emissive_strength.as_ref())
            .map_or(1.0, |s| s.emissive_strength.0);
        let others = ext.map(|e| &e.others);
        let mtoon = mtoon_ext::material(others, alpha_mode, &what, count, ctx)?;
        let emissive_strength =
            emissive_strength * mtoon_ext::emissive_multiplier(others, &what, ctx)?;
        let toon = match ext.and_then(|e| e.others.get(toon_ext::EXTENSION)) {
            Some(value) => Some(toon_ext::material(value, &what, count, ctx)?),
            None => None,
        };
        out.push(Material {
            name: m.name.clone().unwrap_or_else(|| format!("material {i}")),
            base_color_factor: Vec4::from_array(pbr.base_color_factor.0),
            base_color_texture: info_ref(
                &pbr.base_color_texture,
                &slot("baseColorTexture"),
                count,
                ctx,
            )?,
            metallic_factor: pbr.metallic_factor.0,
            roughness_factor: pbr.roughness_factor.0,
            metallic_roughness_texture: info_ref(
                &pbr.metallic_roughness_texture,
                &slot("metallicRoughnessTexture"),
                count,
                ctx,
            )?,
            normal_scale: m.normal_texture.as_ref().map_or(1.0, |n| n.scale),
            normal_texture,
            occlusion_strength: m.occlusion_texture.as_ref().map_or(1.0, |o| o.strength.0),
            occlusion_texture,
            emissive_factor: Vec3::from_array(m.emissive_factor.0) * emissive_strength,
            emissive_texture: info_ref(&m.emissive_texture, &slot("emissiveTexture"), count, ctx)?,
            alpha_mode,
            alpha_cutoff: m.alpha_cutoff.map_or(0.5, |c| c.0),
            double_sided: m.double_sided,
            unlit: mtoon.is_none() && ext.is_some_and(|e| e.unlit.is_some()),
            toon,
            mtoon,
            outline_override: None,
        });
    }
    mtoon_v0::migrate(root, &mut out, count, ctx)?;
    Ok(out)
}
