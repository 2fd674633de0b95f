//! Camera and light options shared by `sumi render` and `sumi inspect`.

use anyhow::{bail, Result};
use glam::{Quat, Vec3};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::scene::{HumanBone, Scene};
use sumi_toon::{LightRig, RigLight, ShadowSettings};

/// Where the camera is.
#[derive(clap::Args, Debug, Clone)]
pub struct CameraArgs {
    /// A glTF camera of the file, by name or index (default: frame the model's bounds).
    #[arg(long)]
    pub camera: Option<String>,
    /// Frame the head node (the look's or extension's head, else a VRM humanoid head) and
    /// shoulders.
    #[arg(long, conflicts_with = "camera")]
    pub portrait: bool,
    /// Orbit angle around the model in degrees (0 = in front of it: +Z for glTF, -Z for VRM
    /// 0.x avatars), -3600..=3600.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true, value_parser = parse_yaw)]
    pub yaw: f32,
    /// Elevation in degrees (positive looks down), -89..=89.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true, value_parser = parse_pitch)]
    pub pitch: f32,
    /// Camera distance from the framed centre in scene units, 0.001..=1000000 (default: fit
    /// the model).
    #[arg(long, allow_hyphen_values = true, value_parser = parse_distance)]
    pub distance: Option<f32>,
    /// Vertical field of view in degrees, 1..=170.
    #[arg(long, default_value_t = 35.0, value_parser = parse_fov)]
    pub fov: f32,
    /// How the default camera fits the model: its bounding sphere, or its bounding box seen
    /// from the front with a 1.1 margin (the three-vrm peer's framing).
    #[arg(long, value_enum, default_value = "sphere")]
    pub fit: FitArg,
}

/// How the default camera fits the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum FitArg {
    /// The bounding sphere fills the narrower side of the image.
    Sphere,
    /// The front face of the bounding box (width and height, times 1.1) fits the image.
    Box,
}

/// Which lights light the frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum LightsArg {
    /// The file's lights if it has any, else the default rig.
    Auto,
    /// The file's `KHR_lights_punctual` lights.
    File,
    /// The default key / fill / rim rig, turned with the camera's yaw.
    Rig,
    /// One directional light from the camera's upper left.
    Single,
    /// The three-vrm peer's scene (`../shared/peer`): one white directional light of
    /// intensity 1 from normalize(-0.5, 0.8, 0.6), ambient 0.3, no shadow map.
    Peer,
}

/// How MToon's direct light is scaled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum LightConvention {
    /// The MToon spec and UniVRM: light colour as given.
    Spec,
    /// three.js r155+: direct light divided by pi (for side-by-side comparisons).
    Threejs,
}

/// Light options.
#[derive(clap::Args, Debug, Clone)]
pub struct LightArgs {
    /// Light setup.
    #[arg(long, value_enum, default_value = "auto")]
    pub lights: LightsArg,
    /// Ambient intensity (overrides the setup's), 0..=1000.
    #[arg(long, allow_hyphen_values = true, value_parser = parse_intensity)]
    pub ambient: Option<f32>,
    /// No shadow map for the main light.
    #[arg(long)]
    pub no_shadows: bool,
    /// Rim light only on the main light's lit side.
    #[arg(long)]
    pub rim_lit_side: bool,
    /// Turn every light around the vertical axis by this many degrees (positive moves
    /// lights from the model's left towards its right, seen from the front), -3600..=3600.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true, value_parser = parse_yaw)]
    pub light_yaw: f32,
    /// Ground colour intensity of the ambient for MToon's GI (sky = --ambient), 0..=1000;
    /// default: the ambient itself (uniform).
    #[arg(long, allow_hyphen_values = true, value_parser = parse_intensity)]
    pub ambient_ground: Option<f32>,
    /// MToon direct-light convention.
    #[arg(long, value_enum, default_value = "spec")]
    pub light_convention: LightConvention,
}

fn parse_intensity(text: &str) -> std::result::Result<f32, String> {
    super::parse_ranged(text, 0.0, 1000.0)
}

fn parse_yaw(text: &str) -> std::result::Result<f32, String> {
    super::parse_ranged(text, -3600.0, 3600.0)
}

fn parse_pitch(text: &str) -> std::result::Result<f32, String> {
    super::parse_ranged(text, -89.0, 89.0)
}

fn parse_distance(text: &str) -> std::result::Result<f32, String> {
    super::parse_ranged(text, 0.001, 1.0e6)
}

fn parse_fov(text: &str) -> std::result::Result<f32, String> {
    super::parse_ranged(text, 1.0, 170.0)
}

/// The yaw, in degrees, that puts a camera in front of the model (0 for +Z, 180 for -Z).
pub fn front_yaw(scene: &Scene) -> f32 {
    scene.front.x.atan2(scene.front.z).to_degrees()
}

impl CameraArgs {
    /// The view of frame `turn` (0..1 of a full turn added to the yaw) at `width` x `height`,
    /// framing the rest pose.
    pub fn view(&self, scene: &Scene, turn: f32, width: u32, height: u32) -> Result<View> {
        let worlds: Vec<glam::Mat4> = scene.nodes.iter().map(|n| n.world).collect();
        self.view_posed(scene, &scene.bounds, &worlds, turn, width, height)
    }

