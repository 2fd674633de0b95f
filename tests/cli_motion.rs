//! `sumi render` with motion, end to end on the shared models and with validation on:
//! `--animation` / `--time`, `--pose`, `--expression`, `--clip`, `--look-at` each change the
//! picture; bad values are one-line errors naming what was wrong and leave no output; and
//! spring-bone frames rendered alone equal the same frames of a longer run, bit for bit.

mod common;

use common::cli::sumi;
use std::path::{Path, PathBuf};
use std::process::Output;

fn assets() -> Option<PathBuf> {
    common::gbuffer::shared_assets()
}

struct Scratch(PathBuf);

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn scratch(name: &str) -> Scratch {
    let dir = std::env::temp_dir().join(format!("sumi-cli-motion-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch folder");
    Scratch(dir)
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Renders `model` with `extra` options to `out` (small PNG) and returns the file's bytes.
fn render(model: &Path, out: &Path, extra: &[&str]) -> Vec<u8> {
    let mut args = vec![
        "render",
        model.to_str().expect("utf-8 path"),
        "--size",
        "96x128",
        "--fov",
        "30",
        "--fit",
        "box",
        "-o",
        out.to_str().expect("utf-8 path"),
    ];
    args.extend_from_slice(extra);
    let result = sumi(&args);
    let log = stderr(&result);
    assert!(result.status.success(), "sumi {args:?} failed: {log}");
    assert!(
        !log.contains("VUID") && !log.contains("SYNC-HAZARD"),
        "validation messages: {log}"
    );
    std::fs::read(out).expect("the output exists")
}

#[test]
fn every_motion_option_changes_the_picture() {
    let Some(assets) = assets() else { return };
    let s = scratch("options");
    let godette = assets.join("vrm0/Godette_vrm_v4.vrm");
    let vrma = assets.join("three-vrm/test.vrma");
    let vrma = vrma.to_str().expect("utf-8 path");
    let rest = render(&godette, &s.0.join("rest.png"), &[]);
    let cases: [(&str, Vec<&str>); 4] = [
        ("apose", vec!["--pose", "apose"]),
        ("mouth", vec!["--expression", "aa=1,blink=1"]),
        ("clip", vec!["--clip", vrma, "--time", "0.5"]),
        ("look", vec!["--look-at", "0,1.2,-0.4"]),
    ];
    for (name, extra) in &cases {
        let image = render(&godette, &s.0.join(format!("{name}.png")), extra);
        assert_ne!(image, rest, "{name}: {extra:?} renders the rest pose");
    }
    // Godette's rest pose is a T-pose: without springs `--pose tpose` changes nothing.
    let still = render(&godette, &s.0.join("still.png"), &["--no-springs"]);
    let tpose = render(
        &godette,
        &s.0.join("tpose.png"),
        &["--pose", "tpose", "--no-springs"],
    );
    assert_eq!(
        tpose, still,
        "--pose tpose moves Godette away from her rest pose"
    );
    // The eyes follow a camera to the side (Godette's lookAt is expression-type).
    let side = render(
        &godette,
        &s.0.join("side.png"),
        &["--yaw", "40", "--no-springs"],
    );
    let looking = render(
        &godette,
        &s.0.join("side_look.png"),
        &["--yaw", "40", "--no-springs", "--look-at", "camera"],
    );
    assert_ne!(looking, side, "--look-at camera does not turn the eyes");
    let fox = assets.join("gltf/Fox.glb");
    let still = render(&fox, &s.0.join("fox.png"), &[]);
    let a = render(
        &fox,
        &s.0.join("fox_a.png"),
        &["--animation", "Run", "--time", "0.3"],
    );
    let b = render(
        &fox,
        &s.0.join("fox_b.png"),
        &["--animation", "2", "--time", "0.6"],
    );
    assert_ne!(a, still, "the Run clip moves the fox");
    assert_ne!(a, b, "clip time moves the fox");
}

#[test]
fn bad_motion_values_are_one_line_errors() {
    let Some(assets) = assets() else { return };
    let s = scratch("bad");
    let godette = assets.join("vrm0/Godette_vrm_v4.vrm");
    let fox = assets.join("gltf/Fox.glb");
    let bad_bone = s.0.join("bad_bone.toml");
    std::fs::write(
        &bad_bone,
        "[bones]\nleftElbowPad = { euler = [0, 0, 10] }\n",
    )
    .expect("write");
    let broken = s.0.join("broken.json");
    std::fs::write(&broken, "{\"bones\": {\"hips\": {\"rotation\": [0, 0, 0]}").expect("write");
    let cases: [(&Path, Vec<&str>, &str); 7] = [
        (&fox, vec!["--animation", "Dance"], "Dance"),
        (&fox, vec!["--animation", "7"], "Survey"),
        (&godette, vec!["--expression", "sneeze=1"], "sneeze"),
        (
            &godette,
            vec!["--pose", bad_bone.to_str().expect("utf-8")],
            "leftElbowPad",
        ),
        (
            &godette,
            vec!["--pose", broken.to_str().expect("utf-8")],
            "broken.json",
        ),
        (&fox, vec!["--pose", "apose"], "not a VRM avatar"),
        (&godette, vec!["--clip", "missing.vrma"], "missing.vrma"),
    ];
    for (model, extra, needle) in &cases {
        let out = s.0.join("out.png");
        let mut args = vec![
            "render",
            model.to_str().expect("utf-8"),
            "--size",
            "32x32",
            "-o",
            out.to_str().expect("utf-8"),
        ];
        args.extend_from_slice(extra);
        let result = sumi(&args);
        let log = stderr(&result);
        assert!(!result.status.success(), "{extra:?} was accepted");
        let lines: Vec<&str> = log.lines().filter(|l| !l.contains(" WARN ")).collect();
        assert_eq!(lines.len(), 1, "{extra:?}: not one line: {log}");
        assert!(
            lines[0].contains(needle),
            "{extra:?}: {log} does not name {needle}"
        );
        assert!(!out.exists(), "{extra:?} left an output file");
    }
    for (option, value) in [
        ("--expression", "happy=2"),
        ("--time", "100000"),
        ("--look-at", "1,2"),
    ] {
        let out = s.0.join("out.png");
        let result = sumi(&[
            "render",
            godette.to_str().expect("utf-8"),
            option,
            value,
            "-o",
            out.to_str().expect("utf-8"),
        ]);
        let log = stderr(&result);
        assert!(!result.status.success(), "{option} {value} was accepted");
        assert!(
            log.contains(option) && log.contains(value),
            "{option} {value}: {log}"
        );
    }
}

/// Renders frames `range` of Godette playing the VRMA clip (spring bones on unless
/// `springs` is false) as EXR into `dir`; returns each frame's bytes by number.
fn spring_frames(assets: &Path, dir: &Path, range: &str, springs: bool) -> Vec<(u32, Vec<u8>)> {
    let godette = assets.join("vrm0/Godette_vrm_v4.vrm");
    let vrma = assets.join("three-vrm/test.vrma");
    let pattern = dir.join("f_###.exr");
    let mut args = vec![
        "render",
        godette.to_str().expect("utf-8"),
        "--clip",
        vrma.to_str().expect("utf-8"),
        "--frames",
        range,
        "--size",
        "48x64",
        "--yaw",
        "30",
        "-o",
        pattern.to_str().expect("utf-8"),
    ];
    if !springs {
        args.push("--no-springs");
    }
    let result = sumi(&args);
    assert!(result.status.success(), "{range}: {}", stderr(&result));
    let (first, last) = range.split_once("..").expect("a range");
    let (first, last): (u32, u32) = (first.parse().expect("n"), last.parse().expect("n"));
    (first..=last)
        .map(|f| {
            (
                f,
                std::fs::read(dir.join(format!("f_{f:03}.exr"))).expect("frame"),
            )
        })
        .collect()
}

#[test]
fn spring_frames_rendered_alone_equal_the_same_frames_of_a_long_run() {
    let Some(assets) = assets() else { return };
    let (long, alone, again, still) = (
        scratch("long"),
        scratch("alone"),
        scratch("again"),
        scratch("still"),
    );
    let full = spring_frames(&assets, &long.0, "0..99", true);
    let chunk = spring_frames(&assets, &alone.0, "40..49", true);
    let repeat = spring_frames(&assets, &again.0, "40..49", true);
    let rigid = spring_frames(&assets, &still.0, "40..49", false);
    for ((f, bytes), (_, repeated)) in chunk.iter().zip(&repeat) {
        let in_full = &full[*f as usize].1;
        assert!(
            bytes == in_full,
            "frame {f} alone differs from frame {f} of 0..99"
        );
        assert!(bytes == repeated, "frame {f} differs between two runs");
    }
    // The springs matter in these frames: without them the pictures differ.
    assert!(
        chunk.iter().zip(&rigid).any(|((_, a), (_, b))| a != b),
        "the spring bones do not move anything in frames 40..49"
    );
}
