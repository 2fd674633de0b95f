//! How the lighting pipelines are specialised to the light rig: the main light's shadow
//! lookup and the loop over the other lights are compiled in only where a rig needs them
//! (`SHADOW_MAP` and `EXTRA_LIGHTS` in `glsl/include/toon_lights.glsl`). llvmpipe runs a
//! branch it cannot skip under a lane mask and compiles every variant at its first draw, so
//! a variant without them is faster to run and to make.

use crate::lights::LightRig;

/// Constant id of `SHADOW_MAP` in `toon_lights.glsl`.
pub(crate) const SHADOW_MAP_CONSTANT_ID: u32 = 8;

/// Constant id of `EXTRA_LIGHTS` in `toon_lights.glsl`.
pub(crate) const EXTRA_LIGHTS_CONSTANT_ID: u32 = 9;

/// How a lighting pipeline is specialised to the rig: with the main light's shadow lookup,
/// and with the loop over the lights after the main one.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RigVariant {
    /// The main light casts a shadow map.
    pub shadowed: bool,
    /// The rig has lights besides the main one.
    pub extra_lights: bool,
}

impl RigVariant {
    /// All four, in [`RigVariant::index`] order.
    pub const ALL: [RigVariant; 4] = [
        RigVariant::new(false, false),
        RigVariant::new(true, false),
        RigVariant::new(false, true),
        RigVariant::new(true, true),
    ];

    const fn new(shadowed: bool, extra_lights: bool) -> RigVariant {
        RigVariant {
            shadowed,
            extra_lights,
        }
    }

    /// The variant of `rig`'s frames with or without a shadow map.
    pub fn of(rig: &LightRig, shadowed: bool) -> RigVariant {
        RigVariant::new(shadowed, rig.has_lights_beyond_main())
    }

    /// This variant's place in [`RigVariant::ALL`].
    pub fn index(self) -> usize {
        usize::from(self.shadowed) + 2 * usize::from(self.extra_lights)
    }

    /// Its specialisation constants.
    pub fn constants(self) -> [(u32, u32); 2] {
        [
            (SHADOW_MAP_CONSTANT_ID, u32::from(self.shadowed)),
            (EXTRA_LIGHTS_CONSTANT_ID, u32::from(self.extra_lights)),
        ]
    }
}
