#version 460
// Forward shading: a transparent (BLEND) surface, a hull outline, or an opaque surface of a
// frame lit forward (glsl/include/forward_main.glsl).
#include "forward_main.glsl"
