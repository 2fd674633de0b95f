//! The logical device: queue, allocator, debug names, object and memory counters, memory
//! limits, one-shot submissions.

use crate::budget::{query_limits, MemoryLimits};
use crate::error::{CoreError, Result, VkContext};
use crate::instance::{create_instance, load_entry, InstanceParts};
use crate::physical::{choose, inspect, DeviceSelector, REQUIRED_EXTENSIONS};
use crate::pipeline::{PipelineCache, PipelineCacheDir};
use crate::validation::ValidationLog;
use ash::vk;
use gpu_allocator::vulkan::{Allocator, AllocatorCreateDesc};
use std::ffi::CString;
use std::mem::ManuallyDrop;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};

/// Environment variable that turns validation on (`1`) or off (`0`).
pub const ENV_VALIDATION: &str = "SUMI_VALIDATION";
/// Environment variable that forces a device: an index or a name fragment (`llvmpipe`).
pub const ENV_DEVICE: &str = "SUMI_DEVICE";

/// How to create a [`Device`].
#[derive(Debug, Clone, Default)]
pub struct DeviceOptions {
    /// Validation layer + synchronization validation. `None`: the `SUMI_VALIDATION` env var,
    /// else on in debug builds and off in release builds.
    pub validation: Option<bool>,
    /// Which device. `None`: the `SUMI_DEVICE` env var, else [`DeviceSelector::Auto`].
    pub selector: Option<DeviceSelector>,
    /// Where the persistent pipeline cache lives (default: from the environment, see
    /// [`PipelineCacheDir::FromEnv`]).
    pub pipeline_cache: PipelineCacheDir,
}

impl DeviceOptions {
    /// Options with validation forced on and no persistent pipeline cache (what tests use:
    /// they never read or write the user's cache folder unless they name a folder).
    pub fn validated() -> Self {
        DeviceOptions {
            validation: Some(true),
            selector: None,
            pipeline_cache: PipelineCacheDir::Off,
        }
    }

    fn resolved_validation(&self) -> bool {
        self.validation
            .unwrap_or_else(|| match std::env::var(ENV_VALIDATION) {
                Ok(v) => !matches!(v.trim(), "0" | "false" | "off" | "no"),
                Err(_) => cfg!(debug_assertions),
            })
    }

    fn resolved_selector(&self) -> DeviceSelector {
        self.selector.clone().unwrap_or_else(|| {
            std::env::var(ENV_DEVICE)
                .map(|v| DeviceSelector::parse(&v))
                .unwrap_or_default()
        })
    }
}

/// A Vulkan device that a host program created and hands to sumi.
///
/// The device must be Vulkan 1.3 with `dynamicRendering`, `synchronization2` and
/// `maintenance4` (compute shaders declare their workgroup size with `LocalSizeId`) enabled
/// and the `VK_KHR_push_descriptor` extension enabled. sumi never destroys these handles.
pub struct ExternalDevice {
    /// The loader entry the host used.
    pub entry: ash::Entry,
    /// The host's instance.
    pub instance: ash::Instance,
    /// The physical device behind `device`.
    pub physical: vk::PhysicalDevice,
    /// The host's logical device.
    pub device: ash::Device,
    /// A queue family with graphics and compute.
    pub queue_family: u32,
    /// A queue of that family that sumi may submit to (externally synchronised by the host).
    pub queue: vk::Queue,
    /// Whether the host enabled `VK_EXT_debug_utils` on the instance; sumi then names its
    /// objects and labels its passes, otherwise it does neither.
    pub debug_utils: bool,
}

/// Everything behind a [`Device`]; resources keep an `Arc` of it so they can destroy themselves.
pub struct DeviceShared {
    instance_parts: InstanceParts,
    owns_device: bool,
    /// The physical device.
    pub physical: vk::PhysicalDevice,
    /// Its properties.
    pub properties: vk::PhysicalDeviceProperties,
    /// The device name.
    pub name: String,
    /// The logical device.
    pub raw: ash::Device,
    /// The queue family sumi submits to.
    pub queue_family: u32,
    /// The queue sumi submits to.
    pub queue: vk::Queue,
    /// `VK_KHR_push_descriptor` functions.
    pub push_descriptor: ash::khr::push_descriptor::Device,
    debug_utils: Option<ash::ext::debug_utils::Device>,
    allocator: ManuallyDrop<Mutex<Allocator>>,
    log: Arc<ValidationLog>,
    created: AtomicU64,
    destroyed: AtomicU64,
    allocated: AtomicU64,
    memory_budget_ext: bool,
    heap_bytes: u64,
    one_shot_pool: Mutex<vk::CommandPool>,
    queue_lock: Mutex<()>,
    pipeline_cache: PipelineCache,
}

