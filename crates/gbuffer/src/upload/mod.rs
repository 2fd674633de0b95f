//! The scene on the GPU, uploaded once: one vertex and one index buffer for all primitives,
//! the instance and material tables, textures with mips, the ramp atlas, and the frame
//! uniforms (the only thing written per frame, in place).

mod bone_ids;
mod ramp_atlas;
mod tables;
mod textures;
mod transparent_order;

pub use bone_ids::bone_table;
pub use ramp_atlas::{RampAtlas, DEFAULT_RAMP, RAMP_WIDTH};
pub use tables::{
    head_vectors, material_params, material_slots, model_and_flags, mtoon_outline_width,
    stencil_bits,
};
pub use textures::{sampler_desc, GpuTextures};
pub use transparent_order::{sort_transparent, TransparentDraw};

use crate::camera::View;
use crate::error::{GBufferError, Result};
use crate::gpu_types::{FrameUniforms, InstanceData, MaterialParams, TEXTURE_SLOTS};
use crate::scene::{AlphaMode, Scene, ToonModel, Vertex};
use std::hash::{Hash, Hasher};
use sumi_core::graph::StaticDescriptor;
use sumi_core::vk;
use sumi_core::{Buffer, BufferDesc, DescriptorKind, Device, Image, ImageDesc, MemoryLocation};
use sumi_core::{Sampler, SamplerDesc};

/// Which base-pass pipeline variant a draw needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct PipelineKey {
    /// Alpha-tested (MASK, and BLEND drawn as MASK).
    pub alpha_test: bool,
    /// No back-face culling.
    pub double_sided: bool,
    /// The instance's transform mirrors (negative determinant): front faces are clockwise.
    pub mirrored: bool,
    /// The material's feature row (`MaterialParams::ids`: shading model, texture slots, UV
    /// sets, transforms, MToon flags), specialised into the fragment shaders that read a
    /// material: CPU rasterisers run both sides of every branch, so the slot tests must fold
    /// when the pipeline is made (docs/performance.md, "Materials specialised").
    pub features: [u32; 4],
}

impl PipelineKey {
    /// The key of the depth-only variants, which read no material feature (the draws of
    /// one raster state share them).
    pub fn depth_only(self) -> PipelineKey {
        PipelineKey {
            features: [0; 4],
            ..self
        }
    }
}

/// One draw of the base pass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Draw {
    /// Row of the instance table.
    pub instance: u32,
    /// Row of the material table.
    pub material: u32,
    /// First index in the shared index buffer.
    pub first_index: u32,
    /// Number of indices.
    pub index_count: u32,
    /// Added to every index (the primitive's first vertex).
    pub vertex_offset: i32,
    /// Pipeline variant.
    pub key: PipelineKey,
    /// Stencil bits written.
    pub stencil: u32,
    /// Where the instance's vertices start in the posed vertex buffer, when it deforms
    /// (skinned or morphed): drawing passes bind that buffer for it.
    pub posed_vertex_offset: Option<i32>,
    /// Drawn into the eyebrow custom depth.
    pub eyebrow: bool,
    /// Drawn into the hair depth.
    pub hair: bool,
    /// A BLEND material's draw: drawn by the forward transparent pass, not into the
    /// G-buffer or the custom depths (the shadow map draws it alpha-tested).
    pub transparent: Option<TransparentDraw>,
    /// Its material has a hull outline (drawn by the outline pass, or right after the
    /// surface by the transparent pass).
    pub hull: bool,
}

impl Draw {
    /// Whether the draw goes into the G-buffer (it is not transparent).
    pub fn opaque(&self) -> bool {
        self.transparent.is_none()
    }
}

/// Whether material row `m` writes the G-buffer flag `flag` (the flags sit above the model
/// nibble of `ids.x`).
fn writes_flag(m: &MaterialParams, flag: u8) -> bool {
    (m.ids[0] >> 4) & u32::from(flag) != 0
}

