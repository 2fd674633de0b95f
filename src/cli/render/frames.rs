//! Frame ranges (`A..B`) and output patterns with `#` frame padding.

use anyhow::{bail, Result};
use std::path::{Path, PathBuf};

/// An inclusive frame range.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FrameRange {
    /// First frame.
    pub first: u32,
    /// Last frame (inclusive).
    pub last: u32,
}

/// The largest frame number (frame times stay distinct in f32 seconds).
pub const MAX_FRAME: u32 = 999_999;

/// The most frames one render writes.
pub const MAX_FRAMES: u32 = 100_000;

/// Parses `A..B` (inclusive) or a single frame number: frame numbers `0..=MAX_FRAME`, at
/// most `MAX_FRAMES` frames.
pub fn parse_range(text: &str) -> Result<FrameRange, String> {
    let bad = || format!("{text:?} is not a frame range like 1..24");
    let (a, b) = match text.split_once("..") {
        Some((a, b)) => (a, b.trim_start_matches('=')),
        None => (text, text),
    };
    let first: u32 = a.trim().parse().map_err(|_| bad())?;
    let last: u32 = b.trim().parse().map_err(|_| bad())?;
    if last > MAX_FRAME {
        return Err(format!(
            "{text:?}: frame numbers must be in 0..={MAX_FRAME}"
        ));
    }
    if last < first {
        return Err(format!("{text:?}: the last frame comes before the first"));
    }
    if last - first >= MAX_FRAMES {
        return Err(format!("{text:?}: more than {MAX_FRAMES} frames"));
    }
    Ok(FrameRange { first, last })
}

/// The output path of frame `frame`: the run of `#` in the file name replaced by the
/// zero-padded frame number. Fails when several frames are written and there is no `#`.
pub fn frame_path(pattern: &Path, frame: u32, frames: usize) -> Result<PathBuf> {
    let name = pattern
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or_default();
    let Some(start) = name.find('#') else {
        if frames > 1 {
            bail!(
                "{}: {frames} frames need a frame-number pattern in the file name, e.g. frame_####.exr",
                pattern.display()
            );
        }
        return Ok(pattern.to_path_buf());
    };
    let width = name[start..].chars().take_while(|&c| c == '#').count();
    if name[start + width..].contains('#') {
        bail!(
            "{}: use one run of # for the frame number",
            pattern.display()
        );
    }
    let number = format!("{frame:0width$}");
    let file = format!("{}{number}{}", &name[..start], &name[start + width..]);
    Ok(pattern.with_file_name(file))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_and_patterns() {
        assert_eq!(parse_range("1..3"), Ok(FrameRange { first: 1, last: 3 }));
        assert_eq!(parse_range("7"), Ok(FrameRange { first: 7, last: 7 }));
        assert!(parse_range("3..1").is_err());
        assert!(parse_range("a..b").is_err());
        assert!(parse_range("-1..2").is_err());
        assert!(parse_range("0..1000000").is_err());
        assert!(parse_range("0..100000").is_err());
        assert!(parse_range("0..99999").is_ok());
        let p = frame_path(Path::new("out/f_####.exr"), 12, 3).unwrap();
        assert_eq!(p, Path::new("out/f_0012.exr"));
        assert!(frame_path(Path::new("out/f.exr"), 1, 3).is_err());
        assert_eq!(
            frame_path(Path::new("f.exr"), 1, 1).unwrap(),
            Path::new("f.exr")
        );
        assert!(frame_path(Path::new("f#_#.exr"), 1, 2).is_err());
    }
}
