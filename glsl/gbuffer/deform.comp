#version 460
// Morphs and skins the vertices of one deformed instance (one dispatch per instance).
// Rust twin: crates/gbuffer/src/scene/motion/deform.rs. Layouts: crates/gbuffer/src/deform/.
//   morph: p += Σ w_k dp_k, n += Σ w_k dn_k, t.xyz += Σ w_k dt_k (sparse, per vertex)
//   skin:  S = Σ w_i J[j_i]; p = S p; n = cofactor(mat3 S) n; t.xyz = mat3(S) t.xyz
//   then n and t.xyz are renormalised (the rest vectors where they vanish).
layout(local_size_x = 64) in;

// Vertex: 18 floats (position 3, normal 3, tangent 4, uv0 2, uv1 2, colour 4).
layout(binding = 0, std430) readonly buffer Rest { float rest_vertices[]; };
layout(binding = 1, std430) writeonly buffer Posed { float posed_vertices[]; };
// Per skinned vertex: joints (two u16 per word), weights 0..3, weights 4..7 (float bits).
layout(binding = 2, std430) readonly buffer Influences { uvec4 influences[]; };
// Per morphed vertex: its first entry; one more word ends the last vertex's list.
layout(binding = 3, std430) readonly buffer MorphOffsets { uint morph_offsets[]; };
// Per entry: position delta with the target index (as a float) in w, normal, tangent deltas.
layout(binding = 4, std430) readonly buffer MorphEntries { vec4 morph_entries[]; };
layout(binding = 5, std430) readonly buffer Joints { mat4 joint_matrices[]; };
layout(binding = 6, std430) readonly buffer Weights { float morph_weights[]; };

layout(push_constant) uniform Job {
    uint src;        // first rest vertex
    uint dst;        // first posed vertex
    uint count;      // vertices
    uint influence;  // first influence row, NONE when not skinned
    uint morph;      // first morph offset, NONE when not morphed
    uint weight;     // first morph weight
    uint joint;      // first joint matrix
    uint pad;
} job;

const uint NONE = 0xffffffffu;
const uint STRIDE = 18u;

void main() {
    uint i = gl_GlobalInvocationID.x;
    if (i >= job.count) {
        return;
    }
    uint s = (job.src + i) * STRIDE;
    vec3 rest_n = vec3(rest_vertices[s + 3u], rest_vertices[s + 4u], rest_vertices[s + 5u]);
    vec3 rest_t = vec3(rest_vertices[s + 6u], rest_vertices[s + 7u], rest_vertices[s + 8u]);
    vec3 p = vec3(rest_vertices[s], rest_vertices[s + 1u], rest_vertices[s + 2u]);
    vec3 n = rest_n;
    vec3 t = rest_t;
    if (job.morph != NONE) {
        uint first = morph_offsets[job.morph + i];
        uint last = morph_offsets[job.morph + i + 1u];
        for (uint e = first; e < last; ++e) {
            vec4 dp = morph_entries[e * 3u];
            float w = morph_weights[job.weight + uint(dp.w)];
            if (w != 0.0) {
                p += w * dp.xyz;
                n += w * morph_entries[e * 3u + 1u].xyz;
                t += w * morph_entries[e * 3u + 2u].xyz;
            }
        }
    }
    if (job.influence != NONE) {
        uint row = (job.influence + i) * 3u;
        uvec4 packed = influences[row];
        vec4 w0 = uintBitsToFloat(influences[row + 1u]);
        vec4 w1 = uintBitsToFloat(influences[row + 2u]);
        mat4 skin = mat4(0.0);
        for (uint k = 0u; k < 8u; ++k) {
            float w = k < 4u ? w0[k] : w1[k - 4u];
            if (w != 0.0) {
                uint word = packed[k / 2u];
                uint j = (k % 2u == 0u) ? (word & 0xffffu) : (word >> 16u);
                skin += w * joint_matrices[job.joint + j];
            }
        }
        p = (skin * vec4(p, 1.0)).xyz;
        mat3 m = mat3(skin);
        mat3 cofactor = mat3(cross(m[1], m[2]), cross(m[2], m[0]), cross(m[0], m[1]));
        n = cofactor * n;
        t = m * t;
    }
    n = dot(n, n) > 0.0 ? normalize(n) : rest_n;
    t = dot(t, t) > 0.0 ? normalize(t) : rest_t;
    uint d = (job.dst + i) * STRIDE;
    posed_vertices[d] = p.x;
    posed_vertices[d + 1u] = p.y;
    posed_vertices[d + 2u] = p.z;
    posed_vertices[d + 3u] = n.x;
    posed_vertices[d + 4u] = n.y;
    posed_vertices[d + 5u] = n.z;
    posed_vertices[d + 6u] = t.x;
    posed_vertices[d + 7u] = t.y;
    posed_vertices[d + 8u] = t.z;
    for (uint k = 9u; k < STRIDE; ++k) {
        posed_vertices[d + k] = rest_vertices[s + k];
    }
}
