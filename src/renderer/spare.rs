//! Buffers of frames given back to the renderer ([`super::Renderer::recycle`]), which the
//! next frames' readbacks are copied or decoded into instead of new allocations (no page
//! faults for a frame's largest vectors in a loop that hands its frames back).

/// How many given-back buffers of each kind are kept.
pub(super) const MAX_SPARE: usize = 8;

/// The kept buffers, by element type.
#[derive(Default)]
pub(super) struct SpareBuffers {
    /// Beauty readbacks, with where they can differ from 0.
    pub beauty: Vec<super::lit_copy::KeptBeauty>,
    /// Readback bytes: display, G-buffer targets, stencil.
    pub bytes: Vec<Vec<u8>>,
    /// Depths.
    pub floats: Vec<Vec<f32>>,
    /// Per-pixel ids.
    pub ids: Vec<Vec<[u32; 3]>>,
}

/// A kept buffer that holds `len` elements without growing (emptied), or a new one.
pub(super) fn take<T>(kept: &mut Vec<Vec<T>>, len: usize) -> Vec<T> {
    match kept.iter().position(|b| b.capacity() >= len) {
        Some(i) => {
            let mut buffer = kept.swap_remove(i);
            buffer.clear();
            buffer
        }
        None => Vec::new(),
    }
}

/// Keeps `buffer` for reuse unless it holds no memory or enough are kept.
pub(super) fn keep<T>(kept: &mut Vec<Vec<T>>, buffer: Vec<T>) {
    if buffer.capacity() > 0 && kept.len() < MAX_SPARE {
        kept.push(buffer);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_kept_buffer_is_reused_only_when_it_is_large_enough() {
        let mut kept: Vec<Vec<u32>> = Vec::new();
        keep(&mut kept, Vec::new());
        assert!(kept.is_empty(), "an empty buffer is not kept");
        let mut small = Vec::with_capacity(4);
        small.extend([1, 2]);
        keep(&mut kept, small);
        assert_eq!(take(&mut kept, 8).capacity(), 0, "too small: a new one");
        let reused = take(&mut kept, 3);
        assert!(reused.is_empty() && reused.capacity() >= 4);
        assert!(kept.is_empty());
        for _ in 0..MAX_SPARE + 3 {
            keep(&mut kept, vec![0u32; 2]);
        }
        assert_eq!(kept.len(), MAX_SPARE);
    }
}