/// A scene uploaded to the GPU.
pub struct GpuScene {
    /// All vertices (72-byte [`Vertex`]).
    pub vertices: Buffer,
    /// All indices (u32).
    pub indices: Buffer,
    /// The instance table ([`InstanceData`] per draw), host-visible: rewritten by
    /// [`GpuScene::set_pose`].
    pub instances: Buffer,
    /// Per instance-table row: the `Scene::instances` index it draws.
    pub instance_rows: Vec<usize>,
    /// The ID pass's humanoid bone id per drawn vertex (`upload::bone_table`), u32.
    pub bone_ids: Buffer,
    /// Per `Scene::instances` entry, where its draws' vertex indices start in `bone_ids`
    /// (written to `InstanceData::ids.w`).
    pub instance_bone_base: Vec<u32>,
    /// Skinning and morph buffers, when the scene deforms.
    pub deform: Option<crate::deform::GpuDeform>,
    /// The material table ([`MaterialParams`] per material), host-visible: expression
    /// binds rewrite rows in place.
    pub materials: Buffer,
    /// The frame uniforms ([`FrameUniforms`]), host-visible, rewritten by
    /// [`GpuScene::set_view`].
    pub frame: Buffer,
    /// Draws, opaque first, grouped by pipeline variant.
    pub draws: Vec<Draw>,
    /// Per material, its nine texture slots (see `gpu_types::TEXTURE_SLOTS`).
    pub material_textures: Vec<[(vk::ImageView, vk::Sampler); TEXTURE_SLOTS.len()]>,
    /// The material-table rows as uploaded.
    pub material_params: Vec<MaterialParams>,
    /// Material names, by material index.
    pub material_names: Vec<String>,
    /// The ramp atlas on the CPU (the Rust twin samples it).
    pub ramp_atlas: RampAtlas,
    /// The ramp atlas texture (RGBA8 sRGB, no mips).
    pub ramp_image: Image,
    /// Linear clamp sampler for the ramp atlas.
    pub ramp_sampler: Sampler,
    /// The uploaded textures.
    pub textures: GpuTextures,
    /// The view last written with [`GpuScene::set_view`].
    pub view: View,
    /// World-space bounds of every instance.
    pub bounds: crate::scene::Aabb,
    /// World-space bounds of the eyebrow instances (those drawn into the custom depth).
    pub eyebrow_bounds: crate::scene::Aabb,
    /// What the bounds are recomputed from when the pose changes.
    pub posed_bounds: crate::scene::motion::PosedBounds,
    /// Per draw, its instance's posed world-space bounds (empty when unknown); their
    /// centres are the transparent sort key.
    pub draw_bounds: Vec<crate::scene::Aabb>,
    /// Indices into `draws` of the transparent draws, in drawing order
    /// ([`sort_transparent`]), kept current by [`GpuScene::set_view`] and
    /// [`GpuScene::set_pose`].
    pub transparent_order: Vec<usize>,
    /// Materials the last pose's expression binds changed (their rows are rewritten, and
    /// restored when a later pose no longer binds them).
    pub bound_materials: Vec<usize>,
    /// A hash of everything the last pose wrote (node transforms, morph weights, the
    /// material rows its binds changed): equal fingerprints draw the same geometry, so a
    /// pass whose view has not moved either (the shadow map of a fixed rig) can be reused.
    pub pose_fingerprint: u64,
    /// Unique among the scenes this process uploaded (what a pass kept across frames is
    /// keyed by, with the pose fingerprint).
    pub uid: u64,
}

/// The next [`GpuScene::uid`].
static NEXT_SCENE_UID: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

/// Whether instance `i` is drawn with a toon eyebrow material.
fn is_eyebrow(scene: &Scene, i: usize) -> bool {
    scene
        .instances
        .get(i)
        .and_then(|inst| scene.primitives.get(inst.primitive))
        .and_then(|p| scene.materials.get(p.material))
        .and_then(|m| m.toon.as_ref())
        .is_some_and(|t| t.model == ToonModel::Eyebrow)
}

