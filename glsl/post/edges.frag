#version 460
// Edge pass: finds the line segments of the G-buffer. Every pixel p tests the pair (p, p+x)
// and the pair (p, p+y) and writes one word per pair (x: right, y: down): the owner's
// material index (bits 0..15), the line width in 1/WIDTH_UNITS pixels at the output
// resolution (16..23) and the kind (24..26, 0 = no segment). The owner of a pair is its
// nearer pixel. See docs/post.md; Rust twin: crates/post/src/twin/outline.rs.
#include "gbuffer.glsl"
#include "scene_types.glsl"
#include "post_types.glsl"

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

layout(location = 0) out uvec2 o_edges;

struct Px {
    float d;
    float z;
    bool bg;
    uint id;
    uint flags;
    uint material;
    vec3 n;
    float lines;
    bool brow;
    bool hidden_brow;
};

Px fetch_px(ivec2 p) {
    Px x;
    x.d = texelFetch(u_depth, p, 0).r;
    x.bg = x.d >= 1.0;
    x.z = x.bg ? 3.0e38 : linear_depth(x.d);
    GBufferFields f = gbuffer_unpack(vec4(0.0), texelFetch(u_normal, p, 0),
                                     texelFetch(u_surface, p, 0), vec4(0.0),
                                     texelFetch(u_masks, p, 0));
    x.id = x.bg ? 0u : f.outline_id;
    x.flags = x.bg ? 0u : f.flags;
    x.material = f.material_index;
    x.n = oct_decode(vec2(f.normal_oct_x, f.normal_oct_y));
    x.lines = x.bg ? 0.0 : f.lines_mask;
    x.brow = false;
    x.hidden_brow = false;
    if ((pc.flags.x & EDGE_EYEBROW) != 0u) {
        float dc = texelFetch(u_custom_depth, p, 0).r;
        x.brow = dc < 1.0;
        x.hidden_brow = x.brow && !x.bg && abs(linear_depth(dc) - x.z) >= pc.thresholds.w;
    }
    return x;
}

// Relative error of the depth `d_pred` extrapolated from one side against the linear depth
// `z` found on the other side; negative when the extrapolation is unusable.
float side_error(float d_near, float d_far, float z) {
    if (d_far >= 1.0) {
        return -1.0;
    }
    float d_pred = 2.0 * d_near - d_far;
    if (d_pred <= 0.0 || d_pred >= 1.0) {
        return -1.0;
    }
    float zp = linear_depth(d_pred);
    return abs(zp - z) / max(min(zp, z), 1e-6);
}

// Whether a depth discontinuity separates a and b. `da_out` is the depth one pixel beyond a
// (away from b), `db_out` one pixel beyond b. With the slope correction, each side's plane
// (extrapolated from its two pixels in device depth, which is affine in screen space on a
// plane) predicts the other side's depth; the pair is continuous when either prediction
// holds, so planes at any angle give no line.
bool depth_edge(Px a, Px b, float da_out, float db_out) {
    float t = pc.thresholds.x;
    float plain = abs(a.z - b.z) / max(min(a.z, b.z), 1e-6);
    if (pc.flags.y == 0u) {
        return plain > t;
    }
    float eb = side_error(a.d, da_out, b.z);
    float ea = side_error(b.d, db_out, a.z);
    if (eb < 0.0 && ea < 0.0) {
        return plain > t;
    }
    float e = min(eb < 0.0 ? 3.0e38 : eb, ea < 0.0 ? 3.0e38 : ea);
    return e > t;
}

uint segment_word(uint kind, float width, uint material) {
    uint w = uint(clamp(round(width * float(WIDTH_UNITS)), 0.0, 255.0));
    if (w == 0u) {
        return 0u;
    }
    return (material & 65535u) | (w << 16u) | (kind << 24u);
}

uint segment(Px a, Px b, float da_out, float db_out) {
    if (a.bg && b.bg) {
        return 0u;
    }
    float scale = frame.params.z;
    if ((pc.flags.x & EDGE_EYEBROW) != 0u && a.hidden_brow != b.hidden_brow
        && !(a.brow && b.brow)) {
        return segment_word(KIND_EYEBROW, pc.widths.w * scale, 0u);
    }
    bool a_owns = a.z <= b.z;
    uint material = a_owns ? a.material : b.material;
    uint flags = a_owns ? a.flags : b.flags;
    bool outlined = (flags & GBUFFER_FLAG_OUTLINE) != 0u;
    float width = materials[material].outline.w * scale;
    if (outlined && (pc.flags.x & EDGE_OUTER) != 0u
        && (a.bg != b.bg || a.id != b.id || depth_edge(a, b, da_out, db_out))) {
        return segment_word(KIND_OUTER, width * pc.widths.x, material);
    }
    if ((pc.flags.x & EDGE_LINES) != 0u && abs(a.lines - b.lines) > pc.thresholds.z) {
        return segment_word(KIND_LINES, width * pc.widths.z, material);
    }
    if (outlined && (pc.flags.x & EDGE_INNER) != 0u && !a.bg && !b.bg
        && dot(a.n, b.n) < pc.thresholds.y) {
        return segment_word(KIND_INNER, width * pc.widths.y, material);
    }
    return 0u;
}

float depth_at(ivec2 p, ivec2 size) {
    if (any(lessThan(p, ivec2(0))) || any(greaterThanEqual(p, size))) {
        return 1.0;
    }
    return texelFetch(u_depth, p, 0).r;
}

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    ivec2 size = ivec2(frame.viewport.xy);
    Px c = fetch_px(p);
    uvec2 words = uvec2(0u);
    if (p.x + 1 < size.x) {
        Px r = fetch_px(p + ivec2(1, 0));
        words.x = segment(c, r, depth_at(p - ivec2(1, 0), size), depth_at(p + ivec2(2, 0), size));
    }
    if (p.y + 1 < size.y) {
        Px b = fetch_px(p + ivec2(0, 1));
        words.y = segment(c, b, depth_at(p - ivec2(0, 1), size), depth_at(p + ivec2(0, 2), size));
    }
    o_edges = words;
}
