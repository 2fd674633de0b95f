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
    let headers = [
        ("gbuffer_layout.glsl", glsl_gen::layout_header()),
        ("scene_types.glsl", glsl_gen::scene_types_header()),
    ];
    // Dependent crates' build scripts (lighting, post) read the same generated headers
    // from here, through the `links` metadata (`DEP_SUMI_GBUFFER_GLSL_INCLUDE`).
    let out = std::path::PathBuf::from(std::env::var_os("OUT_DIR").unwrap_or_default());
    let include = out.join("glsl-include");
    let written = std::fs::create_dir_all(&include).and_then(|()| {
        headers
            .iter()
            .try_for_each(|(name, text)| std::fs::write(include.join(name), text))
    });
    if let Err(e) = written {
        panic!(
            "cannot write generated headers to {}: {e}",
            include.display()
        );
    }
    println!("cargo:glsl_include={}", include.display());
    sumi_shader_build::build_script_main_with(&["gbuffer"], "sumi_core", &[], &headers);
}
