//! Outlines (SPEC 8): the edge pass that finds line segments in the G-buffer, the line-tile
//! pass that marks where lines can be, and the outline pass (edges + tiles + the line pass
//! drawing anti-aliased lines in place over the HDR image).

use crate::gpu_types::{EdgeConstants, TileConstants, TILE_SIZE};
use crate::gpu_types::{EDGE_EYEBROW, EDGE_INNER, EDGE_LINES, EDGE_OUTER};
use crate::lines::{add_line_chain, LineChain};
use crate::pipelines::{PostPipelines, EDGE_FORMAT, TILE_FORMAT};
use crate::settings::{EyebrowParams, OutlineParams};
use crate::shaders::{edges_frag as b, line_tiles_frag as t};
use sumi_core::graph::{ClearValue, ImageHandle, LoadOp, PassKind, RenderGraph, TransientImage};
use sumi_core::vk;
use sumi_core::DescriptorKind;
use sumi_gbuffer::base_pass::GBufferTargets;
use sumi_gbuffer::encoding::{FLAG_EYEBROW, FLAG_OUTLINE};
use sumi_gbuffer::gpu_types::{MaterialParams, STENCIL_TOON};
use sumi_gbuffer::upload::GpuScene;

/// A screen rectangle: x, y, width, height (in pixels, or in tiles where said).
pub type PixelRect = (u32, u32, u32, u32);

/// Name of the edge pass.
pub const EDGE_PASS: &str = "post edges";
/// Name of the line-tile pass.
pub const TILE_PASS: &str = "post line tiles";
/// Name of the line pass [`add_outline_pass`] adds.
pub const OUTLINE_PASS: &str = "outlines";

/// The edge pass's outputs.
pub struct Edges {
    /// Per pixel: its segment word (its material, the kinds of the segments it owns on its
    /// four sides, the covered-eyebrow flag) and its width word (the widths of its outer,
    /// inner and colour lines), [`EDGE_FORMAT`]. Defined only inside [`edge_image_rect`]
    /// (0 there where nothing was found); the texels outside are never read by the post
    /// passes and hold whatever the pooled image held before.
    pub segments: ImageHandle,
}

/// The part of the edge image the edge pass defines for `scene` (clamp it to the image):
/// the scene's screen rectangle grown by what the line-tile and line passes can read around
/// it. `None` when nothing can be drawn (then no texel is written).
pub fn edge_image_rect(scene: &GpuScene) -> Option<PixelRect> {
    scene_rect(scene).map(read_area)
}

/// `rect` grown by [`READ_MARGIN`] on every side.
fn read_area((x, y, w, h): PixelRect) -> PixelRect {
    let m = READ_MARGIN;
    (
        x.saturating_sub(m),
        y.saturating_sub(m),
        w + 2 * m,
        h + 2 * m,
    )
}

/// The affine map q = A d + B from device depth d to the quantity the edge pass compares:
/// 1 / linear depth for a perspective projection, the linear depth for an orthographic one
/// (`proj` as `FrameUniforms::proj`, column-major).
pub fn depth_mapping(proj: &[[f32; 4]; 4]) -> [f32; 2] {
    // View-space z = (P[3][2] - d P[3][3]) / (d P[2][3] - P[2][2]), linear depth = -z.
    let (p22, p23, p32, p33) = (proj[2][2], proj[2][3], proj[3][2], proj[3][3]);
    if p23.abs() > 1e-12 && p32.abs() > 1e-30 && p33 == 0.0 {
        // 1 / linear depth = (P[2][2] - d P[2][3]) / P[3][2].
        [-p23 / p32, p22 / p32]
    } else {
        // Linear depth = (P[3][2] - d P[3][3]) / P[2][2] (P[2][3] = 0).
        [-p33 / p22, p32 / p22]
    }
}

/// The edge pass's push constants for these settings (`None` = that part off) and the
/// projection `proj` of the frame.
pub fn edge_constants(
    outline: Option<&OutlineParams>,
    eyebrow: Option<&EyebrowParams>,
    proj: &[[f32; 4]; 4],
) -> EdgeConstants {
    let mut kinds = 0;
    let mut c = EdgeConstants::default();
    let [a, b] = depth_mapping(proj);
    c.depth = [a, b, 0.0, 0.0];
    if let Some(o) = outline.filter(|o| o.enabled) {
        for (kind, bit) in [
            (o.outer, EDGE_OUTER),
            (o.inner, EDGE_INNER),
            (o.color_lines, EDGE_LINES),
        ] {
            if kind.enabled {
                kinds |= bit;
            }
        }
        c.widths[0] = o.outer.width_scale;
        c.widths[1] = o.inner.width_scale;
        c.widths[2] = o.color_lines.width_scale;
        c.thresholds[0] = o.depth_threshold;
        c.thresholds[1] = o.crease_angle.to_radians().cos();
        c.thresholds[2] = o.lines_mask_threshold;
        c.flags[1] = u32::from(o.depth_slope_correction);
    }
    if let Some(e) = eyebrow.filter(|e| e.enabled) {
        kinds |= EDGE_EYEBROW;
        c.thresholds[3] = e.threshold;
    }
    c.flags[0] = kinds;
    c
}

