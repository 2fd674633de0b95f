#version 460
// Composite pass: the lit HDR image -> the post-processed HDR image (scene-linear), in this
// order: hair shadow on the face, eyebrows through hair, lines (anti-aliased coverage of the
// edge image's segments). Each feature is switched by a bit of pc.flags.x.
// See docs/post.md; Rust twins: crates/post/src/twin/.
#include "gbuffer.glsl"
#include "scene_types.glsl"
#include "post_types.glsl"

layout(binding = 0) uniform sampler2D u_input;
layout(binding = 1) uniform usampler2D u_edges;
layout(binding = 2) uniform sampler2D u_depth;
layout(binding = 3) uniform sampler2D u_normal;
layout(binding = 4) uniform sampler2D u_masks;
layout(binding = 5) uniform sampler2D u_hair_depth;
layout(binding = 6) uniform sampler2D u_custom_depth;
layout(binding = 7, std140) uniform Frame {
    FrameUniforms frame;
};
layout(binding = 8, std430) readonly buffer Materials {
    MaterialParams materials[];
};
layout(push_constant) uniform Push {
    CompositeConstants pc;
};

#include "post_common.glsl"

layout(location = 0) out vec4 o_color;

// Hair-shadow taps in the unit disc (two rings of four, rotated against each other).
const vec2 SHADOW_TAPS[8] = vec2[8](
    vec2(0.5, 0.0), vec2(0.0, 0.5), vec2(-0.5, 0.0), vec2(0.0, -0.5),
    vec2(0.70710678, 0.70710678), vec2(-0.70710678, 0.70710678), vec2(-0.70710678, -0.70710678), vec2(0.70710678, -0.70710678));

vec3 hair_shadow(ivec2 p, vec3 color) {
    float d = texelFetch(u_depth, p, 0).r;
    if (d >= 1.0) {
        return color;
    }
    GBufferFields f = gbuffer_unpack(vec4(0.0), texelFetch(u_normal, p, 0), vec4(0.0),
                                     vec4(0.0), texelFetch(u_masks, p, 0));
    if ((f.flags & GBUFFER_FLAG_RECEIVES_HAIR_SHADOW) == 0u || f.hair_mask >= 0.5
        || f.shading_model == SHADING_MODEL_TOON_HAIR) {
        return color;
    }
    vec3 world = world_position(p, d);
    float z = linear_depth(d);
    vec4 here = frame.view_proj * vec4(world, 1.0);
    vec4 there = frame.view_proj * vec4(world + pc.light.xyz * pc.light.w, 1.0);
    if (there.w <= 0.0) {
        return color;
    }
    vec2 centre = (there.xy / there.w * 0.5 + 0.5) * frame.viewport.xy;
    float radius = max(pc.shadow.w * pixels_per_unit(here.w), 0.5);
    ivec2 size = ivec2(frame.viewport.xy);
    float hits = 0.0;
    for (int i = 0; i < 8; i++) {
        vec2 q = centre + SHADOW_TAPS[i] * radius;
        ivec2 qi = ivec2(floor(q));
        if (any(lessThan(qi, ivec2(0))) || any(greaterThanEqual(qi, size))) {
            continue;
        }
        float dh = texelFetch(u_hair_depth, qi, 0).r;
        if (dh < 1.0 && linear_depth(dh) <= z + pc.misc.x) {
            hits += 1.0;
        }
    }
    return color * mix(vec3(1.0), pc.shadow.rgb, hits / 8.0);
}

vec3 eyebrow(ivec2 p, vec3 color) {
    float dc = texelFetch(u_custom_depth, p, 0).r;
    if (dc >= 1.0) {
        return color;
    }
    float ds = texelFetch(u_depth, p, 0).r;
    float difference = abs(linear_depth(ds) - linear_depth(dc));
    if (difference < pc.brow_line.w) {
        return color;
    }
    return mix(color, pc.brow.rgb, pc.brow.w);
}

