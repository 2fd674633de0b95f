//! Golden images: a render compared with a committed PNG under `tests/golden/`, by RMSE over
//! the display-encoded RGBA channels (0..1) and the share of pixels off by more than 8/255.
//! `SUMI_BLESS=1 cargo test --test golden_demo` rewrites the goldens and prints what changed.
#![allow(dead_code)]

use std::path::PathBuf;

/// Bounds a render must stay within.
#[derive(Debug, Clone, Copy)]
pub struct GoldenBound {
    /// Largest RMSE over all channels (0..1 units).
    pub rmse: f64,
    /// Largest fraction of pixels with a channel off by more than 8/255.
    pub outliers: f64,
}

/// The default bound: the same driver renders bit-identically, so this only absorbs small
/// rasterisation differences between Mesa builds.
pub const DEFAULT_BOUND: GoldenBound = GoldenBound {
    rmse: 0.01,
    outliers: 0.01,
};

fn golden_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(format!("{name}.png"))
}

/// RMSE and outlier fraction between two RGBA8 images of the same size.
pub fn compare(a: &[u8], b: &[u8]) -> (f64, f64) {
    let mut sum = 0.0;
    let mut outliers = 0usize;
    for (pa, pb) in a.chunks_exact(4).zip(b.chunks_exact(4)) {
        let mut off = false;
        for c in 0..4 {
            let d = (f64::from(pa[c]) - f64::from(pb[c])) / 255.0;
            sum += d * d;
            off |= d.abs() > 8.0 / 255.0;
        }
        outliers += usize::from(off);
    }
    let pixels = (a.len() / 4).max(1);
    (
        (sum / (pixels * 4) as f64).sqrt(),
        outliers as f64 / pixels as f64,
    )
}

/// Checks `rgba8` (`width` x `height`) against golden `name`, or rewrites it when
/// `SUMI_BLESS=1`.
pub fn check(name: &str, width: u32, height: u32, rgba8: &[u8], bound: GoldenBound) {
    let path = golden_path(name);
    let bless = std::env::var("SUMI_BLESS").is_ok_and(|v| v == "1");
    let old = image::open(&path).ok().map(|i| i.to_rgba8());
    if bless {
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).unwrap();
        }
        let change = match &old {
            Some(o) if o.dimensions() == (width, height) => {
                let (rmse, outliers) = compare(o.as_raw(), rgba8);
                format!("RMSE {rmse:.5}, {:.3} % pixels off", outliers * 100.0)
            }
            Some(o) => format!("size {:?} -> {width}x{height}", o.dimensions()),
            None => "new".into(),
        };
        image::save_buffer(&path, rgba8, width, height, image::ExtendedColorType::Rgba8).unwrap();
        eprintln!("blessed {name}: {change}");
        return;
    }
    let Some(old) = old else {
        panic!(
            "no golden {} (run `SUMI_BLESS=1 cargo test --test golden_demo` to create it)",
            path.display()
        );
    };
    assert_eq!(old.dimensions(), (width, height), "{name}: golden size");
    let (rmse, outliers) = compare(old.as_raw(), rgba8);
    if rmse > bound.rmse || outliers > bound.outliers {
        let failed = std::env::temp_dir().join(format!("{name}.actual.png"));
        let _ = image::save_buffer(
            &failed,
            rgba8,
            width,
            height,
            image::ExtendedColorType::Rgba8,
        );
        panic!(
            "{name}: RMSE {rmse:.5} (bound {}), {:.3} % pixels off (bound {:.3} %); the render is in {}",
            bound.rmse,
            outliers * 100.0,
            bound.outliers * 100.0,
            failed.display()
        );
    }
}
