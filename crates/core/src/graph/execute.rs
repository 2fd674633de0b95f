//! Executing a compiled graph: physical resources, barriers, rendering, timings, readbacks.

use super::arena::ArenaKey;
use super::builder::{PassKind, ReadbackRegion, RenderGraph, ResourceKind};
use super::compile::{compile, Barrier, CompiledGraph};
use super::context::PassContext;
use super::handle::ReadbackId;
use super::host_readback::{self, InPlace};
use super::pool::{Slot, TransientPool};
use super::GraphError;
use crate::buffer::BufferDesc;
use crate::device::Device;
use crate::error::{CoreError, Result, VkContext};
use crate::format;
use crate::image::{copy_region, full_range, Image, ImageDesc};
use crate::sync::Fence;
use ash::vk;
use std::collections::HashMap;

/// The GPU time of one pass.
#[derive(Debug, Clone, PartialEq)]
pub struct PassTiming {
    /// The pass's name.
    pub name: String,
    /// GPU time between its start and end timestamps, in milliseconds.
    pub gpu_ms: f64,
}

/// The image behind a graph image for this frame.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PhysicalImage {
    pub raw: vk::Image,
    pub view: vk::ImageView,
    pub desc: ImageDesc,
}

/// The Vulkan object behind a graph resource for this frame.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Physical {
    Image(PhysicalImage),
    Buffer { raw: vk::Buffer, size: u64 },
    Unused,
}

/// Where the bytes of one readback are after the frame.
enum ReadbackSlot {
    /// Copied into a pooled host-visible buffer.
    Buffer(Slot<BufferDesc>),
    /// In the mapped memory of a host-readable image; `packed` holds tightly packed rows
    /// when the image's rows are padded.
    InPlace {
        image: Slot<ImageDesc>,
        packed: Option<Vec<u8>>,
    },
    /// An in-place readback whose image a frame that keeps no images took out of the pool:
    /// [`FrameOutput::take_readback`] copies it out and frees it (`None` once taken, or at
    /// once when `packed` holds the rows).
    Detached {
        image: Option<Image>,
        packed: Option<Vec<u8>>,
    },
}

/// CPU time spent on the phases of one frame.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FrameCpuTimes {
    /// Compiling the graph (validation, culling, barriers).
    pub compile: std::time::Duration,
    /// Acquiring resources and recording the command buffer.
    pub record: std::time::Duration,
    /// Submitting and waiting for the GPU.
    pub submit_wait: std::time::Duration,
}

/// Runs graphs frame after frame, keeping its command buffer, fence, timestamp queries,
/// transient images and readback buffers, so steady-state frames create no Vulkan object.
pub struct GraphExecutor {
    device: Device,
    command_pool: vk::CommandPool,
    cmd: vk::CommandBuffer,
    fence: Fence,
    queries: vk::QueryPool,
    query_capacity: u32,
    pool: TransientPool,
    physical: Vec<Physical>,
    readbacks: Vec<ReadbackSlot>,
    readback_regions: Vec<Option<ReadbackRegion>>,
    linear_support: HashMap<(vk::Format, vk::ImageUsageFlags), bool>,
    allow_in_place: bool,
    /// Per resource: a transient image created for this frame, on a CPU device, whose
    /// `DontCare` attachment loads are recorded as clears (`begin_rendering`).
    fresh: Vec<bool>,
    alias_memory: bool,
    /// Per resource: the stages and writes its first use waits for, those of the earlier
    /// images whose memory it reuses (empty for the others).
    alias_wait: Vec<(vk::PipelineStageFlags2, vk::AccessFlags2)>,
    timings: Vec<PassTiming>,
    cpu_times: FrameCpuTimes,
    skip_barriers: bool,
    keep_images: bool,
}

/// What a frame produced: pass timings and readback bytes (valid until the next frame).
pub struct FrameOutput<'e> {
    executor: &'e mut GraphExecutor,
}