/// The draws, the instance-table rows, the `Scene::instances` index of each row, the deform
/// pass's layout and the ID pass's bone table with each instance's base in it.
struct DrawList {
    draws: Vec<Draw>,
    instances: Vec<InstanceData>,
    rows: Vec<usize>,
    deform: crate::deform::DeformLayout,
    bones: Vec<u32>,
    bone_base: Vec<u32>,
}

/// The instance-table row of instance `i` with node world transforms `worlds`: skinned
/// deformed instances are already in world space (identity).
fn instance_row(
    scene: &Scene,
    i: usize,
    worlds: Option<&[glam::Mat4]>,
    bone_base: &[u32],
) -> Option<InstanceData> {
    let inst = scene.instances.get(i)?;
    let p = scene.primitives.get(inst.primitive)?;
    let m = scene.materials.get(p.material)?;
    let skinned = p.skin.is_some() && inst.skin.is_some_and(|s| s < scene.skins.len());
    let world = match worlds {
        _ if skinned => glam::Mat4::IDENTITY,
        Some(w) => w.get(inst.node).copied().unwrap_or(inst.world),
        None => inst.world,
    };
    let mut row = tables::instance_data(&world, p.material as u32, stencil_bits(m), i as u32);
    row.ids[3] = bone_base.get(i).copied().unwrap_or(0);
    Some(row)
}

fn draw_list(scene: &Scene, materials: &[MaterialParams]) -> Result<DrawList> {
    let mut first_index = 0u32;
    let mut first_vertex = 0i32;
    let mut offsets = Vec::with_capacity(scene.primitives.len());
    for p in &scene.primitives {
        offsets.push((first_index, first_vertex));
        let too_many = || GBufferError::Invalid(format!("{}: too many vertices", p.name));
        first_index = first_index
            .checked_add(u32::try_from(p.indices.len()).map_err(|_| too_many())?)
            .ok_or_else(too_many)?;
        first_vertex = first_vertex
            .checked_add(i32::try_from(p.vertices.len()).map_err(|_| too_many())?)
            .ok_or_else(too_many)?;
    }
    let first_vertex: Vec<u32> = offsets.iter().map(|&(_, v)| v as u32).collect();
    let deform = crate::deform::DeformLayout::build(scene, &first_vertex);
    let deformed: Vec<(usize, u32)> = deform
        .instances
        .iter()
        .map(|d| (d.instance, d.job.dst))
        .collect();
    let (bones, bone_base) = bone_table(scene, &first_vertex, first_vertex_total(scene), &deformed);
    let mut draws = Vec::new();
    let mut instances = Vec::new();
    let mut rows = Vec::new();
    for (object, inst) in scene.instances.iter().enumerate() {
        let (Some(p), Some(&(first_index, vertex_offset))) = (
            scene.primitives.get(inst.primitive),
            offsets.get(inst.primitive),
        ) else {
            continue;
        };
        let (Some(m), Some(params)) = (scene.materials.get(p.material), materials.get(p.material))
        else {
            continue;
        };
        if p.indices.is_empty() {
            continue;
        }
        let stencil = stencil_bits(m);
        let row = instances.len() as u32;
        let Some(data) = instance_row(scene, object, None, &bone_base) else {
            continue;
        };
        instances.push(data);
        rows.push(object);
        let posed_vertex_offset = deform
            .instances
            .iter()
            .find(|d| d.instance == object)
            .map(|d| d.job.dst as i32);
        let model = m.toon.as_ref().map(|t| t.model);
        draws.push(Draw {
            instance: row,
            material: p.material as u32,
            first_index,
            index_count: p.indices.len() as u32,
            vertex_offset,
            key: PipelineKey {
                alpha_test: m.alpha_mode != AlphaMode::Opaque,
                double_sided: m.double_sided,
                mirrored: inst.world.determinant() < 0.0,
                features: params.ids,
            },
            stencil,
            posed_vertex_offset,
            eyebrow: model == Some(ToonModel::Eyebrow),
            hair: model == Some(ToonModel::Hair),
            transparent: m.is_transparent().then(|| TransparentDraw {
                queue: m.render_queue(),
                z_write: m.transparent_z_write(),
            }),
            hull: m.hull_outline().is_some(),
        });
    }
    draws.sort_by_key(|d| d.key);
    Ok(DrawList {
        draws,
        instances,
        rows,
        deform,
        bones,
        bone_base,
    })
}

