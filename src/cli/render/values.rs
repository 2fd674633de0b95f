//! The allowed values of `sumi render`'s own options, as clap value parsers: a bad value is
//! refused with one line naming the option, the value and the range.

/// `--exposure`: stops, -32..=32 (2^±32 covers any scene-linear range a half float holds).
pub const EXPOSURE: (f32, f32) = (-32.0, 32.0);

/// `--line-width`: outline width multiplier, 0..=16.
pub const LINE_WIDTH: (f32, f32) = (0.0, 16.0);

/// `--turntable`: frames in the turn, 1..=100000.
pub const TURNTABLE_FRAMES: std::ops::RangeInclusive<i64> = 1..=100_000;

/// `--supersample`: factor, 1..=8 (the supersampled size must fit the device: its largest
/// image side and its memory, checked by the renderer before the first frame).
pub const SUPERSAMPLE: std::ops::RangeInclusive<i64> = 1..=8;

/// Parses `--exposure`.
pub fn parse_exposure(text: &str) -> Result<f32, String> {
    super::super::parse_ranged(text, EXPOSURE.0, EXPOSURE.1)
}

/// Parses `--line-width`.
pub fn parse_line_width(text: &str) -> Result<f32, String> {
    super::super::parse_ranged(text, LINE_WIDTH.0, LINE_WIDTH.1)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exposure_and_line_width_are_finite_and_in_range() {
        assert_eq!(parse_exposure("-2.5"), Ok(-2.5));
        assert_eq!(parse_exposure("32"), Ok(32.0));
        for bad in ["nan", "inf", "-inf", "32.5", "-33", "two"] {
            assert!(parse_exposure(bad).is_err(), "{bad}");
        }
        assert_eq!(parse_line_width("0"), Ok(0.0));
        assert_eq!(parse_line_width("16"), Ok(16.0));
        for bad in ["nan", "inf", "-0.1", "16.01"] {
            assert!(parse_line_width(bad).is_err(), "{bad}");
        }
    }
}
