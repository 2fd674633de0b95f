//! The material and instance tables as the GPU reads them, packed from the scene.

use super::ramp_atlas::RampAtlas;
use crate::encoding::{
    ShadingModel, FLAG_CASTS_HAIR_SHADOW, FLAG_EYEBROW, FLAG_OUTLINE, FLAG_RECEIVES_HAIR_SHADOW,
};
use crate::gpu_types::{
    InstanceData, MaterialParams, MATERIAL_MTOON_RIM, MATERIAL_SHADE_IS_BASE,
    MATERIAL_UV_ANIMATION, STENCIL_EYEBROW, STENCIL_FACE, STENCIL_HAIR, STENCIL_MTOON,
    STENCIL_TOON,
};
use crate::scene::{
    AlphaMode, MToonMaterial, Material, OutlineWidthMode, Scene, TextureRef, TextureTransform,
    ToonModel,
};
use glam::{Mat4, Vec3};

/// The texture of each slot of [`crate::gpu_types::TEXTURE_SLOTS`] and whether it is sRGB.
/// An MToon material (one without toon inputs) holds its own textures in the toon slots
/// (see [`crate::gpu_types::MTOON_SLOTS`]).
pub fn material_slots(m: &Material) -> [(Option<TextureRef>, bool); 10] {
    if let (None, Some(t)) = (&m.toon, &m.mtoon) {
        let shade = t.shade_multiply_texture.filter(|_| !shade_is_base(m, t));
        return [
            (m.base_color_texture, true),
            (t.outline_width_texture, false),
            (m.normal_texture, false),
            (None, false),
            (shade, true),
            (t.shading_shift_texture, false),
            (t.matcap_texture, true),
            (t.rim_multiply_texture, true),
            (t.uv_animation_mask_texture, false),
            (m.emissive_texture, true),
        ];
    }
    let toon = m.toon.as_ref();
    [
        (m.base_color_texture, true),
        (m.metallic_roughness_texture, false),
        (m.normal_texture, false),
        (m.occlusion_texture, false),
        (toon.and_then(|t| t.shadow_mask), false),
        (toon.and_then(|t| t.ao), false),
        (toon.and_then(|t| t.face_sdf), false),
        (toon.and_then(|t| t.highlight_mask), false),
        (toon.and_then(|t| t.lines_mask), false),
        (m.emissive_texture, true),
    ]
}

/// The shading model and flags a material writes.
pub fn model_and_flags(m: &Material) -> (ShadingModel, u8) {
    let post_outline = m.outline_style().post();
    if let (None, Some(_)) = (&m.toon, &m.mtoon) {
        return (
            ShadingModel::MToon,
            if post_outline { FLAG_OUTLINE } else { 0 },
        );
    }
    let Some(t) = &m.toon else {
        let model = if m.unlit {
            ShadingModel::Unlit
        } else {
            ShadingModel::DefaultLit
        };
        return (model, 0);
    };
    let (model, mut flags) = match t.model {
        ToonModel::Body => (ShadingModel::ToonBody, 0),
        ToonModel::Face => (ShadingModel::ToonFace, 0),
        ToonModel::Hair => (ShadingModel::ToonHair, 0),
        ToonModel::Eyebrow => (ShadingModel::ToonBody, FLAG_EYEBROW),
    };
    if post_outline {
        flags |= FLAG_OUTLINE;
    }
    if t.receives_hair_shadow {
        flags |= FLAG_RECEIVES_HAIR_SHADOW;
    }
    if t.hair_mask {
        flags |= FLAG_CASTS_HAIR_SHADOW;
    }
    (model, flags)
}

/// The stencil bits a material writes (see `gpu_types::STENCIL_*`).
pub fn stencil_bits(m: &Material) -> u32 {
    match m.toon.as_ref().map(|t| t.model) {
        None if m.mtoon.is_some() => STENCIL_TOON | STENCIL_MTOON,
        None => 0,
        Some(ToonModel::Body) => STENCIL_TOON,
        Some(ToonModel::Face) => STENCIL_TOON | STENCIL_FACE,
        Some(ToonModel::Hair) => STENCIL_TOON | STENCIL_HAIR,
        Some(ToonModel::Eyebrow) => STENCIL_TOON | STENCIL_EYEBROW,
    }
}

/// World-space head front/right for a material's face: its named head, else the scene's
/// only head, else the glTF convention (faces look along +Z, the character's right is -X).
pub fn head_vectors(scene: &Scene, m: &Material) -> (Vec3, Vec3) {
    let name = m.toon.as_ref().and_then(|t| t.head.as_deref());
    let head = match name {
        Some(n) => scene.heads.iter().find(|h| h.name == n),
        None if scene.heads.len() == 1 => scene.heads.first(),
        None => None,
    };
    match head.and_then(|h| scene.nodes.get(h.node).map(|n| (h, n))) {
        Some((h, node)) => h.world_vectors(&node.world),
        None => (Vec3::Z, Vec3::NEG_X),
    }
}

fn v4(v: Vec3, w: f32) -> [f32; 4] {
    [v.x, v.y, v.z, w]
}

