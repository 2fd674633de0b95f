//! Bilinear resampling of a scalar plane, texel centres aligned, edges clamped.

/// A row-major scalar plane.
pub(crate) struct Plane {
    pub width: usize,
    pub height: usize,
    pub values: Vec<f32>,
}

impl Plane {
    /// Resamples to `width x height`. Output texel centre `(x + 0.5) / width` maps onto the
    /// same fraction of the source, so the image covers the same area at any size; samples
    /// past the outermost texel centres clamp to the edge. Returns the plane itself when the
    /// size is unchanged (exact).
    pub fn resized(self, width: usize, height: usize) -> Plane {
        if width == self.width && height == self.height {
            return self;
        }
        let xs = axis_taps(self.width, width);
        let ys = axis_taps(self.height, height);
        let mut values = Vec::with_capacity(width * height);
        for &(y0, y1, fy) in &ys {
            let row0 = &self.values[y0 * self.width..(y0 + 1) * self.width];
            let row1 = &self.values[y1 * self.width..(y1 + 1) * self.width];
            for &(x0, x1, fx) in &xs {
                let top = lerp(row0[x0], row0[x1], fx);
                let bottom = lerp(row1[x0], row1[x1], fx);
                values.push(lerp(top, bottom, fy));
            }
        }
        Plane {
            width,
            height,
            values,
        }
    }
}

/// For each output index along an axis, the two source indices and the weight of the
/// second.
fn axis_taps(src: usize, dst: usize) -> Vec<(usize, usize, f32)> {
    let scale = src as f64 / dst as f64;
    let last = src - 1;
    (0..dst)
        .map(|i| {
            let s = ((i as f64 + 0.5) * scale - 0.5).clamp(0.0, last as f64);
            let i0 = s.floor() as usize;
            let i1 = (i0 + 1).min(last);
            (i0, i1, (s - i0 as f64) as f32)
        })
        .collect()
}

fn lerp(a: f32, b: f32, t: f32) -> f32 {
    // Written so that equal ends give exactly that value, whatever their magnitude.
    if a == b {
        a
    } else {
        a + (b - a) * t
    }
}
