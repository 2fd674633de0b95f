//! Decoded images and the samplers that read them.

/// A decoded image, always 8-bit RGBA, rows top to bottom (glTF UV (0,0) is the top-left).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ImageData {
    /// Where it came from ("image 2 (Face.png)").
    pub name: String,
    /// Width in texels.
    pub width: u32,
    /// Height in texels.
    pub height: u32,
    /// `width * height * 4` bytes.
    pub rgba8: Vec<u8>,
}

/// Texture filtering.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Filter {
    /// Nearest texel.
    Nearest,
    /// Bilinear.
    #[default]
    Linear,
}

/// Texture addressing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Wrap {
    /// Repeat.
    #[default]
    Repeat,
    /// Mirrored repeat.
    MirroredRepeat,
    /// Clamp to edge.
    ClampToEdge,
}

/// How a texture is sampled (a glTF sampler; defaults follow the glTF spec's suggestion of
/// linear filtering with trilinear mips).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct SamplerInfo {
    /// Magnification filter.
    pub mag: Filter,
    /// Minification filter.
    pub min: Filter,
    /// Mip filter; `None` = no mipmaps (glTF NEAREST/LINEAR min filters).
    pub mipmap: Option<Filter>,
    /// U addressing.
    pub wrap_u: Wrap,
    /// V addressing.
    pub wrap_v: Wrap,
}

/// A texture: an image and a sampler.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Texture {
    /// Index into `Scene::images`.
    pub image: usize,
    /// How to sample it.
    pub sampler: SamplerInfo,
}