/// The material-table row of `m`.
pub fn material_params(scene: &Scene, m: &Material, atlas: &RampAtlas) -> MaterialParams {
    let (model, flags) = model_and_flags(m);
    let slots = material_slots(m);
    let mut present = 0u32;
    let mut uv1 = 0u32;
    let mut transformed = 0u32;
    let mut uv_transform = [[0.0; 4]; 20];
    for (i, (slot, _)) in slots.iter().enumerate() {
        let transform = slot.map(|r| r.transform).unwrap_or_default().matrix();
        if let Some(r) = slot {
            present |= 1 << i;
            if r.transform != TextureTransform::default() {
                transformed |= 1 << (8 + i);
            }
            if r.tex_coord == 1 {
                uv1 |= 1 << i;
            }
        }
        let rows = transform.transpose();
        uv_transform[i * 2] = v4(rows.x_axis, 0.0);
        uv_transform[i * 2 + 1] = v4(rows.y_axis, 0.0);
    }
    let alpha_mode = match m.alpha_mode {
        AlphaMode::Opaque => 0,
        AlphaMode::Mask => 1,
        AlphaMode::Blend => 2,
    };
    let (front, right) = head_vectors(scene, m);
    let mut p = MaterialParams {
        base_color: m.base_color_factor.to_array(),
        emissive_cutoff: v4(m.emissive_factor, m.alpha_cutoff),
        pbr: [
            m.metallic_factor,
            m.roughness_factor,
            m.normal_scale,
            m.occlusion_strength,
        ],
        ids: [
            model as u32 | u32::from(flags) << 4,
            present,
            uv1,
            alpha_mode | transformed,
        ],
        head_front: v4(front, 0.0),
        head_right: v4(right, 0.0),
        uv_transform,
        toon: [0.0, 0.0, 0.0, atlas.row_v(0)],
        ..MaterialParams::default()
    };
    if let Some(t) = &m.toon {
        let row = atlas.row_of(t.ramp.as_ref());
        p.toon = [
            t.shadow_mask_alpha,
            t.ao_intensity,
            t.sdf_smoothing,
            atlas.row_v(row),
        ];
        p.hair = [
            t.highlight_intensity,
            t.shininess,
            t.highlight_edges[0],
            t.highlight_edges[1],
        ];
        p.rim = v4(t.rim_color, t.rim_exponent);
        p.rim_params = [
            t.rim_threshold,
            if t.receives_shadows { 1.0 } else { 0.0 },
            if m.outline_style().post() {
                1.0 / 255.0
            } else {
                0.0
            },
            if t.hair_mask { 1.0 } else { 0.0 },
        ];
        p.outline = v4(t.outline_color, t.outline_width);
    } else if let Some(t) = &m.mtoon {
        mtoon_params(&mut p, m, t);
    } else {
        p.rim_params = [1.0, 1.0, 0.0, 0.0];
    }
    if let Some(h) = m.hull_outline() {
        let mode = match h.mode {
            OutlineWidthMode::None => 0.0,
            OutlineWidthMode::WorldCoordinates => 1.0,
            OutlineWidthMode::ScreenCoordinates => 2.0,
        };
        let textured = m.toon.is_none() && h.width_texture.is_some();
        p.hull = [
            mode,
            h.width,
            h.lighting_mix,
            if textured { 1.0 } else { 0.0 },
        ];
        p.hull_color = v4(h.color, 1.0);
    }
    p
}

/// The outline width of an MToon material as the post outlines read it: pixels at 1080p for
/// `screenCoordinates` (a fraction of the image height), minus the width in metres for
/// `worldCoordinates` (the edge pass converts it with the pixel's depth); 2 pixels when the
/// material has no outline mode but a look file asks for post outlines.
pub fn mtoon_outline_width(t: &MToonMaterial) -> f32 {
    match t.outline_width_mode {
        OutlineWidthMode::None => 2.0,
        OutlineWidthMode::ScreenCoordinates => t.outline_width * 1080.0,
        OutlineWidthMode::WorldCoordinates => -t.outline_width,
    }
}

/// Whether an MToon material's shade-multiply texture is its base-colour texture (so the
/// base pass reuses that sample).
fn shade_is_base(m: &Material, t: &MToonMaterial) -> bool {
    t.shade_multiply_texture.is_some() && t.shade_multiply_texture == m.base_color_texture
}

fn mtoon_params(p: &mut MaterialParams, m: &Material, t: &MToonMaterial) {
    let outline = m.outline_style().post();
    p.rim_params = [1.0, 1.0, if outline { 1.0 / 255.0 } else { 0.0 }, 0.0];
    p.outline = v4(t.outline_color, mtoon_outline_width(t));
    p.mtoon_shade = v4(t.shade_color, t.shading_toony);
    p.mtoon_shift = [
        t.shading_shift,
        t.shading_shift_texture_scale,
        t.gi_equalization,
        t.rim_lighting_mix,
    ];
    p.mtoon_rim = v4(t.rim_color, t.rim_fresnel_power);
    let matcap = if t.matcap_texture.is_some() {
        t.matcap_factor
    } else {
        Vec3::ZERO
    };
    p.mtoon_matcap = v4(matcap, t.rim_lift);
    p.mtoon_uv_animation = [
        t.uv_scroll_speed.x,
        t.uv_scroll_speed.y,
        t.uv_rotation_speed,
        t.outline_lighting_mix,
    ];
    if t.has_uv_animation() {
        p.ids[3] |= MATERIAL_UV_ANIMATION;
    }
    if shade_is_base(m, t) {
        p.ids[3] |= MATERIAL_SHADE_IS_BASE;
    }
    if t.matcap_texture.is_some() || t.rim_color.max_element() > 0.0 {
        p.ids[3] |= MATERIAL_MTOON_RIM;
    }
}

/// The instance-table row of a draw under `world`.
pub fn instance_data(world: &Mat4, material: u32, stencil: u32, object: u32) -> InstanceData {
    let normal = Mat4::from_mat3(glam::Mat3::from_mat4(*world).inverse().transpose());
    InstanceData {
        world: world.to_cols_array_2d(),
        normal: normal.to_cols_array_2d(),
        ids: [material, stencil, object, 0],
    }
}
