//! The device's Vulkan pipeline cache: every pipeline sumi creates goes through it, and it
//! persists across runs in one file per device and driver (see `cache_file`).

use super::cache_file::{file_name, read_valid, write_atomic, PipelineCacheDir};
use ash::vk;
use std::path::{Path, PathBuf};

/// A `VkPipelineCache`, seeded from its file when one is valid for this device.
pub(crate) struct PipelineCache {
    raw: vk::PipelineCache,
    /// The file it was read from and is saved to (`None`: not persisted).
    path: Option<PathBuf>,
    /// The bytes it started from (to skip saving an unchanged cache).
    loaded: Vec<u8>,
}

impl PipelineCache {
    /// Creates the cache, seeded from `dir`'s file for this device. Never fails: a bad file is
    /// ignored with a warning, and a cache Vulkan cannot create is the null handle.
    pub(crate) fn new(
        device: &ash::Device,
        props: &vk::PhysicalDeviceProperties,
        dir: &PipelineCacheDir,
    ) -> PipelineCache {
        let path = dir.resolve().map(|d| d.join(file_name(props)));
        let loaded = path
            .as_deref()
            .and_then(|p| read_valid(p, props))
            .unwrap_or_default();
        let raw = match create(device, &loaded) {
            Ok(raw) => raw,
            Err(e) if !loaded.is_empty() => {
                let shown = path.as_deref().unwrap_or(Path::new("?")).display();
                tracing::warn!("pipeline cache {shown}: rejected by the driver ({e}); ignored");
                create(device, &[]).unwrap_or_default()
            }
            Err(e) => {
                tracing::warn!("no pipeline cache: vkCreatePipelineCache failed ({e})");
                vk::PipelineCache::null()
            }
        };
        if !loaded.is_empty() {
            tracing::debug!(
                "pipeline cache: {} bytes from {}",
                loaded.len(),
                path.as_deref().unwrap_or(Path::new("?")).display()
            );
        }
        PipelineCache { raw, path, loaded }
    }

    /// The handle to pass to `vkCreate*Pipelines` (may be null).
    pub(crate) fn raw(&self) -> vk::PipelineCache {
        self.raw
    }

    /// The file it was read from and is saved to (`None`: not persisted).
    pub(crate) fn path(&self) -> Option<&Path> {
        self.path.as_deref()
    }

    /// Writes the cache to its file if it differs from what was read, then destroys it.
    ///
    /// # Safety
    /// No pipeline creation may be running, and the cache is not used afterwards.
    pub(crate) unsafe fn save_and_destroy(&mut self, device: &ash::Device) {
        if self.raw == vk::PipelineCache::null() {
            return;
        }
        if let Some(path) = &self.path {
            // SAFETY: valid cache of this device; the caller excludes concurrent use.
            match unsafe { device.get_pipeline_cache_data(self.raw) } {
                Ok(data) if !data.is_empty() && data != self.loaded => write_atomic(path, &data),
                Ok(_) => {}
                Err(e) => tracing::warn!("pipeline cache {}: no data ({e})", path.display()),
            }
        }
        // SAFETY: as above; the handle is nulled so it is destroyed once.
        unsafe { device.destroy_pipeline_cache(self.raw, None) };
        self.raw = vk::PipelineCache::null();
    }
}

fn create(device: &ash::Device, initial: &[u8]) -> Result<vk::PipelineCache, vk::Result> {
    let info = vk::PipelineCacheCreateInfo::default().initial_data(initial);
    // SAFETY: `initial` passed the header checks against this device (or is empty).
    unsafe { device.create_pipeline_cache(&info, None) }
}
