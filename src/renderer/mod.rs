//! `Renderer`: the whole toon pipeline over one loaded scene — upload, base pass, custom
//! depths, the main light's shadow map, deferred toon lighting — behind one type, for hosts
//! that do not assemble the passes themselves. Every frame is checked against the device's
//! memory and image-size limits before anything of it is allocated (`budget`).

mod budget;
mod frame;
mod lit_copy;
mod spare;

use spare::SpareBuffers;

pub use budget::size_label;

pub use frame::{add_frame_passes, FramePasses, FramePipelines, FrameRequest};

use anyhow::{Context, Result};
use glam::Vec3;
use std::path::Path;
use sumi_core::graph::ReadbackId;
use sumi_core::graph::{
    Access, ExternalState, GraphExecutor, ImportedImage, PassKind, ReadbackRegion, RenderGraph,
};
use sumi_core::vk;
use sumi_core::Device;
use sumi_core::ImageDesc;
use sumi_core::MemoryEstimate;
use sumi_gbuffer::base_pass::BasePipelines;
use sumi_gbuffer::camera::{DrawArea, View};
use sumi_gbuffer::id_pass::IdPipelines;
use sumi_gbuffer::inspect::{add_pixel_readback, PixelInfo};
use sumi_gbuffer::scene::{self, Limits, Pose, Scene};
use sumi_gbuffer::upload::GpuScene;
use sumi_post::PostPipelines;
use sumi_toon::{ForwardPipelines, LightRig, ToonLighting};

/// The timings of one frame of [`Renderer::render_timed`].
#[derive(Debug, Clone)]
pub struct TimedFrame {
    /// GPU time of each pass, by pass name, in ms.
    pub passes: Vec<(String, f64)>,
    /// GPU time of the whole frame, in ms.
    pub gpu_total_ms: f64,
    /// CPU time of the graph's compile, record and submit-and-wait phases.
    pub cpu: sumi_core::graph::FrameCpuTimes,
}

/// A scene on the GPU with everything needed to render it.
pub struct Renderer {
    device: Device,
    scene: Scene,
    state: GpuState,
    executor: GraphExecutor,
    /// The rig as the host set it (before culling against the posed bounds).
    rig: LightRig,
    /// Buffers of frames given back ([`Renderer::recycle`]), reused by the next frames'
    /// readbacks.
    spare: SpareBuffers,
}

/// The uploaded scene and the pipelines of its passes (apart from the executor, so a graph
/// can borrow them while the executor runs it).
struct GpuState {
    gpu: GpuScene,
    base: BasePipelines,
    lighting: ToonLighting,
    forward: ForwardPipelines,
    post: PostPipelines,
    /// Created by the first frame that asks for ids.
    ids: Option<IdPipelines>,
}

impl GpuState {
    /// Adds the frame's passes to `graph`.
    fn passes<'a>(&'a self, graph: &mut RenderGraph<'a>, request: &FrameRequest) -> FramePasses {
        let pipelines = FramePipelines {
            base: &self.base,
            lighting: &self.lighting,
            forward: &self.forward,
            post: &self.post,
            ids: self.ids.as_ref(),
        };
        add_frame_passes(graph, &self.gpu, pipelines, request)
    }
}

/// The readbacks of [`Renderer::render`]'s graph.
struct RenderReadbacks {
    beauty: ReadbackId,
    display: Option<ReadbackId>,
    gbuffer: Option<(Vec<Option<ReadbackId>>, ReadbackId, Option<ReadbackId>)>,
    ids: Option<ReadbackId>,
}

/// The G-buffer fields the AOVs decode (`sumi::capture::Aov`).
const AOV_FIELDS: [&str; 12] = [
    "base_color_r",
    "base_color_g",
    "base_color_b",
    "ao",
    "normal_oct_x",
    "normal_oct_y",
    "shading_model",
    "flags",
    "material_index",
    "outline_id",
    "lines_mask",
    "hair_mask",
];

/// The G-buffer fields of the emission AOV, read back only when it is asked for
/// ([`FrameRequest::emission`]).
const EMISSION_FIELDS: [&str; 3] = ["emission_r", "emission_g", "emission_b"];