// Accumulates one segment whose midpoint is `m` (relative to the pixel centre) and whose
// distance from the pixel centre is `dist`.
void add_segment(uint word, vec2 m, float dist, float fit_radius, inout float s0,
                 inout vec2 s1, inout vec3 s2, inout float best, inout uint best_word) {
    float half_width = 0.5 * float((word >> 16u) & 255u) / float(WIDTH_UNITS);
    float g = max(1.0 - (dist * dist) / (fit_radius * fit_radius), 0.0);
    s0 += g;
    s1 += g * m;
    s2 += g * vec3(m.x * m.x, m.y * m.y, m.x * m.y);
    float key = dist - half_width;
    if (key < best) {
        best = key;
        best_word = word;
    }
}

vec4 lines(ivec2 p, vec4 color) {
    int reach = int(pc.flags.y);
    ivec2 size = ivec2(frame.viewport.xy);
    float fit_radius = float(reach) + 0.5;
    float s0 = 0.0;
    vec2 s1 = vec2(0.0);
    vec3 s2 = vec3(0.0);
    float best = 3.0e38;
    uint best_word = 0u;
    for (int j = -reach - 1; j <= reach; j++) {
        for (int i = -reach - 1; i <= reach; i++) {
            ivec2 q = p + ivec2(i, j);
            if (any(lessThan(q, ivec2(0))) || any(greaterThanEqual(q, size))) {
                continue;
            }
            uvec2 e = texelFetch(u_edges, q, 0).xy;
            if (e.x != 0u) {
                // The boundary between q and q + x: a unit vertical segment.
                vec2 m = vec2(float(i) + 0.5, float(j));
                float dist = length(vec2(m.x, max(abs(m.y) - 0.5, 0.0)));
                add_segment(e.x, m, dist, fit_radius, s0, s1, s2, best, best_word);
            }
            if (e.y != 0u) {
                // The boundary between q and q + y: a unit horizontal segment.
                vec2 m = vec2(float(i), float(j) + 0.5);
                float dist = length(vec2(max(abs(m.x) - 0.5, 0.0), m.y));
                add_segment(e.y, m, dist, fit_radius, s0, s1, s2, best, best_word);
            }
        }
    }
    if (best_word == 0u) {
        return color;
    }
    float half_width = 0.5 * float((best_word >> 16u) & 255u) / float(WIDTH_UNITS);
    float staircase = best + half_width;
    float distance = staircase;
    if (s0 > 1e-4) {
        // Least-squares line through the segment midpoints: the centroid and the direction
        // of least spread; used where the midpoints lie on one straight line.
        vec2 mean = s1 / s0;
        float cxx = s2.x / s0 - mean.x * mean.x;
        float cyy = s2.y / s0 - mean.y * mean.y;
        float cxy = s2.z / s0 - mean.x * mean.y;
        float h = 0.5 * (cxx + cyy);
        float r = sqrt(0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy);
        float spread = max(h - r, 0.0);
        // The principal axis (largest spread) is the line's direction; its normal is the
        // eigenvector of the smaller eigenvalue.
        float dxy = cxx - cyy;
        float angle = abs(cxy) + abs(dxy) > 1e-8 ? 0.5 * atan(2.0 * cxy, dxy) : 0.0;
        vec2 normal = vec2(-sin(angle), cos(angle));
        float fitted = abs(dot(mean, normal));
        float confidence = (1.0 - smoothstep(0.1, 0.25, spread)) * smoothstep(1.5, 3.0, s0);
        distance = mix(staircase, clamp(fitted, staircase - 0.6, staircase + 0.6), confidence);
    }
    float coverage = clamp(half_width + 0.5 - distance, 0.0, 1.0) * pc.misc.y;
    if (coverage <= 0.0) {
        return color;
    }
    uint kind = (best_word >> 24u) & 7u;
    vec3 line = kind == KIND_EYEBROW ? pc.brow_line.rgb : materials[best_word & 65535u].outline.rgb;
    return vec4(mix(color.rgb, line, coverage), max(color.a, coverage));
}

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec4 color = texelFetch(u_input, p, 0);
    uint features = pc.flags.x;
    if ((features & FEATURE_HAIR_SHADOW) != 0u) {
        color.rgb = hair_shadow(p, color.rgb);
    }
    if ((features & FEATURE_EYEBROW) != 0u) {
        color.rgb = eyebrow(p, color.rgb);
    }
    if ((features & FEATURE_LINES) != 0u) {
        color = lines(p, color);
    }
    o_color = color;
}
