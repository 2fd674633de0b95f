//! The structs the lighting pass reads, declared once for Rust and GLSL (the build writes
//! `toon_types.glsl` from them).

gpu_struct! {
    /// One light as the lighting pass reads it.
    LightData {
        /// World position (xyz) and kind (w: 0 directional, 1 point, 2 spot).
        position_kind: vec4,
        /// World direction the light travels (xyz) and range (w, 0 = infinite).
        direction_range: vec4,
        /// Linear colour times intensity (rgb), unused (w).
        color: vec4,
        /// Spot cone: cos outer, cos inner, unused, unused.
        cone: vec4,
    }
}

gpu_struct! {
    /// Per-frame lighting settings.
    LightingParams {
        /// Light count, main light index (0: `LightRig::light_data` puts it first; `u32::MAX` for none), option bits (1 = rim on the lit side only, 2 = shadow map on, 4 = MToon direct light / pi), unused.
        counts: uvec4,
        /// Ambient colour times intensity (rgb), unused (w); the sky colour of MToon's GI.
        ambient: vec4,
        /// MToon GI: the ambient's ground colour (rgb; equal to `ambient` for a uniform ambient), unused (w).
        ambient_ground: vec4,
        /// Shadow edge half-width (PCF fraction), depth bias, normal-offset bias (world units), shadow map texel size in world units.
        shadow: vec4,
        /// World to the main light's shadow-map clip space.
        shadow_view_proj: mat4,
    }
}

/// Light kind values of `LightData::position_kind.w`.
pub const LIGHT_DIRECTIONAL: f32 = 0.0;
/// Point light.
pub const LIGHT_POINT: f32 = 1.0;
/// Spot light.
pub const LIGHT_SPOT: f32 = 2.0;
/// Option bit: rim light only on the main light's lit side.
pub const OPTION_RIM_LIT_SIDE: u32 = 1;
/// Option bit: the main light has a shadow map.
pub const OPTION_SHADOWS: u32 = 2;
/// Option bit: MToon direct light divided by pi (the three.js r155+ convention, for
/// side-by-side comparisons; the MToon spec and UniVRM do not divide).
pub const OPTION_DIRECT_OVER_PI: u32 = 4;
/// Most lights one frame takes.
pub const MAX_LIGHTS: usize = 64;