    /// [`CameraArgs::view`] framing a pose: its world `bounds` and node world transforms
    /// `worlds` (the portrait follows the posed head).
    pub fn view_posed(
        &self,
        scene: &Scene,
        bounds: &sumi_gbuffer::scene::Aabb,
        worlds: &[glam::Mat4],
        turn: f32,
        width: u32,
        height: u32,
    ) -> Result<View> {
        let world_of = |node: usize| worlds.get(node).copied().unwrap_or(scene.nodes[node].world);
        let fov = self.fov.to_radians();
        if let Some(which) = &self.camera {
            let index = which
                .parse::<usize>()
                .ok()
                .filter(|&i| i < scene.cameras.len())
                .or_else(|| scene.cameras.iter().position(|c| &c.name == which));
            let Some(i) = index else {
                let names: Vec<&str> = scene.cameras.iter().map(|c| c.name.as_str()).collect();
                bail!("no camera {which:?} in the file (cameras: {names:?})");
            };
            return Ok(View::from_camera(&scene.cameras[i], width, height));
        }
        let yaw = (self.yaw + front_yaw(scene) + turn * 360.0).to_radians();
        let pitch = self.pitch.to_radians();
        let (center, radius) = if self.portrait {
            let height = (bounds.max.y - bounds.min.y).max(1e-3);
            let humanoid_head = scene
                .avatar
                .as_ref()
                .and_then(|a| a.humanoid.node(HumanBone::Head));
            // The humanoid head first: a look (automatic or not) may add a head frame on
            // the same bone, and the framing must not change with the look.
            if let Some(node) = humanoid_head {
                // The humanoid head bone sits at the base of the head: frame from the top of
                // the model down past the bone by a third of the head or 12 % of the height.
                let p = world_of(node).transform_point3(Vec3::ZERO);
                let top = bounds.max.y.max(p.y + 1e-3);
                let bottom = p.y - (0.35 * (top - p.y)).max(0.12 * height);
                (
                    Vec3::new(p.x, (top + bottom) * 0.5, p.z),
                    (top - bottom) * 0.55,
                )
            } else if let Some(head) = scene.heads.first() {
                let p = world_of(head.node).transform_point3(Vec3::ZERO);
                (p - Vec3::Y * height * 0.04, height * 0.16)
            } else {
                bail!(
                    "--portrait needs a head node (a VRM humanoid head, SUMI_materials_toon or \
                     a look file)"
                );
            }
        } else if bounds.is_empty() {
            (Vec3::ZERO, 1.0)
        } else {
            (bounds.center(), bounds.radius())
        };
        let dir = Vec3::new(
            yaw.sin() * pitch.cos(),
            pitch.sin(),
            yaw.cos() * pitch.cos(),
        );
        let aspect = width.max(1) as f32 / height.max(1) as f32;
        let half = (fov * 0.5).tan().min((fov * 0.5).tan() * aspect).atan();
        let fitted = if self.fit == FitArg::Box && !self.portrait && !bounds.is_empty() {
            box_fit_distance(bounds, fov, aspect)
        } else {
            radius.max(1e-3) * 1.05 / half.sin()
        };
        let distance = self.distance.unwrap_or(fitted);
        Ok(View::look_at(
            center + dir * distance,
            center,
            fov,
            width,
            height,
        ))
    }
}

/// The peer's box framing: the distance from the box centre at which the front face of the
/// bounding box (width and height times 1.1) fits a `fov` x `aspect` view, plus the box's
/// half depth (the peer measures from the front face).
fn box_fit_distance(bounds: &sumi_gbuffer::scene::Aabb, fov: f32, aspect: f32) -> f32 {
    let size = bounds.max - bounds.min;
    let tan_v = (fov * 0.5).tan();
    let (half_h, half_w) = (size.y * 0.5 * 1.1, size.x * 0.5 * 1.1);
    (half_h / tan_v).max(half_w / (tan_v * aspect)) + size.z * 0.5
}

impl LightArgs {
    /// The light rig for `scene` seen from yaw `yaw_degrees`.
    pub fn rig(&self, scene: &Scene, yaw_degrees: f32) -> Result<LightRig> {
        let turn = Quat::from_rotation_y((yaw_degrees + front_yaw(scene)).to_radians());
        let mut rig = match self.lights {
            LightsArg::Auto if !scene.lights.is_empty() => LightRig::from_scene(scene),
            LightsArg::File => {
                if scene.lights.is_empty() {
                    bail!("--lights file: the file has no KHR_lights_punctual lights");
                }
                LightRig::from_scene(scene)
            }
            LightsArg::Auto | LightsArg::Rig => {
                let mut rig = LightRig::key_fill_rim();
                for l in &mut rig.lights {
                    l.direction = turn * l.direction;
                }
                rig
            }
            LightsArg::Single => LightRig {
                lights: vec![RigLight::directional(
                    turn * Vec3::new(0.5, -0.55, -0.65),
                    Vec3::ONE,
                    1.0,
                )],
                ambient: Vec3::splat(0.05),
                shadows: Some(ShadowSettings::default()),
                ..LightRig::default()
            },
            LightsArg::Peer => LightRig {
                lights: vec![RigLight::directional(
                    turn * -Vec3::new(-0.5, 0.8, 0.6),
                    Vec3::ONE,
                    1.0,
                )],
                ambient: Vec3::splat(0.3),
                ..LightRig::default()
            },
        };
        let spin = Quat::from_rotation_y(self.light_yaw.to_radians());
        for l in &mut rig.lights {
            l.direction = spin * l.direction;
            l.position = spin * l.position;
        }
        if let Some(a) = self.ambient {
            rig.ambient = Vec3::splat(a);
        }
        rig.ambient_ground = self.ambient_ground.map(Vec3::splat);
        rig.direct_over_pi = self.light_convention == LightConvention::Threejs;
        if self.no_shadows || self.lights == LightsArg::Peer {
            rig.shadows = None;
        } else if rig.shadows.is_none() {
            rig.shadows = Some(ShadowSettings::default());
        }
        rig.rim_lit_side = self.rim_lit_side;
        Ok(rig)
    }
}
