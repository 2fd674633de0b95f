#version 460
// One link of the benchmark's pass chain: copies a storage image, adding a little.

layout(local_size_x = 8, local_size_y = 8) in;
layout(binding = 0, rgba8) uniform readonly image2D u_src;
layout(binding = 1, rgba8) uniform writeonly image2D u_dst;

void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    if (any(greaterThanEqual(p, imageSize(u_dst)))) {
        return;
    }
    imageStore(u_dst, p, imageLoad(u_src, p) + vec4(1.0 / 255.0));
}
