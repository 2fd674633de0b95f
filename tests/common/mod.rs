//! Helpers shared by the lavapipe integration tests.
#![allow(dead_code)]

pub mod avatar;
pub mod cli;
pub mod forward;
pub mod gbuffer;
pub mod glb;
pub mod golden;
pub mod lit;
pub mod posed;
pub mod post_render;
pub mod post_scenes;
pub mod scenes;

use sumi_core::{Device, DeviceOptions};

/// A device with validation and synchronization validation on.
pub fn validated_device() -> Device {
    Device::new(&DeviceOptions::validated()).expect("a Vulkan device (lavapipe) with validation")
}

/// Fails the test if the validation layer reported any warning, error or hazard.
pub fn assert_clean(device: &Device) {
    let log = device.validation_log();
    assert!(
        device.validation_enabled(),
        "validation must be on in tests"
    );
    assert_eq!(
        log.error_count() + log.warning_count(),
        0,
        "validation messages:\n{}",
        log.report()
    );
}

/// Drops the device and fails if the layer reported anything during destruction (leaks).
pub fn drop_and_assert_clean(device: Device) {
    let log = device.validation_log().clone();
    drop(device);
    assert_eq!(
        log.error_count() + log.warning_count(),
        0,
        "validation messages at destruction:\n{}",
        log.report()
    );
}
