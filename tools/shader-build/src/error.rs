//! The error type of shader building.

use std::fmt;
use std::io;
use std::path::PathBuf;

/// Why building the shaders failed.
///
/// Shader names are paths relative to the `glsl/` root, e.g. `core/demo_gbuffer.frag`.
#[derive(Debug)]
pub enum BuildError {
    /// Reading or writing a file or directory failed.
    Io {
        /// The file or directory involved.
        path: PathBuf,
        /// The underlying error.
        source: io::Error,
    },
    /// glslang rejected a shader.
    Compile {
        /// The shader that failed to compile.
        shader: String,
        /// glslang's diagnostics; each line reads `file:line: error: ...`.
        message: String,
    },
    /// An `#include` named a file that exists neither next to the including file, nor in
    /// `glsl/include`, nor among the generated headers.
    IncludeNotFound {
        /// The shader being compiled.
        shader: String,
        /// The file containing the `#include` (relative to `glsl/`).
        includer: String,
        /// The name given to `#include`.
        include: String,
        /// glslang's diagnostics, naming the line of the `#include`.
        message: String,
    },
    /// The compiled SPIR-V could not be reflected, or uses a resource sumi does not support.
    Reflect {
        /// The shader being reflected.
        shader: String,
        /// What went wrong.
        reason: String,
    },
    /// The shaderc compiler could not be set up.
    Compiler(String),
}

impl fmt::Display for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            BuildError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            BuildError::Compile { shader, message } => {
                write!(f, "failed to compile shader `{shader}`:\n{}", message.trim_end())
            }
            BuildError::IncludeNotFound {
                shader,
                includer,
                include,
                message,
            } => write!(
                f,
                "failed to compile shader `{shader}`: {includer}: cannot find #include \"{include}\" (looked next to the including \
                 file, in glsl/include and among the generated headers):\n{}",
                message.trim_end()
            ),
            BuildError::Reflect { shader, reason } => {
                write!(f, "failed to reflect shader `{shader}`: {reason}")
            }
            BuildError::Compiler(reason) => write!(f, "cannot set up shaderc: {reason}"),
        }
    }
}

impl std::error::Error for BuildError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            BuildError::Io { source, .. } => Some(source),
            _ => None,
        }
    }
}

impl BuildError {
    /// Wraps an I/O error with the path it happened on.
    pub(crate) fn io(path: impl Into<PathBuf>, source: io::Error) -> Self {
        BuildError::Io {
            path: path.into(),
            source,
        }
    }
}
