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