/// Number of vertices of all primitives (the rest vertex buffer's length).
fn first_vertex_total(scene: &Scene) -> usize {
    scene.primitives.iter().map(|p| p.vertices.len()).sum()
}

/// A host-visible storage buffer holding `bytes` (rewritten in place between frames).
fn host_table(device: &Device, name: &str, bytes: &[u8]) -> Result<Buffer> {
    let mut buffer = Buffer::new(
        device,
        name,
        BufferDesc {
            size: bytes.len().max(16) as u64,
            usage: vk::BufferUsageFlags::STORAGE_BUFFER,
            location: MemoryLocation::CpuToGpu,
        },
    )?;
    buffer.write(0, bytes)?;
    Ok(buffer)
}

fn storage(
    device: &Device,
    name: &str,
    usage: vk::BufferUsageFlags,
    bytes: &[u8],
) -> Result<Buffer> {
    Ok(Buffer::with_data(device, name, usage, bytes)?)
}

impl GpuScene {
    /// Uploads `scene` (blocking; once per scene).
    pub fn upload(device: &Device, scene: &Scene) -> Result<GpuScene> {
        let vertices: Vec<Vertex> = scene
            .primitives
            .iter()
            .flat_map(|p| p.vertices.iter().copied())
            .collect();
        let indices: Vec<u32> = scene
            .primitives
            .iter()
            .flat_map(|p| p.indices.iter().copied())
            .collect();
        let ramp_atlas = RampAtlas::build(scene);
        let material_params: Vec<MaterialParams> = scene
            .materials
            .iter()
            .map(|m| material_params(scene, m, &ramp_atlas))
            .collect();
        let DrawList {
            draws,
            instances,
            rows: instance_rows,
            deform: layout,
            bones,
            bone_base,
        } = draw_list(scene, &material_params)?;
        let deform = crate::deform::GpuDeform::new(device, scene, layout)?;
        let uses = scene.materials.iter().flat_map(|m| {
            tables::material_slots(m)
                .into_iter()
                .filter_map(|(r, srgb)| r.map(|r| (r, srgb)))
        });
        let textures = GpuTextures::new(device, scene, uses)?;
        let material_textures = scene
            .materials
            .iter()
            .map(|m| {
                tables::material_slots(m).map(|(r, srgb)| textures.get(scene, r.as_ref(), srgb))
            })
            .collect();
        let ramp_desc = ImageDesc::new(
            vk::Format::R8G8B8A8_SRGB,
            RAMP_WIDTH,
            ramp_atlas.rows,
            vk::ImageUsageFlags::SAMPLED,
        );
        let frame = Buffer::new(
            device,
            "frame uniforms",
            BufferDesc {
                size: std::mem::size_of::<FrameUniforms>() as u64,
                usage: vk::BufferUsageFlags::UNIFORM_BUFFER,
                location: MemoryLocation::CpuToGpu,
            },
        )?;
        let mut gpu = GpuScene {
            vertices: storage(
                device,
                "scene vertices",
                vk::BufferUsageFlags::VERTEX_BUFFER | vk::BufferUsageFlags::STORAGE_BUFFER,
                Vertex::slice_bytes(&vertices),
            )?,
            indices: storage(
                device,
                "scene indices",
                vk::BufferUsageFlags::INDEX_BUFFER,
                &indices
                    .iter()
                    .flat_map(|i| i.to_le_bytes())
                    .collect::<Vec<u8>>(),
            )?,
            instances: host_table(
                device,
                "instance table",
                InstanceData::slice_as_bytes(&instances),
            )?,
            instance_rows,
            bone_ids: storage(
                device,
                "bone ids",
                vk::BufferUsageFlags::STORAGE_BUFFER,
                &bones
                    .iter()
                    .chain(std::iter::once(&0))
                    .flat_map(|b| b.to_le_bytes())
                    .collect::<Vec<u8>>(),
            )?,
            instance_bone_base: bone_base,
            deform,
            materials: host_table(
                device,
                "material table",
                MaterialParams::slice_as_bytes(&material_params),
            )?,
            frame,
            draws,
            material_textures,
            material_params,
            material_names: scene.materials.iter().map(|m| m.name.clone()).collect(),
            ramp_image: Image::with_data(device, "ramp atlas", ramp_desc, &ramp_atlas.rgba8)?,
            ramp_atlas,
            ramp_sampler: Sampler::new(device, "ramp sampler", SamplerDesc::LINEAR_CLAMP)?,
            textures,
            view: View::default(),
            // Both are set by the `set_pose` of the rest pose below.
            bounds: crate::scene::Aabb::EMPTY,
            eyebrow_bounds: crate::scene::Aabb::EMPTY,
            posed_bounds: crate::scene::motion::PosedBounds::new(scene),
            draw_bounds: Vec::new(),
            transparent_order: Vec::new(),
            bound_materials: Vec::new(),
            pose_fingerprint: 0,
            uid: NEXT_SCENE_UID.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
        };
        gpu.set_view(&View::default())?;
        gpu.set_pose(scene, &crate::scene::Pose::rest(scene))?;
        Ok(gpu)
    }