/// The widest line these settings can draw on `materials`, in pixels at 1080p.
pub fn widest_line(
    materials: &[MaterialParams],
    metres_to_1080: f32,
    outline: Option<&OutlineParams>,
    eyebrow: Option<&EyebrowParams>,
) -> f32 {
    let mut widest = 0.0f32;
    if let Some(o) = outline.filter(|o| o.enabled) {
        for m in materials {
            let outlined = (m.ids[0] >> 4) & u32::from(FLAG_OUTLINE) != 0;
            let w = m.outline[3];
            let width = if w >= 0.0 { w } else { -w * metres_to_1080 };
            if outlined {
                for kind in [o.outer, o.inner] {
                    if kind.enabled {
                        widest = widest.max(width * kind.width_scale);
                    }
                }
            }
            let has_lines_mask = m.ids[1] & (1 << LINES_MASK_SLOT) != 0;
            if o.color_lines.enabled && has_lines_mask {
                widest = widest.max(width * o.color_lines.width_scale);
            }
        }
    }
    let has_eyebrows = materials
        .iter()
        .any(|m| (m.ids[0] >> 4) & u32::from(FLAG_EYEBROW) != 0);
    if let Some(e) = eyebrow.filter(|e| e.enabled && e.outline && has_eyebrows) {
        widest = widest.max(e.outline_width);
    }
    widest
}

/// Texture slot of the extra-lines mask (`sumi_gbuffer::gpu_types::TEXTURE_SLOTS`).
const LINES_MASK_SLOT: usize = 8;

/// The largest search reach [`line_reach`] gives (lines are at most 31.875 pixels wide).
pub const MAX_LINE_REACH: u32 = 17;

/// How far outside the scene's rectangle the line-tile and line passes read the edge image:
/// the tiles reach [`MAX_LINE_REACH`] beyond it (in whole tiles), their windows as far again.
pub(crate) const READ_MARGIN: u32 = 2 * MAX_LINE_REACH + TILE_SIZE;

/// How far (in pixels, at a render `height`) the line pass looks for segments: the widest
/// line's half width plus one pixel, 0 when no line can be drawn.
pub fn line_reach(widest_at_1080: f32, height: u32) -> u32 {
    let width = (widest_at_1080 * height as f32 / 1080.0).min(31.875);
    if width <= 0.0 {
        return 0;
    }
    (0.5 * width + 1.0).ceil() as u32
}

/// The most pixels at 1080p that one metre can cover in `scene`'s view: at the scene's
/// nearest possible depth (its bounding sphere's near side, or the near plane). Bounds the
/// widths of outlines given in metres (MToon `worldCoordinates`).
pub fn metres_to_1080(scene: &GpuScene) -> f32 {
    let view = &scene.view;
    if scene.bounds.is_empty() {
        return 0.0;
    }
    let perspective = view.proj.z_axis.w != 0.0;
    let depth = if perspective {
        let centre = view.view.transform_point3(scene.bounds.center());
        (-centre.z - scene.bounds.radius()).max(view.near.max(1e-4))
    } else {
        1.0
    };
    0.5 * 1080.0 * view.proj.y_axis.y.abs() / depth
}

/// Adds the edge pass: the G-buffer's line segments (outer, inner and colour lines of
/// `outline`; the covered eyebrows and their outline for `eyebrow`). It runs on toon pixels
/// only (stencil), the other pixels keep the clear value 0.
pub fn add_edge_pass<'a>(
    graph: &mut RenderGraph<'a>,
    pipelines: &'a PostPipelines,
    gbuffer: &GBufferTargets,
    scene: &'a GpuScene,
    outline: Option<&OutlineParams>,
    eyebrow: Option<&EyebrowParams>,
) -> Edges {
    add_named_edge_pass(
        graph, pipelines, gbuffer, scene, outline, eyebrow, EDGE_PASS,
    )
}

