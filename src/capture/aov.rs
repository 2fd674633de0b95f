//! AOVs (arbitrary output variables) of a frame, taken from its read-back G-buffer: the
//! layers a compositor expects next to the beauty.

use crate::renderer::{Frame, GBufferData};
use glam::Vec4;

/// One AOV the user can ask for with `--aov`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, clap::ValueEnum)]
pub enum Aov {
    /// Linear camera depth `Z` (positive distance along the view axis; infinity on
    /// background), in the beauty layer.
    Depth,
    /// Linear base colour, layer `albedo` (R, G, B).
    Albedo,
    /// World-space unit normal, layer `N` (X, Y, Z).
    Normal,
    /// Shading-model ID and flags, layer `shading` (`model`, `flags`).
    Shading,
    /// Line inputs, layer `lines` (`outline` ID, `lines` mask, `hair` mask).
    Lines,
    /// Material index, layer `material` (`index`).
    Material,
    /// Ambient occlusion, layer `ao` (`Y`).
    Ao,
    /// Linear emitted radiance (the material's emissive factor times its emissive texture,
    /// as lighting adds it; 0 on background), layer `emission` (R, G, B). Needs the
    /// emission target read back (`FrameRequest::emission`); without it the layer
    /// is left out, with a warning.
    Emission,
    /// Object id (the `Scene::instances` index + 1, 0 on background) from the ID pass,
    /// layer `object` (`id`, 32-bit float).
    Object,
    /// Humanoid bone id (`HumanBone as u32 + 1`, the bone with the largest skin weight; 0
    /// when none), layer `bone` (`id`, 32-bit float; the names are in the header comments).
    Bone,
    /// Cryptomatte layers `CryptoMaterial` and `CryptoObject` (four ranks each, coverage
    /// from the supersamples) with their manifests in the header.
    Cryptomatte,
}

impl Aov {
    /// Every AOV.
    pub const ALL: [Aov; 11] = [
        Aov::Depth,
        Aov::Albedo,
        Aov::Normal,
        Aov::Shading,
        Aov::Lines,
        Aov::Material,
        Aov::Ao,
        Aov::Emission,
        Aov::Object,
        Aov::Bone,
        Aov::Cryptomatte,
    ];

    /// Whether the AOV needs the ID pass (`FrameRequest::ids`).
    pub fn needs_ids(self) -> bool {
        matches!(self, Aov::Object | Aov::Bone | Aov::Cryptomatte)
    }

    /// Whether the AOV needs the G-buffer read back (`FrameRequest::gbuffer`).
    pub fn needs_gbuffer(self) -> bool {
        !self.needs_ids()
    }

    /// The G-buffer fields the AOV decodes (`sumi_gbuffer::layout::FIELDS` names).
    pub fn gbuffer_fields(self) -> &'static [&'static str] {
        match self {
            Aov::Albedo => &["base_color_r", "base_color_g", "base_color_b"],
            Aov::Normal => &["normal_oct_x", "normal_oct_y"],
            Aov::Shading => &["shading_model", "flags"],
            Aov::Lines => &["outline_id", "lines_mask", "hair_mask"],
            Aov::Material => &["material_index"],
            Aov::Ao => &["ao"],
            // The material's emissive factor multiplies the texel.
            Aov::Emission => &["emission_r", "emission_g", "emission_b", "material_index"],
            Aov::Depth | Aov::Object | Aov::Bone | Aov::Cryptomatte => &[],
        }
    }
}

/// The G-buffer targets (bit i = `sumi_gbuffer::layout::TARGETS[i]`) that `aovs` decode:
/// what `FrameRequest::gbuffer_targets` should read back for them.
pub fn gbuffer_targets(aovs: &[Aov]) -> u32 {
    sumi_gbuffer::layout::FIELDS
        .iter()
        .filter(|f| aovs.iter().any(|a| a.gbuffer_fields().contains(&f.name)))
        .fold(0, |mask, f| mask | 1 << f.target)
}

