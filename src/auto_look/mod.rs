//! The automatic toon look (`--look auto`, `sumi look --auto`): the roles inferred by
//! [`sumi_gbuffer::scene::auto`], the face shadow map and hair highlight band baked from the
//! avatar's own meshes, written as an ordinary look file (with its images beside it) and
//! applied like one. `docs/auto-look.md` describes the rules.

mod cache;
mod images;
mod ramps;

pub use cache::{cache_root, CACHE_ENV};
pub use images::{face_mesh_of, make_images, MadeImage, MadeImages};
pub use ramps::{mtoon_ramps, ramp_value, RAMP_WIDTH};

use crate::capture::write_atomically;
use anyhow::{Context, Result};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::str::FromStr;
use sumi_gbuffer::scene::auto::{write_look, AutoLook};
use sumi_gbuffer::scene::{self, Limits, Scene};

/// Which look a render uses.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum LookChoice {
    /// A look file.
    File(PathBuf),
    /// The automatic look, made from the model itself (cached by the model file's hash).
    Auto,
}

impl FromStr for LookChoice {
    type Err = String;
    /// `auto` is the automatic look; anything else is a look file's path (write `./auto`
    /// for a file named `auto`).
    fn from_str(text: &str) -> Result<Self, String> {
        match text {
            "" => Err("the look must be `auto` or a look file's path".into()),
            "auto" => Ok(LookChoice::Auto),
            path => Ok(LookChoice::File(PathBuf::from(path))),
        }
    }
}

/// A scene loaded with its look, and what the automatic look found.
pub struct LoadedScene {
    /// The scene, look applied.
    pub scene: Scene,
    /// The inference, when the look was automatic.
    pub auto: Option<AutoLook>,
    /// What fell back and why (automatic look only): one line per feature.
    pub fallbacks: Vec<String>,
    /// The look file that was applied (a cache entry for the automatic look).
    pub look_file: Option<PathBuf>,
}

/// Loads `model` with `look` (none, a file, or the automatic look, cached under
/// [`cache_root`]).
pub fn load_scene(model: &Path, look: Option<&LookChoice>, limits: &Limits) -> Result<LoadedScene> {
    load_scene_with_cache(model, look, limits, &cache_root())
}

/// [`load_scene`] with the automatic look's cache under `cache`.
pub fn load_scene_with_cache(
    model: &Path,
    look: Option<&LookChoice>,
    limits: &Limits,
    cache: &Path,
) -> Result<LoadedScene> {
    match look {
        None => Ok(LoadedScene {
            scene: scene::load(model, None, limits)?,
            auto: None,
            fallbacks: Vec::new(),
            look_file: None,
        }),
        Some(LookChoice::File(path)) => Ok(LoadedScene {
            scene: scene::load(model, Some(path), limits)?,
            auto: None,
            fallbacks: Vec::new(),
            look_file: Some(path.clone()),
        }),
        Some(LookChoice::Auto) => load_auto(model, limits, cache),
    }
}

/// The automatic look: infer, then apply the cached look file for this model (made first
/// when the cache has none).
fn load_auto(model: &Path, limits: &Limits, cache: &Path) -> Result<LoadedScene> {
    let plain = scene::load(model, None, limits)?;
    let auto = AutoLook::infer(&plain);
    let entry = cache::entry_for(model, limits, cache)?;
    let mut fallbacks = auto.fallbacks();
    if entry.join(cache::LOOK_FILE).is_file() {
        let mut scene = plain.clone();
        match scene::apply_look(&mut scene, &entry.join(cache::LOOK_FILE), limits) {
            Ok(()) => {
                fallbacks.extend(cache::read_notes(&entry));
                return Ok(LoadedScene {
                    scene,
                    auto: Some(auto),
                    fallbacks,
                    look_file: Some(entry.join(cache::LOOK_FILE)),
                });
            }
            Err(e) => {
                // A damaged or hand-edited entry: made again.
                tracing::warn!(
                    "the cached automatic look {} is unusable ({e}); remaking it",
                    entry.display()
                );
                let _ = std::fs::remove_dir_all(&entry);
            }
        }
    }
    let made = make_images(&plain, &auto, "");
    let text = write_look(&plain, &auto, &made.look_images(), &source_name(model));
    fallbacks.extend(made.notes.iter().cloned());
    // An unwritable cache does not stop the render: the entry goes to a private temporary
    // folder, removed once the look is applied.
    let (folder, temporary) = match cache::store(&entry, &text, &made, &made.notes) {
        Ok(()) => (entry, false),
        Err(e) => {
            let temp = std::env::temp_dir().join(format!(
                "sumi-auto-look-{}-{}",
                std::process::id(),
                entry
                    .file_name()
                    .and_then(|n| n.to_str())
                    .unwrap_or("entry")
            ));
            fallbacks.push(format!("cache: {e:#}; the look is used without caching it"));
            cache::store(&temp, &text, &made, &made.notes)?;
            (temp, true)
        }
    };
    let look_file = folder.join(cache::LOOK_FILE);
    let mut scene = plain;
    let applied = scene::apply_look(&mut scene, &look_file, limits)
        .with_context(|| format!("applying the automatic look {}", look_file.display()));
    if temporary {
        let _ = std::fs::remove_dir_all(&folder);
    }
    applied?;
    Ok(LoadedScene {
        scene,
        auto: Some(auto),
        fallbacks,
        look_file: (!temporary).then_some(look_file),
    })
}

/// Writes the automatic look of `model` to `out` (a `.look.toml`), its images beside it,
/// named after `out`'s stem. Returns the inference and the fallback lines.
pub fn write_auto_look(
    model: &Path,
    out: &Path,
    limits: &Limits,
) -> Result<(AutoLook, Vec<String>)> {
    let scene = scene::load(model, None, limits)?;
    let auto = AutoLook::infer(&scene);
    let stem = out
        .file_name()
        .and_then(|n| n.to_str())
        .map(|n| n.trim_end_matches(".toml").trim_end_matches(".look"))
        .filter(|s| !s.is_empty())
        .unwrap_or("auto");
    let made = make_images(&scene, &auto, &format!("{stem}."));
    let text = write_look(&scene, &auto, &made.look_images(), &source_name(model));
    let folder = out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let write = |path: &Path, bytes: &[u8]| {
        write_atomically(path, |w| {
            w.write_all(bytes)
                .with_context(|| format!("writing {}", path.display()))
        })
    };
    for image in &made.files {
        write(&folder.join(&image.file), &image.png)?;
    }
    write(out, text.as_bytes())?;
    let mut fallbacks = auto.fallbacks();
    fallbacks.extend(made.notes);
    Ok((auto, fallbacks))
}

fn source_name(model: &Path) -> String {
    model.file_name().map_or_else(
        || model.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}
