//! Rendering a scene through the whole `Renderer` frame without post passes (so the forward
//! passes' output is the beauty), and reading EXR channels, for the forward-pass tests.
#![allow(dead_code)]

use glam::{Vec3, Vec4};
use std::path::Path;
use sumi::renderer::{FrameRequest, Renderer};
use sumi_gbuffer::camera::View;
use sumi_gbuffer::scene::Scene;
use sumi_post::PostSettings;
use sumi_toon::LightRig;

/// The scene's beauty from `view` (no post passes), lit by one directional light, on a
/// fresh validated device that is checked clean afterwards.
pub fn render_beauty(scene: Scene, view: &View) -> Vec<Vec4> {
    let device = super::validated_device();
    let mut renderer = Renderer::new(&device, scene).expect("renderer");
    renderer.set_view(view).expect("view");
    renderer
        .set_lights(&LightRig::single(Vec3::new(-0.3, -0.5, -0.8)))
        .expect("lights");
    let mut request = FrameRequest::new(view.width, view.height);
    request.post = PostSettings::none();
    let frame = renderer.render(&request).expect("frame");
    let beauty = frame.beauty().into_iter().map(Vec4::from_array).collect();
    drop(renderer);
    super::drop_and_assert_clean(device);
    beauty
}

/// Channel `name` of the first layer of the EXR at `path`, over its data window, row-major.
pub fn exr_channel(path: &Path, name: &str) -> Vec<f32> {
    let image = exr::prelude::read_all_flat_layers_from_file(path).expect("an EXR");
    let layer = &image.layer_data[0];
    let channel = layer
        .channel_data
        .list
        .iter()
        .find(|c| c.name.to_string() == name)
        .unwrap_or_else(|| panic!("no channel {name} in {}", path.display()));
    (0..layer.size.area())
        .map(|i| channel.sample_data.value_by_flat_index(i).to_f32())
        .collect()
}
