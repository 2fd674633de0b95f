//! The pure compile step: validation, culling, pass order, derived usage and barriers.
//!
//! Nothing here touches a device, so every rule is unit-tested on the CPU.

use super::access::Access;
use super::builder::{RenderGraph, ResourceKind};
use super::handle::ResourceId;
use super::GraphError;
use ash::vk;
use std::collections::HashMap;

/// One derived barrier, recorded before a pass (or at the end of the frame).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Barrier {
    /// The resource it protects.
    pub resource: ResourceId,
    /// Whether it is an image barrier (else a buffer barrier).
    pub image: bool,
    /// Stages that must finish first.
    pub src_stage: vk::PipelineStageFlags2,
    /// Writes made available.
    pub src_access: vk::AccessFlags2,
    /// Stages that wait.
    pub dst_stage: vk::PipelineStageFlags2,
    /// Accesses made visible.
    pub dst_access: vk::AccessFlags2,
    /// Layout before (images).
    pub old_layout: vk::ImageLayout,
    /// Layout after (images).
    pub new_layout: vk::ImageLayout,
}

/// A pass that survived culling, with the barriers recorded before it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CompiledPass {
    /// Index of the pass in declaration order.
    pub index: usize,
    /// Barriers before the pass.
    pub barriers: Vec<Barrier>,
}

/// The result of compiling a graph: pure data.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CompiledGraph {
    /// The passes to run, in order.
    pub passes: Vec<CompiledPass>,
    /// Declaration indices of culled passes.
    pub culled: Vec<usize>,
    /// Barriers after the last pass (exports to their final state).
    pub final_barriers: Vec<Barrier>,
    /// Per resource: the image usage its uses need (empty for buffers and unused images).
    pub image_usage: Vec<vk::ImageUsageFlags>,
    /// Per resource: the buffer usage its uses need.
    pub buffer_usage: Vec<vk::BufferUsageFlags>,
    /// Per resource: whether a surviving pass uses it.
    pub used: Vec<bool>,
    /// Per resource: the positions in `passes` of its first and last use.
    pub lifetimes: Vec<Option<(usize, usize)>>,
    /// Per resource: the stages and the writes of its last uses, which whatever reuses its
    /// memory after it must wait for.
    pub last_use: Vec<(vk::PipelineStageFlags2, vk::AccessFlags2)>,
}

#[derive(Debug, Clone, Copy)]
struct MergedUse {
    resource: ResourceId,
    stage: vk::PipelineStageFlags2,
    access: vk::AccessFlags2,
    layout: vk::ImageLayout,
    reads: bool,
    writes: bool,
}

#[derive(Debug, Clone, Copy, Default)]
struct State {
    layout: vk::ImageLayout,
    write_stage: vk::PipelineStageFlags2,
    write_access: vk::AccessFlags2,
    written: bool,
    reader_stages: vk::PipelineStageFlags2,
    visible_stages: vk::PipelineStageFlags2,
    visible_access: vk::AccessFlags2,
}

/// Compiles `graph`.
pub fn compile(graph: &RenderGraph<'_>) -> Result<CompiledGraph, GraphError> {
    if let Some(e) = graph.errors.first() {
        return Err(e.clone());
    }
    let producers = check_reads(graph)?;
    let needed = needed_passes(graph, &producers);
    let mut compiled = CompiledGraph {
        passes: Vec::new(),
        culled: (0..graph.passes.len()).filter(|i| !needed[*i]).collect(),
        final_barriers: Vec::new(),
        image_usage: vec![vk::ImageUsageFlags::empty(); graph.resources.len()],
        buffer_usage: vec![vk::BufferUsageFlags::empty(); graph.resources.len()],
        used: vec![false; graph.resources.len()],
        lifetimes: vec![None; graph.resources.len()],
        last_use: Vec::new(),
    };
    let mut states: Vec<State> = graph.resources.iter().map(initial_state).collect();
    for index in (0..graph.passes.len()).filter(|&i| needed[i]) {
        let merged = merge_uses(graph, index)?;
        let mut barriers = Vec::new();
        for u in &merged {
            let r = u.resource.0 as usize;
            let info_usage = graph.passes[index]
                .uses
                .iter()
                .filter(|x| x.resource == u.resource)
                .map(|x| x.access.info());
            for info in info_usage {
                compiled.image_usage[r] |= info.image_usage;
                compiled.buffer_usage[r] |= info.buffer_usage;
            }
            compiled.used[r] = true;
            let position = compiled.passes.len();
            let lifetime = &mut compiled.lifetimes[r];
            *lifetime = Some((lifetime.map_or(position, |(first, _)| first), position));
            let is_image = graph.resources[r].is_image();
            if let Some(b) = transition(&mut states[r], u, is_image) {
                barriers.push(b);
            }
        }
        compiled.passes.push(CompiledPass { index, barriers });
    }
    compiled.last_use = states
        .iter()
        .map(|state| {
            let access = if state.written {
                state.write_access
            } else {
                vk::AccessFlags2::NONE
            };
            (state.write_stage | state.reader_stages, access)
        })
        .collect();
    for (r, node) in graph.resources.iter().enumerate() {
        let Some(final_state) = node.export else {
            continue;
        };
        let state = &states[r];
        let old_layout = state.layout;
        compiled.final_barriers.push(Barrier {
            resource: ResourceId(r as u32),
            image: true,
            src_stage: state.write_stage | state.reader_stages,
            src_access: if state.written {
                state.write_access
            } else {
                vk::AccessFlags2::NONE
            },
            dst_stage: final_state.stage,
            dst_access: final_state.access,
            old_layout,
            new_layout: final_state.layout,
        });
    }
    Ok(compiled)
}

