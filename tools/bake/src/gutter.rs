//! Gutter fill: the texels no triangle covers take the value of the nearest covered texel,
//! so that bilinear sampling (and mipmapping) across UV seams and island edges reads the
//! island's own values instead of bleeding in a background.

use crate::edt::nearest_lit;
use crate::mask::Mask;

/// For every texel of an image, the covered texel it copies: itself when covered, else the
/// covered texel whose centre is nearest (exact Euclidean distance, a fixed choice among
/// ties). Computed once, so every plane filled with it (every lit mask, the final map) uses
/// the same sources and stays consistent with the others.
pub(crate) struct Gutter {
    source: Vec<usize>,
}

impl Gutter {
    /// The sources for the covered texels `coverage`; `None` when no texel is covered.
    /// Linear in the number of texels.
    pub fn new(coverage: &Mask) -> Option<Self> {
        nearest_lit(coverage).map(|source| Self { source })
    }

    /// Copies into every uncovered texel of the row-major plane `values` (of the coverage's
    /// size) its source's value.
    pub fn fill<T: Copy>(&self, values: &mut [T]) {
        for (i, &s) in self.source.iter().enumerate() {
            // A source is always covered, so its value is final when it is read.
            values[i] = values[s];
        }
    }
}
