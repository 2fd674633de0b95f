#version 460
// forward.frag that also writes the G-buffer's normal target (location 1) exactly as the base
// pass encodes it: the opaque surfaces of a frame lit forward that reads back the normal AOV.
#define FORWARD_NORMAL_TARGET
#include "forward_main.glsl"
