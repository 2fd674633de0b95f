//! Pipeline layouts derived from shader reflection and checked against what the host declares.

use crate::device::{Device, DeviceShared};
use crate::error::{CoreError, Result, VkContext};
use crate::shader::{DescriptorKind, ShaderSource};
use ash::vk;
use std::collections::BTreeMap;
use std::sync::Arc;

/// A descriptor binding the host promises to provide (set 0, pushed per pass).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct BindingDecl {
    /// Binding number (use the generated constant of the shader module).
    pub binding: u32,
    /// The kind of descriptor.
    pub kind: DescriptorKind,
}

impl BindingDecl {
    /// Shorthand constructor.
    pub const fn new(binding: u32, kind: DescriptorKind) -> Self {
        BindingDecl { binding, kind }
    }
}

/// One binding of a layout: what it is and which stages see it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LayoutBinding {
    /// Binding number.
    pub binding: u32,
    /// Descriptor kind.
    pub kind: DescriptorKind,
    /// Stages that use it.
    pub stages: vk::ShaderStageFlags,
}

/// Merges the reflected bindings of `shaders` and checks them against `declared`.
/// Pure, so it is unit-tested.
pub fn check_bindings(
    pipeline: &str,
    shaders: &[&ShaderSource],
    declared: &[BindingDecl],
) -> Result<Vec<LayoutBinding>> {
    let mismatch = |problem: String| CoreError::BindingMismatch {
        pipeline: pipeline.to_string(),
        problem,
    };
    let mut used: BTreeMap<u32, LayoutBinding> = BTreeMap::new();
    for shader in shaders {
        for b in shader.bindings {
            if b.set != 0 {
                return Err(mismatch(format!(
                    "{} uses set {} ({}); sumi pushes set 0 only",
                    shader.name, b.set, b.name
                )));
            }
            if b.count != 1 {
                return Err(mismatch(format!(
                    "{} binding {} ({}) is an array; not supported",
                    shader.name, b.binding, b.name
                )));
            }
            let entry = used.entry(b.binding).or_insert(LayoutBinding {
                binding: b.binding,
                kind: b.kind,
                stages: vk::ShaderStageFlags::empty(),
            });
            if entry.kind != b.kind {
                return Err(mismatch(format!(
                    "binding {} is {:?} in one stage and {:?} in {}",
                    b.binding, entry.kind, b.kind, shader.name
                )));
            }
            entry.stages |= shader.stage.vk();
        }
    }
    let mut seen = std::collections::BTreeSet::new();
    for d in declared {
        if !seen.insert(d.binding) {
            return Err(mismatch(format!("binding {} is declared twice", d.binding)));
        }
        match used.get(&d.binding) {
            None => {
                return Err(mismatch(format!(
                    "declares binding {} ({:?}) but no shader uses it",
                    d.binding, d.kind
                )))
            }
            Some(u) if u.kind != d.kind => {
                return Err(mismatch(format!(
                    "declares binding {} as {:?} but the shader has {:?}",
                    d.binding, d.kind, u.kind
                )))
            }
            Some(_) => {}
        }
    }
    if let Some(missing) = used.values().find(|u| !seen.contains(&u.binding)) {
        let name = shaders
            .iter()
            .flat_map(|s| s.bindings.iter())
            .find(|b| b.binding == missing.binding)
            .map_or("", |b| b.name);
        return Err(mismatch(format!(
            "shader uses binding {} ({name}, {:?}) that the pipeline does not declare",
            missing.binding, missing.kind
        )));
    }
    Ok(used.into_values().collect())
}

/// A push-descriptor set layout and the pipeline layout around it.
pub struct PipelineLayout {
    device: Arc<DeviceShared>,
    /// The raw pipeline layout.
    pub raw: vk::PipelineLayout,
    /// The push-descriptor set layout (set 0).
    pub set_layout: vk::DescriptorSetLayout,
    /// The bindings, sorted by number.
    pub bindings: Vec<LayoutBinding>,
    /// Push-constant size in bytes.
    pub push_constant_size: u32,
    /// Stages that see the push constants.
    pub push_constant_stages: vk::ShaderStageFlags,
}