/// An image layer: a name ("" for the main layer) and named single-float channels.
#[derive(Debug, Clone, PartialEq)]
pub struct Layer {
    /// Layer name ("" = the main layer with the beauty).
    pub name: &'static str,
    /// Channels, in the order given.
    pub channels: Vec<(&'static str, Vec<f32>)>,
}

/// Linear camera depth of every pixel (infinity on background).
pub fn linear_depth(frame: &Frame, gbuffer: &GBufferData) -> Vec<f32> {
    let inv = frame.view.proj.inverse();
    gbuffer
        .depth
        .iter()
        .enumerate()
        .map(|(i, &d)| {
            if d >= 1.0 {
                return f32::INFINITY;
            }
            let (x, y) = (
                (i as u32 % frame.width) as f32,
                (i as u32 / frame.width) as f32,
            );
            let ndc = Vec4::new(
                (x + 0.5) / frame.width as f32 * 2.0 - 1.0,
                (y + 0.5) / frame.height as f32 * 2.0 - 1.0,
                d,
                1.0,
            );
            let p = inv * ndc;
            -p.z / p.w
        })
        .collect()
}

/// The layers of `aovs` for `frame` (which must carry its G-buffer), beauty first.
pub fn layers(frame: &Frame, aovs: &[Aov]) -> Vec<Layer> {
    let [r, g, b, a] = frame.beauty_planes();
    let mut out = aov_layers(frame, aovs);
    let rgba = [("R", r), ("G", g), ("B", b), ("A", a)];
    out[0].channels.splice(0..0, rgba);
    out
}

/// The beauty's channels as the GPU wrote them (half floats), deinterleaved: R, G, B, A.
pub fn beauty_halves(frame: &Frame) -> [Vec<half::f16>; 4] {
    let n = frame.pixel_count();
    let mut planes = [(); 4].map(|_| Vec::with_capacity(n));
    for p in frame.beauty_rgba16f.chunks_exact(8) {
        for (c, plane) in planes.iter_mut().enumerate() {
            plane.push(half::f16::from_le_bytes([p[c * 2], p[c * 2 + 1]]));
        }
    }
    planes
}

/// The layers of [`layers`] without the beauty's R, G, B, A (the main layer first, holding
/// `Z` when asked for), for writers that take the beauty as half floats directly. Each pixel
/// of the G-buffer is decoded once, straight into the requested channels.
pub fn aov_layers(frame: &Frame, aovs: &[Aov]) -> Vec<Layer> {
    warn_missing(frame, aovs);
    quiet_aov_layers(frame, aovs)
}

/// Warns of the layers of `aovs` that `frame` cannot give (the emission target or the ID
/// image not read back); [`quiet_aov_layers`] leaves them out.
pub(super) fn warn_missing(frame: &Frame, aovs: &[Aov]) {
    let emission_missing = frame.gbuffer.as_ref().is_some_and(|g| !g.has_emission());
    if aovs.contains(&Aov::Emission) && emission_missing {
        tracing::warn!(
            "no emission layer: the emission target was not read back \
             (FrameRequest::emission)"
        );
    }
    if frame.ids.is_none() && aovs.iter().any(|a| matches!(a, Aov::Object | Aov::Bone)) {
        tracing::warn!("no object/bone layer: the frame has no ID image (FrameRequest::ids)");
    }
}

/// [`aov_layers`] without its warnings (for writers that call it for each band of rows).
pub(super) fn quiet_aov_layers(frame: &Frame, aovs: &[Aov]) -> Vec<Layer> {
    let mut main = Layer {
        name: "",
        channels: Vec::new(),
    };
    let ids = id_layers(frame, aovs);
    let Some(g) = frame.gbuffer.as_ref() else {
        let mut out = vec![main];
        out.extend(ids);
        return out;
    };
    if aovs.contains(&Aov::Depth) {
        main.channels.push(("Z", linear_depth(frame, g)));
    }
    let specs: Vec<LayerSpec> = aovs
        .iter()
        .filter(|&&aov| aov != Aov::Emission || g.has_emission())
        .filter_map(|&aov| layer_spec(aov))
        .collect();
    let mut planes = decode_planes(g, frame.pixel_count(), &specs);
    let mut out = vec![main];
    out.extend(ids);
    for spec in &specs {
        let channels = spec
            .channels
            .iter()
            .map(|c| (c.name, planes.next().unwrap_or_default()))
            .collect();
        out.push(Layer {
            name: spec.name,
            channels,
        });
    }
    out
}

/// The meaning of the `bone` layer's ids for the header comments:
/// `bones=1:hips,2:spine,...` (VRM 1.0 names; 0 is no bone).
pub fn bone_legend() -> String {
    let names: Vec<String> = sumi_gbuffer::scene::HumanBone::all()
        .map(|b| format!("{}:{}", b as u32 + 1, b.name()))
        .collect();
    format!("bones={}", names.join(","))
}

/// The `object` and `bone` layers of `aovs` from the frame's ID image (none without one).
fn id_layers(frame: &Frame, aovs: &[Aov]) -> Vec<Layer> {
    let Some(ids) = frame.ids.as_ref() else {
        return Vec::new();
    };
    [(Aov::Object, "object", 0), (Aov::Bone, "bone", 1)]
        .into_iter()
        .filter(|(aov, ..)| aovs.contains(aov))
        .map(|(_, name, word)| Layer {
            name,
            channels: vec![("id", ids.iter().map(|p| p[word] as f32).collect())],
        })
        .collect()
}

/// The value of a channel at a covered pixel: from its decoded G-buffer and the frame's
/// G-buffer data (for per-material values).
type ChannelValue = fn(&sumi_gbuffer::GBuffer, &GBufferData) -> f32;

/// One channel of a G-buffer AOV: its name, its value at a covered pixel and on background.
struct ChannelSpec {
    name: &'static str,
    value: ChannelValue,
    background: f32,
}

/// A G-buffer AOV layer: its name and channels.
struct LayerSpec {
    name: &'static str,
    channels: Vec<ChannelSpec>,
}

/// A channel that is 0 on background.
fn masked(name: &'static str, value: ChannelValue) -> ChannelSpec {
    ChannelSpec {
        name,
        value,
        background: 0.0,
    }
}

/// The G-buffer layer of `aov` (`None` for depth, which comes from the depth buffer, and
/// for the ID pass's layers).
fn layer_spec(aov: Aov) -> Option<LayerSpec> {
    let (name, channels) = match aov {
        Aov::Depth | Aov::Object | Aov::Bone | Aov::Cryptomatte => return None,
        Aov::Albedo => (
            "albedo",
            vec![
                masked("R", |d, _| d.base_color.x),
                masked("G", |d, _| d.base_color.y),
                masked("B", |d, _| d.base_color.z),
            ],
        ),
        Aov::Normal => (
            "N",
            vec![
                masked("X", |d, _| d.normal.x),
                masked("Y", |d, _| d.normal.y),
                masked("Z", |d, _| d.normal.z),
            ],
        ),
        Aov::Shading => (
            "shading",
            vec![
                masked("model", |d, _| f32::from(d.shading_model)),
                masked("flags", |d, _| f32::from(d.flags)),
            ],
        ),
        Aov::Lines => (
            "lines",
            vec![
                masked("outline", |d, _| f32::from(d.outline_id)),
                masked("lines", |d, _| d.lines_mask),
                masked("hair", |d, _| d.hair_mask),
            ],
        ),
        Aov::Material => (
            "material",
            vec![ChannelSpec {
                name: "index",
                value: |d, _| f32::from(d.material_index),
                background: -1.0,
            }],
        ),
        Aov::Ao => ("ao", vec![masked("Y", |d, _| d.ao)]),
        Aov::Emission => (
            "emission",
            vec![
                masked("R", |d, g| g.emission(d).x),
                masked("G", |d, g| g.emission(d).y),
                masked("B", |d, g| g.emission(d).z),
            ],
        ),
    };
    Some(LayerSpec { name, channels })
}

/// The planes of every channel of `specs`, in order, decoding each of the `pixels` pixels
/// of `g` once.
fn decode_planes(
    g: &GBufferData,
    pixels: usize,
    specs: &[LayerSpec],
) -> std::vec::IntoIter<Vec<f32>> {
    let channels: Vec<&ChannelSpec> = specs.iter().flat_map(|s| &s.channels).collect();
    let mut planes: Vec<Vec<f32>> = channels
        .iter()
        .map(|_| Vec::with_capacity(pixels))
        .collect();
    if channels.is_empty() {
        return planes.into_iter();
    }
    let depth = &g.depth[..pixels.min(g.depth.len())];
    let mut i = 0;
    while i < depth.len() {
        // A run of background pixels is filled at once.
        let run = depth[i..].iter().take_while(|&&d| d >= 1.0).count();
        if run > 0 {
            for (plane, c) in planes.iter_mut().zip(&channels) {
                plane.resize(plane.len() + run, c.background);
            }
            i += run;
            continue;
        }
        let decoded = g.decode(i);
        for (plane, c) in planes.iter_mut().zip(&channels) {
            plane.push((c.value)(&decoded, g));
        }
        i += 1;
    }
    planes.into_iter()
}

/// Whether a channel holds IDs or depths that must not be averaged.
fn is_discrete(layer: &str, channel: &str) -> bool {
    matches!(
        (layer, channel),
        ("", "Z")
            | ("shading", _)
            | ("material", _)
            | ("lines", "outline")
            | ("object", _)
            | ("bone", _)
    )
}

/// Box-filters `layers` of a `width` x `height` image (multiples of `n`) down by `n`:
/// continuous channels are averaged, IDs and depth take each block's centre sample.
pub fn downsample(layers: &[Layer], width: u32, height: u32, n: u32) -> Vec<Layer> {
    if n <= 1 {
        return layers.to_vec();
    }
    let (w, h) = (width / n, height / n);
    layers
        .iter()
        .map(|layer| Layer {
            name: layer.name,
            channels: layer
                .channels
                .iter()
                .map(|(name, values)| {
                    let discrete = is_discrete(layer.name, name);
                    let out = (0..w * h)
                        .map(|i| {
                            let (bx, by) = ((i % w) * n, (i / w) * n);
                            if discrete {
                                return values[((by + n / 2) * width + bx + n / 2) as usize];
                            }
                            let mut sum = 0.0;
                            for y in by..by + n {
                                for x in bx..bx + n {
                                    sum += values[(y * width + x) as usize];
                                }
                            }
                            sum / (n * n) as f32
                        })
                        .collect();
                    (*name, out)
                })
                .collect(),
        })
        .collect()
}

#[cfg(test)]
mod target_tests {
    use super::*;

    fn target_of(field: &str) -> u32 {
        sumi_gbuffer::layout::FIELDS
            .iter()
            .find(|f| f.name == field)
            .map(|f| f.target as u32)
            .expect("a field of the layout")
    }

    #[test]
    fn each_aov_reads_back_only_the_targets_of_its_fields() {
        assert_eq!(gbuffer_targets(&[Aov::Depth, Aov::Object]), 0);
        assert_eq!(
            gbuffer_targets(&[Aov::Normal]),
            1 << target_of("normal_oct_x")
        );
        let emission = gbuffer_targets(&[Aov::Emission]);
        assert_ne!(emission & 1 << target_of("emission_r"), 0);
        assert_ne!(
            emission & 1 << target_of("material_index"),
            0,
            "the factor's material"
        );
        let all = gbuffer_targets(&Aov::ALL);
        for aov in Aov::ALL {
            for field in aov.gbuffer_fields() {
                assert_ne!(all & 1 << target_of(field), 0, "{aov:?} {field}");
            }
        }
    }
}
