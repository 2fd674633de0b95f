//! Memory placement of a frame's transient images: images whose lifetimes (the span of
//! passes that use them) do not overlap may share memory, so a frame needs its largest live
//! set rather than the sum of its images (kajiya's and Granite's transient aliasing).

/// One image to place: its memory requirements and the compiled passes that use it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) struct Lifetime {
    /// Bytes of memory it needs.
    pub size: u64,
    /// Required alignment of its offset (a power of two).
    pub alignment: u64,
    /// Position of its first use among the frame's compiled passes.
    pub first: usize,
    /// Position of its last use (inclusive).
    pub last: usize,
}

impl Lifetime {
    fn overlaps_in_time(&self, other: &Lifetime) -> bool {
        self.first <= other.last && other.first <= self.last
    }
}

/// Where each image lies in the shared memory and how much memory they need together.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Placement {
    /// Offset of each image, in the order given.
    pub offsets: Vec<u64>,
    /// Bytes of the shared memory.
    pub size: u64,
}

impl Placement {
    /// Places `images`: the largest first, each at the lowest aligned offset where no
    /// already placed image whose lifetime overlaps its own lies.
    pub(crate) fn of(images: &[Lifetime]) -> Placement {
        let mut order: Vec<usize> = (0..images.len()).collect();
        order.sort_by_key(|&i| (std::cmp::Reverse(images[i].size), images[i].first, i));
        let mut offsets = vec![0u64; images.len()];
        let mut placed: Vec<usize> = Vec::with_capacity(images.len());
        for i in order {
            let image = &images[i];
            // The memory ranges taken, during this image's lifetime, by those placed.
            let mut taken: Vec<(u64, u64)> = placed
                .iter()
                .filter(|&&j| images[j].overlaps_in_time(image))
                .map(|&j| (offsets[j], offsets[j] + images[j].size))
                .collect();
            taken.sort_unstable();
            let mut offset = 0;
            for (start, end) in taken {
                if align_up(offset, image.alignment) + image.size <= start {
                    break;
                }
                offset = offset.max(end);
            }
            offsets[i] = align_up(offset, image.alignment);
            placed.push(i);
        }
        let size = images
            .iter()
            .zip(&offsets)
            .map(|(image, offset)| offset + image.size)
            .max()
            .unwrap_or(0);
        Placement { offsets, size }
    }

    /// For each image, the earlier images whose memory it reuses: their last uses must be
    /// finished before its first use writes that memory.
    pub(crate) fn predecessors(&self, images: &[Lifetime]) -> Vec<Vec<usize>> {
        let range = |i: usize| (self.offsets[i], self.offsets[i] + images[i].size);
        (0..images.len())
            .map(|i| {
                let (start, end) = range(i);
                (0..images.len())
                    .filter(|&j| {
                        let (other_start, other_end) = range(j);
                        images[j].last < images[i].first && other_start < end && start < other_end
                    })
                    .collect()
            })
            .collect()
    }
}

fn align_up(value: u64, alignment: u64) -> u64 {
    let alignment = alignment.max(1);
    value.div_ceil(alignment) * alignment
}

#[cfg(test)]
mod tests {
    use super::*;

    fn image(size: u64, first: usize, last: usize) -> Lifetime {
        Lifetime {
            size,
            alignment: 64,
            first,
            last,
        }
    }

    /// Every pair of images alive at the same time lies in disjoint memory, at aligned
    /// offsets, inside the placement's size.
    fn assert_valid(images: &[Lifetime], placement: &Placement) {
        for (i, a) in images.iter().enumerate() {
            let a_range = placement.offsets[i]..placement.offsets[i] + a.size;
            assert_eq!(placement.offsets[i] % a.alignment, 0);
            assert!(a_range.end <= placement.size);
            for (j, b) in images.iter().enumerate().skip(i + 1) {
                let b_range = placement.offsets[j]..placement.offsets[j] + b.size;
                if a.overlaps_in_time(b) {
                    assert!(
                        a_range.end <= b_range.start || b_range.end <= a_range.start,
                        "images {i} and {j} live together but share memory: {placement:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn images_alive_together_never_share_memory() {
        let images = [image(1000, 0, 3), image(640, 1, 2), image(320, 2, 5)];
        let placement = Placement::of(&images);
        assert_valid(&images, &placement);
        assert_eq!(
            placement.size,
            1024 + 640 + 320,
            "all three at once, 64-aligned"
        );
    }

    /// The demo's deferred frame in small: a 2-unit image born after two 1-unit images died
    /// takes their memory, which the placement finds although they were created apart.
    #[test]
    fn an_image_born_late_takes_the_memory_of_those_that_died() {
        let unit = 4096;
        let images = [
            image(2 * unit, 1, 16), // scene depth
            image(2 * unit, 4, 17), // ids
            image(2 * unit, 5, 10), // HDR
            image(unit, 1, 5),      // toon target
            image(unit, 3, 6),      // hair depth
            image(2 * unit, 7, 9),  // edge segments
        ];
        let placement = Placement::of(&images);
        assert_valid(&images, &placement);
        assert_eq!(
            placement.size,
            8 * unit,
            "the largest live set, not the sum (10)"
        );
        let predecessors = placement.predecessors(&images);
        assert_eq!(
            predecessors[5],
            vec![3, 4],
            "edge segments reuse toon and hair"
        );
        assert!(predecessors[..5].iter().all(Vec::is_empty));
    }

    #[test]
    fn offsets_respect_each_images_alignment() {
        let images = [
            Lifetime {
                size: 100,
                alignment: 1,
                first: 0,
                last: 1,
            },
            Lifetime {
                size: 50,
                alignment: 256,
                first: 0,
                last: 1,
            },
        ];
        let placement = Placement::of(&images);
        assert_valid(&images, &placement);
        assert_eq!(placement.offsets, vec![0, 256]);
    }

    #[test]
    fn no_images_need_no_memory() {
        assert_eq!(
            Placement::of(&[]),
            Placement {
                offsets: vec![],
                size: 0
            }
        );
    }
}
