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

/// Channel `name` of the first layer of the EXR at `path` over the whole frame (the display
/// window), row-major: samples are placed by the data window's origin, and pixels outside
/// it are `outside`.
pub fn exr_frame_channel(path: &Path, name: &str, outside: f32) -> Vec<f32> {
    let image = exr::prelude::read_all_flat_layers_from_file(path).expect("an EXR");
    let frame = image.attributes.display_window.size;
    let layer = &image.layer_data[0];
    let origin = layer.attributes.layer_position;
    let (w, h) = (layer.size.width(), layer.size.height());
    let channel = layer
        .channel_data
        .list
        .iter()
        .find(|c| c.name.to_string() == name)
        .unwrap_or_else(|| panic!("no channel {name} in {}", path.display()));
    let mut full = vec![outside; frame.width() * frame.height()];
    for y in 0..h {
        for x in 0..w {
            let (fx, fy) = (x as i32 + origin.x(), y as i32 + origin.y());
            full[fy as usize * frame.width() + fx as usize] =
                channel.sample_data.value_by_flat_index(y * w + x).to_f32();
        }
    }
    full
}

/// [`exr_frame_channel`] with 0 outside the data window.
pub fn exr_channel(path: &Path, name: &str) -> Vec<f32> {
    exr_frame_channel(path, name, 0.0)
}
