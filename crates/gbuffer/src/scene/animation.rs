//! glTF animations: channels that drive a node's translation, rotation, scale or morph
//! weights from keyframes.

/// What a channel drives.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChannelPath {
    /// Local translation (3 values per key).
    Translation,
    /// Local rotation, a quaternion x, y, z, w (4 values per key).
    Rotation,
    /// Local scale (3 values per key).
    Scale,
    /// Morph weights of the node's mesh (one value per target per key).
    Weights,
}

/// How values between keys are found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    /// The previous key's value.
    Step,
    /// Linear (spherical linear for rotations).
    Linear,
    /// Cubic Hermite spline; each key holds in-tangent, value, out-tangent.
    CubicSpline,
}

/// One animated property of one node.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// Index into `Scene::nodes`.
    pub node: usize,
    /// The property.
    pub path: ChannelPath,
    /// Interpolation mode.
    pub interpolation: Interpolation,
    /// Key times in seconds, strictly increasing, finite, non-negative.
    pub times: Vec<f32>,
    /// Key values, flattened: `times.len() * components` values (three times that for
    /// CUBICSPLINE: in-tangent, value, out-tangent per key).
    pub values: Vec<f32>,
    /// Values per element (3, 4, or the morph target count for weights).
    pub components: usize,
}

/// A glTF animation (a clip).
#[derive(Debug, Clone, PartialEq)]
pub struct Animation {
    /// Name ("animation N" when unnamed).
    pub name: String,
    /// Its channels.
    pub channels: Vec<Channel>,
    /// The last key time of all channels, in seconds.
    pub duration: f32,
}

/// What a clip does after its last key.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Playback {
    /// Wraps around: time `duration + t` is time `t`.
    #[default]
    Loop,
    /// Holds the last key.
    Clamp,
}

impl Playback {
    /// The clip time of `time` for a clip of `duration` seconds.
    pub fn clip_time(self, time: f32, duration: f32) -> f32 {
        if duration <= 0.0 || !time.is_finite() {
            return 0.0;
        }
        match self {
            Playback::Loop => time.rem_euclid(duration),
            Playback::Clamp => time.clamp(0.0, duration),
        }
    }
}

impl Channel {
    /// The channel's value at `time` (seconds; clamped to the first and last key) into
    /// `out` (`components` values). Rotations come out normalised.
    pub fn sample(&self, time: f32, out: &mut [f32]) {
        let n = self.components;
        let keys = self.times.len();
        if keys == 0 || out.len() < n {
            return;
        }
        let stride = match self.interpolation {
            Interpolation::CubicSpline => 3 * n,
            _ => n,
        };
        let value_of = |k: usize| -> &[f32] {
            let base = k * stride + if stride == 3 * n { n } else { 0 };
            &self.values[base..base + n]
        };
        // The last key at or before `time`.
        let next = self.times.partition_point(|&t| t <= time);
        if next == 0 {
            out[..n].copy_from_slice(value_of(0));
        } else if next >= keys {
            out[..n].copy_from_slice(value_of(keys - 1));
        } else {
            let k = next - 1;
            let (t0, t1) = (self.times[k], self.times[next]);
            let dt = t1 - t0;
            let u = if dt > 0.0 { (time - t0) / dt } else { 0.0 };
            match self.interpolation {
                Interpolation::Step => out[..n].copy_from_slice(value_of(k)),
                Interpolation::Linear if self.path == ChannelPath::Rotation && n == 4 => {
                    let q = |v: &[f32]| glam::Quat::from_xyzw(v[0], v[1], v[2], v[3]);
                    let r = q(value_of(k)).slerp(q(value_of(next)), u);
                    out[..4].copy_from_slice(&r.to_array());
                }
                Interpolation::Linear => {
                    let (a, b) = (value_of(k), value_of(next));
                    for i in 0..n {
                        out[i] = a[i] + (b[i] - a[i]) * u;
                    }
                }
                Interpolation::CubicSpline => {
                    // glTF Appendix C: p(u) = (2u³−3u²+1)v0 + (u³−2u²+u)·dt·b0
                    //                         + (−2u³+3u²)v1 + (u³−u²)·dt·a1.
                    let (u2, u3) = (u * u, u * u * u);
                    let v0 = &self.values[k * stride + n..k * stride + 2 * n];
                    let b0 = &self.values[k * stride + 2 * n..k * stride + 3 * n];
                    let a1 = &self.values[next * stride..next * stride + n];
                    let v1 = &self.values[next * stride + n..next * stride + 2 * n];
                    for i in 0..n {
                        out[i] = (2.0 * u3 - 3.0 * u2 + 1.0) * v0[i]
                            + (u3 - 2.0 * u2 + u) * dt * b0[i]
                            + (-2.0 * u3 + 3.0 * u2) * v1[i]
                            + (u3 - u2) * dt * a1[i];
                    }
                }
            }
        }
        if self.path == ChannelPath::Rotation && n == 4 {
            let q = glam::Quat::from_xyzw(out[0], out[1], out[2], out[3]);
            let q = if q.length_squared() > 1e-12 {
                q.normalize()
            } else {
                glam::Quat::IDENTITY
            };
            out[..4].copy_from_slice(&q.to_array());
        }
    }
}

