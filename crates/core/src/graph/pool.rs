//! Transient images and readback buffers kept across frames, keyed by their description.

use super::arena::{ArenaKey, ImageArena};
use crate::buffer::{Buffer, BufferDesc, MemoryLocation};
use crate::device::Device;
use crate::error::Result;
use crate::image::{Image, ImageDesc};
use ash::vk;
use std::collections::HashMap;

/// Frames an unused pooled resource survives before it is destroyed.
const KEEP_UNUSED_FRAMES: u64 = 16;

struct Pooled<T> {
    item: T,
    last_frame: u64,
}

/// A pool of transient images, reused frame after frame when descriptions match.
#[derive(Default)]
pub struct TransientPool {
    images: HashMap<ImageDesc, Vec<Pooled<Image>>>,
    buffers: HashMap<BufferDesc, Vec<Pooled<Buffer>>>,
    arenas: HashMap<ArenaKey, Pooled<ImageArena>>,
    frame: u64,
}

/// Where an acquired pool entry lives (stable for the frame).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Slot<K> {
    key: K,
    index: usize,
}

impl TransientPool {
    /// Starts a new frame: every entry becomes free; long-unused entries are destroyed.
    /// Call only when the GPU has finished the previous frame.
    pub(crate) fn begin_frame(&mut self) {
        self.frame += 1;
        let frame = self.frame;
        for list in self.images.values_mut() {
            list.retain(|p| frame - p.last_frame <= KEEP_UNUSED_FRAMES);
        }
        for list in self.buffers.values_mut() {
            list.retain(|p| frame - p.last_frame <= KEEP_UNUSED_FRAMES);
        }
        self.arenas
            .retain(|_, p| frame - p.last_frame <= KEEP_UNUSED_FRAMES);
    }

    /// The arena of aliased images for a frame of shape `key` (`names` in its order),
    /// created if the pool has none (then `true`: its memory was never written). One arena
    /// serves one frame at a time.
    pub(crate) fn acquire_arena(
        &mut self,
        device: &Device,
        key: &ArenaKey,
        names: &[&str],
    ) -> Result<(&ImageArena, bool)> {
        let frame = self.frame;
        let created = !self.arenas.contains_key(key);
        if created {
            let arena = ImageArena::new(device, key, names)?;
            self.arenas.insert(
                key.clone(),
                Pooled {
                    item: arena,
                    last_frame: frame,
                },
            );
        }
        let pooled = self
            .arenas
            .get_mut(key)
            .expect("the arena was found or inserted");
        pooled.last_frame = frame;
        Ok((&pooled.item, created))
    }

    /// A free image of exactly `desc`, created if none is free (then `true`: its memory
    /// was never written).
    pub(crate) fn acquire_image(
        &mut self,
        device: &Device,
        name: &str,
        desc: ImageDesc,
    ) -> Result<(Slot<ImageDesc>, bool)> {
        acquire(&mut self.images, self.frame, desc, || {
            Image::new(device, &format!("transient {name}"), desc)
        })
    }

    /// A free host-readable buffer of `size` bytes for readbacks.
    pub(crate) fn acquire_readback(
        &mut self,
        device: &Device,
        size: u64,
    ) -> Result<Slot<BufferDesc>> {
        let desc = BufferDesc {
            size,
            usage: vk::BufferUsageFlags::TRANSFER_DST,
            location: MemoryLocation::GpuToCpu,
        };
        self.acquire_buffer(device, "readback", desc)
    }

    /// A free buffer of exactly `desc`, created if none is free.
    pub(crate) fn acquire_buffer(
        &mut self,
        device: &Device,
        name: &str,
        desc: BufferDesc,
    ) -> Result<Slot<BufferDesc>> {
        acquire(&mut self.buffers, self.frame, desc, || {
            Buffer::new(device, &format!("transient {name}"), desc)
        })
        .map(|(slot, _)| slot)
    }

    pub(crate) fn image(&self, slot: Slot<ImageDesc>) -> &Image {
        &self.images[&slot.key][slot.index].item
    }

    pub(crate) fn buffer(&self, slot: Slot<BufferDesc>) -> &Buffer {
        &self.buffers[&slot.key][slot.index].item
    }

    /// Bytes of device memory the pooled images and buffers hold.
    pub fn memory_bytes(&self) -> u64 {
        let images: u64 = self
            .images
            .values()
            .flatten()
            .map(|p| p.item.memory_size())
            .sum();
        let buffers: u64 = self
            .buffers
            .values()
            .flatten()
            .map(|p| p.item.memory_size())
            .sum();
        let arenas: u64 = self.arenas.values().map(|p| p.item.memory_size()).sum();
        images + buffers + arenas
    }

    /// Takes every pooled image out of the pool (the buffers stay): the caller keeps those
    /// it still needs by their slot ([`DrainedImages::take`]); the rest are destroyed with
    /// the returned value, the arenas of aliased images now. Call only when the GPU has
    /// finished with them.
    pub(crate) fn drain_images(&mut self) -> DrainedImages {
        self.arenas.clear();
        DrainedImages(
            self.images
                .drain()
                .map(|(desc, list)| (desc, list.into_iter().map(|p| Some(p.item)).collect()))
                .collect(),
        )
    }

    /// Number of images the pool holds.
    pub fn image_count(&self) -> usize {
        let arenas: usize = self.arenas.values().map(|p| p.item.image_count()).sum();
        self.images.values().map(Vec::len).sum::<usize>() + arenas
    }
}

/// Images taken out of a pool, still found by the slots they had there.
pub(crate) struct DrainedImages(HashMap<ImageDesc, Vec<Option<Image>>>);

impl DrainedImages {
    /// The image that was at `slot` (`None` if already taken).
    pub(crate) fn take(&mut self, slot: Slot<ImageDesc>) -> Option<Image> {
        self.0.get_mut(&slot.key)?.get_mut(slot.index)?.take()
    }
}

/// Marks a free entry of `key` used in `frame`, or creates one with `create` (then `true`).
fn acquire<K: Copy + Eq + std::hash::Hash, T>(
    map: &mut HashMap<K, Vec<Pooled<T>>>,
    frame: u64,
    key: K,
    create: impl FnOnce() -> Result<T>,
) -> Result<(Slot<K>, bool)> {
    let list = map.entry(key).or_default();
    let (index, created) = match list.iter().position(|p| p.last_frame != frame) {
        Some(index) => {
            list[index].last_frame = frame;
            (index, false)
        }
        None => {
            list.push(Pooled {
                item: create()?,
                last_frame: frame,
            });
            (list.len() - 1, true)
        }
    };
    Ok((Slot { key, index }, created))
}
