//! The committed `assets/demo.glb` is exactly what the generator writes.

use std::path::PathBuf;

fn committed_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/demo.glb")
}

#[test]
fn committed_glb_matches_the_generator() {
    let built = sumi_demo_character::build().expect("the generator runs");
    let path = committed_path();
    let committed =
        std::fs::read(&path).unwrap_or_else(|e| panic!("reading {}: {e}", path.display()));
    if built != committed {
        let first = built
            .iter()
            .zip(&committed)
            .position(|(a, b)| a != b)
            .unwrap_or(built.len().min(committed.len()));
        panic!(
            "{} differs from the generator's output ({} bytes committed, {} generated, first \
             difference at byte {first}).\nRegenerate it with:\n    cargo run -p \
             sumi-demo-character -- assets/demo.glb\nand commit the result.",
            path.display(),
            committed.len(),
            built.len()
        );
    }
}

#[test]
fn generator_is_deterministic() {
    let a = sumi_demo_character::build().unwrap();
    let b = sumi_demo_character::build().unwrap();
    assert!(a == b, "two runs of the generator differ");
}
