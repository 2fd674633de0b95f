//! Faults `sumi render` must survive, end to end on lavapipe with validation: bad option
//! values, a disk that fills up mid-sequence (a small tmpfs), two processes writing the same
//! file, an unwritable output folder (a read-only tmpfs) and Ctrl-C during a sequence.
//! Tests that need `mount` (root) print why and pass when it is not permitted.

mod common;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

const QUADS: [(&str, [f32; 3], f32, f32); 2] = [
    ("Face", [0.0, 0.0, 0.0], 1.0, 1.0),
    ("Prop", [1.6, -0.8, 0.0], 0.3, 0.3),
];

fn sumi() -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_sumi"));
    cmd.env("SUMI_VALIDATION", "1");
    cmd.env("SUMI_PIPELINE_CACHE", "0");
    cmd
}

fn run(args: &[&str]) -> Output {
    sumi().args(args).output().unwrap()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// A scratch folder holding the test model, removed on drop.
struct Scratch(PathBuf);

impl Scratch {
    fn new(name: &str) -> Scratch {
        let dir = std::env::temp_dir().join(format!("sumi-faults-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("quads.glb"), common::glb::quads_glb(&QUADS)).unwrap();
        Scratch(dir)
    }
    fn path(&self, name: &str) -> String {
        self.0.join(name).to_string_lossy().into_owned()
    }
    fn model(&self) -> String {
        self.path("quads.glb")
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// A tmpfs mounted on a folder for the test, unmounted on drop.
struct Tmpfs(PathBuf);

impl Tmpfs {
    /// Mounts a tmpfs with `options` on `dir` (created), or says why not and gives `None`.
    fn mount(dir: &Path, options: &str) -> Option<Tmpfs> {
        std::fs::create_dir_all(dir).unwrap();
        let out = Command::new("mount")
            .args(["-t", "tmpfs", "-o", options, "sumi-test"])
            .arg(dir)
            .output();
        match out {
            Ok(out) if out.status.success() => Some(Tmpfs(dir.to_path_buf())),
            Ok(out) => {
                eprintln!(
                    "skipped: cannot mount a tmpfs (root needed): {}",
                    stderr(&out).trim()
                );
                None
            }
            Err(e) => {
                eprintln!("skipped: cannot run mount: {e}");
                None
            }
        }
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let unmounted = Command::new("umount")
            .arg(&self.0)
            .status()
            .is_ok_and(|s| s.success());
        if !unmounted {
            let _ = Command::new("umount").arg("-l").arg(&self.0).status();
        }
    }
}

/// Every entry of `dir`, hidden ones included, sorted, without the model.
fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n != "quads.glb")
        .collect();
    names.sort();
    names
}

/// Asserts `path` is a complete EXR of a `width` x `height` frame (its display window; the
/// data window may be cropped to the covered pixels) with RGBA.
fn assert_valid_exr(path: &Path, width: usize, height: usize) {
    let image = exr::prelude::read_all_flat_layers_from_file(path)
        .unwrap_or_else(|e| panic!("{} is not a valid EXR: {e}", path.display()));
    let frame = image.attributes.display_window;
    assert_eq!(frame.size, exr::prelude::Vec2(width, height), "{path:?}");
    let layer = &image.layer_data[0];
    assert!(
        frame.contains(exr::prelude::IntegerBounds::new(
            layer.attributes.layer_position,
            layer.size
        )),
        "{path:?}: the data window lies in the frame"
    );
    let names: Vec<String> = layer
        .channel_data
        .list
        .iter()
        .map(|c| c.name.to_string())
        .collect();
    assert!(names.iter().any(|n| n == "A"), "{path:?}: {names:?}");
}

/// The frames `f_000.exr ..` in `dir`: asserts they are contiguous from 0 and nothing else
/// (no temporary file) is there; returns their count.
fn contiguous_frames(dir: &Path, size: usize) -> usize {
    let names = entries(dir);
    for (i, name) in names.iter().enumerate() {
        assert_eq!(
            name,
            &format!("f_{i:03}.exr"),
            "only whole frames: {names:?}"
        );
        assert_valid_exr(&dir.join(name), size, size);
    }
    names.len()
}

#[test]
fn out_of_range_option_values_are_refused_with_one_line_naming_option_value_and_range() {
    let s = Scratch::new("values");
    let (model, out) = (s.model(), s.path("x.exr"));
    let cases: [(&[&str], &str, &str); 14] = [
        (&["--turntable", "0"], "--turntable", "1..=100000"),
        (&["--exposure", "nan"], "--exposure", "-32..=32"),
        (&["--exposure", "inf"], "--exposure", "-32..=32"),
        (&["--exposure", "-40"], "--exposure", "-32..=32"),
        (&["--exposure", "33"], "--exposure", "-32..=32"),
        (&["--supersample", "0"], "--supersample", "1..=8"),
        (&["--supersample", "9"], "--supersample", "1..=8"),
        (&["--line-width", "-1"], "--line-width", "0..=16"),
        (&["--line-width", "NaN"], "--line-width", "0..=16"),
        (&["--line-width", "17"], "--line-width", "0..=16"),
        (&["--frames", "0..1000000"], "--frames", "0..=999999"),
        (&["--frames", "0..100000"], "--frames", "100000"),
        (&["--size", "0x64"], "--size", "1..=16384"),
        (&["--size", "16385x2"], "--size", "1..=16384"),
    ];
    for (extra, option, range) in cases {
        let mut args = vec!["render", model.as_str(), "-o", out.as_str()];
        args.extend_from_slice(extra);
        let result = run(&args);
        let text = stderr(&result);
        assert_eq!(result.status.code(), Some(2), "{extra:?}: {text}");
        let first = text.lines().next().unwrap_or_default();
        for needle in [option, extra[1], range] {
            assert!(
                first.contains(needle),
                "{extra:?}: {first:?} names {needle:?}"
            );
        }
    }
    let help = run(&["render", "--help"]);
    let text = String::from_utf8_lossy(&help.stdout);
    for range in [
        "-32..=32",
        "0..=16",
        "1..=100000",
        "1..=8",
        "1..=16384",
        "0..=999999",
    ] {
        assert!(text.contains(range), "--help documents {range}:\n{text}");
    }
    assert_eq!(entries(&s.0), Vec::<String>::new(), "nothing written");
}

#[test]
fn a_full_disk_mid_sequence_fails_naming_the_file_and_keeps_every_earlier_frame() {
    let s = Scratch::new("full");
    let disk = s.0.join("disk");
    // A 64x64 uncompressed whole-frame half RGBA frame is 32 KiB plus its header (9
    // pages): 160 KiB holds four frames and runs out in the fifth.
    let Some(_mount) = Tmpfs::mount(&disk, "size=160k") else {
        return;
    };
    let pattern = disk.join("f_###.exr").to_string_lossy().into_owned();
    let out = run(&[
        "render",
        &s.model(),
        "-o",
        &pattern,
        "--size",
        "64x64",
        "--compression",
        "none",
        "--data-window",
        "full",
        "--frames",
        "0..39",
    ]);
    let text = stderr(&out);
    assert_eq!(out.status.code(), Some(1), "{text}");
    assert_eq!(text.trim().lines().count(), 1, "one line: {text}");
    assert_eq!(
        text.to_lowercase().matches("no space left").count(),
        1,
        "says why, once: {text}"
    );
    let written = contiguous_frames(&disk, 64);
    assert!(
        (1..40).contains(&written),
        "the disk fills mid-sequence: {written} frames"
    );
    let failed = disk.join(format!("f_{written:03}.exr"));
    assert!(
        text.contains(&*failed.to_string_lossy()),
        "names the file that did not fit ({}): {text}",
        failed.display()
    );
}

#[test]
fn two_processes_writing_the_same_file_leave_one_complete_image() {
    let s = Scratch::new("race");
    let render = |yaw: &str, out: &str| {
        sumi()
            .args(["render", &s.model(), "-o", out, "--size", "128x128"])
            .args(["--compression", "none", "--yaw", yaw])
            .output()
            .unwrap()
    };
    let (ref_a, ref_b) = (s.path("ref_a.exr"), s.path("ref_b.exr"));
    for (yaw, out) in [("0", &ref_a), ("40", &ref_b)] {
        let result = render(yaw, out);
        assert!(result.status.success(), "{}", stderr(&result));
    }
    let a = std::fs::read(&ref_a).unwrap();
    let b = std::fs::read(&ref_b).unwrap();
    assert_ne!(a, b, "the two views differ");
    let shared = s.path("shared.exr");
    let done = std::sync::atomic::AtomicBool::new(false);
    std::thread::scope(|scope| {
        let writers: Vec<_> = ["0", "40"]
            .into_iter()
            .map(|yaw| {
                let (render, shared) = (&render, &shared);
                scope.spawn(move || {
                    for _ in 0..3 {
                        let result = render(yaw, shared);
                        assert!(result.status.success(), "{}", stderr(&result));
                    }
                })
            })
            .collect();
        let reader = scope.spawn(|| {
            let mut seen = 0;
            while !done.load(std::sync::atomic::Ordering::SeqCst) {
                if let Ok(bytes) = std::fs::read(&shared) {
                    assert!(
                        bytes == a || bytes == b,
                        "a torn file of {} bytes",
                        bytes.len()
                    );
                    seen += 1;
                }
                std::thread::sleep(Duration::from_millis(2));
            }
            seen
        });
        for writer in writers {
            writer.join().unwrap();
        }
        done.store(true, std::sync::atomic::Ordering::SeqCst);
        assert!(reader.join().unwrap() > 0, "the reader saw the file");
    });
    let last = std::fs::read(&shared).unwrap();
    assert!(last == a || last == b, "one of the two renders");
    assert_valid_exr(Path::new(&shared), 128, 128);
    assert_eq!(
        entries(&s.0),
        ["ref_a.exr", "ref_b.exr", "shared.exr"],
        "no temporary file left"
    );
}

#[test]
fn an_unwritable_output_folder_is_refused_before_rendering() {
    let s = Scratch::new("readonly");
    let refused = |output: &str, model: &str, folder: &str| {
        let out = run(&["render", model, "-o", output, "--frames", "0..2"]);
        let text = stderr(&out);
        assert_eq!(out.status.code(), Some(1), "{output}: {text}");
        assert_eq!(text.trim().lines().count(), 1, "one line: {text}");
        assert!(text.contains(folder), "names {folder}: {text}");
        text
    };
    let missing = s.path("missing");
    let text = refused(&format!("{missing}/f_#.exr"), &s.model(), &missing);
    assert!(text.contains("does not exist"), "{text}");
    let plain = s.path("plain.txt");
    std::fs::write(&plain, "x").unwrap();
    let text = refused(&format!("{plain}/f_#.exr"), &s.model(), &plain);
    assert!(text.contains("not a folder"), "{text}");
    std::fs::remove_file(&plain).unwrap();

    let ro = s.0.join("ro");
    let Some(_mount) = Tmpfs::mount(&ro, "ro,size=64k") else {
        return;
    };
    let folder = ro.to_string_lossy().into_owned();
    let pattern = format!("{folder}/f_#.exr");
    let text = refused(&pattern, &s.model(), &folder);
    assert!(text.contains("not writable"), "{text}");
    // The folder is checked before the model is even loaded, so before any rendering.
    let text = refused(&pattern, &s.path("absent.glb"), &folder);
    assert!(!text.contains("absent.glb"), "{text}");
    assert!(
        entries(&ro).is_empty(),
        "nothing written: {:?}",
        entries(&ro)
    );
}

#[test]
fn ctrl_c_stops_a_sequence_after_a_whole_frame_and_lists_what_was_written() {
    let s = Scratch::new("sigint");
    let frames = s.0.join("frames");
    std::fs::create_dir_all(&frames).unwrap();
    let pattern = frames.join("f_###.exr").to_string_lossy().into_owned();
    let mut child = sumi()
        .args(["render", &s.model(), "-o", &pattern, "--size", "32x32"])
        .args(["--frames", "0..200"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    while !frames.join("f_000.exr").exists() {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "the first frame appears"
        );
        assert!(child.try_wait().unwrap().is_none(), "sumi still runs");
        std::thread::sleep(Duration::from_millis(5));
    }
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let status = child.wait().unwrap();
    let mut text = String::new();
    child
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut text)
        .unwrap();
    assert_eq!(status.code(), Some(130), "{text}");
    assert!(!text.contains("Validation"), "validation messages: {text}");
    let written = contiguous_frames(&frames, 32);
    assert!(written < 201, "stopped early: {written} frames");
    let line = text.trim().lines().last().unwrap_or_default();
    assert!(line.contains("interrupted"), "{text}");
    assert!(
        line.contains(&format!("wrote {written} of 201 frames")),
        "lists the {written} frames written: {text}"
    );
    let last = frames.join(format!("f_{:03}.exr", written - 1));
    assert!(line.contains(&*last.to_string_lossy()), "{text}");
}
