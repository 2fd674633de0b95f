// The line pass's body, included by lines.frag (search reach from the push constants) and
// lines_reach<N>.frag (reach N, the search loops unrolled: the per-texel distances and
// weights become constants). The includer defines LINE_REACH (0 = from push constants).
// Line pass, drawn in place over the HDR image (alpha blending) on the tiles the line-tile
// pass marked: the covered eyebrows' colour (opacity), then the lines, whose anti-aliased
// coverage comes from the segments of the edge pass within the search reach. The output
// alpha a and colour c blend as c a + dst (1 - a), which is mix(mix(dst, brow, brow_a),
// line, coverage). See docs/post.md; Rust twin: crates/post/src/twin/outline.rs.
#ifndef LINE_REACH
#error "define LINE_REACH before including lines.glsl"
#endif
#include "post_types.glsl"
#include "scene_types.glsl"

// Per pixel its segment word and its width word (see edges.frag).
layout(binding = 1) uniform usampler2D u_segments;
layout(binding = 3, std430) readonly buffer Materials {
    MaterialParams materials[];
};
layout(push_constant) uniform Push {
    LineConstants pc;
};

layout(location = 0) out vec4 o_color;

#if LINE_REACH > 0
const int REACH = LINE_REACH;
#define LINE_LOOP [[unroll]]
#else
#define REACH int(pc.flags.y)
#define LINE_LOOP [[dont_unroll]]
#endif

// The line coverage of pixel p and the segment that owns it (material | kind << 24).
//
// Every texel of the window [p - reach, p + reach] holds up to four unit segments on its
// sides (left, right, up, down; midpoints at the texel centre c -+ 0.5 x, -+ 0.5 y). The
// nearest segment by staircase distance minus its half width gives the line (colour,
// width), and a least-squares line through all segment midpoints (weighted by their
// texel's distance) gives a sub-pixel distance where the midpoints lie on a straight line:
// the anti-aliasing. The sums over a texel's segments are written out per texel (n, sum of
// offsets, sum of products) so that each texel costs the same few operations.
float coverage(ivec2 p, out uint owner) {
    ivec2 size = ivec2(pc.size.xy);
    float fit_radius = float(REACH) + 0.5;
    float inv_r2 = 1.0 / (fit_radius * fit_radius);
    float s0 = 0.0;
    vec2 s1 = vec2(0.0);
    vec3 s2 = vec3(0.0);
    float best = 3.0e38;
    float best_half = 0.0;
    uint best_word = 0u;
    LINE_LOOP for (int j = -REACH; j <= REACH; j++) {
        LINE_LOOP for (int i = -REACH; i <= REACH; i++) {
#if LINE_REACH >= 2
            // A corner texel's segments lie at least sqrt(2) (reach - 1/2) >= reach away:
            // beyond any line this reach serves (width <= 2 (reach - 1)), so they can give no
            // coverage (and, as the nearest, only a coverage of 0).
            if (abs(i) == REACH && abs(j) == REACH) {
                continue;
            }
#endif
            ivec2 q = p + ivec2(i, j);
            bool inside = all(greaterThanEqual(q, ivec2(0))) && all(lessThan(q, size));
            uvec2 texel = texelFetch(u_segments, clamp(q, ivec2(0), size - 1), 0).xy;
            uint word = inside ? texel.x : 0u;
            uint widths = texel.y;
            uvec4 kind = (uvec4(word) >> uvec4(16u, 19u, 22u, 25u)) & 7u;
            bvec4 has = notEqual(kind, uvec4(0u));
            vec4 present = vec4(has);
            vec2 c = vec2(i, j);
            // Staircase distances of the four sides' unit segments (constants when the loop
            // is unrolled).
            vec2 across = max(abs(c) - 0.5, vec2(0.0));
            vec4 dist = sqrt(vec4((c.x - 0.5) * (c.x - 0.5), (c.x + 0.5) * (c.x + 0.5),
                                  (c.y - 0.5) * (c.y - 0.5), (c.y + 0.5) * (c.y + 0.5))
                             + vec4(across.y * across.y, across.y * across.y,
                                    across.x * across.x, across.x * across.x));
            dist = mix(vec4(3.0e38), dist, has);
            bool lr = dist.x <= dist.y;
            bool ud = dist.z <= dist.w;
            float m01 = lr ? dist.x : dist.y;
            float m23 = ud ? dist.z : dist.w;
            uint k01 = lr ? kind.x : kind.y;
            uint k23 = ud ? kind.z : kind.w;
            float nearest = min(m01, m23);
            uint k = m01 <= m23 ? k01 : k23;
            float width = k == KIND_EYEBROW
                ? pc.size.z
                : float((widths >> (8u * (max(k, 1u) - 1u))) & 255u) / float(WIDTH_UNITS);
            float half_width = 0.5 * width;
            float key = nearest - half_width;
            if (k != 0u && key < best) {
                best = key;
                best_half = half_width;
                best_word = (word & 65535u) | (k << 24u);
            }
            // The least-squares sums of this texel's segment midpoints (weight g; texels
            // outside the fit radius add nothing).
            float g = max(1.0 - dot(c, c) * inv_r2, 0.0);
            if (g > 0.0) {
                float n = dot(present, vec4(1.0));
                float dx = present.y - present.x;
                float dy = present.w - present.z;
                s0 += g * n;
                s1 += g * (n * c + 0.5 * vec2(dx, dy));
                s2 += g * (n * vec3(c.x * c.x, c.y * c.y, c.x * c.y)
                           + vec3(c.x * dx + 0.25 * (present.x + present.y),
                                  c.y * dy + 0.25 * (present.z + present.w),
                                  0.5 * (c.x * dy + c.y * dx)));
            }
        }
    }
    owner = best_word;
    if (best_word == 0u) {
        return 0.0;
    }
    float half_width = best_half;
    float staircase = best + half_width;
    float distance = staircase;
    if (s0 > 1e-4) {
        // Least-squares line through the segment midpoints: their centroid and the direction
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
        distance = mix(staircase, clamp(fitted, staircase - 0.5, staircase + 0.5), confidence);
    }
    return clamp(half_width + 0.5 - distance, 0.0, 1.0) * pc.size.w;
}

void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    uint features = pc.flags.x;
    float brow_a = 0.0;
    if ((features & FEATURE_EYEBROW) != 0u
        && ((texelFetch(u_segments, p, 0).x >> 28u) & 1u) != 0u) {
        brow_a = pc.brow.w;
    }
    float line_a = 0.0;
    vec3 line = vec3(0.0);
    if ((features & FEATURE_LINES) != 0u) {
        uint owner;
        line_a = coverage(p, owner);
        if (line_a > 0.0) {
            uint kind = owner >> 24u;
            line = kind == KIND_EYEBROW ? pc.brow_line.rgb : materials[owner & 65535u].outline.rgb;
        }
    }
    float a = 1.0 - (1.0 - brow_a) * (1.0 - line_a);
    if (a <= 0.0) {
        discard;
    }
    o_color = vec4((pc.brow.rgb * brow_a * (1.0 - line_a) + line * line_a) / a, a);
}