/// A handle to the device. Cheap to clone.
#[derive(Clone)]
pub struct Device {
    shared: Arc<DeviceShared>,
}

impl std::ops::Deref for Device {
    type Target = DeviceShared;
    fn deref(&self) -> &DeviceShared {
        &self.shared
    }
}

impl Device {
    /// Creates an instance and a device as `options` say.
    pub fn new(options: &DeviceOptions) -> Result<Device> {
        let validation = options.resolved_validation();
        let log = Arc::new(ValidationLog::default());
        let entry = load_entry()?;
        let mut parts = create_instance(entry, c"sumi", validation, &log)?;
        match Self::create_logical(&parts, &options.resolved_selector()) {
            Ok((physical, family, raw)) => {
                let queue = (family, None);
                Self::assemble(
                    parts,
                    true,
                    physical,
                    raw,
                    queue,
                    log,
                    &options.pipeline_cache,
                )
            }
            Err(e) => {
                // SAFETY: the instance has no children yet.
                unsafe { parts.destroy() };
                Err(e)
            }
        }
    }

    /// Wraps a device that the host created. Validation is whatever the host enabled (its
    /// messages go to the host's messenger, not to [`DeviceShared::validation_log`]).
    /// sumi cannot query which features the host enabled; using a device without the ones
    /// listed on [`ExternalDevice`] is undefined behaviour reported by the host's layer.
    /// sumi's pipelines share an in-memory pipeline cache that is not persisted (the host
    /// owns its cache policy).
    pub fn from_external(external: ExternalDevice) -> Result<Device> {
        let debug_utils = external.debug_utils.then(|| crate::instance::DebugUtils {
            loader: ash::ext::debug_utils::Instance::new(&external.entry, &external.instance),
            messenger: vk::DebugUtilsMessengerEXT::null(),
        });
        let parts = InstanceParts {
            entry: external.entry,
            instance: external.instance,
            debug_utils,
            validation: false,
        };
        let log = Arc::new(ValidationLog::default());
        Self::assemble(
            parts,
            false,
            external.physical,
            external.device,
            (external.queue_family, Some(external.queue)),
            log,
            &PipelineCacheDir::Off,
        )
    }

    fn create_logical(
        parts: &InstanceParts,
        selector: &DeviceSelector,
    ) -> Result<(vk::PhysicalDevice, u32, ash::Device)> {
        let instance = &parts.instance;
        // SAFETY: plain enumeration call.
        let physicals =
            unsafe { instance.enumerate_physical_devices() }.vk("vkEnumeratePhysicalDevices")?;
        let candidates = physicals
            .iter()
            .map(|&p| inspect(instance, p))
            .collect::<Result<Vec<_>>>()?;
        let index = choose(&candidates, selector)?;
        let physical = physicals[index];
        let family = candidates[index]
            .suitability
            .clone()
            .map_err(CoreError::NoDevice)?;
        let mut supported13 = vk::PhysicalDeviceVulkan13Features::default();
        let mut supported = vk::PhysicalDeviceFeatures2::default().push_next(&mut supported13);
        // SAFETY: `physical` comes from this instance.
        unsafe { instance.get_physical_device_features2(physical, &mut supported) };
        let base = vk::PhysicalDeviceFeatures::default()
            .sampler_anisotropy(supported.features.sampler_anisotropy == vk::TRUE)
            .independent_blend(supported.features.independent_blend == vk::TRUE);
        let mut f12 = vk::PhysicalDeviceVulkan12Features::default().host_query_reset(true);
        let mut f13 = vk::PhysicalDeviceVulkan13Features::default()
            .dynamic_rendering(true)
            .synchronization2(true)
            .maintenance4(supported13.maintenance4 == vk::TRUE);
        let priorities = [1.0];
        let queues = [vk::DeviceQueueCreateInfo::default()
            .queue_family_index(family)
            .queue_priorities(&priorities)];
        let extensions: Vec<_> = REQUIRED_EXTENSIONS.iter().map(|e| e.as_ptr()).collect();
        let info = vk::DeviceCreateInfo::default()
            .queue_create_infos(&queues)
            .enabled_extension_names(&extensions)
            .enabled_features(&base)
            .push_next(&mut f12)
            .push_next(&mut f13);
        // SAFETY: all pointers refer to locals alive during the call.
        let raw = unsafe { instance.create_device(physical, &info, None) }.vk("vkCreateDevice")?;
        tracing::info!("Vulkan device: {}", candidates[index].name);
        Ok((physical, family, raw))
    }

