#version 460
#extension GL_EXT_control_flow_attributes : require
// The line pass for any search reach (read from the push constants); see lines.glsl.
#define LINE_REACH 0
#include "lines.glsl"