/// Whether G-buffer target `index` holds a field an AOV decodes (the others are not read
/// back); the emission fields count only with `emission`.
fn aov_target(index: usize, emission: bool) -> bool {
    sumi_gbuffer::layout::FIELDS.iter().any(|f| {
        f.target == index
            && (AOV_FIELDS.contains(&f.name) || emission && EMISSION_FIELDS.contains(&f.name))
    })
}

/// Index of the emission target in `sumi_gbuffer::layout::TARGETS`.
fn emission_target() -> Option<usize> {
    sumi_gbuffer::layout::TARGETS
        .iter()
        .position(|t| t.name == "emission")
}

impl GpuState {
    /// The graph of [`Renderer::render`]: the frame and its readbacks (the emission target
    /// with the G-buffer only with `request.emission`).
    fn render_graph(&self, request: &FrameRequest) -> (RenderGraph<'_>, RenderReadbacks) {
        let emission = request.emission;
        let mut graph = RenderGraph::new();
        let passes = self.passes(&mut graph, request);
        let beauty = graph.readback(&passes.beauty);
        let display = passes.display.as_ref().map(|d| graph.readback(d));
        let gbuffer = request.gbuffer.then(|| {
            let full = |aspect| ReadbackRegion {
                aspect,
                offset: [0, 0],
                extent: [request.width, request.height],
            };
            let wanted = |i: usize| match request.gbuffer_targets {
                Some(mask) => mask & (1 << i) != 0,
                None => aov_target(i, emission),
            };
            let targets: Vec<_> = passes
                .gbuffer
                .targets
                .iter()
                .enumerate()
                .map(|(i, t)| wanted(i).then(|| graph.readback(t)))
                .collect();
            let depth =
                graph.readback_region(&passes.gbuffer.depth, full(vk::ImageAspectFlags::DEPTH));
            let stencil = request.gbuffer_targets.is_none().then(|| {
                graph.readback_region(&passes.gbuffer.depth, full(vk::ImageAspectFlags::STENCIL))
            });
            (targets, depth, stencil)
        });
        let id_image = passes.ids.as_ref().map(|i| graph.readback(i));
        let ids = RenderReadbacks {
            beauty,
            display,
            gbuffer,
            ids: id_image,
        };
        (graph, ids)
    }
}

/// The outputs of one rendered frame.
pub struct Frame {
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
    /// Linear HDR RGBA as the GPU wrote it: `R16G16B16A16_SFLOAT` bytes, row-major from the
    /// top (alpha 0 on background). [`Frame::beauty`] decodes it; capture decodes it on the
    /// writer thread, so the render loop does not pay for the conversion.
    pub beauty_rgba16f: Vec<u8>,
    /// The display image (RGBA8, sRGB-encoded, through the output transform) when the
    /// request's output transform is on.
    pub display: Option<Vec<u8>>,
    /// The G-buffer, when the request asked for it.
    pub gbuffer: Option<GBufferData>,
    /// Per pixel the object (`Scene::instances` index + 1), humanoid bone
    /// (`HumanBone as u32 + 1`) and material (+ 1) of the visible opaque surface, 0 for
    /// none, when the request asked for ids.
    pub ids: Option<Vec<[u32; 3]>>,
    /// The camera of the frame.
    pub view: View,
    /// Where the beauty can differ from 0: no pass draws outside this area
    /// (`sumi_post::output::lit_area`); `DrawArea::Whole` when that is not known. The EXR
    /// writer looks for the data window only inside it, so a host that draws into
    /// `beauty_rgba16f` itself sets it to `DrawArea::Whole`.
    pub lit: DrawArea,
    /// GPU time of each pass, in execution order.
    pub timings: Vec<(String, f64)>,
}

impl Frame {
    /// The beauty decoded to linear `f32` RGBA.
    pub fn beauty(&self) -> Vec<[f32; 4]> {
        rgba16f_to_f32(&self.beauty_rgba16f)
    }

