//! Descriptor bindings and push-constant size from SPIR-V, via spirq.

use std::collections::BTreeMap;

use spirq::prelude::{DescriptorType, ReflectConfig, Type, Variable};

use crate::BuildError;

/// The kind of a descriptor binding (mirrors `shader::DescriptorKind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) enum Kind {
    SampledImage,
    CombinedImageSampler,
    Sampler,
    StorageImage,
    UniformBuffer,
    StorageBuffer,
}

impl Kind {
    /// The name of the matching `shader::DescriptorKind` variant.
    pub(crate) fn variant(self) -> &'static str {
        match self {
            Kind::SampledImage => "SampledImage",
            Kind::CombinedImageSampler => "CombinedImageSampler",
            Kind::Sampler => "Sampler",
            Kind::StorageImage => "StorageImage",
            Kind::UniformBuffer => "UniformBuffer",
            Kind::StorageBuffer => "StorageBuffer",
        }
    }

    /// The kind of a spirq descriptor type, if sumi supports it.
    fn from_spirq(ty: &DescriptorType) -> Option<Self> {
        match ty {
            DescriptorType::SampledImage() => Some(Kind::SampledImage),
            DescriptorType::CombinedImageSampler() => Some(Kind::CombinedImageSampler),
            DescriptorType::Sampler() => Some(Kind::Sampler),
            DescriptorType::StorageImage(_) => Some(Kind::StorageImage),
            DescriptorType::UniformBuffer() => Some(Kind::UniformBuffer),
            DescriptorType::StorageBuffer(_) => Some(Kind::StorageBuffer),
            _ => None,
        }
    }
}

/// One statically used descriptor binding.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct Binding {
    pub(crate) set: u32,
    pub(crate) binding: u32,
    pub(crate) kind: Kind,
    pub(crate) count: u32,
    /// The GLSL variable name (block instance name, else block type name; may be empty).
    pub(crate) name: String,
}

/// What a shader's `main` entry point uses.
#[derive(Debug, Clone, Default)]
pub(crate) struct Reflection {
    /// Sorted by (set, binding); one entry per binding point.
    pub(crate) bindings: Vec<Binding>,
    /// Push-constant block size in bytes, 0 if none.
    pub(crate) push_constant_size: u32,
}

/// Reflects the entry point `main` of the optimized SPIR-V `words`, naming the bindings
/// from `named_words`, the unoptimized SPIR-V of the same source (the optimizer strips
/// names). `shader` names the shader in errors.
pub(crate) fn reflect(
    shader: &str,
    words: &[u32],
    named_words: &[u32],
) -> Result<Reflection, BuildError> {
    let fail = |reason: String| BuildError::Reflect {
        shader: shader.to_owned(),
        reason,
    };
    let names = binding_names(&entry_vars(named_words, true).map_err(fail)?);
    let mut reflection = Reflection::default();
    for var in &entry_vars(words, false).map_err(fail)? {
        match var {
            Variable::Descriptor { .. } => {
                let mut binding = binding(var).map_err(fail)?;
                if let Some(name) = names.get(&(binding.set, binding.binding)) {
                    binding.name.clone_from(name);
                }
                reflection.bindings.push(binding);
            }
            Variable::PushConstant { ty, .. } => {
                let size = push_constant_size(ty).map_err(fail)?;
                reflection.push_constant_size = reflection.push_constant_size.max(size);
            }
            _ => {}
        }
    }
    reflection.bindings = merge_aliases(reflection.bindings).map_err(fail)?;
    Ok(reflection)
}

/// The variables of entry point `main`: every declared one with `all`, else only those
/// statically used.
fn entry_vars(words: &[u32], all: bool) -> Result<Vec<Variable>, String> {
    let entry_points = ReflectConfig::new()
        .spv(words)
        .ref_all_rscs(all)
        .combine_img_samplers(false)
        .gen_unique_names(false)
        .reflect()
        .map_err(|e| e.to_string())?;
    entry_points
        .into_iter()
        .find(|ep| ep.name == "main")
        .map(|ep| ep.vars)
        .ok_or_else(|| "no entry point named `main`".to_owned())
}

/// The first non-empty name of a descriptor at each (set, binding) of `vars`.
fn binding_names(vars: &[Variable]) -> BTreeMap<(u32, u32), String> {
    let mut names = BTreeMap::new();
    for var in vars {
        if let Variable::Descriptor {
            name,
            desc_bind,
            ty,
            ..
        } = var
        {
            let name = variable_name(name.as_deref(), ty);
            if !name.is_empty() {
                names
                    .entry((desc_bind.set(), desc_bind.bind()))
                    .or_insert(name);
            }
        }
    }
    names
}

/// The binding described by a `Variable::Descriptor`.
fn binding(var: &Variable) -> Result<Binding, String> {
    let Variable::Descriptor {
        name,
        desc_bind,
        desc_ty,
        ty,
        nbind,
    } = var
    else {
        return Err("not a descriptor variable".to_owned());
    };
    let name = variable_name(name.as_deref(), ty);
    let kind = Kind::from_spirq(desc_ty).ok_or_else(|| {
        format!("variable `{name}` ({desc_bind}) has unsupported descriptor type {desc_ty:?}")
    })?;
    if *nbind == 0 {
        return Err(format!(
            "variable `{name}` ({desc_bind}) is an unsized descriptor array, which is not supported"
        ));
    }
    Ok(Binding {
        set: desc_bind.set(),
        binding: desc_bind.bind(),
        kind,
        count: *nbind,
        name,
    })
}

/// The instance name of a variable, or for a nameless block its type name.
fn variable_name(name: Option<&str>, ty: &Type) -> String {
    match (name, ty) {
        (Some(name), _) if !name.is_empty() => name.to_owned(),
        (_, Type::Struct(block)) => block.name().unwrap_or_default().to_owned(),
        _ => String::new(),
    }
}

/// The size in bytes of a push-constant block.
fn push_constant_size(ty: &Type) -> Result<u32, String> {
    let size = ty
        .nbyte()
        .ok_or_else(|| "cannot determine the push-constant block size".to_owned())?;
    u32::try_from(size).map_err(|_| format!("push-constant block of {size} bytes is too large"))
}

/// Sorts bindings and merges variables aliasing one binding point (they must agree on
/// kind and count; the first name is kept).
fn merge_aliases(mut bindings: Vec<Binding>) -> Result<Vec<Binding>, String> {
    bindings.sort_by(|a, b| (a.set, a.binding, &a.name).cmp(&(b.set, b.binding, &b.name)));
    let mut merged: Vec<Binding> = Vec::with_capacity(bindings.len());
    for binding in bindings {
        match merged.last() {
            Some(prev) if (prev.set, prev.binding) == (binding.set, binding.binding) => {
                if (prev.kind, prev.count) != (binding.kind, binding.count) {
                    return Err(format!(
                        "`{}` and `{}` share set {} binding {} but differ in kind or count",
                        prev.name, binding.name, binding.set, binding.binding
                    ));
                }
            }
            _ => merged.push(binding),
        }
    }
    Ok(merged)
}
