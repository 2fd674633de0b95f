// The lighting pass's inputs, shared by its fragment and compute variants.
#ifndef SUMI_TOON_LIGHTING_BINDINGS
#define SUMI_TOON_LIGHTING_BINDINGS
#include "scene_types.glsl"
#include "toon_types.glsl"

layout(binding = 0) uniform sampler2D u_color;
layout(binding = 1) uniform sampler2D u_normal;
layout(binding = 2) uniform sampler2D u_surface;
layout(binding = 3) uniform sampler2D u_toon;
layout(binding = 4) uniform sampler2D u_emission;
layout(binding = 5) uniform sampler2D u_depth;
layout(binding = 6) uniform sampler2D u_ramp;
layout(binding = 7) uniform sampler2D u_shadow;
layout(binding = 8, std140) uniform Frame {
    FrameUniforms frame;
};
layout(binding = 9, std140) uniform Params {
    LightingParams params;
};
layout(binding = 10, std430) readonly buffer Materials {
    MaterialParams materials[];
};
layout(binding = 11, std140) uniform Lights {
    LightData lights[MAX_LIGHTS];
};

#endif
