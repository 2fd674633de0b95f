//! sumi as a renderer backend inside a host engine: the host creates its own Vulkan
//! instance (with the validation layer and its own messenger), device, queue and a colour
//! image; sumi renders a model on that device straight into the host's image; the host
//! copies the image out with its own commands and destroys everything it created.
//!
//! `cargo run --release --example host_engine -- MODEL.glb out.png`
//! (the integration test `tests/host_engine.rs` runs the same code).
#![allow(dead_code)]

use anyhow::{Context, Result};
use std::ffi::c_void;
use std::sync::atomic::{AtomicU32, Ordering};
use sumi::core::graph::{Access, ExternalState};
use sumi::core::{ash, vk, Device, ExternalDevice};
use sumi::gbuffer::camera::View;
use sumi::gbuffer::scene::Scene;
use sumi::{FrameRequest, HostImage, Renderer};

/// Validation messages (warnings and errors) the host's messenger saw.
pub static HOST_VALIDATION_MESSAGES: AtomicU32 = AtomicU32::new(0);

unsafe extern "system" fn count_messages(
    severity: vk::DebugUtilsMessageSeverityFlagsEXT,
    _types: vk::DebugUtilsMessageTypeFlagsEXT,
    data: *const vk::DebugUtilsMessengerCallbackDataEXT<'_>,
    _user: *mut c_void,
) -> vk::Bool32 {
    if severity.intersects(
        vk::DebugUtilsMessageSeverityFlagsEXT::WARNING
            | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR,
    ) {
        HOST_VALIDATION_MESSAGES.fetch_add(1, Ordering::SeqCst);
        // SAFETY: the layer passes a valid callback data pointer with a C string message.
        if let Some(message) =
            unsafe { data.as_ref() }.and_then(|d| unsafe { d.message_as_c_str() })
        {
            eprintln!("host validation: {}", message.to_string_lossy());
        }
    }
    vk::FALSE
}

/// Everything the host engine owns.
pub struct Host {
    entry: ash::Entry,
    instance: ash::Instance,
    debug: ash::ext::debug_utils::Instance,
    messenger: vk::DebugUtilsMessengerEXT,
    physical: vk::PhysicalDevice,
    device: ash::Device,
    family: u32,
    queue: vk::Queue,
}

impl Host {
    /// Creates the host's instance (validation on) and device (the features sumi needs).
    pub fn new() -> Result<Host> {
        // SAFETY: loading the system Vulkan loader.
        let entry = unsafe { ash::Entry::load() }.context("loading libvulkan")?;
        let app = vk::ApplicationInfo::default().api_version(vk::API_VERSION_1_3);
        let layers = [c"VK_LAYER_KHRONOS_validation".as_ptr()];
        let extensions = [ash::ext::debug_utils::NAME.as_ptr()];
        let enables = [vk::ValidationFeatureEnableEXT::SYNCHRONIZATION_VALIDATION];
        let mut features =
            vk::ValidationFeaturesEXT::default().enabled_validation_features(&enables);
        let info = vk::InstanceCreateInfo::default()
            .application_info(&app)
            .enabled_layer_names(&layers)
            .enabled_extension_names(&extensions)
            .push_next(&mut features);
        // SAFETY: valid create info.
        let instance = unsafe { entry.create_instance(&info, None) }.context("host instance")?;
        let debug = ash::ext::debug_utils::Instance::new(&entry, &instance);
        let messenger_info = vk::DebugUtilsMessengerCreateInfoEXT::default()
            .message_severity(
                vk::DebugUtilsMessageSeverityFlagsEXT::WARNING
                    | vk::DebugUtilsMessageSeverityFlagsEXT::ERROR,
            )
            .message_type(
                vk::DebugUtilsMessageTypeFlagsEXT::GENERAL
                    | vk::DebugUtilsMessageTypeFlagsEXT::VALIDATION
                    | vk::DebugUtilsMessageTypeFlagsEXT::PERFORMANCE,
            )
            .pfn_user_callback(Some(count_messages));
        // SAFETY: valid create info; the callback is a plain function.
        let messenger = unsafe { debug.create_debug_utils_messenger(&messenger_info, None) }?;
        // SAFETY: plain enumeration.
        let physical = *unsafe { instance.enumerate_physical_devices() }?
            .first()
            .context("no Vulkan device")?;
        // SAFETY: valid physical device.
        let families = unsafe { instance.get_physical_device_queue_family_properties(physical) };
        let family = families
            .iter()
            .position(|f| {
                f.queue_flags
                    .contains(vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE)
            })
            .context("no graphics+compute queue")? as u32;
        let priorities = [1.0];
        let queues = [vk::DeviceQueueCreateInfo::default()
            .queue_family_index(family)
            .queue_priorities(&priorities)];
        let device_extensions = [ash::khr::push_descriptor::NAME.as_ptr()];
        let mut f13 = vk::PhysicalDeviceVulkan13Features::default()
            .dynamic_rendering(true)
            .synchronization2(true)
            .maintenance4(true);
        let info = vk::DeviceCreateInfo::default()
            .queue_create_infos(&queues)
            .enabled_extension_names(&device_extensions)
            .push_next(&mut f13);
        // SAFETY: valid create info.
        let device = unsafe { instance.create_device(physical, &info, None) }?;
        // SAFETY: the family has one queue.
        let queue = unsafe { device.get_device_queue(family, 0) };
        Ok(Host {
            entry,
            instance,
            debug,
            messenger,
            physical,
            device,
            family,
            queue,
        })
    }