impl FrameOutput<'_> {
    /// GPU time of every executed pass, in execution order.
    pub fn timings(&self) -> &[PassTiming] {
        &self.executor.timings
    }

    /// CPU time of the frame's compile, record and submit phases.
    pub fn cpu_times(&self) -> FrameCpuTimes {
        self.executor.cpu_times
    }

    /// Sum of the pass times, in milliseconds.
    pub fn total_gpu_ms(&self) -> f64 {
        self.executor.timings.iter().map(|t| t.gpu_ms).sum()
    }

    /// The bytes of a readback (tightly packed rows of mip 0).
    pub fn readback(&self, id: ReadbackId) -> &[u8] {
        let pool = &self.executor.pool;
        match &self.executor.readbacks[id.0] {
            ReadbackSlot::Buffer(slot) => pool.buffer(*slot).mapped().unwrap_or(&[]),
            ReadbackSlot::InPlace {
                packed: Some(bytes),
                ..
            } => bytes,
            ReadbackSlot::InPlace {
                image,
                packed: None,
            } => image_bytes(pool.image(*image)),
            ReadbackSlot::Detached {
                packed: Some(bytes),
                ..
            } => bytes,
            ReadbackSlot::Detached {
                image,
                packed: None,
            } => image.as_ref().map_or(&[], image_bytes),
        }
    }

    /// The bytes of a readback as an owned vector. On a frame that keeps no images
    /// ([`GraphExecutor::keep_images`]) an in-place readback moves out without a second copy
    /// of the frame alive: its image is freed as soon as its texels are copied, and the
    /// readback reads as empty afterwards. Otherwise a copy of [`FrameOutput::readback`].
    pub fn take_readback(&mut self, id: ReadbackId) -> Vec<u8> {
        self.take_readback_into(id, Vec::new())
    }

    /// Hands the bytes of a readback to `read` (as [`FrameOutput::readback`]), then, as
    /// [`FrameOutput::take_readback`] does, frees a detached readback's image: for a caller
    /// that copies only part of the bytes.
    pub fn take_readback_with<R>(&mut self, id: ReadbackId, read: impl FnOnce(&[u8]) -> R) -> R {
        let result = read(self.readback(id));
        if let ReadbackSlot::Detached { image, packed } = &mut self.executor.readbacks[id.0] {
            *image = None;
            *packed = None;
        }
        result
    }

    /// [`FrameOutput::take_readback`] into `buffer`'s memory where the bytes are copied:
    /// a buffer that held an earlier frame's readback takes the copy without new pages (no
    /// allocation, no page faults for the frame's largest copies).
    pub fn take_readback_into(&mut self, id: ReadbackId, mut buffer: Vec<u8>) -> Vec<u8> {
        match &mut self.executor.readbacks[id.0] {
            ReadbackSlot::Detached {
                image,
                packed: Some(bytes),
            } => {
                *image = None;
                std::mem::take(bytes)
            }
            ReadbackSlot::Detached {
                image,
                packed: None,
            } => {
                buffer.clear();
                buffer.extend_from_slice(image.as_ref().map_or(&[][..], image_bytes));
                *image = None;
                buffer
            }
            _ => {
                buffer.clear();
                buffer.extend_from_slice(self.readback(id));
                buffer
            }
        }
    }
}

/// The tightly packed texels of mip 0 of a host-readable image whose rows are not padded.
fn image_bytes(image: &Image) -> &[u8] {
    let size = image.desc.byte_size().unwrap_or(0) as usize;
    image
        .host_texels()
        .and_then(|(texels, _)| texels.get(..size))
        .unwrap_or(&[])
}

