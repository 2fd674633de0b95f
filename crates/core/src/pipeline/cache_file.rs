//! The pipeline cache file on disk: where it lives, its name (device + driver), the checks
//! its bytes pass before Vulkan sees them, and the atomic write.

use ash::vk;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// Environment variable that turns the persistent pipeline cache off (`0`).
pub const ENV_PIPELINE_CACHE: &str = "SUMI_PIPELINE_CACHE";
/// Environment variable naming the folder of sumi's cache files (instead of
/// `$XDG_CACHE_HOME/sumi` or `$HOME/.cache/sumi`).
pub const ENV_CACHE_DIR: &str = "SUMI_CACHE_DIR";
/// The largest cache file that is read; a bigger one is ignored.
pub const MAX_CACHE_BYTES: u64 = 256 << 20;
/// Size of `VkPipelineCacheHeaderVersionOne`.
const HEADER_BYTES: usize = 32;

/// Where the persistent pipeline cache lives.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub enum PipelineCacheDir {
    /// `SUMI_PIPELINE_CACHE=0` turns persistence off; else `SUMI_CACHE_DIR`, else
    /// `$XDG_CACHE_HOME/sumi`, else `$HOME/.cache/sumi`.
    #[default]
    FromEnv,
    /// This folder.
    Dir(PathBuf),
    /// Nothing is read or written; pipelines still share an in-memory cache.
    Off,
}

impl PipelineCacheDir {
    /// The folder this resolves to, or `None` when persistence is off or no folder is known.
    pub fn resolve(&self) -> Option<PathBuf> {
        match self {
            PipelineCacheDir::Off => None,
            PipelineCacheDir::Dir(dir) => Some(dir.clone()),
            PipelineCacheDir::FromEnv => {
                let var = |name| std::env::var_os(name).filter(|v| !v.is_empty());
                if let Some(v) = std::env::var_os(ENV_PIPELINE_CACHE) {
                    let v = v.to_string_lossy();
                    if matches!(v.trim(), "0" | "false" | "off" | "no") {
                        return None;
                    }
                }
                if let Some(dir) = var(ENV_CACHE_DIR) {
                    return Some(PathBuf::from(dir));
                }
                let xdg = var("XDG_CACHE_HOME")
                    .map(PathBuf::from)
                    .filter(|p| p.is_absolute());
                xdg.or_else(|| var("HOME").map(|h| Path::new(&h).join(".cache")))
                    .map(|base| base.join("sumi"))
            }
        }
    }
}

/// The file name for this device and driver: vendor, device, driver version and the
/// pipeline cache UUID.
pub(crate) fn file_name(props: &vk::PhysicalDeviceProperties) -> String {
    let uuid: String = props
        .pipeline_cache_uuid
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    format!(
        "pipelines-{:04x}-{:04x}-{:08x}-{uuid}.vkcache",
        props.vendor_id, props.device_id, props.driver_version
    )
}

/// Why a cache file's bytes are not handed to Vulkan.
fn header_problem(bytes: &[u8], props: &vk::PhysicalDeviceProperties) -> Option<String> {
    if bytes.len() < HEADER_BYTES {
        return Some(format!("{} bytes, shorter than the header", bytes.len()));
    }
    let word = |i: usize| u32::from_le_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
    let (length, version) = (word(0) as usize, word(4));
    if length < HEADER_BYTES || length > bytes.len() {
        return Some(format!("header length {length} is not valid"));
    }
    if version != vk::PipelineCacheHeaderVersion::ONE.as_raw() as u32 {
        return Some(format!("header version {version} is not 1"));
    }
    if (word(8), word(12)) != (props.vendor_id, props.device_id) {
        return Some("made for another device (vendor or device ID)".into());
    }
    if bytes[16..32] != props.pipeline_cache_uuid {
        return Some("made by another driver (pipeline cache UUID)".into());
    }
    None
}

