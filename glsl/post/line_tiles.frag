#version 460
// Line-tile pass: one texel per TILE_SIZE x TILE_SIZE tile of the render, 1 when a segment
// or a covered-eyebrow pixel of the edge pass lies within the line search reach of one of
// the tile's pixels. The line pass draws only those tiles.
#include "post_types.glsl"

layout(binding = 0) uniform usampler2D u_segments;
layout(push_constant) uniform Push {
    TileConstants pc;
};

layout(location = 0) out float o_tile;

void main() {
    ivec2 tile = ivec2(gl_FragCoord.xy);
    int reach = int(pc.params.x);
    vec2 size = vec2(pc.params.yz);
    int side = int(TILE_SIZE);
    // The line pass's window for pixel p is [p - reach, p + reach].
    ivec2 lo = tile * side - reach;
    ivec2 hi = tile * side + side - 1 + reach;
    // The segment kinds and the covered-eyebrow flag are bits 16..28 of a segment word (the
    // x channel). textureGather at the corner between four texels reads the words of all
    // four (clamped at the image border, which can only add tiles).
    uint found = 0u;
    for (int y = lo.y; y <= hi.y && found == 0u; y += 2) {
        for (int x = lo.x; x <= hi.x; x += 2) {
            vec2 uv = (vec2(x, y) + 1.0) / size;
            uvec4 words = textureGather(u_segments, uv, 0);
            found |= (words.x | words.y | words.z | words.w) & 0x1FFF0000u;
        }
    }
    o_tile = found != 0u ? 1.0 : 0.0;
}