fn initial_state(node: &super::builder::ResourceNode) -> State {
    match &node.kind {
        ResourceKind::ImportedImage(img) => State {
            layout: img.initial.layout,
            write_stage: img.initial.stage,
            write_access: img.initial.access,
            written: !img.initial.stage.is_empty() || !img.initial.access.is_empty(),
            ..State::default()
        },
        _ => State::default(),
    }
}

/// Checks every read names a version something produced; returns (resource, version) -> pass.
fn check_reads(graph: &RenderGraph<'_>) -> Result<HashMap<(ResourceId, u32), usize>, GraphError> {
    let mut producers = HashMap::new();
    for (index, pass) in graph.passes.iter().enumerate() {
        for u in &pass.uses {
            if let Some(v) = u.read_version {
                let node = &graph.resources[u.resource.0 as usize];
                if v == 0 && node.is_transient() {
                    return Err(GraphError::ReadBeforeWrite {
                        pass: pass.name.clone(),
                        resource: node.name.clone(),
                    });
                }
            }
        }
        for u in &pass.uses {
            if let Some(v) = u.write_version {
                producers.insert((u.resource, v), index);
            }
        }
    }
    Ok(producers)
}

/// Marks the passes that a root (side effect, readback, export) needs, walking producers.
fn needed_passes(
    graph: &RenderGraph<'_>,
    producers: &HashMap<(ResourceId, u32), usize>,
) -> Vec<bool> {
    let mut needed = vec![false; graph.passes.len()];
    let mut stack: Vec<usize> = graph
        .passes
        .iter()
        .enumerate()
        .filter(|(_, p)| p.side_effect)
        .map(|(i, _)| i)
        .collect();
    for (r, node) in graph.resources.iter().enumerate() {
        if node.export.is_none() {
            continue;
        }
        let last = graph.passes.iter().rposition(|p| {
            p.uses
                .iter()
                .any(|u| u.resource.0 as usize == r && u.write_version.is_some())
        });
        stack.extend(last);
    }
    while let Some(i) = stack.pop() {
        if std::mem::replace(&mut needed[i], true) {
            continue;
        }
        for u in &graph.passes[i].uses {
            if let Some(v) = u.read_version.filter(|&v| v > 0) {
                if let Some(&p) = producers.get(&(u.resource, v)) {
                    stack.push(p);
                }
            }
        }
    }
    needed
}

/// Merges the uses of each resource within one pass; different layouts are an error.
fn merge_uses(graph: &RenderGraph<'_>, index: usize) -> Result<Vec<MergedUse>, GraphError> {
    let pass = &graph.passes[index];
    let mut merged: Vec<MergedUse> = Vec::new();
    for u in &pass.uses {
        let info = u.access.info();
        let is_image = graph.resources[u.resource.0 as usize].is_image();
        let layout = if is_image {
            info.layout
        } else {
            vk::ImageLayout::UNDEFINED
        };
        if let Some(m) = merged.iter_mut().find(|m| m.resource == u.resource) {
            if m.layout != layout {
                return Err(GraphError::ConflictingUses {
                    pass: pass.name.clone(),
                    resource: graph.resources[u.resource.0 as usize].name.clone(),
                });
            }
            m.stage |= info.stage;
            m.access |= info.access;
            m.reads |= info.reads;
            m.writes |= info.writes;
        } else {
            merged.push(MergedUse {
                resource: u.resource,
                stage: info.stage,
                access: info.access,
                layout,
                reads: info.reads || u.access == Access::DepthAttachmentReadOnly,
                writes: info.writes,
            });
        }
    }
    Ok(merged)
}

/// Advances a resource's state through one use and returns the barrier it needs, if any.
fn transition(state: &mut State, u: &MergedUse, is_image: bool) -> Option<Barrier> {
    let layout_change = is_image && state.layout != u.layout;
    let covered = u.stage & !state.visible_stages == vk::PipelineStageFlags2::empty()
        && u.access & !state.visible_access == vk::AccessFlags2::empty();
    let raw = u.reads && state.written && !covered;
    let war_or_waw = u.writes && (state.written || !state.reader_stages.is_empty());
    let barrier = if layout_change || raw || war_or_waw {
        let (src_stage, src_access) = if state.written || !state.reader_stages.is_empty() {
            (
                state.write_stage | state.reader_stages,
                if state.written {
                    state.write_access
                } else {
                    vk::AccessFlags2::NONE
                },
            )
        } else {
            (vk::PipelineStageFlags2::NONE, vk::AccessFlags2::NONE)
        };
        Some(Barrier {
            resource: u.resource,
            image: is_image,
            src_stage,
            src_access,
            dst_stage: u.stage,
            dst_access: u.access,
            old_layout: if is_image {
                state.layout
            } else {
                vk::ImageLayout::UNDEFINED
            },
            new_layout: u.layout,
        })
    } else {
        None
    };
    if u.writes {
        state.write_stage = u.stage;
        state.write_access = u.access;
        state.written = true;
        state.reader_stages = vk::PipelineStageFlags2::empty();
        state.visible_stages = vk::PipelineStageFlags2::empty();
        state.visible_access = vk::AccessFlags2::empty();
    } else {
        if barrier.is_some() && layout_change {
            state.visible_stages = vk::PipelineStageFlags2::empty();
            state.visible_access = vk::AccessFlags2::empty();
        }
        state.reader_stages |= u.stage;
        state.visible_stages |= u.stage;
        state.visible_access |= u.access;
    }
    state.layout = u.layout;
    barrier
}
