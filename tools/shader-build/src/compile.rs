//! GLSL to SPIR-V with shaderc, resolving `#include`s.

use std::cell::RefCell;
use std::collections::BTreeSet;
use std::fs;
use std::path::{Path, PathBuf};

use shaderc::{CompilationArtifact, IncludeType, OptimizationLevel, ResolvedInclude};

use crate::discover::{normalize, relative_name, ShaderFile};
use crate::{BuildError, Options};

/// Deeper include nesting than this is reported as an error (most likely a cycle).
const MAX_INCLUDE_DEPTH: usize = 32;

/// Prefix of the resolved names of generated (virtual) headers.
const GENERATED_PREFIX: &str = "<generated>/";

/// A successfully compiled shader.
pub(crate) struct Compiled {
    /// The optimized SPIR-V words (what ships). The optimizer strips variable names.
    pub(crate) words: Vec<u32>,
    /// Unoptimized SPIR-V of the same source, which still has the variable names.
    pub(crate) named_words: Vec<u32>,
    /// glslang's warnings (empty if none).
    pub(crate) warnings: String,
    /// Every file on disk pulled in through `#include`.
    pub(crate) included: BTreeSet<PathBuf>,
}

/// Compiles shaders with one shaderc compiler and a fixed set of options.
pub(crate) struct ShaderCompiler<'a> {
    compiler: shaderc::Compiler,
    glsl_root: &'a Path,
    opts: &'a Options<'a>,
}

impl<'a> ShaderCompiler<'a> {
    /// Sets up shaderc. `glsl_root` is the normalized GLSL root directory.
    pub(crate) fn new(glsl_root: &'a Path, opts: &'a Options<'a>) -> Result<Self, BuildError> {
        let compiler = shaderc::Compiler::new().map_err(|e| BuildError::Compiler(e.to_string()))?;
        Ok(ShaderCompiler {
            compiler,
            glsl_root,
            opts,
        })
    }

    /// Compiles one shader to SPIR-V, optimized and (for reflecting names) unoptimized.
    pub(crate) fn compile(&self, shader: &ShaderFile) -> Result<Compiled, BuildError> {
        let source =
            fs::read_to_string(&shader.path).map_err(|e| BuildError::io(&shader.path, e))?;
        let resolver = IncludeResolver {
            glsl_root: self.glsl_root,
            generated: self.opts.generated_includes,
            failure: RefCell::new(None),
            included: RefCell::new(BTreeSet::new()),
        };
        let named = self.compile_at(&resolver, shader, &source, OptimizationLevel::Zero)?;
        let optimized =
            self.compile_at(&resolver, shader, &source, OptimizationLevel::Performance)?;
        Ok(Compiled {
            words: optimized.as_binary().to_vec(),
            named_words: named.as_binary().to_vec(),
            warnings: named.get_warning_messages(),
            included: resolver.included.into_inner(),
        })
    }

    /// One shaderc compilation of `source` at optimization `level`.
    fn compile_at(
        &self,
        resolver: &IncludeResolver,
        shader: &ShaderFile,
        source: &str,
        level: OptimizationLevel,
    ) -> Result<CompilationArtifact, BuildError> {
        let mut options =
            shaderc::CompileOptions::new().map_err(|e| BuildError::Compiler(e.to_string()))?;
        options.set_source_language(shaderc::SourceLanguage::GLSL);
        options.set_target_env(
            shaderc::TargetEnv::Vulkan,
            shaderc::EnvVersion::Vulkan1_3 as u32,
        );
        options.set_optimization_level(level);
        for (name, value) in self.opts.defines {
            options.add_macro_definition(name, *value);
        }
        options.set_include_callback(|requested, kind, requester, depth| {
            resolver.resolve(requested, kind, requester, depth)
        });
        self.compiler
            .compile_into_spirv(
                source,
                shader.stage.shader_kind(),
                &shader.name,
                "main",
                Some(&options),
            )
            .map_err(|error| resolver.compile_error(shader, error))
    }
}

/// Answers glslang's `#include` requests and remembers what went wrong.
struct IncludeResolver<'a> {
    glsl_root: &'a Path,
    generated: &'a [(&'a str, String)],
    /// The first include failure, reported instead of glslang's generic message.
    failure: RefCell<Option<BuildError>>,
    included: RefCell<BTreeSet<PathBuf>>,
}

impl IncludeResolver<'_> {
    /// Looks `requested` up next to `requester` (for `#include "..."`), then in
    /// `glsl/include`, then among the generated headers.
    fn resolve(
        &self,
        requested: &str,
        kind: IncludeType,
        requester: &str,
        depth: usize,
    ) -> Result<ResolvedInclude, String> {
        if depth > MAX_INCLUDE_DEPTH {
            return Err(format!(
                "#include nesting deeper than {MAX_INCLUDE_DEPTH} (an include cycle?)"
            ));
        }
        let mut candidates = Vec::with_capacity(2);
        if kind == IncludeType::Relative {
            if let Some(dir) = self.glsl_root.join(requester).parent() {
                candidates.push(normalize(&dir.join(requested)));
            }
        }
        candidates.push(normalize(&self.glsl_root.join("include").join(requested)));
        if let Some(path) = candidates.into_iter().find(|p| p.is_file()) {
            return self.read_file(path);
        }
        if let Some((name, content)) = self.generated.iter().find(|(n, _)| *n == requested) {
            return Ok(ResolvedInclude {
                resolved_name: format!("{GENERATED_PREFIX}{name}"),
                content: content.clone(),
            });
        }
        self.record_failure(BuildError::IncludeNotFound {
            shader: String::new(),
            includer: requester.to_owned(),
            include: requested.to_owned(),
            message: String::new(),
        });
        Err(format!("cannot find include file \"{requested}\""))
    }

    /// Reads an include file from disk.
    fn read_file(&self, path: PathBuf) -> Result<ResolvedInclude, String> {
        match fs::read_to_string(&path) {
            Ok(content) => {
                let resolved_name = relative_name(self.glsl_root, &path);
                self.included.borrow_mut().insert(path);
                Ok(ResolvedInclude {
                    resolved_name,
                    content,
                })
            }
            Err(e) => {
                let message = format!("cannot read {}: {e}", path.display());
                self.record_failure(BuildError::io(path, e));
                Err(message)
            }
        }
    }

    /// Keeps the first failure only (glslang retries a failed `"..."` include as `<...>`).
    fn record_failure(&self, error: BuildError) {
        self.failure.borrow_mut().get_or_insert(error);
    }

    /// The error to report for a failed compilation of `shader`.
    fn compile_error(&self, shader: &ShaderFile, error: shaderc::Error) -> BuildError {
        let message = match error {
            shaderc::Error::CompilationError(_, message) => message,
            other => other.to_string(),
        };
        match self.failure.borrow_mut().take() {
            Some(BuildError::IncludeNotFound {
                includer, include, ..
            }) => BuildError::IncludeNotFound {
                shader: shader.name.clone(),
                includer,
                include,
                message,
            },
            Some(other) => other,
            None => BuildError::Compile {
                shader: shader.name.clone(),
                message,
            },
        }
    }
}
