//! The persistent pipeline cache on lavapipe: a second device reads what the first saved and
//! renders the same; corrupt, truncated, foreign and oversized files and an unwritable folder
//! are warnings, never errors; every Vulkan object is destroyed (validation clean).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};
use sumi_core::demo::DemoGraph;
use sumi_core::graph::{GraphExecutor, RenderGraph};
use sumi_core::pipeline::{PipelineCacheDir, MAX_CACHE_BYTES};
use sumi_core::{Device, DeviceOptions};

const W: u32 = 48;
const H: u32 = 32;

/// A fresh, empty folder for one test.
fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sumi-pcache-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn options(dir: &Path) -> DeviceOptions {
    DeviceOptions {
        pipeline_cache: PipelineCacheDir::Dir(dir.to_path_buf()),
        ..DeviceOptions::validated()
    }
}

/// Fails if the validation layer reported anything on `device`, then drops it and fails if
/// destruction (leaked objects included) reported anything.
fn drop_and_assert_clean(device: Device) {
    assert!(device.validation_enabled(), "validation must be on");
    let log = device.validation_log().clone();
    assert_eq!(
        log.error_count() + log.warning_count(),
        0,
        "{}",
        log.report()
    );
    drop(device);
    assert_eq!(
        log.error_count() + log.warning_count(),
        0,
        "at destruction: {}",
        log.report()
    );
}

#[derive(Clone, Default)]
struct Captured(Arc<Mutex<Vec<u8>>>);

impl Write for Captured {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        self.0.lock().unwrap().extend_from_slice(buf);
        Ok(buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// Runs `f` with sumi's log messages (debug and up) captured; returns them with `f`'s result.
fn logged<T>(f: impl FnOnce() -> T) -> (T, String) {
    let captured = Captured::default();
    let writer = captured.clone();
    let subscriber = tracing_subscriber::fmt()
        .with_env_filter("sumi_core=debug")
        .with_ansi(false)
        .with_writer(move || writer.clone())
        .finish();
    let out = tracing::subscriber::with_default(subscriber, f);
    let text = String::from_utf8_lossy(&captured.0.lock().unwrap()).into_owned();
    (out, text)
}

/// Renders the core demo graph (its pipelines come from the device's cache), checks it
/// against the CPU reference and drops everything, validation clean.
fn render_demo(device: Device) -> Vec<u8> {
    let pixels = {
        let demo = DemoGraph::new(&device).expect("demo pipelines");
        let mut executor = GraphExecutor::new(&device).unwrap();
        let mut graph = RenderGraph::new();
        let outputs = demo.add_to(&mut graph, W, H).unwrap();
        let id = graph.readback(&outputs.output);
        executor.run(graph).expect("frame").readback(id).to_vec()
    };
    let expected = DemoGraph::expected(W, H);
    let worst = pixels
        .iter()
        .zip(expected.iter().flatten())
        .map(|(&a, &b)| (i32::from(a) - i32::from(b)).abs())
        .max();
    assert!(
        worst <= Some(1),
        "output matches the reference (worst {worst:?})"
    );
    drop_and_assert_clean(device);
    pixels
}

/// Creates a device on `dir`, renders, drops it; returns the cache file, the pixels and the log.
fn run_once(dir: &Path) -> (PathBuf, Vec<u8>, String) {
    let ((path, pixels), log) = logged(|| {
        let device = Device::new(&options(dir)).expect("device");
        let path = device
            .pipeline_cache_path()
            .expect("persisted")
            .to_path_buf();
        (path, render_demo(device))
    });
    (path, pixels, log)
}

/// The cache file name this machine's device uses and a valid header for it.
fn cache_header() -> (String, Vec<u8>) {
    let probe = temp_dir("probe");
    let device = Device::new(&options(&probe)).unwrap();
    let name = device.pipeline_cache_path().unwrap().file_name().unwrap();
    let p = &device.properties;
    let mut header = Vec::new();
    header.extend(32u32.to_le_bytes());
    header.extend(1u32.to_le_bytes());
    header.extend(p.vendor_id.to_le_bytes());
    header.extend(p.device_id.to_le_bytes());
    header.extend(p.pipeline_cache_uuid);
    let name = name.to_string_lossy().into_owned();
    drop(device);
    let _ = std::fs::remove_dir_all(&probe);
    (name, header)
}

#[test]
fn a_second_device_reads_the_saved_cache_and_renders_the_same() {
    let dir = temp_dir("reuse");
    let (path, first, log) = run_once(&dir);
    assert!(!log.contains("WARN"), "{log}");
    let saved = std::fs::read(&path).expect("the cache was saved on drop");
    assert!(saved.len() >= 32, "{} bytes", saved.len());
    let (again_path, second, log) = run_once(&dir);
    assert_eq!(again_path, path);
    assert!(!log.contains("WARN"), "{log}");
    assert!(
        log.contains("pipeline cache: "),
        "the file was read:\n{log}"
    );
    assert_eq!(
        first, second,
        "pipelines from the cache give the same output"
    );
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .filter(|n| n.to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_cache_files_are_ignored_with_a_warning_and_replaced() {
    let (name, header) = cache_header();
    let mut foreign_uuid = header.clone();
    foreign_uuid[20] ^= 0x5a;
    let mut foreign_device = header.clone();
    foreign_device[12] ^= 0x01;
    let mut bad_version = header.clone();
    bad_version[4] = 7;
    let random: Vec<u8> = (0u32..4096)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    let cases: [(&str, Option<Vec<u8>>, &str); 6] = [
        ("random", Some(random), "header"),
        (
            "truncated",
            Some(header[..20].to_vec()),
            "shorter than the header",
        ),
        ("uuid", Some(foreign_uuid), "another driver"),
        ("device", Some(foreign_device), "another device"),
        ("version", Some(bad_version), "version"),
        ("oversized", None, "larger than"),
    ];
    for (case, bytes, reason) in cases {
        let dir = temp_dir(case);
        let path = dir.join(&name);
        match &bytes {
            Some(b) => std::fs::write(&path, b).unwrap(),
            // A sparse file one byte over the cap: its size alone rules it out.
            None => std::fs::File::create(&path)
                .unwrap()
                .set_len(MAX_CACHE_BYTES + 1)
                .unwrap(),
        }
        let (used, _, log) = run_once(&dir);
        assert_eq!(used, path);
        let warning = log
            .lines()
            .find(|l| l.contains("WARN") && l.contains(&path.display().to_string()))
            .unwrap_or_else(|| panic!("{case}: no warning naming the file:\n{log}"));
        assert!(
            warning.contains(reason) && warning.contains("ignored"),
            "{case}: {warning}"
        );
        let replaced = std::fs::read(&path).unwrap();
        assert_eq!(
            replaced[4..32],
            header[4..32],
            "{case}: a valid cache replaced it"
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn an_unwritable_cache_folder_is_a_warning() {
    let dir = temp_dir("unwritable");
    // A regular file where a folder should be: nothing can be created below it, even as root.
    let blocker = dir.join("blocker");
    std::fs::write(&blocker, b"not a folder").unwrap();
    let (path, _, log) = run_once(&blocker.join("sumi"));
    assert!(!path.exists());
    assert!(
        log.lines()
            .any(|l| l.contains("WARN") && l.contains("not saved")),
        "{log}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn test_devices_persist_nothing_unless_asked() {
    let device = Device::new(&DeviceOptions::validated()).unwrap();
    assert_eq!(device.pipeline_cache_path(), None);
    render_demo(device);
}
