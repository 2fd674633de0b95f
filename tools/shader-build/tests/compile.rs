//! End-to-end tests of `compile_shaders` on small GLSL trees in temporary directories.

use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use sumi_shader_build::{compile_shaders, BuildError, Options};

/// A fresh directory under the system temp dir, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> Self {
        static NEXT: AtomicUsize = AtomicUsize::new(0);
        let n = NEXT.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!(
            "sumi-shader-build-{tag}-{}-{n}",
            std::process::id()
        ));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).expect("create temp dir");
        TempDir(dir)
    }

    /// Writes `contents` to `relative` under the directory, creating parents.
    fn write(&self, relative: &str, contents: &str) {
        let path = self.0.join(relative);
        fs::create_dir_all(path.parent().expect("has parent")).expect("create dirs");
        fs::write(path, contents).expect("write file");
    }

    fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

/// A GLSL tree (`glsl/`) and an output directory.
struct Fixture {
    glsl: TempDir,
    out: TempDir,
}

impl Fixture {
    fn new(tag: &str) -> Self {
        let glsl = TempDir::new(&format!("{tag}-glsl"));
        fs::create_dir_all(glsl.path().join("include")).expect("create include dir");
        Fixture {
            glsl,
            out: TempDir::new(&format!("{tag}-out")),
        }
    }

    fn build(&self, subdirs: &[&str], generated: &[(&str, String)]) -> Result<String, BuildError> {
        compile_shaders(&Options {
            glsl_root: self.glsl.path(),
            subdirs,
            out_dir: self.out.path(),
            core_path: "sumi_core",
            defines: &[("SUMI_TEST_DEFINE", Some("2"))],
            generated_includes: generated,
        })?;
        Ok(fs::read_to_string(self.out.path().join("shaders.rs")).expect("shaders.rs written"))
    }
}

const COMMON: &str = "\
#ifndef COMMON_GLSL
#define COMMON_GLSL
float luminance(vec3 c) { return dot(c, vec3(0.2126, 0.7152, 0.0722)); }
#endif
";

const TONEMAP_COMP: &str = r#"#version 460
#include "common.glsl"
layout(local_size_x = 8, local_size_y = 8) in;
layout(set = 0, binding = 0, rgba16f) uniform writeonly image2D u_output;
layout(set = 0, binding = 1) uniform texture2D u_input;
layout(set = 0, binding = 2) uniform sampler u_sampler;
layout(set = 1, binding = 0) uniform FrameParams { vec4 tint; float exposure; } frame;
layout(set = 0, binding = 3) uniform texture2D u_unused;
layout(push_constant) uniform Push { vec2 texel; uint mode; uint pad; } pc;
void main() {
    ivec2 p = ivec2(gl_GlobalInvocationID.xy);
    vec3 c = texture(sampler2D(u_input, u_sampler), (vec2(p) + 0.5) * pc.texel).rgb;
    c *= frame.tint.rgb * frame.exposure * float(pc.mode + SUMI_TEST_DEFINE);
    imageStore(u_output, p, vec4(c, luminance(c)));
}
"#;

#[test]
fn compute_shader_with_include_is_compiled_and_reflected() {
    let fx = Fixture::new("compute");
    fx.glsl.write("include/common.glsl", COMMON);
    fx.glsl.write("post/tonemap.comp", TONEMAP_COMP);
    fx.glsl.write("post/notes.txt", "not a shader");
    let rs = fx.build(&["post"], &[]).expect("builds");

    assert!(rs.contains("/// `post/tonemap.comp`\npub const TONEMAP_COMP: sumi_core::shader::ShaderSource = sumi_core::shader::ShaderSource {"), "{rs}");
    assert!(rs.contains("    name: \"post/tonemap.comp\",\n"), "{rs}");
    assert!(
        rs.contains("stage: sumi_core::shader::ShaderStage::Compute,"),
        "{rs}"
    );
    for binding in [
        "{ set: 0, binding: 0, kind: sumi_core::shader::DescriptorKind::StorageImage, count: 1, name: \"u_output\" }",
        "{ set: 0, binding: 1, kind: sumi_core::shader::DescriptorKind::SampledImage, count: 1, name: \"u_input\" }",
        "{ set: 0, binding: 2, kind: sumi_core::shader::DescriptorKind::Sampler, count: 1, name: \"u_sampler\" }",
        "{ set: 1, binding: 0, kind: sumi_core::shader::DescriptorKind::UniformBuffer, count: 1, name: \"frame\" }",
    ] {
        assert!(rs.contains(binding), "missing {binding} in\n{rs}");
    }
    assert!(rs.contains("push_constant_size: 16,"), "{rs}");
    assert!(rs.contains("pub mod tonemap_comp {"), "{rs}");
    assert!(
        rs.contains("    /// `layout(binding = 0) u_output`\n    pub const U_OUTPUT: u32 = 0;"),
        "{rs}"
    );
    assert!(rs.contains("pub const U_INPUT: u32 = 1;"), "{rs}");
    assert!(
        rs.contains("    /// `layout(set = 1, binding = 0) frame`\n    pub const FRAME: u32 = 0;"),
        "{rs}"
    );
    assert!(
        rs.contains(
            "pub const ALL: &[sumi_core::shader::ShaderSource] = &[\n    TONEMAP_COMP,\n];"
        ),
        "{rs}"
    );

    let spv = fx.out.path().join("post/tonemap.comp.spv");
    let bytes = fs::read(&spv).expect(".spv written");
    assert_eq!(bytes[..4], 0x0723_0203u32.to_le_bytes());
    assert!(
        rs.contains(&format!(
            "include_bytes!({:?})",
            spv.to_str().expect("utf-8")
        )),
        "{rs}"
    );
}