impl PipelineLayout {
    /// Builds the layout for `shaders`, checking `declared` against their reflection.
    pub fn new(
        device: &Device,
        name: &str,
        shaders: &[&ShaderSource],
        declared: &[BindingDecl],
    ) -> Result<PipelineLayout> {
        let bindings = check_bindings(name, shaders, declared)?;
        let push_constant_size = shaders
            .iter()
            .map(|s| s.push_constant_size)
            .max()
            .unwrap_or(0);
        let limit = device.properties.limits.max_push_constants_size;
        if push_constant_size > limit {
            return Err(CoreError::BindingMismatch {
                pipeline: name.into(),
                problem: format!("{push_constant_size} bytes of push constants > limit {limit}"),
            });
        }
        let push_constant_stages = shaders
            .iter()
            .filter(|s| s.push_constant_size > 0)
            .fold(vk::ShaderStageFlags::empty(), |acc, s| acc | s.stage.vk());
        let vk_bindings: Vec<_> = bindings
            .iter()
            .map(|b| {
                vk::DescriptorSetLayoutBinding::default()
                    .binding(b.binding)
                    .descriptor_type(b.kind.vk())
                    .descriptor_count(1)
                    .stage_flags(b.stages)
            })
            .collect();
        let set_info = vk::DescriptorSetLayoutCreateInfo::default()
            .flags(vk::DescriptorSetLayoutCreateFlags::PUSH_DESCRIPTOR_KHR)
            .bindings(&vk_bindings);
        // SAFETY: valid create info.
        let set_layout = unsafe { device.raw.create_descriptor_set_layout(&set_info, None) }
            .vk("vkCreateDescriptorSetLayout")?;
        device.count_created();
        device.set_name(set_layout, &format!("{name} set 0"));
        let ranges = [vk::PushConstantRange::default()
            .stage_flags(push_constant_stages)
            .size(push_constant_size)];
        let set_layouts = [set_layout];
        let mut info = vk::PipelineLayoutCreateInfo::default().set_layouts(&set_layouts);
        if push_constant_size > 0 {
            info = info.push_constant_ranges(&ranges);
        }
        // SAFETY: valid create info.
        let raw = match unsafe { device.raw.create_pipeline_layout(&info, None) } {
            Ok(raw) => raw,
            Err(result) => {
                // SAFETY: unused set layout.
                unsafe { device.raw.destroy_descriptor_set_layout(set_layout, None) };
                device.count_destroyed();
                return Err(CoreError::Vulkan {
                    call: "vkCreatePipelineLayout",
                    result,
                });
            }
        };
        device.count_created();
        device.set_name(raw, &format!("{name} layout"));
        Ok(PipelineLayout {
            device: device.shared().clone(),
            raw,
            set_layout,
            bindings,
            push_constant_size,
            push_constant_stages,
        })
    }

    /// The layout binding with this number.
    pub fn binding(&self, binding: u32) -> Option<&LayoutBinding> {
        self.bindings.iter().find(|b| b.binding == binding)
    }
}

impl Drop for PipelineLayout {
    fn drop(&mut self) {
        // SAFETY: pipelines using this layout are destroyed first (they own it).
        unsafe {
            self.device.raw.destroy_pipeline_layout(self.raw, None);
            self.device
                .raw
                .destroy_descriptor_set_layout(self.set_layout, None);
        }
        self.device.count_destroyed();
        self.device.count_destroyed();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shader::{ReflectedBinding, ShaderStage};

    const FRAG_BINDINGS: &[ReflectedBinding] = &[
        ReflectedBinding {
            set: 0,
            binding: 0,
            kind: DescriptorKind::CombinedImageSampler,
            count: 1,
            name: "u_albedo",
        },
        ReflectedBinding {
            set: 0,
            binding: 2,
            kind: DescriptorKind::UniformBuffer,
            count: 1,
            name: "u_params",
        },
    ];
    const FRAG: ShaderSource = ShaderSource {
        name: "test.frag",
        stage: ShaderStage::Fragment,
        spirv: &[],
        bindings: FRAG_BINDINGS,
        push_constant_size: 0,
    };
    const VERT_BINDINGS: &[ReflectedBinding] = &[ReflectedBinding {
        set: 0,
        binding: 2,
        kind: DescriptorKind::UniformBuffer,
        count: 1,
        name: "u_params",
    }];
    const VERT: ShaderSource = ShaderSource {
        name: "test.vert",
        stage: ShaderStage::Vertex,
        spirv: &[],
        bindings: VERT_BINDINGS,
        push_constant_size: 16,
    };

    #[test]
    fn matching_declaration_merges_stages() {
        let declared = [
            BindingDecl::new(0, DescriptorKind::CombinedImageSampler),
            BindingDecl::new(2, DescriptorKind::UniformBuffer),
        ];
        let b = check_bindings("p", &[&VERT, &FRAG], &declared).unwrap();
        assert_eq!(b.len(), 2);
        assert_eq!(
            b[1].stages,
            vk::ShaderStageFlags::VERTEX | vk::ShaderStageFlags::FRAGMENT
        );
    }

    #[test]
    fn mismatches_are_errors() {
        let wrong_kind = [
            BindingDecl::new(0, DescriptorKind::StorageImage),
            BindingDecl::new(2, DescriptorKind::UniformBuffer),
        ];
        let e = check_bindings("p", &[&FRAG], &wrong_kind)
            .unwrap_err()
            .to_string();
        assert!(e.contains("binding 0") && e.contains("StorageImage"), "{e}");
        let missing = [BindingDecl::new(0, DescriptorKind::CombinedImageSampler)];
        let e = check_bindings("p", &[&FRAG], &missing)
            .unwrap_err()
            .to_string();
        assert!(e.contains("u_params"), "{e}");
        let extra = [
            BindingDecl::new(0, DescriptorKind::CombinedImageSampler),
            BindingDecl::new(2, DescriptorKind::UniformBuffer),
            BindingDecl::new(5, DescriptorKind::StorageBuffer),
        ];
        let e = check_bindings("p", &[&FRAG], &extra)
            .unwrap_err()
            .to_string();
        assert!(e.contains("binding 5") && e.contains("no shader"), "{e}");
    }
}
