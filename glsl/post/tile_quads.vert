#version 460
// The line pass's geometry: two triangles per TILE_SIZE x TILE_SIZE tile of the drawn tile
// rectangle (first tile and tiles per row in the push constants), moved outside the clip
// volume (so never rasterised) where the line-tile image is 0.
#include "post_types.glsl"

layout(binding = 0) uniform sampler2D u_tiles;
layout(push_constant) uniform Push {
    LineConstants pc;
};

const vec2 CORNERS[6] = vec2[6](vec2(0.0, 0.0), vec2(1.0, 0.0), vec2(1.0, 1.0),
                                 vec2(0.0, 0.0), vec2(1.0, 1.0), vec2(0.0, 1.0));

void main() {
    int tile = gl_VertexIndex / 6;
    int tiles_x = int(pc.flags.w);
    ivec2 first = ivec2(pc.flags.z & 65535u, pc.flags.z >> 16u);
    ivec2 t = first + ivec2(tile % tiles_x, tile / tiles_x);
    if (texelFetch(u_tiles, t, 0).r == 0.0) {
        gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
        return;
    }
    vec2 size = pc.size.xy;
    vec2 px = min((vec2(t) + CORNERS[gl_VertexIndex % 6]) * float(TILE_SIZE), size);
    gl_Position = vec4(px / size * 2.0 - 1.0, 0.0, 1.0);
}