#[test]
fn unused_binding_is_not_listed() {
    let fx = Fixture::new("unused");
    fx.glsl.write("include/common.glsl", COMMON);
    fx.glsl.write("post/tonemap.comp", TONEMAP_COMP);
    let rs = fx.build(&["post"], &[]).expect("builds");
    assert!(!rs.contains("u_unused"), "{rs}");
    assert!(!rs.contains("binding: 3"), "{rs}");
}

#[test]
fn syntax_error_names_file_and_line() {
    let fx = Fixture::new("syntax");
    fx.glsl.write(
        "core/broken.frag",
        "#version 460\nlayout(location = 0) out vec4 o_color;\nvoid main() { o_color = vec4(1.0) }\n",
    );
    let err = fx.build(&["core"], &[]).expect_err("must fail");
    let text = err.to_string();
    assert!(matches!(err, BuildError::Compile { .. }), "{err:?}");
    assert!(text.contains("core/broken.frag:3:"), "{text}");
}

#[test]
fn missing_include_is_reported() {
    let fx = Fixture::new("missing");
    fx.glsl.write(
        "core/a.vert",
        "#version 460\n\n#include \"nowhere.glsl\"\nvoid main() { gl_Position = vec4(0.0); }\n",
    );
    let err = fx.build(&["core"], &[]).expect_err("must fail");
    let text = err.to_string();
    match &err {
        BuildError::IncludeNotFound {
            includer, include, ..
        } => {
            assert_eq!(includer, "core/a.vert");
            assert_eq!(include, "nowhere.glsl");
        }
        other => panic!("expected IncludeNotFound, got {other:?}"),
    }
    assert!(
        text.contains("nowhere.glsl") && text.contains("core/a.vert:3:"),
        "{text}"
    );
}

#[test]
fn generated_and_relative_includes_resolve() {
    let fx = Fixture::new("generated");
    fx.glsl.write(
        "core/lib/local.glsl",
        "#include \"../../include/common.glsl\"\n",
    );
    fx.glsl.write(
        "core/gbuffer.frag",
        r#"#version 460
#include "lib/local.glsl"
#include "materials.glsl"
layout(location = 0) out vec4 o_color;
layout(set = 0, binding = MATERIAL_BINDING) readonly buffer Materials { vec4 albedo[]; };
layout(set = 0, binding = 4) uniform sampler2D u_textures[3];
void main() { o_color = albedo[0] * luminance(texture(u_textures[1], vec2(0.5)).rgb); }
"#,
    );
    fx.glsl.write("include/common.glsl", COMMON);
    let generated = [("materials.glsl", "#define MATERIAL_BINDING 7\n".to_owned())];
    let rs = fx.build(&["core"], &generated).expect("builds");
    assert!(rs.contains("{ set: 0, binding: 7, kind: sumi_core::shader::DescriptorKind::StorageBuffer, count: 1, name: \"Materials\" }"), "{rs}");
    assert!(rs.contains("{ set: 0, binding: 4, kind: sumi_core::shader::DescriptorKind::CombinedImageSampler, count: 3, name: \"u_textures\" }"), "{rs}");
    assert!(rs.contains("pub const MATERIALS: u32 = 7;"), "{rs}");
    assert!(rs.contains("push_constant_size: 0,"), "{rs}");
    let four = rs.find("binding: 4").expect("binding 4");
    let seven = rs.find("binding: 7").expect("binding 7");
    assert!(four < seven, "bindings sorted:\n{rs}");
}

#[test]
fn same_file_name_in_two_subdirs_is_prefixed() {
    let fx = Fixture::new("clash");
    let shader = "#version 460\nlayout(local_size_x = 1) in;\nvoid main() {}\n";
    fx.glsl.write("core/blur.comp", shader);
    fx.glsl.write("post/blur.comp", shader);
    fx.glsl.write("post/fxaa.comp", shader);
    let rs = fx.build(&["post", "core"], &[]).expect("builds");
    assert!(rs.contains("pub const CORE_BLUR_COMP:"), "{rs}");
    assert!(rs.contains("pub const POST_BLUR_COMP:"), "{rs}");
    assert!(rs.contains("pub mod post_blur_comp {"), "{rs}");
    assert!(rs.contains("pub const FXAA_COMP:"), "{rs}");
    assert!(rs.contains("bindings: &[],"), "{rs}");
    let core = rs.find("CORE_BLUR_COMP:").expect("core");
    let post = rs.find("POST_BLUR_COMP:").expect("post");
    assert!(core < post, "shaders sorted by name:\n{rs}");
}

#[test]
fn nested_missing_include_names_the_including_header() {
    let fx = Fixture::new("nested");
    fx.glsl.write("include/a.glsl", "\n#include \"b.glsl\"\n");
    fx.glsl.write(
        "core/a.vert",
        "#version 460\n#include \"a.glsl\"\nvoid main() { gl_Position = vec4(0.0); }\n",
    );
    let err = fx.build(&["core"], &[]).expect_err("must fail");
    assert!(
        matches!(&err, BuildError::IncludeNotFound { shader, includer, include, .. }
            if shader == "core/a.vert" && includer == "include/a.glsl" && include == "b.glsl"),
        "{err:?}"
    );
    assert!(err.to_string().contains("include/a.glsl:2:"), "{err}");
}

#[test]
fn include_cycle_is_an_error() {
    let fx = Fixture::new("cycle");
    fx.glsl.write("include/a.glsl", "#include \"a.glsl\"\n");
    fx.glsl.write(
        "core/a.comp",
        "#version 460\n#include \"a.glsl\"\nvoid main() {}\n",
    );
    let err = fx.build(&["core"], &[]).expect_err("must fail");
    assert!(err.to_string().contains("include cycle"), "{err}");
}
