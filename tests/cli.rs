//! End-to-end tests of the `sumi` binary: files written, read back, errors reported.

use std::path::{Path, PathBuf};
use std::process::Command;
use sumi_core::demo::DemoGraph;

fn sumi() -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_sumi"));
    cmd.env("SUMI_VALIDATION", "1");
    cmd.env("SUMI_PIPELINE_CACHE", "0");
    cmd
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sumi-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn entries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect()
}

#[test]
fn demo_writes_an_exr_that_the_exr_crate_and_exrheader_read() {
    let dir = scratch("exr");
    let path = dir.join("demo.exr");
    let out = sumi()
        .args(["demo", "--size", "64x48", "-o"])
        .arg(&path)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert_eq!(
        stderr.lines().count(),
        1,
        "only the summary line, no validation message: {stderr}"
    );
    assert_eq!(entries(&dir), ["demo.exr"], "no temporary file left behind");

    let image = exr::prelude::read_first_rgba_layer_from_file(
        &path,
        |size, _| vec![[0f32; 4]; size.width() * size.height()],
        |px: &mut Vec<[f32; 4]>, pos, (r, g, b, a): (f32, f32, f32, f32)| {
            px[pos.y() * 64 + pos.x()] = [r, g, b, a]
        },
    )
    .unwrap();
    assert_eq!(image.layer_data.size.width(), 64);
    assert_eq!(
        image
            .layer_data
            .attributes
            .layer_name
            .as_ref()
            .map(|t| t.to_string()),
        Some("beauty".into())
    );
    let pixels = &image.layer_data.channel_data.pixels;
    // The EXR holds the compute result; the PNG path holds the swizzled 8-bit output.
    let expected = DemoGraph::expected(64, 48);
    for (i, px) in pixels.iter().enumerate() {
        let want = expected[i];
        let swizzled =
            [px[2], px[0], px[1], 1.0 - px[3]].map(|v| (v.clamp(0.0, 1.0) * 255.0).round() as i32);
        for c in 0..4 {
            assert!(
                (swizzled[c] - i32::from(want[c])).abs() <= 1,
                "pixel {i}: {swizzled:?} vs {want:?}"
            );
        }
    }

    let header = Command::new("exrheader")
        .arg(&path)
        .output()
        .expect("exrheader (openexr) is installed");
    assert!(header.status.success());
    let text = String::from_utf8_lossy(&header.stdout);
    assert!(
        text.contains("(0 0) - (63 47)") && text.contains("16-bit floating-point"),
        "{text}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn demo_writes_a_png() {
    let dir = scratch("png");
    let path = dir.join("demo.png");
    let out = sumi()
        .args(["demo", "--size", "32x32", "-o"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let png = image::open(&path).unwrap().to_rgba8();
    let expected = DemoGraph::expected(32, 32);
    for (got, want) in png.pixels().zip(&expected) {
        for c in 0..4 {
            assert!((i32::from(got[c]) - i32::from(want[c])).abs() <= 1);
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_arguments_exit_with_code_2_and_one_line() {
    let out = sumi().args(["demo", "--size", "banana"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("banana"), "{stderr}");
    let out = sumi().args(["no-such-command"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn unwritable_output_is_an_error_and_leaves_nothing() {
    let dir = scratch("unwritable");
    let missing = dir.join("no-such-folder").join("demo.exr");
    let out = sumi()
        .args(["demo", "--size", "16x16", "-o"])
        .arg(&missing)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("demo.exr") && stderr.lines().count() == 1,
        "{stderr}"
    );
    assert!(
        entries(&dir).is_empty(),
        "nothing left behind: {:?}",
        entries(&dir)
    );
    let out = sumi()
        .args(["demo", "--size", "16x16", "-o"])
        .arg(dir.join("demo.tiff"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains(".exr or .png"));
    let _ = std::fs::remove_dir_all(&dir);
}
