//! Compiles `glsl/core` into SPIR-V and the `shaders` module.
fn main() {
    sumi_shader_build::build_script_main(&["core"], "crate");
}