    fn assemble(
        instance_parts: InstanceParts,
        owns_device: bool,
        physical: vk::PhysicalDevice,
        raw: ash::Device,
        (queue_family, queue): (u32, Option<vk::Queue>),
        log: Arc<ValidationLog>,
        cache_dir: &PipelineCacheDir,
    ) -> Result<Device> {
        let instance = &instance_parts.instance;
        // SAFETY: `physical` comes from this instance.
        let properties = unsafe { instance.get_physical_device_properties(physical) };
        let name = properties
            .device_name_as_c_str()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        // SAFETY: the family was requested at device creation.
        let queue = queue.unwrap_or_else(|| unsafe { raw.get_device_queue(queue_family, 0) });
        let push_descriptor = ash::khr::push_descriptor::Device::new(instance, &raw);
        // SAFETY: `physical` comes from this instance.
        let memory_budget_ext = unsafe { instance.enumerate_device_extension_properties(physical) }
            .unwrap_or_default()
            .iter()
            .any(|e| e.extension_name_as_c_str().ok() == Some(ash::ext::memory_budget::NAME));
        let debug_utils = instance_parts
            .debug_utils
            .as_ref()
            .map(|_| ash::ext::debug_utils::Device::new(instance, &raw));
        let allocator = Allocator::new(&AllocatorCreateDesc {
            instance: instance.clone(),
            device: raw.clone(),
            physical_device: physical,
            debug_settings: Default::default(),
            buffer_device_address: false,
            allocation_sizes: Default::default(),
        })
        .map_err(|e| CoreError::Allocation {
            name: "allocator".into(),
            reason: e.to_string(),
        })?;
        let heap_bytes = query_limits(instance, physical, &properties, false).heap_bytes;
        let pool_info = vk::CommandPoolCreateInfo::default()
            .queue_family_index(queue_family)
            .flags(vk::CommandPoolCreateFlags::TRANSIENT);
        // SAFETY: valid device and family.
        let pool =
            unsafe { raw.create_command_pool(&pool_info, None) }.vk("vkCreateCommandPool")?;
        let pipeline_cache = PipelineCache::new(&raw, &properties, cache_dir);
        let device = Device {
            shared: Arc::new(DeviceShared {
                instance_parts,
                owns_device,
                physical,
                properties,
                name,
                raw,
                queue_family,
                queue,
                push_descriptor,
                debug_utils,
                allocator: ManuallyDrop::new(Mutex::new(allocator)),
                log,
                created: AtomicU64::new(0),
                destroyed: AtomicU64::new(0),
                allocated: AtomicU64::new(0),
                memory_budget_ext,
                heap_bytes,
                one_shot_pool: Mutex::new(pool),
                queue_lock: Mutex::new(()),
                pipeline_cache,
            }),
        };
        device.set_name(pool, "sumi one-shot command pool");
        Ok(device)
    }

    /// Every physical device of this instance, as device selection saw it.
    pub fn candidates(&self) -> Result<Vec<crate::physical::Candidate>> {
        let instance = self.instance();
        // SAFETY: plain enumeration call.
        let physicals =
            unsafe { instance.enumerate_physical_devices() }.vk("vkEnumeratePhysicalDevices")?;
        physicals.iter().map(|&p| inspect(instance, p)).collect()
    }

