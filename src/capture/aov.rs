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
}

impl Aov {
    /// Every AOV.
    pub const ALL: [Aov; 7] = [
        Aov::Depth,
        Aov::Albedo,
        Aov::Normal,
        Aov::Shading,
        Aov::Lines,
        Aov::Material,
        Aov::Ao,
    ];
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
/// `Z` when asked for), for writers that take the beauty as half floats directly.
pub fn aov_layers(frame: &Frame, aovs: &[Aov]) -> Vec<Layer> {
    let pixels = frame.pixel_count();
    let channel = |f: &dyn Fn(usize) -> f32| (0..pixels).map(f).collect::<Vec<f32>>();
    let mut main = Layer {
        name: "",
        channels: Vec::new(),
    };
    let mut out = Vec::new();
    let Some(g) = frame.gbuffer.as_ref() else {
        return vec![main];
    };
    let decoded: Vec<sumi_gbuffer::GBuffer> = (0..pixels).map(|i| g.decode(i)).collect();
    let background = |i: usize| g.depth[i] >= 1.0;
    let masked = |i: usize, v: f32| if background(i) { 0.0 } else { v };
    for aov in aovs {
        match aov {
            Aov::Depth => main.channels.push(("Z", linear_depth(frame, g))),
            Aov::Albedo => out.push(Layer {
                name: "albedo",
                channels: vec![
                    ("R", channel(&|i| masked(i, decoded[i].base_color.x))),
                    ("G", channel(&|i| masked(i, decoded[i].base_color.y))),
                    ("B", channel(&|i| masked(i, decoded[i].base_color.z))),
                ],
            }),
            Aov::Normal => out.push(Layer {
                name: "N",
                channels: vec![
                    ("X", channel(&|i| masked(i, decoded[i].normal.x))),
                    ("Y", channel(&|i| masked(i, decoded[i].normal.y))),
                    ("Z", channel(&|i| masked(i, decoded[i].normal.z))),
                ],
            }),
            Aov::Shading => out.push(Layer {
                name: "shading",
                channels: vec![
                    (
                        "model",
                        channel(&|i| masked(i, f32::from(decoded[i].shading_model))),
                    ),
                    (
                        "flags",
                        channel(&|i| masked(i, f32::from(decoded[i].flags))),
                    ),
                ],
            }),
            Aov::Lines => out.push(Layer {
                name: "lines",
                channels: vec![
                    (
                        "outline",
                        channel(&|i| masked(i, f32::from(decoded[i].outline_id))),
                    ),
                    ("lines", channel(&|i| masked(i, decoded[i].lines_mask))),
                    ("hair", channel(&|i| masked(i, decoded[i].hair_mask))),
                ],
            }),
            Aov::Material => out.push(Layer {
                name: "material",
                channels: vec![(
                    "index",
                    channel(&|i| {
                        if background(i) {
                            -1.0
                        } else {
                            f32::from(decoded[i].material_index)
                        }
                    }),
                )],
            }),
            Aov::Ao => out.push(Layer {
                name: "ao",
                channels: vec![("Y", channel(&|i| masked(i, decoded[i].ao)))],
            }),
        }
    }
    out.insert(0, main);
    out
}

/// Whether a channel holds IDs or depths that must not be averaged.
fn is_discrete(layer: &str, channel: &str) -> bool {
    matches!(
        (layer, channel),
        ("", "Z") | ("shading", _) | ("material", _) | ("lines", "outline")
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