    /// sumi on the host's device.
    pub fn sumi_device(&self) -> Result<Device> {
        Ok(Device::from_external(ExternalDevice {
            entry: self.entry.clone(),
            instance: self.instance.clone(),
            physical: self.physical,
            device: self.device.clone(),
            queue_family: self.family,
            queue: self.queue,
            debug_utils: true,
        })?)
    }
}

/// A host-owned RGBA8 sRGB colour image with its memory and view.
pub struct HostTarget {
    image: vk::Image,
    memory: vk::DeviceMemory,
    view: vk::ImageView,
    width: u32,
    height: u32,
}

const FORMAT: vk::Format = vk::Format::R8G8B8A8_SRGB;
/// A typical engine render target: drawn into, copied from.
const USAGE: vk::ImageUsageFlags = vk::ImageUsageFlags::from_raw(
    vk::ImageUsageFlags::COLOR_ATTACHMENT.as_raw()
        | vk::ImageUsageFlags::TRANSFER_DST.as_raw()
        | vk::ImageUsageFlags::TRANSFER_SRC.as_raw(),
);

impl HostTarget {
    /// Creates the image (transfer destination and source) on the host's device.
    pub fn new(host: &Host, width: u32, height: u32) -> Result<HostTarget> {
        let info = vk::ImageCreateInfo::default()
            .image_type(vk::ImageType::TYPE_2D)
            .format(FORMAT)
            .extent(vk::Extent3D {
                width,
                height,
                depth: 1,
            })
            .mip_levels(1)
            .array_layers(1)
            .samples(vk::SampleCountFlags::TYPE_1)
            .tiling(vk::ImageTiling::OPTIMAL)
            .usage(USAGE)
            .initial_layout(vk::ImageLayout::UNDEFINED);
        // SAFETY: valid create info on the host's device.
        let image = unsafe { host.device.create_image(&info, None) }?;
        // SAFETY: image just created.
        let req = unsafe { host.device.get_image_memory_requirements(image) };
        // SAFETY: valid physical device.
        let props = unsafe {
            host.instance
                .get_physical_device_memory_properties(host.physical)
        };
        let type_index = (0..props.memory_type_count)
            .find(|&i| req.memory_type_bits & (1 << i) != 0)
            .context("no memory type")?;
        let alloc = vk::MemoryAllocateInfo::default()
            .allocation_size(req.size)
            .memory_type_index(type_index);
        // SAFETY: valid allocation info; bound right after.
        let memory = unsafe { host.device.allocate_memory(&alloc, None) }?;
        // SAFETY: fresh memory of the required size.
        unsafe { host.device.bind_image_memory(image, memory, 0) }?;
        let view_info = vk::ImageViewCreateInfo::default()
            .image(image)
            .view_type(vk::ImageViewType::TYPE_2D)
            .format(FORMAT)
            .subresource_range(vk::ImageSubresourceRange {
                aspect_mask: vk::ImageAspectFlags::COLOR,
                base_mip_level: 0,
                level_count: 1,
                base_array_layer: 0,
                layer_count: 1,
            });
        // SAFETY: valid image and view info.
        let view = unsafe { host.device.create_image_view(&view_info, None) }?;
        Ok(HostTarget {
            image,
            memory,
            view,
            width,
            height,
        })
    }

    /// How sumi sees it: undefined before the frame, left as a transfer source.
    pub fn as_host_image(&self) -> HostImage {
        HostImage {
            image: self.image,
            view: self.view,
            format: FORMAT,
            width: self.width,
            height: self.height,
            usage: USAGE,
            before: ExternalState::UNDEFINED,
            after: ExternalState::after(Access::TransferSrc),
        }
    }