impl Animation {
    /// Applies the clip at clip time `time` (seconds) to `pose`: every channel overwrites the
    /// property it drives. Weights channels write as many weights as the node has.
    pub fn apply(&self, time: f32, pose: &mut crate::scene::Pose) {
        let mut value = Vec::new();
        for channel in &self.channels {
            value.clear();
            value.resize(channel.components, 0.0);
            channel.sample(time, &mut value);
            let Some(local) = pose.locals.get_mut(channel.node) else {
                continue;
            };
            match channel.path {
                ChannelPath::Translation => local.translation = glam::Vec3::from_slice(&value),
                ChannelPath::Scale => local.scale = glam::Vec3::from_slice(&value),
                ChannelPath::Rotation => {
                    local.rotation = glam::Quat::from_slice(&value);
                }
                ChannelPath::Weights => {
                    if let Some(weights) = pose.weights.get_mut(channel.node) {
                        for (w, v) in weights.iter_mut().zip(&value) {
                            *w = *v;
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn channel(path: ChannelPath, interpolation: Interpolation, values: Vec<f32>) -> Channel {
        let components = match path {
            ChannelPath::Rotation => 4,
            ChannelPath::Weights => 1,
            _ => 3,
        };
        Channel {
            node: 0,
            path,
            interpolation,
            times: vec![1.0, 3.0],
            values,
            components,
        }
    }

    fn at(c: &Channel, t: f32) -> Vec<f32> {
        let mut out = vec![0.0; c.components];
        c.sample(t, &mut out);
        out
    }

    #[test]
    fn step_and_linear_match_hand_computed_values() {
        let v = vec![0.0, 0.0, 0.0, 4.0, 8.0, -2.0];
        let step = channel(ChannelPath::Translation, Interpolation::Step, v.clone());
        assert_eq!(at(&step, 0.0), [0.0; 3]);
        assert_eq!(at(&step, 2.9), [0.0; 3]);
        assert_eq!(at(&step, 3.0), [4.0, 8.0, -2.0]);
        let linear = channel(ChannelPath::Translation, Interpolation::Linear, v);
        assert_eq!(at(&linear, 1.5), [1.0, 2.0, -0.5]);
        assert_eq!(at(&linear, 2.0), [2.0, 4.0, -1.0]);
        assert_eq!(at(&linear, 9.0), [4.0, 8.0, -2.0]);
    }

    #[test]
    fn linear_rotation_is_a_slerp() {
        let h = std::f32::consts::FRAC_1_SQRT_2;
        // Identity to 90° about Y: halfway is 45° about Y.
        let c = channel(
            ChannelPath::Rotation,
            Interpolation::Linear,
            vec![0.0, 0.0, 0.0, 1.0, 0.0, h, 0.0, h],
        );
        let q = glam::Quat::from_slice(&at(&c, 2.0));
        let expected = glam::Quat::from_rotation_y(std::f32::consts::FRAC_PI_4);
        assert!(q.dot(expected).abs() > 1.0 - 1e-6, "{q:?}");
    }

    #[test]
    fn cubic_spline_matches_the_hermite_formula() {
        // Scalar weights: key 0 (a=0, v=0, b=1), key 1 (a=-1, v=1, b=0); dt = 2.
        let c = channel(
            ChannelPath::Weights,
            Interpolation::CubicSpline,
            vec![0.0, 0.0, 1.0, -1.0, 1.0, 0.0],
        );
        // u = 0.5: 0.5·v1 + 0.125·dt·b0 − 0.125·dt·a1 = 0.5 + 0.25 + 0.25.
        assert!((at(&c, 2.0)[0] - 1.0).abs() < 1e-6);
        assert_eq!(at(&c, 1.0), [0.0]);
        assert_eq!(at(&c, 3.0), [1.0]);
    }

    #[test]
    fn playback_loops_or_clamps() {
        assert!((Playback::Loop.clip_time(5.5, 2.0) - 1.5).abs() < 1e-6);
        assert_eq!(Playback::Clamp.clip_time(5.5, 2.0), 2.0);
        assert_eq!(Playback::Clamp.clip_time(-1.0, 2.0), 0.0);
    }
}
