#version 460
#extension GL_EXT_control_flow_attributes : require
// Edge pass: finds the line segments of the G-buffer. It runs on toon pixels only (stencil
// test on the TOON bit; no other material can own a line) and tests the pair each pixel
// forms with each of its four neighbours. A pair's segment is stored once, by its owner:
// the nearer pixel (the left / upper one on a tie, the drawn one against the background),
// or for the eyebrow outline the covered-eyebrow pixel. Output: two 32-bit words per pixel
// (an R32G32_UINT target cleared to 0):
//   x, the segment word: owner material (bits 0..15), the kind of the left, right, up and
//      down segment (3 bits each from bit 16; 0 = none), covered-eyebrow flag (bit 28);
//   y, the width word: width of an outer, inner and colour line of this pixel, in
//      1/WIDTH_UNITS pixels at the output resolution (8 bits each).
// Depth tests run on q = A d + B (push constants), which is 1 / linear depth for a
// perspective projection and the linear depth for an orthographic one: q is affine in the
// device depth d, so planes stay planes, and a relative depth difference |z1 - z2| /
// min(z1, z2) is |q1 - q2| / min(q1, q2) in both cases, compared without a division.
// See docs/post.md; Rust twin: crates/post/src/twin/outline.rs.
#include "gbuffer.glsl"
#include "scene_types.glsl"
#include "post_types.glsl"

// Whether the line kinds and the covered eyebrows are looked for (pipeline variants).
layout(constant_id = 0) const bool LINES = true;
layout(constant_id = 1) const bool EYEBROW = true;

layout(binding = 0) uniform sampler2D u_depth;
layout(binding = 1) uniform sampler2D u_normal;
layout(binding = 2) uniform sampler2D u_surface;
layout(binding = 3) uniform sampler2D u_masks;
layout(binding = 4) uniform sampler2D u_custom_depth;
layout(binding = 5, std140) uniform Frame {
    FrameUniforms frame;
};
layout(binding = 6, std430) readonly buffer Materials {
    MaterialParams materials[];
};
layout(push_constant) uniform Push {
    EdgeConstants pc;
};

#include "post_common.glsl"

layout(location = 0) out uvec2 o_segments;

// Left, right, up, down.
const ivec2 DIRECTIONS[4] = ivec2[4](ivec2(-1, 0), ivec2(1, 0), ivec2(0, -1), ivec2(0, 1));

// What a pair test needs of one pixel.
struct Px {
    float d;
    float q;
    bool bg;
    uint id;
    uint flags;
    vec3 n;
    float lines;
};

Px px_at(ivec2 p, float d) {
    Px x;
    x.d = d;
    x.bg = d >= 1.0;
    x.q = pc.depth.x * d + pc.depth.y;
    GBufferFields f = gbuffer_unpack(vec4(0.0), texelFetch(u_normal, p, 0), vec4(0.0),
                                     vec4(0.0), texelFetch(u_masks, p, 0), vec4(0.0));
    x.id = x.bg ? 0u : f.outline_id;
    x.flags = x.bg ? 0u : f.flags;
    x.n = oct_decode(vec2(f.normal_oct_x, f.normal_oct_y));
    x.lines = x.bg ? 0.0 : f.lines_mask;
    return x;
}

// Whether `q_other` is not explained by the plane through a side's two pixels (device
// depths `d_near` next to the pair, `d_far` one further): true when the extrapolation is
// unusable.
bool side_fails(float d_near, float d_far, float q_other) {
    float d_pred = 2.0 * d_near - d_far;
    if (d_far >= 1.0 || d_pred <= 0.0 || d_pred >= 1.0) {
        return true;
    }
    float q_pred = pc.depth.x * d_pred + pc.depth.y;
    return abs(q_pred - q_other) > pc.thresholds.x * min(q_pred, q_other);
}

// Whether a depth discontinuity separates a and b (symmetric in the two): their linear
// depths differ by more than the threshold (relative to the nearer), and, with the slope
// correction, neither side's plane explains the other side (each side's plane extrapolated
// from its two pixels; `a_out` is the depth one pixel beyond a, away from b, `b_out` one
// beyond b), so planes at any angle give no line.
bool depth_edge(Px a, Px b, float a_out, float b_out) {
    bool plain = abs(a.q - b.q) > pc.thresholds.x * min(a.q, b.q);
    bool corrected = pc.flags.y == 0u
        || (side_fails(a.d, a_out, b.q) && side_fails(b.d, b_out, a.q));
    return plain && corrected;
}

