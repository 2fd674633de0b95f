//! The structs the GPU reads (frame uniforms, instance table, material table), declared
//! once with `sumi_core::gpu_struct!`, which produces the Rust `#[repr(C)]` struct and the
//! field list from which `build.rs` writes the GLSL twin (`scene_types.glsl`).
//!
//! Plain data with no dependencies so that `build.rs` can include it.

gpu_struct! {
    /// Per-frame camera data (uniform buffer of the base and lighting passes).
    FrameUniforms {
        /// World to view.
        view: mat4,
        /// View to clip (Vulkan clip space, depth 0..1).
        proj: mat4,
        /// World to clip.
        view_proj: mat4,
        /// Clip to world.
        inv_view_proj: mat4,
        /// Camera position in world space (w = 1).
        camera_position: vec4,
        /// Render size: width, height, 1/width, 1/height.
        viewport: vec4,
        /// Near plane, far plane (0 = infinite), output height / 1080, frame time in seconds
        /// (drives MToon UV animation).
        params: vec4,
    }
}

gpu_struct! {
    /// One drawn instance (storage buffer indexed by the draw's push constant).
    InstanceData {
        /// Object to world.
        world: mat4,
        /// Normal matrix: inverse transpose of the world 3x3 (in a mat4).
        normal: mat4,
        /// Material index, stencil bits, object index (`Scene::instances`), base of the
        /// instance's vertices in the ID pass's bone table.
        ids: uvec4,
    }
}

/// The material texture slots in binding order; `MaterialParams::ids.y` has bit i set when
/// slot i holds a texture of the material, and `ids.z` bit i when it reads UV1.
///
/// MToon materials hold other textures in the toon slots (a material is either toon or
/// MToon): [`MTOON_SLOTS`] names them.
pub const TEXTURE_SLOTS: [&str; 10] = [
    "base_color",
    "metallic_roughness",
    "normal",
    "occlusion",
    "shadow_mask",
    "toon_ao",
    "face_sdf",
    "highlight_mask",
    "lines_mask",
    "emissive",
];

/// What the slots MToon does not use for glTF textures hold on an MToon material (the
/// metallic-roughness slot and the toon slots 4..8), in slot order.
pub const MTOON_SLOTS: [(&str, usize); 6] = [
    ("outline_width_multiply", 1),
    ("shade_multiply", 4),
    ("shading_shift", 5),
    ("matcap", 6),
    ("rim_multiply", 7),
    ("uv_animation_mask", 8),
];

gpu_struct! {
    /// One row of the material table (storage buffer indexed by the G-buffer's material
    /// index; read by the base pass, the lighting and the post passes).
    MaterialParams {
        /// Linear base colour factor.
        base_color: vec4,
        /// Linear emissive factor (rgb) and alpha cutoff (w).
        emissive_cutoff: vec4,
        /// Metallic, roughness, normal scale, occlusion strength.
        pbr: vec4,
        /// G-buffer model byte (model | flags << 4), texture slot bits, UV1 slot bits, alpha mode (bits 0-7: 0 opaque, 1 mask, 2 blend) | transformed slot bits << 8.
        ids: uvec4,
        /// Shadow-mask alpha, AO intensity, face SDF smoothing, ramp atlas v of the material's row.
        toon: vec4,
        /// Hair highlight intensity, shininess, band edge 0, band edge 1.
        hair: vec4,
        /// Rim colour (rgb) and exponent (w).
        rim: vec4,
        /// Rim threshold, receives shadows (0/1), outline ID / 255, hair mask value.
        rim_params: vec4,
        /// Outline colour (rgb) and width in pixels at 1080p (w).
        outline: vec4,
        /// World-space head front vector (xyz).
        head_front: vec4,
        /// World-space head right vector (xyz).
        head_right: vec4,
        /// MToon: shade colour factor (rgb), shading toony.
        mtoon_shade: vec4,
        /// MToon: shading shift factor, shift texture scale, GI equalization, rim lighting mix.
        mtoon_shift: vec4,
        /// MToon: parametric rim colour (rgb), fresnel power.
        mtoon_rim: vec4,
        /// MToon: matcap factor (rgb, 0 without a matcap texture), rim lift.
        mtoon_matcap: vec4,
        /// MToon: UV scroll speed x, y (UV units/s), rotation speed (rad/s), outline lighting mix.
        mtoon_uv_animation: vec4,
        /// Hull outline: width mode (0 none, 1 world metres, 2 screen-height fraction), width,
        /// outline lighting mix, 1 when the outline-width texture is in slot 1.
        hull: vec4,
        /// Hull outline colour (linear rgb).
        hull_color: vec4,
        /// Per slot two rows (a, b, c), (d, e, f) of the KHR_texture_transform: uv' = (a u + b v + c, d u + e v + f).
        uv_transform: [vec4; 20],
    }
}

/// Bit of `MaterialParams::ids.w` set on MToon materials with UV animation.
pub const MATERIAL_UV_ANIMATION: u32 = 1 << 24;
/// Bit of `MaterialParams::ids.w` set on MToon materials whose shade-multiply texture is
/// their base-colour texture (same texture, UV set and transform: VRoid exports and the 0.x
/// migration do this): the base pass reuses the base-colour sample.
pub const MATERIAL_SHADE_IS_BASE: u32 = 1 << 25;
/// Bit of `MaterialParams::ids.w` set on MToon materials with a rim term (a matcap texture
/// or a non-zero parametric rim colour); without it the base pass stores no rim.
pub const MATERIAL_MTOON_RIM: u32 = 1 << 26;

/// Stencil bit of face pixels.
pub const STENCIL_FACE: u32 = 1;
/// Stencil bit of hair pixels.
pub const STENCIL_HAIR: u32 = 2;
/// Stencil bit of eyebrow pixels.
pub const STENCIL_EYEBROW: u32 = 4;
/// Stencil bit of every toon (character) pixel.
pub const STENCIL_TOON: u32 = 8;
/// Stencil bit of MToon pixels (set together with [`STENCIL_TOON`], so post passes treat
/// them as character pixels; the lighting pass gives them their own pipeline).
pub const STENCIL_MTOON: u32 = 16;

/// The stencil bits by name, for the generated GLSL constants.
pub const STENCIL_BITS: [(&str, u32); 5] = [
    ("FACE", STENCIL_FACE),
    ("HAIR", STENCIL_HAIR),
    ("EYEBROW", STENCIL_EYEBROW),
    ("TOON", STENCIL_TOON),
    ("MTOON", STENCIL_MTOON),
];