    /// The beauty's channels decoded to linear `f32` planes (R, G, B, A).
    pub fn beauty_planes(&self) -> [Vec<f32>; 4] {
        use half::slice::HalfFloatSliceExt;
        let n = self.beauty_rgba16f.len() / 8;
        let mut halves = [(); 4].map(|_| Vec::with_capacity(n));
        for p in self.beauty_rgba16f.chunks_exact(8) {
            for (c, plane) in halves.iter_mut().enumerate() {
                plane.push(half::f16::from_le_bytes([p[c * 2], p[c * 2 + 1]]));
            }
        }
        halves.map(|h| {
            let mut f = vec![0f32; h.len()];
            h.convert_to_f32_slice(&mut f);
            f
        })
    }

    /// Number of pixels.
    pub fn pixel_count(&self) -> usize {
        self.beauty_rgba16f.len() / 8
    }
}

/// An image the host owns, as [`Renderer::render_into`] writes it.
#[derive(Debug, Clone, Copy)]
pub struct HostImage {
    /// The image (2D, one mip, one layer, usage including `TRANSFER_DST`).
    pub image: vk::Image,
    /// A view of it.
    pub view: vk::ImageView,
    /// Its format (any format that supports blit destinations).
    pub format: vk::Format,
    /// Width.
    pub width: u32,
    /// Height.
    pub height: u32,
    /// Its usage flags.
    pub usage: vk::ImageUsageFlags,
    /// Layout, stage and access it is in before the frame (the graph waits for them).
    pub before: ExternalState,
    /// Layout, stage and access the frame leaves it in.
    pub after: ExternalState,
}

/// A G-buffer read back to the host.
pub struct GBufferData {
    /// Raw texels of each colour target (`sumi_gbuffer::layout::TARGETS` order); empty for
    /// the targets not read back (no AOV reads them, emission unless [`FrameRequest::emission`]
    /// is on, or not in [`FrameRequest::gbuffer_targets`]), whose fields decode as 0.
    pub targets: Vec<Vec<u8>>,
    /// Scene depth (0..1, 1 = background).
    pub depth: Vec<f32>,
    /// Stencil bits (empty when the request named its targets: `FrameRequest::gbuffer_targets`).
    pub stencil: Vec<u8>,
    /// Linear emissive factor of each material, by material index: the material table's
    /// `emissive_cutoff.rgb` as the frame used it (expression binds included).
    pub emissive_factors: Vec<Vec3>,
}

impl GBufferData {
    /// Whether the emission target was read back (what [`GBufferData::emission`] needs).
    pub fn has_emission(&self) -> bool {
        emission_target()
            .and_then(|t| self.targets.get(t))
            .is_some_and(|t| !t.is_empty())
    }

    /// The linear radiance pixel `g` emits, as lighting adds it: its material's emissive
    /// factor times its emission texel (0 where the emission target was not read back).
    pub fn emission(&self, g: &sumi_gbuffer::GBuffer) -> Vec3 {
        let factor = self.emissive_factors.get(usize::from(g.material_index));
        factor.map_or(Vec3::ZERO, |f| *f * g.emission)
    }

    /// The decoded G-buffer of pixel index `i` (the fields of targets not read back are 0).
    pub fn decode(&self, i: usize) -> sumi_gbuffer::GBuffer {
        let mut texels: sumi_gbuffer::Texels = Default::default();
        let mut present = 0u32;
        for (t, (texel, target)) in texels.iter_mut().zip(&self.targets).enumerate() {
            if let Some(b) = target.get(i * 4..i * 4 + 4) {
                texel.copy_from_slice(b);
                present |= 1 << t;
            }
        }
        sumi_gbuffer::GBuffer::decode_targets(&texels, present)
    }
}

/// Decodes RGBA16F bytes (F16C-accelerated where the CPU has it: the software conversion
/// costs ~10 ns a value, 80 ms a 1080p frame).
fn rgba16f_to_f32(bytes: &[u8]) -> Vec<[f32; 4]> {
    use half::slice::HalfFloatSliceExt;
    let halves: Vec<half::f16> = bytes
        .chunks_exact(2)
        .map(|b| half::f16::from_le_bytes([b[0], b[1]]))
        .collect();
    let mut floats = vec![0f32; halves.len()];
    halves.convert_to_f32_slice(&mut floats);
    floats
        .chunks_exact(4)
        .map(|c| [c[0], c[1], c[2], c[3]])
        .collect()
}

