//! `sumi devices`: which Vulkan device sumi uses.

use anyhow::{Context, Result};
use sumi_core::{Device, DeviceOptions};

/// Prints the device sumi selects with the current environment.
pub fn run() -> Result<()> {
    let device = Device::new(&DeviceOptions::default()).context("creating the Vulkan device")?;
    for (i, c) in device.candidates()?.iter().enumerate() {
        match &c.suitability {
            Ok(_) => println!("{i}: {} ({:?})", c.name, c.kind),
            Err(why) => println!("{i}: {} ({:?}) unsuitable: {why}", c.name, c.kind),
        }
    }
    let p = &device.properties;
    print!("selected: ");
    println!(
        "{} (Vulkan {}.{}.{}, {:?}), validation {}",
        device.name,
        sumi_core::vk::api_version_major(p.api_version),
        sumi_core::vk::api_version_minor(p.api_version),
        sumi_core::vk::api_version_patch(p.api_version),
        p.device_type,
        if device.validation_enabled() {
            "on"
        } else {
            "off"
        }
    );
    Ok(())
}
