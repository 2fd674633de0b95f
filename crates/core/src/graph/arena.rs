//! A frame's aliased transient images: created together, placed in shared memory by their
//! lifetimes (`aliasing`), kept by the pool for the next frame of the same shape.

use super::aliasing::{Lifetime, Placement};
use crate::device::Device;
use crate::error::Result;
use crate::image::{check_fits_heap, described, Image, ImageDesc};
use crate::memory_block::MemoryBlock;

/// The frame shape an arena serves: per image, its description and the positions of its
/// first and last use among the compiled passes.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub(crate) struct ArenaKey(pub Vec<(ImageDesc, usize, usize)>);

/// Images sharing memory where their lifetimes allow it.
/// Its memory is its own (not a part of one of the allocator's blocks), so a frame that
/// frees its images returns it at once.
pub(crate) struct ImageArena {
    /// The images, in the key's order (declared before the memory: dropped first).
    images: Vec<Image>,
    /// Per image, the earlier images (key indices) whose memory it reuses.
    predecessors: Vec<Vec<usize>>,
    /// One block per group of images with the same memory types.
    memory: Vec<MemoryBlock>,
}

impl ImageArena {
    /// Creates the images of `key` (named by `names`, same order) and their memory: one
    /// allocation per set of images that accept the same memory types, each placed so
    /// that images alive at the same time never overlap.
    pub(crate) fn new(device: &Device, key: &ArenaKey, names: &[&str]) -> Result<ImageArena> {
        let mut arena = ImageArena {
            images: Vec::with_capacity(key.0.len()),
            predecessors: vec![Vec::new(); key.0.len()],
            memory: Vec::new(),
        };
        let names: Vec<String> = names.iter().map(|n| format!("transient {n}")).collect();
        let mut lifetimes = Vec::with_capacity(key.0.len());
        for (&(desc, first, last), name) in key.0.iter().zip(&names) {
            let image =
                Image::unbound(device, name, desc).map_err(|e| e.within(described(name, &desc)))?;
            let requirements = image.requirements();
            check_fits_heap(device, name, requirements.size)
                .map_err(|e| e.within(described(name, &desc)))?;
            lifetimes.push((
                requirements.memory_type_bits,
                Lifetime {
                    size: requirements.size,
                    alignment: requirements.alignment,
                    first,
                    last,
                },
            ));
            arena.images.push(image);
        }
        let mut groups: Vec<(u32, Vec<usize>)> = Vec::new();
        for (i, (bits, _)) in lifetimes.iter().enumerate() {
            match groups.iter_mut().find(|(b, _)| b == bits) {
                Some((_, members)) => members.push(i),
                None => groups.push((*bits, vec![i])),
            }
        }
        for (memory_type_bits, members) in groups {
            let group: Vec<Lifetime> = members.iter().map(|&i| lifetimes[i].1).collect();
            let placement = Placement::of(&group);
            for (m, before) in placement.predecessors(&group).into_iter().enumerate() {
                arena.predecessors[members[m]] = before.into_iter().map(|b| members[b]).collect();
            }
            let requirements = ash::vk::MemoryRequirements {
                size: placement.size,
                alignment: group.iter().map(|l| l.alignment).max().unwrap_or(1),
                memory_type_bits,
            };
            let what = format!("the shared memory of {} transient images", members.len());
            check_fits_heap(device, &what, placement.size)?;
            let block = MemoryBlock::new(device, &what, requirements)?;
            let memory = block.raw;
            arena.memory.push(block);
            for (m, &i) in members.iter().enumerate() {
                arena.images[i].bind(device, &names[i], memory, placement.offsets[m])?;
            }
        }
        Ok(arena)
    }

    /// The image at `index` of the key.
    pub(crate) fn image(&self, index: usize) -> &Image {
        &self.images[index]
    }

    /// The earlier images (key indices) whose memory the image at `index` reuses.
    pub(crate) fn predecessors(&self, index: usize) -> &[usize] {
        &self.predecessors[index]
    }

    /// Bytes of memory the arena holds.
    pub(crate) fn memory_size(&self) -> u64 {
        self.memory.iter().map(|block| block.size).sum()
    }

    /// Number of images.
    pub(crate) fn image_count(&self) -> usize {
        self.images.len()
    }
}