pub(crate) fn add_named_edge_pass<'a>(
    graph: &mut RenderGraph<'a>,
    pipelines: &'a PostPipelines,
    gbuffer: &GBufferTargets,
    scene: &'a GpuScene,
    outline: Option<&OutlineParams>,
    eyebrow: Option<&EyebrowParams>,
    name: &str,
) -> Edges {
    let constants = edge_constants(outline, eyebrow, &scene.view.proj.to_cols_array_2d());
    let lines = constants.flags[0] & (EDGE_OUTER | EDGE_INNER | EDGE_LINES) != 0;
    let eyebrows = constants.flags[0] & EDGE_EYEBROW != 0;
    // The draws (pipeline, rectangle): the lines over the scene, the covered eyebrows only
    // around the eyebrows (a second draw over the lines-only one there).
    let scene_pixels = scene_rect(scene);
    let brow_pixels = scene.view.screen_rect(&scene.eyebrow_bounds, 2.0);
    let line_draw = lines.then_some((&pipelines.edges[0], scene_pixels));
    let brow_variant = if lines { 1 } else { 2 };
    let brow_draw = eyebrows.then_some((&pipelines.edges[brow_variant], brow_pixels));
    let image = |graph: &mut RenderGraph<'a>, label: &str, format| {
        graph.create_image(
            label,
            TransientImage {
                format,
                width: gbuffer.width,
                height: gbuffer.height,
            },
        )
    };
    let mut segments = image(graph, "post edge segments", EDGE_FORMAT);
    let nearest = pipelines.nearest.raw;
    let mut pass = graph.add_pass(name, PassKind::Raster);
    pass.bind_sampled_with(b::U_DEPTH, &gbuffer.depth, nearest)
        .bind_sampled_with(b::U_NORMAL, &gbuffer.targets[1], nearest)
        .bind_sampled_with(b::U_SURFACE, &gbuffer.targets[2], nearest)
        .bind_sampled_with(b::U_MASKS, &gbuffer.targets[4], nearest);
    if constants.flags[0] & EDGE_EYEBROW != 0 {
        pass.bind_sampled_with(b::U_CUSTOM_DEPTH, &gbuffer.custom_depth, nearest);
    } else {
        pass.bind_static_image(b::U_CUSTOM_DEPTH, pipelines.no_depth.view, Some(nearest));
    }
    pass.bind_static_buffer(
        b::FRAME,
        DescriptorKind::UniformBuffer,
        scene.frame.raw,
        0,
        vk::WHOLE_SIZE,
    )
    .bind_static_buffer(
        b::MATERIALS,
        DescriptorKind::StorageBuffer,
        scene.materials.raw,
        0,
        vk::WHOLE_SIZE,
    )
    .color(&mut segments, LoadOp::DontCare)
    .depth_read_only(&gbuffer.depth);
    // Only the scene's pixels can own a segment (toon stencil); the rest keep the clear,
    // which covers what the line-tile and line passes read: the scene grown by their reach.
    let cleared = scene_pixels.map(read_area);
    pass.execute(move |ctx| {
        let Some(cleared) = cleared else {
            return Ok(());
        };
        ctx.clear_color_rect(0, cleared, ClearValue::ColorUint([0; 4]));
        for (lazy, rect) in [line_draw, brow_draw].into_iter().flatten() {
            let Some((x, y, w, h)) = rect else {
                continue;
            };
            let pipeline = lazy.get(ctx.device)?;
            ctx.set_scissor(x, y, w, h);
            ctx.bind_pipeline(pipeline)?;
            ctx.set_stencil_reference(STENCIL_TOON);
            ctx.push_constants(pipeline, constants.as_bytes())?;
            ctx.draw(3);
        }
        Ok(())
    });
    Edges { segments }
}

/// The screen rectangle (x, y, width, height) of the scene's pixels, with a margin of two
/// pixels; `None` when nothing can be drawn.
pub fn scene_rect(scene: &GpuScene) -> Option<PixelRect> {
    scene.view.screen_rect(&scene.bounds, 2.0)
}

