//! LookAt: how the eyes follow a target (`VRMC_vrm.lookAt`; 0.x `firstPerson.lookAt*`).

use super::names::VrmEnum;
use glam::Vec3;

/// What moves the eyes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LookAtType {
    /// `bone`: the `leftEye` and `rightEye` bones rotate (0.x `Bone`).
    #[default]
    Bone,
    /// `expression`: the `lookUp/Down/Left/Right` expressions (0.x `BlendShape`).
    Expression,
}

impl VrmEnum for LookAtType {
    const NAMES: &'static [(&'static str, Self)] = &[
        ("bone", LookAtType::Bone),
        ("expression", LookAtType::Expression),
    ];
}

/// Maps a yaw or pitch (degrees, absolute value) to a bone angle or expression weight:
/// `min(|v|, input_max_value) / input_max_value * output_scale`.
#[derive(Debug, Clone, PartialEq)]
pub struct RangeMap {
    /// `inputMaxValue` (0.x `xRange`), degrees, finite and > 0.
    pub input_max_value: f32,
    /// `outputScale` (0.x `yRange`), finite and ≥ 0.
    pub output_scale: f32,
    /// 0.x only: the Unity animation curve, as (time, value, in tangent, out tangent) keys.
    pub curve: Vec<[f32; 4]>,
}

impl RangeMap {
    /// The mapped value of `degrees` (the curve, if any, is not applied).
    pub fn map(&self, degrees: f32) -> f32 {
        degrees.abs().min(self.input_max_value) / self.input_max_value * self.output_scale
    }
}

/// The avatar's lookAt settings.
#[derive(Debug, Clone, PartialEq)]
pub struct LookAt {
    /// Bone or expression.
    pub kind: LookAtType,
    /// The lookAt origin in the head bone's frame (0.x `firstPersonBoneOffset`).
    pub offset_from_head_bone: Vec3,
    /// `rangeMapHorizontalInner` (0.x `lookAtHorizontalInner`).
    pub horizontal_inner: RangeMap,
    /// `rangeMapHorizontalOuter` (0.x `lookAtHorizontalOuter`).
    pub horizontal_outer: RangeMap,
    /// `rangeMapVerticalDown` (0.x `lookAtVerticalDown`).
    pub vertical_down: RangeMap,
    /// `rangeMapVerticalUp` (0.x `lookAtVerticalUp`).
    pub vertical_up: RangeMap,
}