    /// The host copies its image to memory with its own command buffer (the image is in
    /// `TRANSFER_SRC_OPTIMAL`, as the frame left it).
    pub fn read(&self, host: &Host) -> Result<Vec<u8>> {
        let d = &host.device;
        let size = u64::from(self.width) * u64::from(self.height) * 4;
        let buffer_info = vk::BufferCreateInfo::default()
            .size(size)
            .usage(vk::BufferUsageFlags::TRANSFER_DST);
        // SAFETY: the calls below use the objects they create, in order, on the host device.
        unsafe {
            let buffer = d.create_buffer(&buffer_info, None)?;
            let req = d.get_buffer_memory_requirements(buffer);
            let props = host
                .instance
                .get_physical_device_memory_properties(host.physical);
            let visible =
                vk::MemoryPropertyFlags::HOST_VISIBLE | vk::MemoryPropertyFlags::HOST_COHERENT;
            let type_index = (0..props.memory_type_count)
                .find(|&i| {
                    req.memory_type_bits & (1 << i) != 0
                        && props.memory_types[i as usize]
                            .property_flags
                            .contains(visible)
                })
                .context("no host-visible memory")?;
            let memory = d.allocate_memory(
                &vk::MemoryAllocateInfo::default()
                    .allocation_size(req.size)
                    .memory_type_index(type_index),
                None,
            )?;
            d.bind_buffer_memory(buffer, memory, 0)?;
            let pool = d.create_command_pool(
                &vk::CommandPoolCreateInfo::default().queue_family_index(host.family),
                None,
            )?;
            let cmd = d.allocate_command_buffers(
                &vk::CommandBufferAllocateInfo::default()
                    .command_pool(pool)
                    .level(vk::CommandBufferLevel::PRIMARY)
                    .command_buffer_count(1),
            )?[0];
            d.begin_command_buffer(cmd, &vk::CommandBufferBeginInfo::default())?;
            let region = vk::BufferImageCopy::default()
                .image_subresource(vk::ImageSubresourceLayers {
                    aspect_mask: vk::ImageAspectFlags::COLOR,
                    mip_level: 0,
                    base_array_layer: 0,
                    layer_count: 1,
                })
                .image_extent(vk::Extent3D {
                    width: self.width,
                    height: self.height,
                    depth: 1,
                });
            d.cmd_copy_image_to_buffer(
                cmd,
                self.image,
                vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                buffer,
                &[region],
            );
            let to_host = vk::MemoryBarrier2::default()
                .src_stage_mask(vk::PipelineStageFlags2::COPY)
                .src_access_mask(vk::AccessFlags2::TRANSFER_WRITE)
                .dst_stage_mask(vk::PipelineStageFlags2::HOST)
                .dst_access_mask(vk::AccessFlags2::HOST_READ);
            d.cmd_pipeline_barrier2(
                cmd,
                &vk::DependencyInfo::default().memory_barriers(&[to_host]),
            );
            d.end_command_buffer(cmd)?;
            let cmds = [cmd];
            d.queue_submit(
                host.queue,
                &[vk::SubmitInfo::default().command_buffers(&cmds)],
                vk::Fence::null(),
            )?;
            d.queue_wait_idle(host.queue)?;
            let ptr = d.map_memory(memory, 0, size, vk::MemoryMapFlags::empty())?;
            let bytes = std::slice::from_raw_parts(ptr.cast::<u8>(), size as usize).to_vec();
            d.unmap_memory(memory);
            d.destroy_command_pool(pool, None);
            d.destroy_buffer(buffer, None);
            d.free_memory(memory, None);
            Ok(bytes)
        }
    }

    /// Destroys the image.
    pub fn destroy(self, host: &Host) {
        // SAFETY: the GPU is idle (read waited); the objects belong to the host device.
        unsafe {
            host.device.destroy_image_view(self.view, None);
            host.device.destroy_image(self.image, None);
            host.device.free_memory(self.memory, None);
        }
    }
}

impl Drop for Host {
    fn drop(&mut self) {
        // SAFETY: sumi's objects are gone (its Device was dropped first); the host destroys
        // what it created, device before instance.
        unsafe {
            let _ = self.device.device_wait_idle();
            self.device.destroy_device(None);
            self.debug
                .destroy_debug_utils_messenger(self.messenger, None);
            self.instance.destroy_instance(None);
        }
    }
}

/// Renders `scene` into a fresh host image of `width` x `height` and returns its RGBA8
/// sRGB bytes, with everything sumi created already destroyed.
pub fn render_on_host(
    host: &Host,
    scene: Scene,
    view: &View,
    width: u32,
    height: u32,
) -> Result<Vec<u8>> {
    let target = HostTarget::new(host, width, height)?;
    {
        let device = host.sumi_device()?;
        let mut renderer = Renderer::new(&device, scene)?;
        renderer.set_view(view)?;
        renderer.set_lights(&sumi::toon::LightRig::key_fill_rim())?;
        renderer.render_into(&FrameRequest::new(width, height), &target.as_host_image())?;
    }
    let pixels = target.read(host)?;
    target.destroy(host);
    Ok(pixels)
}

fn main() -> Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let (Some(model), Some(out)) = (args.get(1), args.get(2)) else {
        anyhow::bail!("usage: host_engine MODEL OUT.png");
    };
    let scene = sumi::gbuffer::scene::load(model.as_ref(), None, &Default::default())?;
    let (w, h) = (960, 540);
    let view = View::framing(&scene.bounds, 0.0, 0.0, 35f32.to_radians(), 1.05, w, h);
    let host = Host::new()?;
    let pixels = render_on_host(&host, scene, &view, w, h)?;
    image::save_buffer(out, &pixels, w, h, image::ExtendedColorType::Rgba8)?;
    println!(
        "rendered {model} into the host's image and saved {out}; host validation messages: {}",
        HOST_VALIDATION_MESSAGES.load(Ordering::SeqCst)
    );
    Ok(())
}