    /// The posed world-space bounds of the draws `keep` selects (empty when it selects none):
    /// where a pass that only matters for those draws' pixels can scissor to.
    pub fn bounds_of(&self, keep: impl Fn(&Draw) -> bool) -> crate::scene::Aabb {
        self.draws
            .iter()
            .zip(&self.draw_bounds)
            .filter(|(d, _)| keep(d))
            .fold(crate::scene::Aabb::EMPTY, |a, (_, b)| a.union(b))
    }

    /// Whether material `material` writes the G-buffer flag `flag` (`encoding::FLAG_*`).
    pub fn material_has_flag(&self, material: u32, flag: u8) -> bool {
        self.material_params
            .get(material as usize)
            .is_some_and(|m| writes_flag(m, flag))
    }

    /// Whether any material of the scene writes the G-buffer flag `flag`
    /// (`encoding::FLAG_*`): passes that only matter for such materials skip otherwise.
    pub fn any_material_has_flag(&self, flag: u8) -> bool {
        self.material_params.iter().any(|m| writes_flag(m, flag))
    }

    /// Writes the frame uniforms for `view`. Call between frames (sumi keeps one frame in
    /// flight, and the graph executor waits for it).
    pub fn set_view(&mut self, view: &View) -> Result<()> {
        self.view = *view;
        self.frame.write(0, view.uniforms().as_bytes())?;
        sort_transparent(
            &self.draws,
            &self.draw_bounds,
            &self.view,
            &mut self.transparent_order,
        );
        Ok(())
    }

