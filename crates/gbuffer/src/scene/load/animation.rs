//! Animations: channels checked against their target node, sampler inputs (key times) and
//! outputs (key values) read and counted against `Limits::max_animation_values`.

use super::accessor::{Accept, Accessors};
use super::{label, Ctx};
use crate::scene::{Animation, Channel, ChannelPath, Interpolation, Mesh, Node, SceneError};
use gltf::json::{self, accessor::Type, animation::Property, validation::Checked};

/// Reads `root.animations`. Channels without a target node were dropped at parse (glTF
/// allows them; an extension would give their target).
pub(crate) fn animations(
    root: &json::Root,
    accessors: &Accessors,
    nodes: &[Node],
    meshes: &[Mesh],
    ctx: &Ctx,
) -> Result<Vec<Animation>, SceneError> {
    let mut budget = Budget {
        used: 0,
        cap: ctx.limits.max_animation_values,
    };
    let mut out = Vec::with_capacity(root.animations.len());
    for (a, animation) in root.animations.iter().enumerate() {
        let what = label("animation", a, animation.name.as_deref());
        let mut channels = Vec::with_capacity(animation.channels.len());
        for (c, channel) in animation.channels.iter().enumerate() {
            let cwhat = format!("{what} channel {c}");
            channels.push(read_channel(
                root,
                accessors,
                (animation, channel),
                &cwhat,
                (nodes, meshes),
                &mut budget,
            )?);
        }
        let duration = channels
            .iter()
            .filter_map(|c| c.times.last().copied())
            .fold(0.0f32, f32::max);
        out.push(Animation {
            name: animation
                .name
                .clone()
                .unwrap_or_else(|| format!("animation {a}")),
            channels,
            duration,
        });
    }
    Ok(out)
}

/// Key values read so far, against the cap.
struct Budget {
    used: u64,
    cap: u64,
}

impl Budget {
    /// Reserves accessor `index`'s `count × dims` values, or fails naming the limit. Returns
    /// the most elements the read may then hold.
    fn reserve(
        &mut self,
        root: &json::Root,
        index: usize,
        role: &str,
        dims: u64,
        ctx: &Ctx,
    ) -> Result<u64, SceneError> {
        let count = root.accessors.get(index).map_or(0, |a| a.count.0);
        let values = count.saturating_mul(dims);
        let total = self.used.saturating_add(values);
        if total > self.cap {
            return Err(ctx.too_large(format!(
                "accessor {index} ({role}): {total} animation values in all, the limit \
                 (max_animation_values) is {}",
                self.cap
            )));
        }
        self.used = total;
        Ok(count)
    }
}

fn read_channel(
    root: &json::Root,
    accessors: &Accessors,
    (animation, channel): (&json::Animation, &json::animation::Channel),
    what: &str,
    (nodes, meshes): (&[Node], &[Mesh]),
    budget: &mut Budget,
) -> Result<Channel, SceneError> {
    let ctx = accessors.ctx;
    let node = channel.target.node.value();
    let Some(target) = nodes.get(node) else {
        return Err(ctx.content(format!(
            "{what}: target node {node} does not exist (the file has {} nodes)",
            nodes.len()
        )));
    };
    let s = channel.sampler.value();
    let sampler = animation
        .samplers
        .get(s)
        .ok_or_else(|| ctx.content(format!("{what}: sampler {s} does not exist")))?;
    let Checked::Valid(property) = channel.target.path else {
        return Err(ctx.content(format!("{what}: invalid target path")));
    };
    let Checked::Valid(interpolation) = sampler.interpolation else {
        return Err(ctx.content(format!("{what}: sampler {s}: invalid interpolation")));
    };
    let interpolation = match interpolation {
        json::animation::Interpolation::Step => Interpolation::Step,
        json::animation::Interpolation::Linear => Interpolation::Linear,
        json::animation::Interpolation::CubicSpline => Interpolation::CubicSpline,
    };
    let (path, components, type_, accept) = match property {
        Property::Translation => (ChannelPath::Translation, 3, Type::Vec3, Accept::Float),
        Property::Scale => (ChannelPath::Scale, 3, Type::Vec3, Accept::Float),
        Property::Rotation => (ChannelPath::Rotation, 4, Type::Vec4, Accept::FloatOrNorm),
        Property::MorphTargetWeights => {
            let targets = target
                .mesh
                .and_then(|m| meshes.get(m))
                .map_or(0, |m| m.weights.len());
            if targets == 0 {
                return Err(ctx.content(format!(
                    "{what}: animates the weights of {}, whose mesh has no morph targets",
                    label("node", node, Some(&target.name))
                )));
            }
            (
                ChannelPath::Weights,
                targets,
                Type::Scalar,
                Accept::FloatOrNorm,
            )
        }
    };

    let input = sampler.input.value();
    let role = format!("input of {what}");
    let room = budget.reserve(root, input, &role, 1, ctx)?;
    let (_, times) = accessors.floats(input, &role, &[Type::Scalar], Accept::Float, room)?;
    check_times(&times).map_err(|p| ctx.content(format!("accessor {input} ({role}): {p}")))?;

    let output = sampler.output.value();
    let role = format!("output of {what}");
    let dims = if type_ == Type::Scalar {
        1
    } else {
        components as u64
    };
    let room = budget.reserve(root, output, &role, dims, ctx)?;
    let (_, values) = accessors.floats(output, &role, &[type_], accept, room)?;
    let per_key = components
        * if interpolation == Interpolation::CubicSpline {
            3
        } else {
            1
        };
    let expected = times.len().checked_mul(per_key);
    if expected != Some(values.len()) {
        let spline = if per_key > components {
            " × 3 (CUBICSPLINE)"
        } else {
            ""
        };
        return Err(ctx.content(format!(
            "accessor {output} ({role}): {} values, but {} keys × {components} components{spline} \
             need {}",
            values.len(),
            times.len(),
            expected.map_or("more".into(), |e| e.to_string())
        )));
    }
    Ok(Channel {
        node,
        path,
        interpolation,
        times,
        values,
        components,
    })
}

/// Key times must be at least one, non-negative and strictly increasing (finiteness is
/// checked by the read).
fn check_times(times: &[f32]) -> Result<(), String> {
    if times.is_empty() {
        return Err("has no keys".into());
    }
    if let Some(k) = times.iter().position(|&t| t < 0.0) {
        return Err(format!("key {k} has negative time {}", times[k]));
    }
    if let Some(k) = times.windows(2).position(|w| w[1] <= w[0]) {
        return Err(format!(
            "key times are not strictly increasing: key {} is {} after {}",
            k + 1,
            times[k + 1],
            times[k]
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_times_must_increase_strictly_from_zero_up() {
        assert!(check_times(&[0.0, 0.5, 1.0]).is_ok());
        assert!(check_times(&[]).is_err());
        assert!(check_times(&[-0.1, 0.5]).unwrap_err().contains("negative"));
        assert!(check_times(&[0.0, 0.5, 0.5])
            .unwrap_err()
            .contains("strictly increasing"));
    }
}
