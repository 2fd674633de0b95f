//! Build-time GLSL compilation and SPIR-V reflection for sumi's crates.
//!
//! A crate that owns shaders calls [`build_script_main`] from its `build.rs`:
//!
//! ```ignore
//! // build.rs
//! fn main() {
//!     sumi_shader_build::build_script_main(&["core"], "crate");
//! }
//! ```
//!
//! and includes the generated file in a module:
//!
//! ```ignore
//! pub mod shaders {
//!     include!(concat!(env!("OUT_DIR"), "/shaders.rs"));
//! }
//! ```
//!
//! Every `*.vert`, `*.frag` and `*.comp` file under `glsl/<subdir>` becomes a
//! `shader::ShaderSource` constant named after the file (`demo_gbuffer.frag` ->
//! `DEMO_GBUFFER_FRAG`) holding the SPIR-V and the descriptor bindings and push-constant
//! size reflected from it, plus a module (`demo_gbuffer_frag`) with one `u32` constant per
//! binding, named after the GLSL variable. `ALL` lists every shader.
//!
//! `#include "x.glsl"` is looked up next to the including file, then in `glsl/include`, then
//! among [`Options::generated_includes`].

mod codegen;
mod compile;
mod discover;
mod error;
mod reflect;

use std::collections::BTreeSet;
use std::env;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};

pub use error::BuildError;

use codegen::BuiltShader;
use compile::{Compiled, ShaderCompiler};
use discover::ShaderFile;

/// What [`compile_shaders`] compiles and where it writes the results.
#[derive(Debug, Clone, Copy)]
pub struct Options<'a> {
    /// The `glsl/` directory: shaders live in its subdirectories, shared headers in
    /// `include/`.
    pub glsl_root: &'a Path,
    /// The subdirectories of `glsl_root` whose shaders to compile (recursively), e.g. `["core"]`.
    pub subdirs: &'a [&'a str],
    /// Where to write the SPIR-V (`<out_dir>/<subdir>/<file>.spv`) and `shaders.rs`.
    pub out_dir: &'a Path,
    /// The path of the sumi-core crate from the crate including `shaders.rs`: `"crate"` inside
    /// sumi-core, `"sumi_core"` elsewhere.
    pub core_path: &'a str,
    /// Preprocessor macros defined for every shader (`(name, value)`; `None` defines it empty).
    pub defines: &'a [(&'a str, Option<&'a str>)],
    /// Virtual header files (`(name, contents)`) that `#include "name"` resolves to when no
    /// file of that name exists, for headers generated from Rust tables.
    pub generated_includes: &'a [(&'a str, String)],
}

/// Compiles every shader (`*.vert`, `*.frag`, `*.comp`) under `glsl_root/<subdir>` for each
/// of `opts.subdirs`, writes each SPIR-V to `out_dir/<subdir>/<file>.spv` and the Rust file
/// `out_dir/shaders.rs` describing them, and prints `cargo:rerun-if-changed` for the shader
/// and include directories and every file in them (and `cargo:warning` for glslang warnings).
///
/// Stops at the first shader that fails to compile or reflect.
pub fn compile_shaders(opts: &Options) -> Result<(), BuildError> {
    let glsl_root = discover::normalize(opts.glsl_root);
    let shaders = discover::find_shaders(&glsl_root, opts.subdirs)?;
    let compiler = ShaderCompiler::new(&glsl_root, opts)?;
    let mut watched = watched_files(&glsl_root, opts.subdirs)?;
    let mut built = Vec::with_capacity(shaders.len());
    for shader in shaders {
        let compiled = compiler.compile(&shader)?;
        watched.extend(compiled.included.iter().cloned());
        built.push(build_one(shader, compiled, opts.out_dir)?);
    }
    let source = codegen::generate(opts.core_path, &built);
    write_if_changed(&opts.out_dir.join("shaders.rs"), source.as_bytes())?;
    for path in &watched {
        println!("cargo:rerun-if-changed={}", path.display());
    }
    Ok(())
}

/// The build-script entry point: compiles the shaders of `subdirs` of the workspace's `glsl/`
/// directory into `OUT_DIR` (see [`compile_shaders`]) with no defines and no generated
/// headers.
///
/// # Panics
///
/// When not run by cargo as a build script, when no `glsl/include` directory is found above
/// `CARGO_MANIFEST_DIR`, or when a shader fails to build; the message names the shader file
/// (relative to `glsl/`) and line, and is also printed as `cargo:warning` lines.
#[track_caller]
pub fn build_script_main(subdirs: &[&str], core_path: &str) {
    build_script_main_with(subdirs, core_path, &[], &[]);
}

