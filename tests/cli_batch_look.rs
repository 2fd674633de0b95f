//! `look = "auto"` in a batch job: every model gets the automatic toon look (baked on the
//! loader thread), the sidecar records it, and the frames differ from the authored look.

mod common;

use common::cli::{fresh_dir, sumi_with};
use std::path::Path;

fn job(dir: &Path, model: &Path, out: &str, look: &str) -> std::path::PathBuf {
    let text = format!(
        r#"version = 1
output = "{out}"
size = [48, 48]
{look}
[[models]]
path = "{}"

[[views]]
fixed = {{ yaw = 0.0, pitch = 0.0, distance = 0.0, fov = 30.0 }}
"#,
        model.display()
    );
    let path = dir.join(format!("{out}.toml"));
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn a_batch_with_the_automatic_look_records_it_and_renders_it() {
    let Some(assets) = common::gbuffer::shared_assets() else {
        return;
    };
    let dir = fresh_dir("batch_look");
    let cache = dir.join("cache");
    let model = std::fs::canonicalize(assets.join("vrm0/Godette_vrm_v4.vrm")).unwrap();
    let mut beauty = Vec::new();
    for (out, look, expect) in [
        ("auto", "look = \"auto\"", "auto"),
        ("authored", "", "authored"),
    ] {
        let path = job(&dir, &model, out, look);
        let run = sumi_with(
            &["batch", path.to_str().unwrap()],
            &[("SUMI_CACHE_DIR", &cache)],
        );
        let err = String::from_utf8_lossy(&run.stderr);
        assert!(run.status.success(), "{err}");
        assert!(!err.contains("VUID") && !err.contains("THREADING"), "{err}");
        let item = dir.join(out).join("m0000_Godette_vrm_v4/p00_rest");
        let sidecar: serde_json::Value =
            serde_json::from_slice(&std::fs::read(item.join("v0000.json")).unwrap()).unwrap();
        assert_eq!(sidecar["look"], expect);
        beauty.push(std::fs::read(item.join("v0000.exr")).unwrap());
    }
    assert_ne!(beauty[0], beauty[1], "the automatic look changes the frame");
    assert!(cache.join("auto-look").is_dir(), "the batch used the cache");
}