/// The linear emissive factor of each material as `gpu`'s material table holds it now.
/// Checks the frame against the device's memory, then runs it; a frame that fails either
/// way leaves the kept shadow map marked stale (it may not have been drawn).
fn run_checked<'e>(
    device: &Device,
    executor: &'e mut GraphExecutor,
    lighting: &ToonLighting,
    graph: RenderGraph<'_>,
    request: &FrameRequest,
) -> Result<sumi_core::graph::FrameOutput<'e>> {
    if let Err(e) = budget::check(device, executor, &graph, request) {
        lighting.invalidate_shadow_cache();
        return Err(e);
    }
    let out = executor.run(graph);
    if out.is_err() {
        lighting.invalidate_shadow_cache();
    }
    Ok(out?)
}

fn emissive_factors(gpu: &GpuScene) -> Vec<Vec3> {
    gpu.material_params
        .iter()
        .map(|m| glam::Vec4::from(m.emissive_cutoff).truncate())
        .collect()
}

impl Renderer {
    /// Uploads `scene` and creates the pipelines it needs. The decoded pixels of the scene's
    /// images are released once uploaded (their names and sizes stay): the GPU holds them.
    pub fn new(device: &Device, mut scene: Scene) -> Result<Renderer> {
        let start = std::time::Instant::now();
        let ms = |t: std::time::Instant| t.elapsed().as_secs_f64() * 1e3;
        let gpu = GpuScene::upload(device, &scene).context("uploading the scene")?;
        for image in &mut scene.images {
            image.rgba8 = Vec::new();
        }
        tracing::debug!("scene uploaded in {:.0} ms", ms(start));
        let t = std::time::Instant::now();
        let base = BasePipelines::new(device, &gpu).context("creating base-pass pipelines")?;
        tracing::debug!("{} base-pass pipelines in {:.0} ms", base.count(), ms(t));
        let t = std::time::Instant::now();
        let lighting = ToonLighting::new(device).context("creating the lighting pass")?;
        tracing::debug!(
            "lighting set up in {:.0} ms (its pipelines are made on first use)",
            ms(t)
        );
        let t = std::time::Instant::now();
        let forward =
            ForwardPipelines::new(device, &gpu).context("creating the forward pipelines")?;
        tracing::debug!("{} forward pipelines in {:.0} ms", forward.count(), ms(t));
        let t = std::time::Instant::now();
        let post = PostPipelines::new(device).context("creating the post passes")?;
        tracing::debug!(
            "post pipelines in {:.0} ms (edge and line variants on first use)",
            ms(t)
        );
        Ok(Renderer {
            device: device.clone(),
            scene,
            state: GpuState {
                gpu,
                base,
                lighting,
                forward,
                post,
                ids: None,
            },
            executor: GraphExecutor::new(device)?,
            rig: LightRig::default(),
            spare: SpareBuffers::default(),
        })
    }

    /// Loads a glTF / GLB / VRM file (and a look file) and uploads it.
    pub fn load(device: &Device, path: &Path, look: Option<&Path>) -> Result<Renderer> {
        let scene = scene::load(path, look, &Limits::default())?;
        Renderer::new(device, scene)
    }

    /// The loaded scene (its images without their pixels, which are on the GPU).
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The uploaded scene: its current view, posed bounds, draws and material rows.
    pub fn gpu_scene(&self) -> &GpuScene {
        &self.state.gpu
    }

    /// The device.
    pub fn device(&self) -> &Device {
        &self.device
    }

    /// Sets the camera of the next frames.
    pub fn set_view(&mut self, view: &View) -> Result<()> {
        Ok(self.state.gpu.set_view(view)?)
    }

    /// Sets the lights of the next frames (the shadow map is fitted to the posed bounds).
    pub fn set_lights(&mut self, rig: &LightRig) -> Result<()> {
        self.rig = rig.clone();
        Ok(self
            .state
            .lighting
            .set_lights(rig, &self.state.gpu.bounds)?)
    }

