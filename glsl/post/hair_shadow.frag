#version 460
// Hair shadow on the face: multiplies the HDR image in place (multiply blending; the stencil
// admits toon pixels that are not hair) by mix(1, shadow colour, the fraction of look-up
// taps that find hair) on receiving pixels (the RECEIVES_HAIR_SHADOW flag, never hair). The look-up disc is centred on the screen
// position of the pixel's world point moved `offset` towards the main light, radius
// `softness` (world units, at least half a pixel); hair counts when it is not more than
// `depth_tolerance` behind the pixel. See docs/post.md; Rust twin:
// crates/post/src/twin/character.rs.
#include "gbuffer.glsl"
#include "scene_types.glsl"
#include "post_types.glsl"

layout(binding = 1) uniform sampler2D u_depth;
layout(binding = 2) uniform sampler2D u_normal;
layout(binding = 3) uniform sampler2D u_masks;
layout(binding = 4) uniform sampler2D u_hair_depth;
layout(binding = 5, std140) uniform Frame {
    FrameUniforms frame;
};
layout(push_constant) uniform Push {
    HairShadowConstants pc;
};

#include "post_common.glsl"

layout(location = 0) out vec4 o_color;

// Look-up taps in the unit disc (two rings of four, rotated against each other).
const vec2 SHADOW_TAPS[8] = vec2[8](
    vec2(0.5, 0.0), vec2(0.0, 0.5), vec2(-0.5, 0.0), vec2(0.0, -0.5),
    vec2(0.70710678, 0.70710678), vec2(-0.70710678, 0.70710678),
    vec2(-0.70710678, -0.70710678), vec2(0.70710678, -0.70710678));

float shadow_amount(ivec2 p) {
    GBufferFields f = gbuffer_unpack(vec4(0.0), texelFetch(u_normal, p, 0), vec4(0.0),
                                     vec4(0.0), vec4(0.0), vec4(0.0));
    if ((f.flags & GBUFFER_FLAG_RECEIVES_HAIR_SHADOW) == 0u
        || f.shading_model == SHADING_MODEL_TOON_HAIR) {
        return 0.0;
    }
    float d = texelFetch(u_depth, p, 0).r;
    if (d >= 1.0) {
        return 0.0;
    }
    GBufferFields m = gbuffer_unpack(vec4(0.0), vec4(0.0), vec4(0.0), vec4(0.0),
                                     texelFetch(u_masks, p, 0), vec4(0.0));
    if (m.hair_mask >= 0.5) {
        return 0.0;
    }
    vec3 world = world_position(p, d);
    float z = linear_depth(d);
    vec4 here = frame.view_proj * vec4(world, 1.0);
    vec4 there = frame.view_proj * vec4(world + pc.light.xyz * pc.light.w, 1.0);
    if (there.w <= 0.0) {
        return 0.0;
    }
    vec2 centre = (there.xy / there.w * 0.5 + 0.5) * frame.viewport.xy;
    float radius = max(pc.shadow.w * pixels_per_unit(here.w), 0.5);
    ivec2 size = ivec2(frame.viewport.xy);
    float hits = 0.0;
    for (int i = 0; i < 8; i++) {
        ivec2 q = ivec2(floor(centre + SHADOW_TAPS[i] * radius));
        if (any(lessThan(q, ivec2(0))) || any(greaterThanEqual(q, size))) {
            continue;
        }
        float dh = texelFetch(u_hair_depth, q, 0).r;
        if (dh < 1.0 && linear_depth(dh) <= z + pc.misc.x) {
            hits += 1.0;
        }
    }
    return hits / 8.0;
}

void main() {
    o_color = vec4(mix(vec3(1.0), pc.shadow.rgb, shadow_amount(ivec2(gl_FragCoord.xy))), 1.0);
}
