//! Finding shader sources on disk.

use std::fs;
use std::path::{Component, Path, PathBuf};

use crate::BuildError;

/// The pipeline stage of a shader, decided by its file extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Stage {
    Vertex,
    Fragment,
    Compute,
}

impl Stage {
    /// The stage for a file extension (`vert`, `frag`, `comp`), if it is a shader.
    fn from_extension(ext: &str) -> Option<Self> {
        match ext {
            "vert" => Some(Stage::Vertex),
            "frag" => Some(Stage::Fragment),
            "comp" => Some(Stage::Compute),
            _ => None,
        }
    }

    /// The shaderc shader kind to compile this stage with.
    pub(crate) fn shader_kind(self) -> shaderc::ShaderKind {
        match self {
            Stage::Vertex => shaderc::ShaderKind::Vertex,
            Stage::Fragment => shaderc::ShaderKind::Fragment,
            Stage::Compute => shaderc::ShaderKind::Compute,
        }
    }

    /// The name of the matching `shader::ShaderStage` variant.
    pub(crate) fn variant(self) -> &'static str {
        match self {
            Stage::Vertex => "Vertex",
            Stage::Fragment => "Fragment",
            Stage::Compute => "Compute",
        }
    }
}

/// One shader source file.
#[derive(Debug, Clone)]
pub(crate) struct ShaderFile {
    /// The file on disk.
    pub(crate) path: PathBuf,
    /// Its path relative to the GLSL root with `/` separators, e.g. `core/demo_gbuffer.frag`.
    pub(crate) name: String,
    /// Its stage.
    pub(crate) stage: Stage,
}

impl ShaderFile {
    /// The file name, e.g. `demo_gbuffer.frag`.
    pub(crate) fn file_name(&self) -> &str {
        self.name.rsplit('/').next().unwrap_or(&self.name)
    }
}

/// Every shader under `glsl_root/<subdir>` for each subdir, sorted by name.
pub(crate) fn find_shaders(
    glsl_root: &Path,
    subdirs: &[&str],
) -> Result<Vec<ShaderFile>, BuildError> {
    let mut shaders = Vec::new();
    for subdir in subdirs {
        for path in list_files(&glsl_root.join(subdir))? {
            let stage = path
                .extension()
                .and_then(|ext| ext.to_str())
                .and_then(Stage::from_extension);
            if let Some(stage) = stage {
                let name = relative_name(glsl_root, &path);
                shaders.push(ShaderFile { path, name, stage });
            }
        }
    }
    shaders.sort_by(|a, b| a.name.cmp(&b.name));
    shaders.dedup_by(|a, b| a.name == b.name);
    Ok(shaders)
}

/// Every regular file under `dir`, recursively, sorted.
pub(crate) fn list_files(dir: &Path) -> Result<Vec<PathBuf>, BuildError> {
    let mut files = Vec::new();
    let mut pending = vec![dir.to_path_buf()];
    while let Some(dir) = pending.pop() {
        let entries = fs::read_dir(&dir).map_err(|e| BuildError::io(&dir, e))?;
        for entry in entries {
            let path = entry.map_err(|e| BuildError::io(&dir, e))?.path();
            if path.is_dir() {
                pending.push(path);
            } else {
                files.push(path);
            }
        }
    }
    files.sort();
    Ok(files)
}

/// `path` relative to `root` with `/` separators, or the whole path when it lies outside.
pub(crate) fn relative_name(root: &Path, path: &Path) -> String {
    match path.strip_prefix(root) {
        Ok(relative) => relative
            .components()
            .map(|c| c.as_os_str().to_string_lossy())
            .collect::<Vec<_>>()
            .join("/"),
        Err(_) => path.display().to_string(),
    }
}

/// Removes `.` and resolves `..` components lexically (without touching the file system).
pub(crate) fn normalize(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for component in path.components() {
        match component {
            Component::CurDir => {}
            Component::ParentDir => {
                if !out.pop() {
                    out.push("..");
                }
            }
            other => out.push(other.as_os_str()),
        }
    }
    out
}