    /// Poses the scene for the next frames (node transforms, skinning, morph weights); the
    /// bounds, and with them the shadow-map fit, follow the posed geometry.
    pub fn set_pose(&mut self, pose: &Pose) -> Result<()> {
        self.state.gpu.set_pose(&self.scene, pose)?;
        Ok(self
            .state
            .lighting
            .set_lights(&self.rig, &self.state.gpu.bounds)?)
    }

    /// World bounds of the scene in the pose last set (the rest pose before any).
    pub fn bounds(&self) -> scene::Aabb {
        self.state.gpu.bounds
    }

    /// Whether frames keep their transient images (G-buffer, depths, HDR and post images)
    /// for the next frame: the default, so steady-state frames create no Vulkan objects. With
    /// `false` each frame frees them once the GPU is done, before its readbacks are copied
    /// into the [`Frame`], which lowers the peak memory of a last frame (or a single still)
    /// by their size; the next frame makes them again.
    pub fn keep_frame_images(&mut self, keep: bool) {
        self.executor.keep_images(keep);
    }

    /// Whether a frame's transient images share memory where their lifetimes allow it (the
    /// default): a frame then holds the memory of its largest live set of images, not of
    /// all of them. `false` gives every image memory of its own (the same pixels).
    pub fn alias_transient_memory(&mut self, alias: bool) {
        self.executor.alias_memory(alias);
    }

    /// Bytes of device memory the frames' pooled transient images and buffers hold now.
    pub fn transient_memory_bytes(&self) -> u64 {
        self.executor.pooled_bytes()
    }

    /// Gives a frame's byte buffers back once the caller is done with it: the next frames
    /// copy their readbacks into them instead of new allocations (a capture loop that hands
    /// each written frame back allocates no frame memory in steady state). Keeps at most a
    /// few buffers.
    pub fn recycle(&mut self, frame: Frame) {
        let spare = &mut self.spare;
        let mut gbuffer_bytes = Vec::new();
        if let Some(g) = frame.gbuffer {
            gbuffer_bytes = g.targets;
            gbuffer_bytes.push(g.stencil);
            spare::keep(&mut spare.floats, g.depth);
        }
        if let Some(ids) = frame.ids {
            spare::keep(&mut spare.ids, ids);
        }
        if spare.beauty.len() < spare::MAX_SPARE && frame.beauty_rgba16f.capacity() > 0 {
            spare.beauty.push(lit_copy::KeptBeauty {
                bytes: frame.beauty_rgba16f,
                size: (frame.width, frame.height),
                lit: frame.lit,
            });
        }
        for buffer in frame.display.into_iter().chain(gbuffer_bytes) {
            spare::keep(&mut spare.bytes, buffer);
        }
    }

    /// The estimated device memory of a frame of `request` as [`Renderer::render`] runs
    /// it: its transient images (G-buffer, depths, HDR and post images) and readback buffers
    /// at the rendered size. Allocates nothing. The shadow map is not among them: the
    /// lighting keeps it across frames, allocated when the lights are set.
    pub fn estimate_frame_memory(&self, request: &FrameRequest) -> Result<MemoryEstimate> {
        let (graph, _) = self.state.render_graph(request);
        Ok(graph.memory_estimate()?)
    }