/// The tiles (x, y, width, height in tiles) of a `size` render whose line window can reach
/// into the pixel rectangle `rect`: `rect` grown by `reach` pixels, in whole [`TILE_SIZE`]
/// tiles, within the image's tiles.
pub fn tile_rect(rect: PixelRect, reach: u32, size: (u32, u32)) -> PixelRect {
    let (x, y, w, h) = rect;
    let (tiles_x, tiles_y) = (size.0.div_ceil(TILE_SIZE), size.1.div_ceil(TILE_SIZE));
    let x0 = (x.saturating_sub(reach) / TILE_SIZE).min(tiles_x);
    let y0 = (y.saturating_sub(reach) / TILE_SIZE).min(tiles_y);
    let x1 = (x + w + reach).div_ceil(TILE_SIZE).clamp(x0, tiles_x);
    let y1 = (y + h + reach).div_ceil(TILE_SIZE).clamp(y0, tiles_y);
    (x0, y0, x1 - x0, y1 - y0)
}

/// Adds the line-tile pass: one texel per [`TILE_SIZE`]-pixel tile of a `size` render, 1
/// where a segment (or a covered-eyebrow pixel) of `segments` lies within `reach` of one of
/// its pixels. Only the tiles of `tiles` (x, y, width, height in tiles, see [`tile_rect`];
/// `None`: none) run the shader, the rest stay 0: segments lie only where those tiles
/// reach. Returns the [`TILE_FORMAT`] image.
pub fn add_tile_pass<'a>(
    graph: &mut RenderGraph<'a>,
    pipelines: &'a PostPipelines,
    segments: &ImageHandle,
    reach: u32,
    size: (u32, u32),
    tiles: Option<PixelRect>,
    name: &str,
) -> ImageHandle {
    let (width, height) = size;
    let constants = TileConstants {
        params: [reach, width, height, 0],
    };
    let mut out = graph.create_image(
        "post line tiles",
        TransientImage {
            format: TILE_FORMAT,
            width: width.div_ceil(TILE_SIZE),
            height: height.div_ceil(TILE_SIZE),
        },
    );
    let mut pass = graph.add_pass(name, PassKind::Raster);
    pass.bind_sampled_with(t::U_SEGMENTS, segments, pipelines.nearest.raw)
        .color(&mut out, LoadOp::Clear(ClearValue::Color([0.0; 4])));
    let pipeline = &pipelines.tiles;
    pass.execute(move |ctx| {
        let Some((x, y, w, h)) = tiles else {
            return Ok(());
        };
        ctx.set_scissor(x, y, w, h);
        ctx.bind_pipeline(pipeline)?;
        ctx.push_constants(pipeline, constants.as_bytes())?;
        ctx.draw(3);
        Ok(())
    });
    out
}

/// Adds the outline pass on its own: an edge pass, a line-tile pass and the line pass,
/// which draws the lines in place over `hdr`. Returns `hdr` (written when `params.enabled`
/// and some material can draw a line).
pub fn add_outline_pass<'a>(
    graph: &mut RenderGraph<'a>,
    pipelines: &'a PostPipelines,
    gbuffer: &GBufferTargets,
    scene: &'a GpuScene,
    mut hdr: ImageHandle,
    params: &OutlineParams,
) -> ImageHandle {
    let widest = widest_line(
        &scene.material_params,
        metres_to_1080(scene),
        Some(params),
        None,
    );
    let reach = line_reach(widest, gbuffer.height);
    if !params.enabled || reach == 0 {
        return hdr;
    }
    let chain = LineChain {
        outline: Some(params),
        eyebrow: None,
        reach,
        names: [EDGE_PASS, TILE_PASS, OUTLINE_PASS],
    };
    add_line_chain(graph, pipelines, gbuffer, scene, &mut hdr, &chain);
    hdr
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_reach_exceeds_the_cleared_margin() {
        for height in [1, 540, 1080, 2160, 16384] {
            assert!(line_reach(f32::MAX, height) <= MAX_LINE_REACH);
        }
        assert_eq!(line_reach(f32::MAX, 1080), MAX_LINE_REACH);
        assert_eq!(line_reach(0.0, 1080), 0);
        assert_eq!(line_reach(2.0, 1080), 2);
    }

    #[test]
    fn tile_rect_covers_the_grown_rectangle() {
        // Pixels 10..30 grown by 3: 7..33, tiles 0..5 of 8 pixels (0..40).
        assert_eq!(tile_rect((10, 10, 20, 20), 3, (100, 100)), (0, 0, 5, 5));
        assert_eq!(tile_rect((16, 8, 8, 8), 0, (100, 100)), (2, 1, 1, 1));
        // At the image's border: no tile beyond the image's 13 x 13 tiles.
        assert_eq!(tile_rect((90, 90, 10, 10), 3, (100, 100)), (10, 10, 3, 3));
        assert_eq!(tile_rect((0, 0, 100, 100), 17, (100, 100)), (0, 0, 13, 13));
    }
}