    /// Poses the scene for the next frames: instance transforms follow the pose's node
    /// transforms, skinned and morphed instances are deformed by the deform pass, and the
    /// bounds follow the posed geometry. Call between frames.
    pub fn set_pose(&mut self, scene: &Scene, pose: &crate::scene::Pose) -> Result<()> {
        let worlds = pose.world_transforms(scene);
        let mut fingerprint = std::hash::DefaultHasher::new();
        let rows: Vec<InstanceData> = self
            .instance_rows
            .iter()
            .filter_map(|&i| instance_row(scene, i, Some(&worlds), &self.instance_bone_base))
            .collect();
        self.instances
            .write(0, InstanceData::slice_as_bytes(&rows))?;
        InstanceData::slice_as_bytes(&rows).hash(&mut fingerprint);
        for w in &worlds {
            w.to_cols_array().map(f32::to_bits).hash(&mut fingerprint);
        }
        for weights in &pose.weights {
            weights
                .iter()
                .map(|w| w.to_bits())
                .for_each(|b| b.hash(&mut fingerprint));
        }
        if let Some(deform) = &mut self.deform {
            deform.write_pose(scene, pose, &worlds)?;
        }
        let bound = crate::scene::motion::bound_materials(pose);
        let mut rows: Vec<usize> = bound.iter().chain(&self.bound_materials).copied().collect();
        rows.sort_unstable();
        rows.dedup();
        let size = std::mem::size_of::<MaterialParams>();
        for m in rows {
            let Some(material) = scene.materials.get(m) else {
                continue;
            };
            let posed = crate::scene::motion::posed_material(material, m, pose);
            let row = material_params(scene, &posed, &self.ramp_atlas);
            self.materials.write((m * size) as u64, row.as_bytes())?;
            (m, row.as_bytes()).hash(&mut fingerprint);
            if let Some(slot) = self.material_params.get_mut(m) {
                *slot = row;
            }
        }
        self.bound_materials = bound;
        self.pose_fingerprint = fingerprint.finish();
        let boxes = self.posed_bounds.instance_bounds(scene, pose, &worlds);
        let union = |keep: &dyn Fn(usize) -> bool| {
            boxes
                .iter()
                .enumerate()
                .filter(|&(i, _)| keep(i))
                .fold(crate::scene::Aabb::EMPTY, |a, (_, b)| a.union(b))
        };
        self.bounds = union(&|_| true);
        self.eyebrow_bounds = union(&|i| is_eyebrow(scene, i));
        let rows = &self.instance_rows;
        self.draw_bounds.clear();
        self.draw_bounds.extend(self.draws.iter().map(|d| {
            rows.get(d.instance as usize)
                .and_then(|&i| boxes.get(i))
                .copied()
                .unwrap_or(crate::scene::Aabb::EMPTY)
        }));
        sort_transparent(
            &self.draws,
            &self.draw_bounds,
            &self.view,
            &mut self.transparent_order,
        );
        Ok(())
    }

    /// The vertex buffer and vertex offset `draw` reads: the posed vertices when it deforms
    /// and the frame ran the deform pass (`posed`), the rest vertices otherwise.
    pub fn vertex_source(&self, draw: &Draw, posed: bool) -> (vk::Buffer, i32) {
        match (
            self.deform.as_ref().filter(|_| posed),
            draw.posed_vertex_offset,
        ) {
            (Some(d), Some(offset)) => (d.posed.raw, offset),
            _ => (self.vertices.raw, draw.vertex_offset),
        }
    }

    /// The per-draw descriptors of material `material`: texture slot i at `bindings[i]`
    /// (use the shader's generated binding constants; a shorter list binds fewer slots).
    pub fn material_descriptors(&self, material: u32, bindings: &[u32]) -> Vec<StaticDescriptor> {
        self.material_textures
            .get(material as usize)
            .map(|t| {
                t.iter()
                    .zip(bindings)
                    .map(|(&(view, sampler), &b)| StaticDescriptor::texture(b, view, sampler))
                    .collect()
            })
            .unwrap_or_default()
    }

    /// The frame uniforms, instance table and material table descriptors at the given
    /// bindings.
    pub fn table_descriptors(
        &self,
        frame: u32,
        instances: u32,
        materials: u32,
    ) -> [StaticDescriptor; 3] {
        [
            StaticDescriptor::buffer(frame, DescriptorKind::UniformBuffer, self.frame.raw),
            StaticDescriptor::buffer(instances, DescriptorKind::StorageBuffer, self.instances.raw),
            StaticDescriptor::buffer(materials, DescriptorKind::StorageBuffer, self.materials.raw),
        ]
    }
}
