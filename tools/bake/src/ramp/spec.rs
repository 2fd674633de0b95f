//! The ramp TOML format: parsing and validation.

use std::collections::HashSet;
use std::path::Path;

use serde::Deserialize;

use super::color::Srgb;
use crate::BakeError;

/// The largest atlas width, and the largest atlas height (`row_height * rows`), accepted.
pub const MAX_WIDTH: u32 = 16384;

/// The largest row height accepted.
pub const MAX_ROW_HEIGHT: u32 = 256;

/// A ramp atlas description, as read from TOML:
///
/// ```toml
/// width = 256        # texels per row, optional (default 256)
/// row_height = 4     # texels per row band, optional (default 4)
///
/// [[rows]]
/// name = "skin"
/// feather = 0.02     # optional, default 0 (hard steps)
/// stops = [ { pos = 0.0, color = "#c48a8a" }, { pos = 0.5, color = "#ffe5d8" } ]
/// ```
///
/// Unknown keys are errors. See [`evaluate`](super::evaluate) for what the stops mean.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RampSpec {
    /// Texels per row (the ramp's 0..1 domain); default 256.
    #[serde(default = "default_width")]
    pub width: u32,
    /// Height in texels of each row's band in the atlas; default 4.
    #[serde(default = "default_row_height")]
    pub row_height: u32,
    /// The rows, top to bottom in the atlas.
    pub rows: Vec<RampRow>,
    /// Where the spec came from, used in error messages: the path for
    /// [`from_file`](Self::from_file), `"<inline>"` otherwise. Not read from TOML.
    #[serde(skip, default = "inline_source")]
    pub source: String,
}

/// One ramp: a named list of colour stops.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RampRow {
    /// The row's name, unique in the spec; look files find the row index by it.
    pub name: String,
    /// The default feather of the row's stops, in the ramp's 0..1 domain; 0 for hard steps.
    #[serde(default)]
    pub feather: f32,
    /// The stops, in strictly increasing `pos` order.
    pub stops: Vec<RampStop>,
}

/// A colour stop: from `pos` onwards the colour is `color`.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RampStop {
    /// Where the stop is, in `0..=1`.
    pub pos: f32,
    /// The colour from `pos` onwards.
    pub color: Srgb,
    /// The width of the transition into this stop's colour, overriding the row's `feather`.
    #[serde(default)]
    pub feather: Option<f32>,
}

impl RampStop {
    /// The feather that applies to this stop in `row`.
    pub fn feather_in(&self, row: &RampRow) -> f32 {
        self.feather.unwrap_or(row.feather)
    }
}

fn default_width() -> u32 {
    256
}

fn default_row_height() -> u32 {
    4
}

fn inline_source() -> String {
    "<inline>".to_owned()
}

impl Default for RampSpec {
    /// Width 256, row height 4, no rows (add some before baking).
    fn default() -> Self {
        Self {
            width: default_width(),
            row_height: default_row_height(),
            rows: Vec::new(),
            source: inline_source(),
        }
    }
}

impl RampSpec {
    /// Parses and validates a spec from TOML text; errors name the source `"<inline>"`.
    pub fn from_toml_str(text: &str) -> Result<Self, BakeError> {
        Self::from_toml_str_named(text, "<inline>")
    }

    /// Parses and validates a spec from TOML text, naming it `source` in errors.
    pub fn from_toml_str_named(text: &str, source: &str) -> Result<Self, BakeError> {
        let mut spec: RampSpec = toml::from_str(text).map_err(|e| BakeError::RampParse {
            file: source.to_owned(),
            message: e.to_string().trim_end().to_owned(),
        })?;
        spec.source = source.to_owned();
        spec.validate()?;
        Ok(spec)
    }

    /// Reads, parses and validates a spec file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, BakeError> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| BakeError::io(path, e))?;
        Self::from_toml_str_named(&text, &path.display().to_string())
    }

    /// Checks the rules the TOML types cannot express: sizes in range, at least one row,
    /// an atlas at most [`MAX_WIDTH`] tall, unique non-empty row names, at least one stop per row, stop positions in `0..=1` and
    /// strictly increasing, feathers in `0..=1`. The error names [`source`](Self::source),
    /// the row and the stop.
    pub fn validate(&self) -> Result<(), BakeError> {
        let fail = |message: String| {
            Err(BakeError::RampInvalid {
                file: self.source.clone(),
                message,
            })
        };
        if !(1..=MAX_WIDTH).contains(&self.width) {
            return fail(format!("width {} must be 1..={MAX_WIDTH}", self.width));
        }
        if !(1..=MAX_ROW_HEIGHT).contains(&self.row_height) {
            return fail(format!(
                "row_height {} must be 1..={MAX_ROW_HEIGHT}",
                self.row_height
            ));
        }
        if self.rows.is_empty() {
            return fail("no rows: add at least one [[rows]] table".to_owned());
        }
        if self.rows.len() as u64 * u64::from(self.row_height) > u64::from(MAX_WIDTH) {
            return fail(format!(
                "{} rows of height {} make an atlas taller than {MAX_WIDTH} texels",
                self.rows.len(),
                self.row_height
            ));
        }
        let mut names = HashSet::new();
        for (r, row) in self.rows.iter().enumerate() {
            let here = format!("row {r} ({:?})", row.name);
            if row.name.is_empty() {
                return fail(format!("row {r}: the name is empty"));
            }
            if !names.insert(row.name.as_str()) {
                return fail(format!("{here}: duplicate row name"));
            }
            if !valid_feather(row.feather) {
                return fail(format!("{here}: feather {} must be in 0..1", row.feather));
            }
            if row.stops.is_empty() {
                return fail(format!("{here}: no stops"));
            }
            let mut prev: Option<f32> = None;
            for (s, stop) in row.stops.iter().enumerate() {
                if !(0.0..=1.0).contains(&stop.pos) {
                    return fail(format!(
                        "{here}, stop {s}: pos {} is outside 0..1",
                        stop.pos
                    ));
                }
                if let Some(p) = prev {
                    if stop.pos <= p {
                        return fail(format!(
                            "{here}, stop {s}: pos {} is not after the previous stop's {p} \
                             (stops must be in strictly increasing order)",
                            stop.pos
                        ));
                    }
                }
                if let Some(f) = stop.feather {
                    if !valid_feather(f) {
                        return fail(format!("{here}, stop {s}: feather {f} must be in 0..1"));
                    }
                }
                if stop.color.0.iter().any(|c| !(0.0..=1.0).contains(c)) {
                    return fail(format!(
                        "{here}, stop {s}: colour {:?} has a channel outside 0..1",
                        stop.color.0
                    ));
                }
                prev = Some(stop.pos);
            }
        }
        Ok(())
    }

    /// The index of the row called `name`.
    pub fn row_index(&self, name: &str) -> Option<usize> {
        self.rows.iter().position(|r| r.name == name)
    }
}

fn valid_feather(f: f32) -> bool {
    (0.0..=1.0).contains(&f)
}
