//! Generates `gbuffer_layout.glsl` from the layout table and compiles `glsl/gbuffer`.

#[path = "src/layout.rs"]
#[allow(dead_code)]
mod layout;

#[path = "../core/src/gpu_struct.rs"]
#[macro_use]
#[allow(dead_code)]
mod gpu_struct;

#[path = "src/gpu_types.rs"]
#[allow(dead_code)]
mod gpu_types;

#[path = "src/glsl_gen.rs"]
mod glsl_gen;

fn main() {
    println!("cargo:rerun-if-changed=src/layout.rs");
    println!("cargo:rerun-if-changed=src/glsl_gen.rs");
    println!("cargo:rerun-if-changed=src/gpu_types.rs");
    println!("cargo:rerun-if-changed=../core/src/gpu_struct.rs");
    let header = glsl_gen::layout_header();
    let scene_types = glsl_gen::scene_types_header();
    sumi_shader_build::build_script_main_with(
        &["gbuffer"],
        "sumi_core",
        &[],
        &[
            ("gbuffer_layout.glsl", header),
            ("scene_types.glsl", scene_types),
        ],
    );
}