/// Reads `path` if it holds a cache this device can use; anything else (missing aside) is a
/// warning and `None`.
pub(crate) fn read_valid(path: &Path, props: &vk::PhysicalDeviceProperties) -> Option<Vec<u8>> {
    let file = match std::fs::File::open(path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return None,
        Err(e) => {
            tracing::warn!(
                "pipeline cache {}: cannot open ({e}); ignored",
                path.display()
            );
            return None;
        }
    };
    let size = file.metadata().map(|m| m.len()).unwrap_or(0);
    if size > MAX_CACHE_BYTES {
        tracing::warn!(
            "pipeline cache {}: {size} bytes, larger than {MAX_CACHE_BYTES} bytes; ignored",
            path.display()
        );
        return None;
    }
    let mut bytes = Vec::new();
    if let Err(e) = file.take(MAX_CACHE_BYTES + 1).read_to_end(&mut bytes) {
        tracing::warn!(
            "pipeline cache {}: cannot read ({e}); ignored",
            path.display()
        );
        return None;
    }
    let problem = if bytes.len() as u64 > MAX_CACHE_BYTES {
        Some(format!("larger than {MAX_CACHE_BYTES} bytes"))
    } else {
        header_problem(&bytes, props)
    };
    match problem {
        Some(p) => {
            tracing::warn!("pipeline cache {}: {p}; ignored", path.display());
            None
        }
        None => Some(bytes),
    }
}

/// Writes `bytes` to `path` through a unique temporary file in the same folder (written,
/// flushed to disk, renamed), so a reader sees the old file or the new one, never a part.
/// Failures are warnings: the cache only saves time.
pub(crate) fn write_atomic(path: &Path, bytes: &[u8]) {
    if let Err(e) = try_write_atomic(path, bytes) {
        tracing::warn!("pipeline cache {}: not saved ({e})", path.display());
    }
}

fn try_write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    static COUNTER: AtomicU64 = AtomicU64::new(0);
    let dir = path.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    let name = path.file_name().unwrap_or_default().to_string_lossy();
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let temp = dir.join(format!(".{name}.{}.{n}.tmp", std::process::id()));
    let result = (|| {
        let mut file = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&temp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        std::fs::rename(&temp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&temp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    fn props() -> vk::PhysicalDeviceProperties {
        vk::PhysicalDeviceProperties {
            vendor_id: 0x10005,
            device_id: 7,
            pipeline_cache_uuid: [3; 16],
            ..Default::default()
        }
    }

    fn header(p: &vk::PhysicalDeviceProperties) -> Vec<u8> {
        let mut b = Vec::new();
        b.extend(32u32.to_le_bytes());
        b.extend(1u32.to_le_bytes());
        b.extend(p.vendor_id.to_le_bytes());
        b.extend(p.device_id.to_le_bytes());
        b.extend(p.pipeline_cache_uuid);
        b
    }

    #[test]
    fn a_matching_header_passes_and_anything_else_is_named() {
        let p = props();
        assert_eq!(header_problem(&header(&p), &p), None);
        assert!(header_problem(&header(&p)[..31], &p)
            .unwrap()
            .contains("shorter"));
        let mut long = header(&p);
        long[0] = 200;
        assert!(header_problem(&long, &p).unwrap().contains("length"));
        let mut v2 = header(&p);
        v2[4] = 2;
        assert!(header_problem(&v2, &p).unwrap().contains("version"));
        let mut other = header(&p);
        other[12] = 8;
        assert!(header_problem(&other, &p).unwrap().contains("device"));
        let mut uuid = header(&p);
        uuid[20] ^= 1;
        assert!(header_problem(&uuid, &p).unwrap().contains("UUID"));
    }

    #[test]
    fn the_file_name_holds_device_driver_and_uuid() {
        let name = file_name(&props());
        assert!(
            name.starts_with("pipelines-10005-0007-00000000-0303"),
            "{name}"
        );
        assert!(name.ends_with(".vkcache"), "{name}");
    }

    #[test]
    fn explicit_dir_and_off_resolve_without_the_environment() {
        let dir = PipelineCacheDir::Dir("/tmp/x".into());
        assert_eq!(dir.resolve(), Some(PathBuf::from("/tmp/x")));
        assert_eq!(PipelineCacheDir::Off.resolve(), None);
    }
}