    /// The shared state, for resources that must outlive borrows of the device.
    pub fn shared(&self) -> &Arc<DeviceShared> {
        &self.shared
    }

    /// Records commands with `record` into a fresh command buffer, submits them and waits.
    /// For uploads and tests; frames go through the render graph.
    pub fn one_shot(&self, record: impl FnOnce(vk::CommandBuffer)) -> Result<()> {
        let guard = self.one_shot_pool.lock().unwrap_or_else(|p| p.into_inner());
        let pool = *guard;
        let info = vk::CommandBufferAllocateInfo::default()
            .command_pool(pool)
            .level(vk::CommandBufferLevel::PRIMARY)
            .command_buffer_count(1);
        // SAFETY: valid pool; the pool mutex serialises use of the pool.
        let cmd =
            unsafe { self.raw.allocate_command_buffers(&info) }.vk("vkAllocateCommandBuffers")?[0];
        self.set_name(cmd, "one-shot command buffer");
        let result = self.submit_and_wait(cmd, record);
        // SAFETY: the submission finished (or never started).
        unsafe { self.raw.free_command_buffers(pool, &[cmd]) };
        drop(guard);
        result
    }

    fn submit_and_wait(
        &self,
        cmd: vk::CommandBuffer,
        record: impl FnOnce(vk::CommandBuffer),
    ) -> Result<()> {
        let begin = vk::CommandBufferBeginInfo::default()
            .flags(vk::CommandBufferUsageFlags::ONE_TIME_SUBMIT);
        // SAFETY: fresh command buffer.
        unsafe { self.raw.begin_command_buffer(cmd, &begin) }.vk("vkBeginCommandBuffer")?;
        record(cmd);
        // SAFETY: recording.
        unsafe { self.raw.end_command_buffer(cmd) }.vk("vkEndCommandBuffer")?;
        let fence = crate::sync::Fence::new(self, "one-shot fence")?;
        self.submit(cmd, fence.raw)?;
        fence.wait()
    }

    /// Submits one command buffer to sumi's queue, signalling `fence`.
    pub fn submit(&self, cmd: vk::CommandBuffer, fence: vk::Fence) -> Result<()> {
        let cmds = [vk::CommandBufferSubmitInfo::default().command_buffer(cmd)];
        let submit = [vk::SubmitInfo2::default().command_buffer_infos(&cmds)];
        let _queue = self.queue_lock.lock().unwrap_or_else(|p| p.into_inner());
        // SAFETY: the command buffer is executable; the lock serialises use of the queue.
        unsafe { self.raw.queue_submit2(self.queue, &submit, fence) }.vk("vkQueueSubmit2")
    }
}

impl DeviceShared {
    /// The Vulkan loader entry (kept loaded for the device's lifetime).
    pub fn entry(&self) -> &ash::Entry {
        &self.instance_parts.entry
    }

    /// The Vulkan instance.
    pub fn instance(&self) -> &ash::Instance {
        &self.instance_parts.instance
    }

    /// Whether the validation layer is on for this device.
    pub fn validation_enabled(&self) -> bool {
        self.instance_parts.validation
    }

    /// The validation messages of this device (empty when validation is off).
    pub fn validation_log(&self) -> &Arc<ValidationLog> {
        &self.log
    }

    /// Number of Vulkan objects sumi has created on this device so far.
    pub fn objects_created(&self) -> u64 {
        self.created.load(Ordering::Relaxed)
    }

    /// Counts one created Vulkan object (every `vkCreate*` in sumi calls this).
    pub(crate) fn count_created(&self) {
        self.created.fetch_add(1, Ordering::Relaxed);
    }

    /// Number of Vulkan objects sumi has destroyed on this device so far.
    pub fn objects_destroyed(&self) -> u64 {
        self.destroyed.load(Ordering::Relaxed)
    }

    /// Number of Vulkan objects sumi created on this device and has not destroyed yet.
    pub fn objects_live(&self) -> u64 {
        self.objects_created()
            .saturating_sub(self.objects_destroyed())
    }

    /// Counts one destroyed Vulkan object (every `vkDestroy*` of a counted object calls this).
    pub(crate) fn count_destroyed(&self) {
        self.destroyed.fetch_add(1, Ordering::Relaxed);
    }