impl GraphExecutor {
    /// Creates an executor on `device`.
    pub fn new(device: &Device) -> Result<GraphExecutor> {
        let pool_info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(device.queue_family)
            .flags(vk::CommandPoolCreateFlags::TRANSIENT);
        // SAFETY: valid device and family.
        let command_pool = unsafe { device.raw.create_command_pool(&pool_info, None) }
            .vk("vkCreateCommandPool")?;
        device.count_created();
        device.set_name(command_pool, "graph command pool");
        let alloc = vk::CommandBufferAllocateInfo::default()
            .command_pool(command_pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        // SAFETY: valid pool.
        let cmd = match unsafe { device.raw.allocate_command_buffers(&alloc) } {
            Ok(c) => c[0],
            Err(result) => {
                // SAFETY: unused pool.
                unsafe { device.raw.destroy_command_pool(command_pool, None) };
                device.count_destroyed();
                return Err(CoreError::Vulkan {
                    call: "vkAllocateCommandBuffers",
                    result,
                });
            }
        };
        device.set_name(cmd, "graph command buffer");
        let mut executor = GraphExecutor {
            device: device.clone(),
            command_pool,
            cmd,
            fence: Fence::new(device, "graph frame fence")?,
            queries: vk::QueryPool::null(),
            query_capacity: 0,
            pool: TransientPool::default(),
            physical: Vec::new(),
            readbacks: Vec::new(),
            readback_regions: Vec::new(),
            linear_support: HashMap::new(),
            allow_in_place: true,
            fresh: Vec::new(),
            alias_memory: true,
            alias_wait: Vec::new(),
            timings: Vec::new(),
            cpu_times: FrameCpuTimes::default(),
            skip_barriers: false,
            keep_images: true,
        };
        executor.ensure_queries(64)?;
        Ok(executor)
    }

    /// The device this executor records for.
    pub fn device(&self) -> &Device {
        &self.device
    }

    /// Whether frames keep their transient images in the pool for the next frame (the
    /// default, so steady-state frames create none) or destroy them once the GPU has
    /// finished, before the caller copies the readbacks: for a last frame, whose peak memory
    /// this lowers by the images' size.
    pub fn keep_images(&mut self, keep: bool) {
        self.keep_images = keep;
    }

    /// Whether readbacks may be served in place on a CPU device (the default; see
    /// `host_readback`), or always copied to a readback buffer.
    pub fn read_back_in_place(&mut self, allow: bool) {
        self.allow_in_place = allow;
    }

    /// Whether a frame's transient images share memory where their lifetimes allow it (the
    /// default; `aliasing`): the frame then needs the memory of its largest live set of
    /// images rather than of all of them. With `false` each image has memory of its own.
    pub fn alias_memory(&mut self, alias: bool) {
        self.alias_memory = alias;
    }

    /// How many readbacks of the last frame were read in place, with no copy.
    pub fn in_place_readbacks(&self) -> usize {
        self.readbacks
            .iter()
            .filter(|r| {
                matches!(
                    r,
                    ReadbackSlot::InPlace { .. } | ReadbackSlot::Detached { .. }
                )
            })
            .count()
    }

    /// Number of transient images currently pooled.
    pub fn pooled_images(&self) -> usize {
        self.pool.image_count()
    }

    /// Test hook: record no barriers at all, so synchronization validation must report
    /// hazards. Never use outside tests that prove the validation is live.
    #[doc(hidden)]
    pub fn debug_skip_barriers(&mut self, skip: bool) {
        self.skip_barriers = skip;
    }

    fn ensure_queries(&mut self, passes: u32) -> Result<()> {
        if passes <= self.query_capacity {
            return Ok(());
        }
        let capacity = passes.next_power_of_two().max(64);
        let info = vk::QueryPoolCreateInfo::default()
            .query_type(vk::QueryType::TIMESTAMP)
            .query_count(capacity * 2);
        // SAFETY: valid create info.
        let pool =
            unsafe { self.device.raw.create_query_pool(&info, None) }.vk("vkCreateQueryPool")?;
        self.device.count_created();
        self.device.set_name(pool, "graph timestamps");
        if self.queries != vk::QueryPool::null() {
            // SAFETY: no frame is in flight between runs.
            unsafe { self.device.raw.destroy_query_pool(self.queries, None) };
            self.device.count_destroyed();
        }
        self.queries = pool;
        self.query_capacity = capacity;
        Ok(())
    }

    /// Bytes of device memory the pooled transient images and buffers hold.
    pub fn pooled_bytes(&self) -> u64 {
        self.pool.memory_bytes()
    }

    /// Compiles and runs `graph`, waits for it, and returns its timings and readbacks.
    /// Errors (out of device or host memory, a lost device) name the image, buffer or pass
    /// they come from; those of the submission and the wait name the frame's passes.
    pub fn run(&mut self, mut graph: RenderGraph<'_>) -> Result<FrameOutput<'_>> {
        let start = std::time::Instant::now();
        let (compiled, in_place) = self.compile_placing_readbacks(&mut graph)?;
        let compiled_at = std::time::Instant::now();
        self.ensure_queries(compiled.passes.len() as u32)
            .map_err(|e| e.within("the frame's timestamp queries"))?;
        self.pool.begin_frame();
        self.acquire_resources(&graph, &compiled, &in_place)?;
        self.record(&mut graph, &compiled)?;
        let recorded_at = std::time::Instant::now();
        let frame = || frame_description(&graph, &compiled);
        self.fence
            .reset()
            .map_err(|e| e.within(format!("resetting the fence of {}", frame())))?;
        self.device
            .submit(self.cmd, self.fence.raw)
            .map_err(|e| e.within(format!("submitting {}", frame())))?;
        self.fence
            .wait()
            .map_err(|e| e.within(format!("waiting for {}", frame())))?;
        self.cpu_times = FrameCpuTimes {
            compile: compiled_at - start,
            record: recorded_at - compiled_at,
            submit_wait: recorded_at.elapsed(),
        };
        self.read_timings(&graph, &compiled)
            .map_err(|e| e.within(format!("reading the timestamps of {}", frame())))?;
        self.pack_padded_readbacks();
        if !self.keep_images {
            self.detach_images();
        }
        Ok(FrameOutput { executor: self })
    }

    /// Empties the pool of images for a frame that keeps none: the in-place readbacks'
    /// images move into their readback slots (freed one by one as the caller takes them),
    /// the others are freed now. Call only when the GPU has finished the frame.
    fn detach_images(&mut self) {
        let mut images = self.pool.drain_images();
        for slot in &mut self.readbacks {
            if let ReadbackSlot::InPlace { image, packed } = slot {
                let packed = packed.take();
                let image = images.take(*image).filter(|_| packed.is_none());
                *slot = ReadbackSlot::Detached { image, packed };
            }
        }
    }

    /// Compiles `graph` with its readbacks in place where the device allows it
    /// (`host_readback`); a readback whose linear image would not support its derived usage
    /// falls back to a copy.
    fn compile_placing_readbacks(
        &mut self,
        graph: &mut RenderGraph<'_>,
    ) -> Result<(CompiledGraph, InPlace)> {
        let mut in_place = host_readback::plan(&self.device, graph, self.allow_in_place);
        let compiled = compile(graph)?;
        let mut fallback = false;
        for (r, node) in graph.resources.iter().enumerate() {
            let ResourceKind::TransientImage(t) = &node.kind else {
                continue;
            };
            if in_place[r]
                && !host_readback::linear_supported(
                    &self.device,
                    &mut self.linear_support,
                    t.format,
                    compiled.image_usage[r],
                )
            {
                in_place[r] = false;
                fallback = true;
            }
        }
        if !fallback {
            return Ok((compiled, in_place));
        }
        host_readback::set_accesses(graph, &in_place);
        Ok((compile(graph)?, in_place))
    }

    /// Copies the rows of in-place readbacks whose image rows are padded into packed bytes.
    fn pack_padded_readbacks(&mut self) {
        for slot in &mut self.readbacks {
            let ReadbackSlot::InPlace { image, packed } = slot else {
                continue;
            };
            let image = self.pool.image(*image);
            let desc = image.desc;
            let row_bytes = desc.byte_size().unwrap_or(0) as usize / desc.height.max(1) as usize;
            *packed = match image.host_texels() {
                Some((texels, pitch)) if pitch != row_bytes => Some(host_readback::pack_rows(
                    texels,
                    pitch,
                    row_bytes,
                    desc.height as usize,
                )),
                _ => None,
            };
        }
    }

    fn acquire_resources(
        &mut self,
        graph: &RenderGraph<'_>,
        compiled: &CompiledGraph,
        in_place: &InPlace,
    ) -> Result<()> {
        self.physical.clear();
        self.fresh.clear();
        self.fresh.resize(graph.resources.len(), false);
        self.alias_wait.clear();
        self.alias_wait.resize(
            graph.resources.len(),
            (vk::PipelineStageFlags2::NONE, vk::AccessFlags2::NONE),
        );
        let cpu = self.device.properties.device_type == vk::PhysicalDeviceType::CPU;
        let desc_of = |r: usize, t: &super::builder::TransientImage| ImageDesc {
            host_readable: in_place[r],
            ..ImageDesc::new(t.format, t.width, t.height, compiled.image_usage[r])
        };
        // The transient images that share memory: all but those read in place, whose
        // memory is the host's.
        let mut arena_index = vec![None; graph.resources.len()];
        let mut members = Vec::new();
        let mut key = ArenaKey(Vec::new());
        let mut names = Vec::new();
        for (r, node) in graph.resources.iter().enumerate() {
            if let (ResourceKind::TransientImage(t), Some((first, last)), true, false) = (
                &node.kind,
                compiled.lifetimes[r],
                self.alias_memory && compiled.used[r],
                in_place[r],
            ) {
                arena_index[r] = Some(key.0.len());
                members.push(r);
                key.0.push((desc_of(r, t), first, last));
                names.push(node.name.as_str());
            }
        }
        // Per arena index, the image the frame uses.
        let mut arena_images = Vec::with_capacity(members.len());
        if !members.is_empty() {
            let (arena, created) = self.pool.acquire_arena(&self.device, &key, &names)?;
            for (index, &r) in members.iter().enumerate() {
                for &before in arena.predecessors(index) {
                    let (stage, access) = compiled.last_use[members[before]];
                    self.alias_wait[r].0 |= stage;
                    self.alias_wait[r].1 |= access;
                }
                self.fresh[r] = created && cpu && arena.predecessors(index).is_empty();
                let image = arena.image(index);
                arena_images.push(PhysicalImage {
                    raw: image.raw,
                    view: image.view,
                    desc: image.desc,
                });
            }
        }
        let mut image_slots = vec![None; graph.resources.len()];
        for (r, node) in graph.resources.iter().enumerate() {
            let physical = match &node.kind {
                _ if !compiled.used[r] => Physical::Unused,
                ResourceKind::TransientImage(_) if arena_index[r].is_some() => {
                    Physical::Image(arena_images[arena_index[r].unwrap_or_default()])
                }
                ResourceKind::TransientImage(t) => {
                    let desc = desc_of(r, t);
                    let (slot, created) =
                        self.pool.acquire_image(&self.device, &node.name, desc)?;
                    self.fresh[r] = created && cpu;
                    image_slots[r] = Some(slot);
                    let image = self.pool.image(slot);
                    Physical::Image(PhysicalImage {
                        raw: image.raw,
                        view: image.view,
                        desc,
                    })
                }
                ResourceKind::ImportedImage(i) => Physical::Image(PhysicalImage {
                    raw: i.raw,
                    view: i.view,
                    desc: i.desc,
                }),
                ResourceKind::TransientBuffer { size } => {
                    let desc = BufferDesc {
                        size: *size,
                        usage: compiled.buffer_usage[r],
                        location: crate::buffer::MemoryLocation::GpuOnly,
                    };
                    let slot = self.pool.acquire_buffer(&self.device, &node.name, desc)?;
                    Physical::Buffer {
                        raw: self.pool.buffer(slot).raw,
                        size: *size,
                    }
                }
                ResourceKind::ImportedBuffer { raw, size } => Physical::Buffer {
                    raw: *raw,
                    size: *size,
                },
            };
            self.physical.push(physical);
        }
        self.readbacks.clear();
        self.readback_regions.clear();
        for &(resource, region) in &graph.readbacks {
            if let Some(image) =
                image_slots[resource.0 as usize].filter(|_| in_place[resource.0 as usize])
            {
                self.readbacks.push(ReadbackSlot::InPlace {
                    image,
                    packed: None,
                });
                self.readback_regions.push(region);
                continue;
            }
            let size = match (self.physical[resource.0 as usize], region) {
                (Physical::Image(img), None) => img.desc.byte_size()?,
                (Physical::Image(img), Some(r)) => {
                    readback_region_size(&img.desc, &r).ok_or_else(|| {
                        CoreError::Invalid(format!(
                            "readback of {:?}: region {r:?} is outside the image or its aspect",
                            graph.resource_name(resource)
                        ))
                    })?
                }
                _ => 0,
            };
            let slot = self
                .pool
                .acquire_readback(&self.device, size.max(1))
                .map_err(|e| {
                    e.within(format!("readback of {:?}", graph.resource_name(resource)))
                })?;
            self.readbacks.push(ReadbackSlot::Buffer(slot));
            self.readback_regions.push(region);
        }
        Ok(())
    }

    fn record(&mut self, graph: &mut RenderGraph<'_>, compiled: &CompiledGraph) -> Result<()> {
        let device = self.device.clone();
        let cmd = self.cmd;
        let command_buffer = |e: CoreError| e.within("the frame's command buffer");
        // SAFETY: the previous frame finished (its fence was waited on).
        unsafe {
            device
                .raw
                .reset_command_pool(self.command_pool, vk::CommandPoolResetFlags::empty())
                .vk("vkResetCommandPool")
                .map_err(command_buffer)?;
            let begin = vk::CommandBufferBeginInfo::default()
                .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
            device
                .raw
                .begin_command_buffer(cmd, &begin)
                .vk("vkBeginCommandBuffer")
                .map_err(command_buffer)?;
            device
                .raw
                .cmd_reset_query_pool(cmd, self.queries, 0, self.query_capacity * 2);
        }
        for (slot, pass) in compiled.passes.iter().enumerate() {
            self.emit_barriers(&pass.barriers);
            let node = &mut graph.passes[pass.index];
            device.begin_label(cmd, &node.name);
            // SAFETY: recording; query index within capacity.
            unsafe {
                device.raw.cmd_write_timestamp2(
                    cmd,
                    vk::PipelineStageFlags2::ALL_COMMANDS,
                    self.queries,
                    slot as u32 * 2,
                )
            };
            let extent = self
                .begin_rendering(node)
                .map_err(|e| e.within(format!("pass {:?}", node.name)))?;
            if let Some(id) = node.readback {
                self.record_readback(id, node.uses[0].resource.0 as usize);
            }
            if let Some(record) = node.record.take() {
                let mut ctx = PassContext::new(
                    &device,
                    cmd,
                    &self.physical,
                    &node.descriptors,
                    &node.name,
                    extent,
                );
                record(&mut ctx).map_err(|e| e.within(format!("pass {:?}", node.name)))?;
            }
            if node.kind == PassKind::Raster {
                // SAFETY: rendering was begun above.
                unsafe { device.raw.cmd_end_rendering(cmd) };
            }
            // SAFETY: recording; query index within capacity.
            unsafe {
                device.raw.cmd_write_timestamp2(
                    cmd,
                    vk::PipelineStageFlags2::ALL_COMMANDS,
                    self.queries,
                    slot as u32 * 2 + 1,
                )
            };
            device.end_label(cmd);
        }
        self.emit_barriers(&compiled.final_barriers);
        if !graph.readbacks.is_empty() {
            crate::sync::transfer_to_host_barrier(&device.raw, cmd);
        }
        // SAFETY: recording.
        unsafe { device.raw.end_command_buffer(cmd) }
            .vk("vkEndCommandBuffer")
            .map_err(command_buffer)
    }

    fn emit_barriers(&self, barriers: &[Barrier]) {
        if self.skip_barriers || barriers.is_empty() {
            return;
        }
        let mut images = Vec::new();
        let mut buffers = Vec::new();
        for b in barriers {
            let r = b.resource.0 as usize;
            // An image's first use (from UNDEFINED) also waits for the earlier images whose
            // memory it takes.
            let (wait_stage, wait_access) = match b.old_layout {
                vk::ImageLayout::UNDEFINED if b.image => self.alias_wait[r],
                _ => (vk::PipelineStageFlags2::NONE, vk::AccessFlags2::NONE),
            };
            match self.physical[r] {
                Physical::Image(img) => images.push(
                    vk::ImageMemoryBarrier2::default()
                        .src_stage_mask(b.src_stage | wait_stage)
                        .src_access_mask(b.src_access | wait_access)
                        .dst_stage_mask(b.dst_stage)
                        .dst_access_mask(b.dst_access)
                        .old_layout(b.old_layout)
                        .new_layout(b.new_layout)
                        .image(img.raw)
                        .subresource_range(full_range(&img.desc)),
                ),
                Physical::Buffer { raw, .. } => buffers.push(
                    vk::BufferMemoryBarrier2::default()
                        .src_stage_mask(b.src_stage)
                        .src_access_mask(b.src_access)
                        .dst_stage_mask(b.dst_stage)
                        .dst_access_mask(b.dst_access)
                        .buffer(raw)
                        .size(vk::WHOLE_SIZE),
                ),
                Physical::Unused => {}
            }
        }
        let dep = vk::DependencyInfo::default()
            .image_memory_barriers(&images)
            .buffer_memory_barriers(&buffers);
        // SAFETY: recording; all handles are alive for the frame.
        unsafe { self.device.raw.cmd_pipeline_barrier2(self.cmd, &dep) };
    }

    fn image_of(&self, resource: super::handle::ResourceId) -> Result<PhysicalImage> {
        match self.physical[resource.0 as usize] {
            Physical::Image(img) => Ok(img),
            _ => Err(GraphError::NotAnImage {
                resource: resource.0,
            }
            .into()),
        }
    }

    fn begin_rendering(&self, node: &super::builder::PassNode<'_>) -> Result<Option<vk::Extent2D>> {
        if node.kind != PassKind::Raster {
            return Ok(None);
        }
        let attachment = |a: &super::builder::Attachment,
                          layout: vk::ImageLayout|
         -> Result<(
            vk::RenderingAttachmentInfo<'static>,
            vk::Extent2D,
            vk::Format,
        )> {
            let img = self.image_of(a.resource)?;
            let (load_op, clear) = match a.load {
                super::builder::LoadOp::Clear(c) => (vk::AttachmentLoadOp::CLEAR, c.vk()),
                super::builder::LoadOp::Load => {
                    (vk::AttachmentLoadOp::LOAD, vk::ClearValue::default())
                }
                // On a CPU device a new image's pages are still unmapped; llvmpipe reads a
                // block before a partial write, mapping the shared zero page, and the write
                // that follows takes a copy-on-write fault with a TLB shoot-down of the other
                // cores. Clearing first (a valid `DontCare`) maps each page by a write.
                super::builder::LoadOp::DontCare if self.fresh[a.resource.0 as usize] => {
                    (vk::AttachmentLoadOp::CLEAR, vk::ClearValue::default())
                }
                super::builder::LoadOp::DontCare => {
                    (vk::AttachmentLoadOp::DONT_CARE, vk::ClearValue::default())
                }
            };
            let info = vk::RenderingAttachmentInfo::default()
                .image_view(img.view)
                .image_layout(layout)
                .load_op(load_op)
                .store_op(vk::AttachmentStoreOp::STORE)
                .clear_value(clear);
            Ok((info, img.desc.extent(), img.desc.format))
        };
        let mut extent = None;
        let mut colors = Vec::with_capacity(node.colors.len());
        for a in &node.colors {
            let (info, e, _) = attachment(a, vk::ImageLayout::ATTACHMENT_OPTIMAL)?;
            extent.get_or_insert(e);
            colors.push(info);
        }
        let mut depth_info = None;
        let mut stencil_info = None;
        if let Some(a) = &node.depth {
            let read_only = a.load == super::builder::LoadOp::Load
                && node.uses.iter().any(|u| {
                    u.resource == a.resource
                        && u.access == super::access::Access::DepthAttachmentReadOnly
                });
            let layout = if read_only {
                vk::ImageLayout::READ_ONLY_OPTIMAL
            } else {
                vk::ImageLayout::ATTACHMENT_OPTIMAL
            };
            let (mut info, e, fmt) = attachment(a, layout)?;
            if read_only {
                info = info.store_op(vk::AttachmentStoreOp::NONE);
            }
            extent.get_or_insert(e);
            if format::has_depth(fmt) {
                depth_info = Some(info);
            }
            if format::has_stencil(fmt) {
                stencil_info = Some(info);
            }
        }
        let extent = extent.ok_or_else(|| GraphError::NoAttachments {
            pass: node.name.clone(),
        })?;
        let area = vk::Rect2D {
            offset: vk::Offset2D::default(),
            extent,
        };
        let mut info = vk::RenderingInfo::default()
            .render_area(area)
            .layer_count(1)
            .color_attachments(&colors);
        if let Some(d) = depth_info.as_ref() {
            info = info.depth_attachment(d);
        }
        if let Some(s) = stencil_info.as_ref() {
            info = info.stencil_attachment(s);
        }
        let viewport = vk::Viewport {
            x: 0.0,
            y: 0.0,
            width: extent.width as f32,
            height: extent.height as f32,
            min_depth: 0.0,
            max_depth: 1.0,
        };
        // SAFETY: recording outside a render pass; attachments are in the declared layouts.
        unsafe {
            self.device.raw.cmd_begin_rendering(self.cmd, &info);
            self.device.raw.cmd_set_viewport(self.cmd, 0, &[viewport]);
            self.device.raw.cmd_set_scissor(self.cmd, 0, &[area]);
        }
        Ok(Some(extent))
    }

    fn record_readback(&self, id: ReadbackId, resource: usize) {
        let Physical::Image(img) = self.physical[resource] else {
            return;
        };
        let ReadbackSlot::Buffer(slot) = self.readbacks[id.0] else {
            return;
        };
        let buffer = self.pool.buffer(slot);
        let region = match self.readback_regions[id.0] {
            None => copy_region(&img.desc, format::primary_aspect(img.desc.format)),
            Some(r) => vk::BufferImageCopy::default()
                .image_subresource(vk::ImageSubresourceLayers {
                    aspect_mask: r.aspect,
                    mip_level: 0,
                    base_array_layer: 0,
                    layer_count: 1,
                })
                .image_offset(vk::Offset3D {
                    x: r.offset[0] as i32,
                    y: r.offset[1] as i32,
                    z: 0,
                })
                .image_extent(vk::Extent3D {
                    width: r.extent[0],
                    height: r.extent[1],
                    depth: 1,
                }),
        };
        // SAFETY: the image is in TRANSFER_SRC_OPTIMAL (derived barrier); the buffer fits mip 0.
        unsafe {
            self.device.raw.cmd_copy_image_to_buffer(
                self.cmd,
                img.raw,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                buffer.raw,
                &[region],
            )
        };
    }

    fn read_timings(&mut self, graph: &RenderGraph<'_>, compiled: &CompiledGraph) -> Result<()> {
        self.timings.clear();
        let count = compiled.passes.len() * 2;
        if count == 0 {
            return Ok(());
        }
        let mut stamps = vec![0u64; count];
        // SAFETY: the frame finished; the queries were written in it.
        unsafe {
            self.device.raw.get_query_pool_results(
                self.queries,
                0,
                &mut stamps,
                vk::QueryResultFlags::TYPE_64 | vk::QueryResultFlags::WAIT,
            )
        }
        .vk("vkGetQueryPoolResults")?;
        let period = f64::from(self.device.properties.limits.timestamp_period);
        for (i, pass) in compiled.passes.iter().enumerate() {
            let ticks = stamps[i * 2 + 1].saturating_sub(stamps[i * 2]);
            self.timings.push(PassTiming {
                name: graph.passes[pass.index].name.clone(),
                gpu_ms: ticks as f64 * period / 1.0e6,
            });
        }
        Ok(())
    }
}

impl Drop for GraphExecutor {
    fn drop(&mut self) {
        // SAFETY: wait for any submitted frame, then destroy what this executor created.
        unsafe {
            let _ = self.device.raw.device_wait_idle();
            self.device.raw.destroy_query_pool(self.queries, None);
            self.device
                .raw
                .destroy_command_pool(self.command_pool, None);
        }
        self.device.count_destroyed();
        if self.queries != vk::QueryPool::null() {
            self.device.count_destroyed();
        }
    }
}

/// "the frame of 3 passes (a, b, c)": what a submission or wait error names, since the GPU
/// does not say which pass of a command buffer failed.
fn frame_description(graph: &RenderGraph<'_>, compiled: &CompiledGraph) -> String {
    let names: Vec<&str> = compiled
        .passes
        .iter()
        .map(|p| graph.pass_name(p.index))
        .collect();
    format!("the frame of {} passes ({})", names.len(), names.join(", "))
}

/// Bytes of a region readback, or `None` when the region or aspect does not fit the image.
pub(crate) fn readback_region_size(desc: &ImageDesc, r: &ReadbackRegion) -> Option<u64> {
    let inside = r.extent[0] > 0
        && r.extent[1] > 0
        && r.offset[0].checked_add(r.extent[0])? <= desc.width
        && r.offset[1].checked_add(r.extent[1])? <= desc.height;
    let texel = format::aspect_texel_size(desc.format, r.aspect)?;
    inside.then(|| u64::from(texel) * u64::from(r.extent[0]) * u64::from(r.extent[1]))
}