// The kind of line (KIND_*, 0 = none) the pair (a, b) draws, the owner having `flags`.
// Every test is symmetric in a and b, so each pixel passes itself as a.
uint pair_kind(Px a, Px b, float a_out, float b_out, uint flags) {
    bool outlined = (flags & GBUFFER_FLAG_OUTLINE) != 0u;
    if (outlined && (pc.flags.x & EDGE_OUTER) != 0u
        && (a.bg != b.bg || a.id != b.id || depth_edge(a, b, a_out, b_out))) {
        return KIND_OUTER;
    }
    if ((pc.flags.x & EDGE_LINES) != 0u && abs(a.lines - b.lines) > pc.thresholds.z) {
        return KIND_LINES;
    }
    if (outlined && (pc.flags.x & EDGE_INNER) != 0u && !a.bg && !b.bg
        && dot(a.n, b.n) < pc.thresholds.y) {
        return KIND_INNER;
    }
    return 0u;
}

uint width_code(float width) {
    return uint(clamp(round(width * float(WIDTH_UNITS)), 0.0, 255.0));
}

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    ivec2 size = ivec2(frame.viewport.xy);
    // This pixel's depth and its four neighbours' from two gathers at the corners before
    // and after it (left, this, up | down, right), the depths two pixels away fetched.
    vec2 texel = 1.0 / vec2(size);
    vec4 before = textureGather(u_depth, vec2(p) * texel, 0);
    vec4 after = textureGather(u_depth, vec2(p + 1) * texel, 0);
    float d = before.y;
    Px me = px_at(p, d);
    // The neighbours' depths (2 = outside the image: no pair) and those two pixels away
    // (1 = background outside the image).
    vec4 gathered = vec4(before.x, after.z, before.z, after.x);
    float near_d[4];
    float far_d[4];
    [[unroll]] for (int k = 0; k < 4; k++) {
        ivec2 q = p + DIRECTIONS[k];
        ivec2 r = p + 2 * DIRECTIONS[k];
        bool q_in = all(greaterThanEqual(q, ivec2(0))) && all(lessThan(q, size));
        bool r_in = all(greaterThanEqual(r, ivec2(0))) && all(lessThan(r, size));
        near_d[k] = q_in ? gathered[k] : 2.0;
        far_d[k] = r_in ? texelFetch(u_depth, clamp(r, ivec2(0), size - 1), 0).r : 1.0;
    }
    bool hidden_brow = false;
    if (EYEBROW) {
        float dc = texelFetch(u_custom_depth, p, 0).r;
        hidden_brow = dc < 1.0 && abs(linear_depth(dc) - linear_depth(d)) >= pc.thresholds.w;
    }
    uint kinds = 0u;
    [[unroll]] for (int k = 0; k < 4; k++) {
        ivec2 q = clamp(p + DIRECTIONS[k], ivec2(0), size - 1);
        // 2.0: outside the image, no pair.
        float dq = near_d[k];
        uint kind = 0u;
        if (LINES) {
            // This pixel owns the pair when it is nearer (or drawn against the background),
            // and on a tie when it is the left / upper one (odd k: the neighbour is right /
            // down).
            bool first = (k & 1) == 1;
            bool owns = dq >= 1.0 || d < dq || (d == dq && first);
            Px other = px_at(q, min(dq, 1.0));
            // The depth beyond this pixel (away from the neighbour) is the opposite
            // neighbour's; beyond the neighbour, the one two pixels away.
            float beyond_me = min(near_d[k ^ 1], 1.0);
            uint found = pair_kind(me, other, beyond_me, far_d[k], me.flags);
            kind = owns ? found : 0u;
        }
        if (EYEBROW && hidden_brow && texelFetch(u_custom_depth, q, 0).r >= 1.0) {
            // The covered eyebrow's edge (the other side is no eyebrow).
            kind = KIND_EYEBROW;
        }
        kind = dq > 1.0 ? 0u : kind;
        kinds |= kind << (16u + 3u * uint(k));
    }
    uint segments = 0u;
    uint widths = 0u;
    if (kinds != 0u || hidden_brow) {
        uint material = gbuffer_unpack(vec4(0.0), vec4(0.0), texelFetch(u_surface, p, 0),
                                       vec4(0.0), vec4(0.0), vec4(0.0)).material_index;
        segments = (material & 65535u) | kinds | (hidden_brow ? 1u << 28u : 0u);
        float w = outline_pixels(materials[material].outline.w, d);
        widths = width_code(w * pc.widths.x) | (width_code(w * pc.widths.y) << 8u)
            | (width_code(w * pc.widths.z) << 16u);
    }
    o_segments = uvec2(segments, widths);
}
