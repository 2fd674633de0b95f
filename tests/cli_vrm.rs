//! `sumi render`, `sumi info` and `sumi inspect` on VRM and MToon files: a malformed avatar
//! is refused with one line naming the file and the field and leaves no output; `info`
//! prints the avatar's licence and MToon values; `inspect` decodes an MToon pixel.

#[path = "../crates/gbuffer/tests/vrm_support/mod.rs"]
mod vrm_support;

use serde_json::json;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use vrm_support::{mutate_glb, GODETTE, VRM1};

fn sumi(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sumi"))
        .env("SUMI_VALIDATION", "1")
        .env("SUMI_PIPELINE_CACHE", "0")
        .args(args)
        .output()
        .unwrap()
}

fn assets() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/assets");
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("skipping: {} not found", dir.display());
        None
    }
}

struct Scratch(PathBuf);

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

fn scratch(name: &str) -> Scratch {
    let dir = std::env::temp_dir().join(format!("sumi-cli-vrm-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    Scratch(dir)
}

#[test]
fn a_malformed_avatar_fails_in_one_line_naming_file_and_field() {
    let Some(assets) = assets() else { return };
    let s = scratch("bad");
    let cases = [
        (
            mutate_glb(&assets.join(VRM1), &s.0, "bad_bone.vrm", |j| {
                j["extensions"]["VRMC_vrm"]["humanoid"]["humanBones"]["leftHand"]["node"] =
                    json!(99999)
            }),
            "VRMC_vrm.humanoid.humanBones.leftHand.node",
        ),
        (
            mutate_glb(&assets.join(GODETTE), &s.0, "bad_group.vrm", |j| {
                j["extensions"]["VRM"]["blendShapeMaster"]["blendShapeGroups"][1]["binds"][0]
                    ["mesh"] = json!(7)
            }),
            "VRM.blendShapeMaster.blendShapeGroups[1].binds[0].mesh",
        ),
    ];
    for (model, field) in &cases {
        let out_file = s.0.join("out.exr");
        let model_str = model.to_string_lossy();
        let out = sumi(&["render", &model_str, "-o", &out_file.to_string_lossy()]);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{model_str}: {stderr}");
        assert_eq!(stderr.trim().lines().count(), 1, "one line: {stderr}");
        let name = model.file_name().unwrap().to_string_lossy();
        assert!(stderr.contains(name.as_ref()), "names the file: {stderr}");
        assert!(stderr.contains(field), "names {field}: {stderr}");
        assert!(!out_file.exists(), "no output left behind");
    }
}

#[test]
fn info_prints_the_avatar_and_its_licence() {
    let Some(assets) = assets() else { return };
    let model = assets.join(GODETTE);
    let out = sumi(&["info", &model.to_string_lossy()]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for needle in [
        "vrm        0.x",
        "licenseName CC_BY",
        "allowedUserName Everyone",
        "humanoid 45 bones",
        "expressions 17",
        "lookAt expression",
    ] {
        assert!(stdout.contains(needle), "{needle:?} in:\n{stdout}");
    }
}

#[test]
fn info_and_inspect_show_mtoon_materials_and_pixels() {
    let Some(assets) = assets() else { return };
    let model = assets.join("mtoon-cube/cube.gltf");
    let model = model.to_string_lossy();
    let info = sumi(&["info", &model]);
    let stdout = String::from_utf8_lossy(&info.stdout);
    assert!(
        info.status.success(),
        "{}",
        String::from_utf8_lossy(&info.stderr)
    );
    assert!(stdout.contains("MToon"), "shading model in:\n{stdout}");
    assert!(stdout.contains("toony 0.5"), "MToon values in:\n{stdout}");
    let out = sumi(&[
        "inspect", &model, "--pixel", "80,45", "--size", "160x90", "--fov", "30", "--fit", "box",
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for needle in [
        "MToon",
        "mtoon shade",
        "mtoon shift",
        "mtoon rim",
        "lit value",
    ] {
        assert!(stdout.contains(needle), "{needle:?} in:\n{stdout}");
    }
}