    /// Renders one frame of `request` and reads the beauty (and the G-buffer if asked) back.
    /// A frame that cannot fit the device is refused before anything is allocated.
    pub fn render(&mut self, request: &FrameRequest) -> Result<Frame> {
        if request.ids && self.state.ids.is_none() {
            let pipelines =
                IdPipelines::new(&self.device, &self.state.gpu).context("creating the ID pass")?;
            self.state.ids = Some(pipelines);
        }
        let (graph, ids) = self.state.render_graph(request);
        let mut out = run_checked(
            &self.device,
            &mut self.executor,
            &self.state.lighting,
            graph,
            request,
        )?;
        let (beauty_id, display_id) = (ids.beauty, ids.display);
        let size = (request.width, request.height);
        let lit = sumi_post::output::lit_area(&self.state.gpu);
        let SpareBuffers {
            beauty: spare_beauty,
            bytes: spare_bytes,
            floats: spare_floats,
            ids: spare_ids,
        } = &mut self.spare;
        let mut take = |out: &mut sumi_core::graph::FrameOutput<'_>, id| {
            let buffer = spare::take(spare_bytes, out.readback(id).len());
            out.take_readback_into(id, buffer)
        };
        // Only the lit area is copied: the rest is 0.
        let len = out.readback(beauty_id).len();
        let (mut beauty_rgba16f, dirty) = lit_copy::take_beauty(spare_beauty, len, size);
        out.take_readback_with(beauty_id, |src| {
            lit_copy::copy_lit(&mut beauty_rgba16f, src, size, 8, lit, dirty)
        });
        let gbuffer = ids.gbuffer.map(|(targets, depth, stencil)| GBufferData {
            targets: targets
                .iter()
                .map(|id| id.map_or_else(Vec::new, |id| take(&mut out, id)))
                .collect(),
            depth: {
                let bytes = out.readback(depth);
                let mut depth = spare::take(spare_floats, bytes.len() / 4);
                depth.extend(
                    bytes
                        .chunks_exact(4)
                        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]])),
                );
                depth
            },
            stencil: stencil.map_or_else(Vec::new, |id| take(&mut out, id)),
            emissive_factors: emissive_factors(&self.state.gpu),
        });
        Ok(Frame {
            width: request.width,
            height: request.height,
            beauty_rgba16f,
            display: display_id.map(|id| take(&mut out, id)),
            ids: ids.ids.map(|id| {
                let bytes = out.readback(id);
                let mut ids = spare::take(spare_ids, bytes.len() / 8);
                ids.extend(bytes.chunks_exact(8).map(|p| {
                    let object = u32::from_le_bytes([p[0], p[1], p[2], p[3]]);
                    let rest = u32::from_le_bytes([p[4], p[5], p[6], p[7]]);
                    [object, rest & 255, rest >> 8]
                }));
                ids
            }),
            gbuffer,
            view: self.state.gpu.view,
            lit,
            timings: out
                .timings()
                .iter()
                .map(|t| (t.name.clone(), t.gpu_ms))
                .collect(),
        })
    }

    /// The decoded G-buffer of pixel (`x`, `y`) and its lit value, from one frame of
    /// `request` (the pixel inspector; reads back only that pixel).
    pub fn inspect(
        &mut self,
        request: &FrameRequest,
        x: u32,
        y: u32,
    ) -> Result<(PixelInfo, [f32; 4])> {
        let request = &request.deferred();
        let mut graph = RenderGraph::new();
        let passes = self.state.passes(&mut graph, request);
        let pixel = add_pixel_readback(&mut graph, &passes.gbuffer, x, y)?;
        let lit = graph.readback_region(
            &passes.beauty,
            ReadbackRegion {
                aspect: vk::ImageAspectFlags::COLOR,
                offset: [x, y],
                extent: [1, 1],
            },
        );
        let out = run_checked(
            &self.device,
            &mut self.executor,
            &self.state.lighting,
            graph,
            request,
        )?;
        let info = pixel.decode(&out, &self.state.gpu);
        let bytes = out.readback(lit);
        let h = |i: usize| {
            bytes
                .get(i..i + 2)
                .map_or(0.0, |b| half::f16::from_le_bytes([b[0], b[1]]).to_f32())
        };
        Ok((info, [h(0), h(2), h(4), h(6)]))
    }

    /// Renders one frame of `request` into an image the host owns: the beauty is blitted
    /// into `target` (scaled and converted to its format; an sRGB target gets sRGB-encoded
    /// values), which the graph takes from `target.before` and leaves in `target.after`.
    pub fn render_into(&mut self, request: &FrameRequest, target: &HostImage) -> Result<()> {
        let mut graph = RenderGraph::new();
        let passes = self.state.passes(&mut graph, request);
        let mut host = graph.import_image(
            "host target",
            ImportedImage {
                raw: target.image,
                view: target.view,
                desc: ImageDesc::new(target.format, target.width, target.height, target.usage),
                initial: target.before,
            },
        );
        let (src, dst) = (passes.beauty.id(), host.id());
        let (src_size, dst_size) = (
            [request.width, request.height],
            [target.width, target.height],
        );
        let mut pass = graph.add_pass("blit to host image", PassKind::Transfer);
        pass.read(&passes.beauty, Access::TransferSrc)
            .write(&mut host, Access::TransferDst);
        pass.execute(move |ctx| {
            let (Some((src, _)), Some((dst, _))) = (ctx.image_by_id(src), ctx.image_by_id(dst))
            else {
                return Err(sumi_core::CoreError::Invalid("blit images missing".into()));
            };
            let layers = vk::ImageSubresourceLayers {
                aspect_mask: vk::ImageAspectFlags::COLOR,
                mip_level: 0,
                base_array_layer: 0,
                layer_count: 1,
            };
            let corner = |s: [u32; 2]| vk::Offset3D {
                x: s[0] as i32,
                y: s[1] as i32,
                z: 1,
            };
            let blit = vk::ImageBlit {
                src_subresource: layers,
                src_offsets: [vk::Offset3D::default(), corner(src_size)],
                dst_subresource: layers,
                dst_offsets: [vk::Offset3D::default(), corner(dst_size)],
            };
            let filter = if src_size == dst_size {
                vk::Filter::NEAREST
            } else {
                vk::Filter::LINEAR
            };
            // SAFETY: the graph put the beauty in TRANSFER_SRC and the target in TRANSFER_DST.
            unsafe {
                ctx.device.raw.cmd_blit_image(
                    ctx.cmd,
                    src,
                    vk::ImageLayout::TRANSFER_SRC_OPTIMAL,
                    dst,
                    vk::ImageLayout::TRANSFER_DST_OPTIMAL,
                    &[blit],
                    filter,
                )
            };
            Ok(())
        });
        graph.export_image(&host, target.after);
        run_checked(
            &self.device,
            &mut self.executor,
            &self.state.lighting,
            graph,
            request,
        )?;
        Ok(())
    }

    /// Whether a frame of `request` lights this scene's opaque surfaces forward
    /// ([`FrameRequest::lights_forward`]) rather than deferred.
    pub fn lights_forward(&self, request: &FrameRequest) -> bool {
        request.lights_forward(&self.state.gpu)
    }

    /// The material names, by material index.
    pub fn material_names(&self) -> &[String] {
        &self.state.gpu.material_names
    }

    /// Runs one frame of `request` (the beauty, and the display image when the output
    /// transform is on, read back but not converted); returns the
    /// per-pass GPU times, the total and the frame's CPU phases. For benchmarks.
    pub fn render_timed(&mut self, request: &FrameRequest) -> Result<TimedFrame> {
        let mut graph = RenderGraph::new();
        let passes = self.state.passes(&mut graph, request);
        graph.readback(&passes.beauty);
        if let Some(display) = &passes.display {
            graph.readback(display);
        }
        let out = run_checked(
            &self.device,
            &mut self.executor,
            &self.state.lighting,
            graph,
            request,
        )?;
        let timings = out
            .timings()
            .iter()
            .map(|t| (t.name.clone(), t.gpu_ms))
            .collect();
        Ok(TimedFrame {
            passes: timings,
            gpu_total_ms: out.total_gpu_ms(),
            cpu: out.cpu_times(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_aov_field_is_in_the_layout_and_only_their_targets_are_read_back() {
        let fields = sumi_gbuffer::layout::FIELDS;
        for name in AOV_FIELDS {
            assert!(fields.iter().any(|f| f.name == name), "{name}");
        }
        for name in EMISSION_FIELDS {
            assert!(fields.iter().any(|f| f.name == name), "{name}");
        }
        let read = |emission| -> Vec<usize> {
            (0..sumi_gbuffer::layout::TARGETS.len())
                .filter(|&i| aov_target(i, emission))
                .collect()
        };
        assert_eq!(read(false), [0, 1, 2, 4]);
        assert_eq!(read(true), [0, 1, 2, 4, 5]);
        assert_eq!(emission_target(), Some(5));
    }
}
