// The deferred form of the lighting: one G-buffer pixel decoded and lit (toon_shade.glsl).
// The including shader includes toon_lighting_bindings.glsl.
#ifndef SUMI_TOON_DEFERRED
#define SUMI_TOON_DEFERRED
#include "toon_shade.glsl"

// The lit colour of pixel `px` (alpha 0 on background). `model_class` 0 branches on the
// pixel's shading model; 1 body, 2 face, 3 hair fix it; 4 = the non-toon models; 5 MToon.
vec4 light_pixel(ivec2 px, vec2 size, uint model_class) {
    float depth = texelFetch(u_depth, px, 0).r;
    if (depth >= 1.0) {
        return vec4(0.0);
    }
    GBuffer g = decode_gbuffer(
        texelFetch(u_color, px, 0),
        texelFetch(u_normal, px, 0),
        texelFetch(u_surface, px, 0),
        texelFetch(u_toon, px, 0),
        vec4(0.0), // the masks target is for the post passes
        texelFetch(u_emission, px, 0));
    vec4 ndc = vec4((vec2(px) + 0.5) / size * 2.0 - 1.0, depth, 1.0);
    vec4 world = frame.inv_view_proj * ndc;
    vec3 p = world.xyz / world.w;
    vec3 v = normalize(frame.camera_position.xyz - p);
    uint model = g.shading_model;
    if (model_class == 1u) {
        model = SHADING_MODEL_TOON_BODY;
    } else if (model_class == 2u) {
        model = SHADING_MODEL_TOON_FACE;
    } else if (model_class == 3u) {
        model = SHADING_MODEL_TOON_HAIR;
    } else if (model_class == 4u) {
        model = model == SHADING_MODEL_UNLIT ? SHADING_MODEL_UNLIT : SHADING_MODEL_DEFAULT_LIT;
    } else if (model_class == 5u) {
        model = SHADING_MODEL_MTOON;
    }
    return vec4(shade_pixel(g, model, g.material_index, p, v, false), 1.0);
}

#endif