/// [`build_script_main`] with preprocessor `defines` and `generated_includes` (see
/// [`Options`]).
///
/// # Panics
///
/// As [`build_script_main`].
#[track_caller]
pub fn build_script_main_with(
    subdirs: &[&str],
    core_path: &str,
    defines: &[(&str, Option<&str>)],
    generated_includes: &[(&str, String)],
) {
    let manifest_dir = env_path("CARGO_MANIFEST_DIR");
    let out_dir = env_path("OUT_DIR");
    let Some(glsl_root) = find_glsl_root(&manifest_dir) else {
        fail(&format!(
            "no `glsl/include` directory found in {} or any parent",
            manifest_dir.display()
        ));
    };
    let opts = Options {
        glsl_root: &glsl_root,
        subdirs,
        out_dir: &out_dir,
        core_path,
        defines,
        generated_includes,
    };
    if let Err(error) = compile_shaders(&opts) {
        fail(&error.to_string());
    }
}

/// The generated GLSL headers a dependency published with `cargo:glsl_include=DIR` (the
/// dependency has `links = "<name>"`; `links_upper` is that name upper-cased, e.g.
/// `SUMI_GBUFFER`), as (file name, text) pairs for [`build_script_main_with`]. Fails the
/// build with a clear message when the dependency published none.
pub fn dependency_includes(links_upper: &str) -> Vec<(String, String)> {
    let var = format!("DEP_{links_upper}_GLSL_INCLUDE");
    let Some(dir) = env::var_os(&var) else {
        fail(&format!(
            "{var} is not set: the dependency publishes no generated GLSL headers"
        ));
    };
    let dir = PathBuf::from(dir);
    println!("cargo:rerun-if-changed={}", dir.display());
    let entries = match fs::read_dir(&dir) {
        Ok(e) => e,
        Err(e) => fail(&format!("cannot read {}: {e}", dir.display())),
    };
    let mut out = Vec::new();
    for entry in entries.flatten() {
        let path = entry.path();
        let name = entry.file_name().to_string_lossy().into_owned();
        if path.extension().is_some_and(|e| e == "glsl") {
            match fs::read_to_string(&path) {
                Ok(text) => out.push((name, text)),
                Err(e) => fail(&format!("cannot read {}: {e}", path.display())),
            }
        }
    }
    out.sort();
    out
}

/// The `glsl/` directory of the nearest ancestor of `start` (or `start` itself) that has a
/// `glsl/include` directory.
pub fn find_glsl_root(start: &Path) -> Option<PathBuf> {
    start
        .ancestors()
        .map(|dir| dir.join("glsl"))
        .find(|glsl| glsl.join("include").is_dir())
}

/// Writes the SPIR-V of one shader and reflects it.
fn build_one(
    file: ShaderFile,
    compiled: Compiled,
    out_dir: &Path,
) -> Result<BuiltShader, BuildError> {
    for line in compiled.warnings.lines().filter(|l| !l.trim().is_empty()) {
        println!("cargo:warning={line}");
    }
    let reflection = reflect::reflect(&file.name, &compiled.words, &compiled.named_words)?;
    let spv_file = out_dir.join(format!("{}.spv", file.name));
    let bytes: Vec<u8> = compiled
        .words
        .iter()
        .flat_map(|w| w.to_le_bytes())
        .collect();
    write_if_changed(&spv_file, &bytes)?;
    let spv_path = absolute(&spv_file)?;
    Ok(BuiltShader {
        file,
        spv_path,
        reflection,
    })
}

/// The shader and include directories and every file in them (the include directory is
/// optional).
fn watched_files(glsl_root: &Path, subdirs: &[&str]) -> Result<BTreeSet<PathBuf>, BuildError> {
    let mut watched = BTreeSet::new();
    let include = glsl_root.join("include");
    let dirs = subdirs.iter().map(|s| glsl_root.join(s));
    for dir in dirs.chain(include.is_dir().then_some(include)) {
        watched.extend(discover::list_files(&dir)?);
        watched.insert(dir);
    }
    Ok(watched)
}

/// Writes `contents` to `path` (creating its directory) unless it already holds exactly that,
/// so unchanged outputs keep their modification time.
fn write_if_changed(path: &Path, contents: &[u8]) -> Result<(), BuildError> {
    if fs::read(path).is_ok_and(|old| old == contents) {
        return Ok(());
    }
    if let Some(dir) = path.parent() {
        fs::create_dir_all(dir).map_err(|e| BuildError::io(dir, e))?;
    }
    fs::write(path, contents).map_err(|e| BuildError::io(path, e))
}

/// `path` made absolute, as UTF-8 (it goes into an `include_bytes!` string literal).
fn absolute(path: &Path) -> Result<String, BuildError> {
    let absolute = std::path::absolute(path).map_err(|e| BuildError::io(path, e))?;
    absolute.into_os_string().into_string().map_err(|_| {
        BuildError::io(
            path,
            io::Error::new(io::ErrorKind::InvalidData, "path is not valid UTF-8"),
        )
    })
}

/// A path from a cargo build-script environment variable.
#[track_caller]
fn env_path(var: &str) -> PathBuf {
    match env::var_os(var) {
        Some(value) => PathBuf::from(value),
        None => fail(&format!(
            "{var} is not set; run this from a cargo build script"
        )),
    }
}

/// Reports `message` as cargo warnings and fails the build.
#[track_caller]
fn fail(message: &str) -> ! {
    for line in message.lines() {
        println!("cargo:warning={line}");
    }
    panic!("{message}");
}