    /// Bytes of device memory sumi's images and buffers hold now (their allocations' sizes).
    pub fn allocated_bytes(&self) -> u64 {
        self.allocated.load(Ordering::Relaxed)
    }

    /// Counts `bytes` of memory bound to a new image or buffer.
    pub(crate) fn count_allocated(&self, bytes: u64) {
        self.allocated.fetch_add(bytes, Ordering::Relaxed);
    }

    /// Counts `bytes` of memory freed with an image or buffer.
    pub(crate) fn count_freed(&self, bytes: u64) {
        self.allocated.fetch_sub(bytes, Ordering::Relaxed);
    }

    /// The device's largest image side and device-local heap, and the heap's budget for
    /// this process where the device has `VK_EXT_memory_budget` (read now: it changes).
    pub fn memory_limits(&self) -> MemoryLimits {
        query_limits(
            self.instance(),
            self.physical,
            &self.properties,
            self.memory_budget_ext,
        )
    }

    /// Size of the largest device-local heap, in bytes (read once at device creation).
    pub fn memory_heap_bytes(&self) -> u64 {
        self.heap_bytes
    }

    /// gpu-allocator's figures: bytes allocated and bytes of the memory blocks it holds.
    pub fn allocator_totals(&self) -> (u64, u64) {
        let report = self.allocator().generate_report();
        (report.total_allocated_bytes, report.total_capacity_bytes)
    }

    /// Gives a Vulkan object a debug name (shown in validation messages and tools).
    pub fn set_name<H: vk::Handle>(&self, handle: H, name: &str) {
        let Some(du) = &self.debug_utils else { return };
        let Ok(name) = CString::new(name) else { return };
        let info = vk::DebugUtilsObjectNameInfoEXT::default()
            .object_handle(handle)
            .object_name(&name);
        // SAFETY: the handle belongs to this device. A failure to name is harmless.
        let _ = unsafe { du.set_debug_utils_object_name(&info) };
    }

    /// Opens a debug label region in `cmd`.
    pub fn begin_label(&self, cmd: vk::CommandBuffer, name: &str) {
        let Some(du) = &self.debug_utils else { return };
        let Ok(name) = CString::new(name) else { return };
        let label = vk::DebugUtilsLabelEXT::default().label_name(&name);
        // SAFETY: `cmd` is recording.
        unsafe { du.cmd_begin_debug_utils_label(cmd, &label) };
    }

    /// Closes the label region opened by [`DeviceShared::begin_label`].
    pub fn end_label(&self, cmd: vk::CommandBuffer) {
        if let Some(du) = &self.debug_utils {
            // SAFETY: `cmd` is recording with an open label.
            unsafe { du.cmd_end_debug_utils_label(cmd) };
        }
    }

    /// The pipeline cache every pipeline is created with (may be the null handle).
    pub(crate) fn pipeline_cache(&self) -> vk::PipelineCache {
        self.pipeline_cache.raw()
    }

    /// The file the pipeline cache is read from and saved to when the device is destroyed
    /// (`None`: not persisted).
    pub fn pipeline_cache_path(&self) -> Option<&std::path::Path> {
        self.pipeline_cache.path()
    }

    /// The memory allocator.
    pub(crate) fn allocator(&self) -> MutexGuard<'_, Allocator> {
        self.allocator.lock().unwrap_or_else(|p| p.into_inner())
    }
}

impl Drop for DeviceShared {
    fn drop(&mut self) {
        // SAFETY: this is the last reference; every resource holding an Arc is gone, so
        // nothing else uses the device. Children go before the device, the device before
        // the instance.
        unsafe {
            let _ = self.raw.device_wait_idle();
            let pool = *self
                .one_shot_pool
                .get_mut()
                .unwrap_or_else(|p| p.into_inner());
            self.raw.destroy_command_pool(pool, None);
            self.pipeline_cache.save_and_destroy(&self.raw);
            ManuallyDrop::drop(&mut self.allocator);
            if self.owns_device {
                self.raw.destroy_device(None);
                self.instance_parts.destroy();
            }
        }
    }
}
