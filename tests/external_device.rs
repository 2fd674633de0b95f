//! A host program creates its own Vulkan instance and device, hands them to sumi, renders
//! the demo graph, and destroys its device itself afterwards.

use sumi_core::ash;
use sumi_core::demo::DemoGraph;
use sumi_core::graph::{GraphExecutor, RenderGraph};
use sumi_core::{vk, Device, ExternalDevice};

struct Host {
    entry: ash::Entry,
    instance: ash::Instance,
    physical: vk::PhysicalDevice,
    device: ash::Device,
    family: u32,
}

fn host_device() -> Host {
    // SAFETY: loading the system Vulkan loader.
    let entry = unsafe { ash::Entry::load() }.expect("libvulkan");
    let app = vk::ApplicationInfo::default().api_version(vk::API_VERSION_1_3);
    // SAFETY: valid create info.
    let instance = unsafe {
        entry.create_instance(
            &vk::InstanceCreateInfo::default().application_info(&app),
            None,
        )
    }
    .unwrap();
    // SAFETY: plain enumeration.
    let physical = unsafe { instance.enumerate_physical_devices() }.unwrap()[0];
    // SAFETY: valid physical device.
    let families = unsafe { instance.get_physical_device_queue_family_properties(physical) };
    let family = families
        .iter()
        .position(|f| {
            f.queue_flags
                .contains(vk::QueueFlags::GRAPHICS | vk::QueueFlags::COMPUTE)
        })
        .unwrap() as u32;
    let priorities = [1.0];
    let queues = [vk::DeviceQueueCreateInfo::default()
        .queue_family_index(family)
        .queue_priorities(&priorities)];
    let extensions = [ash::khr::push_descriptor::NAME.as_ptr()];
    let mut f13 = vk::PhysicalDeviceVulkan13Features::default()
        .dynamic_rendering(true)
        .synchronization2(true)
        .maintenance4(true);
    let info = vk::DeviceCreateInfo::default()
        .queue_create_infos(&queues)
        .enabled_extension_names(&extensions)
        .push_next(&mut f13);
    // SAFETY: valid create info.
    let device = unsafe { instance.create_device(physical, &info, None) }.unwrap();
    Host {
        entry,
        instance,
        physical,
        device,
        family,
    }
}

#[test]
fn sumi_renders_on_a_device_the_host_owns() {
    let host = host_device();
    // SAFETY: the family was created with one queue.
    let queue = unsafe { host.device.get_device_queue(host.family, 0) };
    let sumi = Device::from_external(ExternalDevice {
        entry: host.entry.clone(),
        instance: host.instance.clone(),
        physical: host.physical,
        device: host.device.clone(),
        queue_family: host.family,
        queue,
        debug_utils: false,
    })
    .unwrap();
    let demo = DemoGraph::new(&sumi).unwrap();
    let mut executor = GraphExecutor::new(&sumi).unwrap();
    let mut graph = RenderGraph::new();
    let outputs = demo.add_to(&mut graph, 48, 32).unwrap();
    let id = graph.readback(&outputs.output);
    let frame = executor.run(graph).unwrap();
    let expected = DemoGraph::expected(48, 32);
    for (got, want) in frame.readback(id).chunks_exact(4).zip(&expected) {
        for c in 0..4 {
            assert!((i32::from(got[c]) - i32::from(want[c])).abs() <= 1);
        }
    }
    drop(executor);
    drop(demo);
    drop(sumi);
    // The host's device is still alive and usable after sumi is gone.
    // SAFETY: sumi destroyed all of its objects; the host owns and destroys the rest.
    unsafe {
        host.device.device_wait_idle().unwrap();
        host.device.destroy_device(None);
        host.instance.destroy_instance(None);
    }
}
