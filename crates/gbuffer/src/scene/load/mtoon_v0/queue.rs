//! VRM 0.x render queues → ordered `renderQueueOffsetNumber`s, as UniVRM's migrator does:
//! the distinct queues of the file's transparent MToon materials map, from the last drawn
//! down, to 0, −1, … (clamped at −9); those of transparent-with-z-write materials, from the
//! first drawn up, to 0, +1, … (clamped at +9). The drawing order within each group is kept.

use std::collections::{BTreeMap, BTreeSet};

/// The blend group a 0.x queue belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Group {
    /// `_BlendMode` 2.
    Transparent,
    /// `_BlendMode` 3.
    TransparentZWrite,
}

/// The offsets of one file's queues.
#[derive(Debug, Default)]
pub(super) struct QueueMap {
    transparent: BTreeMap<i64, i32>,
    z_write: BTreeMap<i64, i32>,
}

impl QueueMap {
    /// The map of the (group, queue) pairs of a file's MToon materials.
    pub fn new(queues: impl IntoIterator<Item = (Group, i64)>) -> QueueMap {
        let (mut transparent, mut z_write) = (BTreeSet::new(), BTreeSet::new());
        for (group, queue) in queues {
            match group {
                Group::Transparent => transparent.insert(queue),
                Group::TransparentZWrite => z_write.insert(queue),
            };
        }
        let to_offset = |i: usize, sign: i32| sign * i32::try_from(i.min(9)).unwrap_or(9);
        QueueMap {
            transparent: transparent
                .iter()
                .rev()
                .enumerate()
                .map(|(i, &q)| (q, to_offset(i, -1)))
                .collect(),
            z_write: z_write
                .iter()
                .enumerate()
                .map(|(i, &q)| (q, to_offset(i, 1)))
                .collect(),
        }
    }

    /// The offset of `queue` in `group` (0 for a queue the map was not built with).
    pub fn offset(&self, group: Group, queue: i64) -> i32 {
        let map = match group {
            Group::Transparent => &self.transparent,
            Group::TransparentZWrite => &self.z_write,
        };
        map.get(&queue).copied().unwrap_or(0)
    }

    /// Whether a group uses more distinct queues than 1.0 can order (10).
    pub fn overflows(&self) -> bool {
        self.transparent.len() > 10 || self.z_write.len() > 10
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn order_is_kept() {
        let map = QueueMap::new([
            (Group::Transparent, 3000),
            (Group::Transparent, 2990),
            (Group::Transparent, 2995),
            (Group::Transparent, 3000),
            (Group::TransparentZWrite, 2510),
            (Group::TransparentZWrite, 2501),
        ]);
        assert_eq!(map.offset(Group::Transparent, 3000), 0);
        assert_eq!(map.offset(Group::Transparent, 2995), -1);
        assert_eq!(map.offset(Group::Transparent, 2990), -2);
        assert_eq!(map.offset(Group::TransparentZWrite, 2501), 0);
        assert_eq!(map.offset(Group::TransparentZWrite, 2510), 1);
        assert!(!map.overflows());
    }

    #[test]
    fn clamped_at_nine() {
        let map = QueueMap::new((0..12).map(|i| (Group::TransparentZWrite, 2501 + i)));
        assert_eq!(map.offset(Group::TransparentZWrite, 2501), 0);
        assert_eq!(map.offset(Group::TransparentZWrite, 2510), 9);
        assert_eq!(map.offset(Group::TransparentZWrite, 2512), 9);
        assert!(map.overflows());
    }
}
