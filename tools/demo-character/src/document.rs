//! Assembles the character: meshes, textures, materials, nodes, camera and lights, written
//! as one GLB (every array and key in a fixed order).

use crate::body::{collar_mesh, neck_mesh, ribbon_mesh, torso_mesh};
use crate::gltf::{glb, Json};
use crate::hair::{cap_mesh, strands_mesh};
use crate::head::{eye_mesh, eyebrow_mesh, head_meshes, HEAD_CENTER};
use crate::mesh::Mesh;
use crate::textures as tex;
use anyhow::{ensure, Result};
use glam::{DQuat, DVec3};

/// The name of the head frame the face material uses.
pub const HEAD_NAME: &str = "head";
/// The index of the "Head" node in the written file.
pub const HEAD_NODE: usize = 2;

/// The light rig written into the file (`KHR_lights_punctual`, directional lights placed by
/// nodes): the same key / fill / rim as `sumi_toon::LightRig::key_fill_rim`.
pub const LIGHTS: [RigLight; 3] = [
    RigLight {
        name: "Key",
        direction: [0.5, -0.55, -0.65],
        color: [1.0, 0.97, 0.92],
        intensity: 1.0,
    },
    RigLight {
        name: "Fill",
        direction: [-0.7, -0.2, -0.5],
        color: [0.8, 0.88, 1.0],
        intensity: 0.25,
    },
    RigLight {
        name: "Rim",
        direction: [0.2, -0.3, 0.9],
        color: [1.0, 1.0, 1.0],
        intensity: 0.35,
    },
];

/// One directional light of the rig.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigLight {
    /// Node and light name.
    pub name: &'static str,
    /// The direction the light travels, world space (normalised when written).
    pub direction: [f64; 3],
    /// Linear colour.
    pub color: [f64; 3],
    /// Intensity (1 = the toon formulas' unit light).
    pub intensity: f64,
}

/// The camera: portrait framing of head and shoulders from the front.
pub const CAMERA_POSITION: [f64; 3] = [0.0, 1.42, 1.5];
/// The camera's vertical field of view, radians.
pub const CAMERA_YFOV: f64 = 0.36;

/// What went into the file.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Stats {
    /// Triangles of every primitive.
    pub triangles: usize,
    /// Vertices of every primitive.
    pub vertices: usize,
    /// `(primitive name, triangles)`, in file order.
    pub primitives: Vec<(String, usize)>,
    /// `(image name, PNG bytes)`, in file order.
    pub images: Vec<(String, usize)>,
    /// Size of the GLB.
    pub bytes: usize,
}

/// A glTF mesh: its name and its primitives (name, geometry, material index).
type MeshGroup = (&'static str, Vec<(&'static str, Mesh, usize)>);

/// The binary chunk and the arrays that index into it.
#[derive(Default)]
struct Builder {
    bin: Vec<u8>,
    views: Vec<Json>,
    accessors: Vec<Json>,
    images: Vec<Json>,
    textures: Vec<Json>,
    image_sizes: Vec<(String, usize)>,
}

const ARRAY_BUFFER: usize = 34962;
const ELEMENT_ARRAY_BUFFER: usize = 34963;
const FLOAT: usize = 5126;
const UNSIGNED_SHORT: usize = 5123;
const UNSIGNED_INT: usize = 5125;

impl Builder {
    fn view(&mut self, bytes: &[u8], target: Option<usize>) -> usize {
        while self.bin.len() % 4 != 0 {
            self.bin.push(0);
        }
        let mut v = Json::obj([
            ("buffer", Json::from(0)),
            ("byteOffset", Json::from(self.bin.len())),
            ("byteLength", Json::from(bytes.len())),
        ]);
        if let Some(t) = target {
            v.push("target", Json::from(t));
        }
        self.bin.extend_from_slice(bytes);
        self.views.push(v);
        self.views.len() - 1
    }

    fn floats(&mut self, values: &[f32], count: usize, kind: &str, bounds: bool) -> usize {
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let view = self.view(&bytes, Some(ARRAY_BUFFER));
        let mut a = Json::obj([
            ("bufferView", Json::from(view)),
            ("componentType", Json::from(FLOAT)),
            ("count", Json::from(count)),
            ("type", Json::from(kind)),
        ]);
        if bounds {
            let n = values.len() / count;
            let (mut lo, mut hi) = (vec![f32::INFINITY; n], vec![f32::NEG_INFINITY; n]);
            for v in values.chunks_exact(n) {
                for k in 0..n {
                    lo[k] = lo[k].min(v[k]);
                    hi[k] = hi[k].max(v[k]);
                }
            }
            a.push("min", Json::nums(lo.iter().map(|&v| v as f64)));
            a.push("max", Json::nums(hi.iter().map(|&v| v as f64)));
        }
        self.accessors.push(a);
        self.accessors.len() - 1
    }

    fn indices(&mut self, indices: &[u32], vertices: usize) -> usize {
        let (bytes, kind): (Vec<u8>, usize) = if vertices <= u16::MAX as usize {
            let b = indices
                .iter()
                .flat_map(|&i| (i as u16).to_le_bytes())
                .collect();
            (b, UNSIGNED_SHORT)
        } else {
            (
                indices.iter().flat_map(|i| i.to_le_bytes()).collect(),
                UNSIGNED_INT,
            )
        };
        let view = self.view(&bytes, Some(ELEMENT_ARRAY_BUFFER));
        self.accessors.push(Json::obj([
            ("bufferView", Json::from(view)),
            ("componentType", Json::from(kind)),
            ("count", Json::from(indices.len())),
            ("type", Json::from("SCALAR")),
        ]));
        self.accessors.len() - 1
    }

    fn primitive(&mut self, mesh: &Mesh, material: usize) -> Result<Json> {
        mesh.validate().map_err(anyhow::Error::msg)?;
        let f3 = |v: &[DVec3]| -> Vec<f32> {
            v.iter()
                .flat_map(|p| [p.x as f32, p.y as f32, p.z as f32])
                .collect()
        };
        let n = mesh.positions.len();
        let position = self.floats(&f3(&mesh.positions), n, "VEC3", true);
        let normals: Vec<DVec3> = mesh.normals.iter().map(|v| v.normalize()).collect();
        let normal = self.floats(&f3(&normals), n, "VEC3", false);
        let uvs: Vec<f32> = mesh
            .uvs
            .iter()
            .flat_map(|t| [t.x as f32, t.y as f32])
            .collect();
        let uv = self.floats(&uvs, n, "VEC2", false);
        let indices = self.indices(&mesh.indices, n);
        Ok(Json::obj([
            (
                "attributes",
                Json::obj([
                    ("POSITION", Json::from(position)),
                    ("NORMAL", Json::from(normal)),
                    ("TEXCOORD_0", Json::from(uv)),
                ]),
            ),
            ("indices", Json::from(indices)),
            ("material", Json::from(material)),
        ]))
    }

    /// Adds a PNG image and a texture of it with `sampler`; returns the texture index.
    fn texture(&mut self, name: &str, png: Vec<u8>, sampler: usize) -> usize {
        let view = self.view(&png, None);
        self.image_sizes.push((name.to_owned(), png.len()));
        self.images.push(Json::obj([
            ("name", Json::from(name)),
            ("bufferView", Json::from(view)),
            ("mimeType", Json::from("image/png")),
        ]));
        self.textures.push(Json::obj([
            ("sampler", Json::from(sampler)),
            ("source", Json::from(self.images.len() - 1)),
        ]));
        self.textures.len() - 1
    }
}

/// Sampler 0: linear, no mips, repeat (textures on wrapping UVs).
const REPEAT: usize = 0;
/// Sampler 1: linear, no mips, clamped (ramps, the face shadow map, the face's masks).
const CLAMP: usize = 1;

// No sampler asks for mipmaps: the textures are small (at most 512 texels) and drawn about
// 1:1 or magnified in portrait framings, and on lavapipe mipmapped textures pick wrong mip
// levels along triangle edges (a wireframe of darker or lighter lines, most visible on
// high-contrast masks such as the hair highlight band).

fn samplers() -> Json {
    let s = |min: usize, wrap: usize| {
        Json::obj([
            ("magFilter", Json::from(9729)),
            ("minFilter", Json::from(min)),
            ("wrapS", Json::from(wrap)),
            ("wrapT", Json::from(wrap)),
        ])
    };
    Json::Arr(vec![s(9729, 10497), s(9729, 33071)])
}

fn info(texture: usize) -> Json {
    Json::obj([("index", Json::from(texture))])
}

fn lin3(c: &str) -> Json {
    Json::nums(tex::linear(tex::hex(c)))
}

fn factor4(c: &str) -> Json {
    let [r, g, b] = tex::linear(tex::hex(c));
    Json::nums([r, g, b, 1.0])
}

/// A material: name, base colour (texture or sRGB hex factor), double-sidedness and the
/// toon object.
fn material(name: &str, base: Result<usize, &str>, double_sided: bool, toon: Json) -> Json {
    let mut pbr = Json::obj::<&str>([]);
    match base {
        Ok(texture) => pbr.push("baseColorTexture", info(texture)),
        Err(hex) => pbr.push("baseColorFactor", factor4(hex)),
    }
    pbr.push("metallicFactor", Json::Num(0.0));
    pbr.push("roughnessFactor", Json::Num(1.0));
    let mut m = Json::obj([("name", Json::from(name)), ("pbrMetallicRoughness", pbr)]);
    if double_sided {
        m.push("doubleSided", Json::from(true));
    }
    m.push("extensions", Json::obj([("SUMI_materials_toon", toon)]));
    m
}

fn ramp(atlas: usize, row: &str) -> Json {
    let index = tex::RAMP_ROWS
        .iter()
        .position(|r| *r == row)
        .expect("a ramp row of the atlas");
    Json::obj([
        ("index", Json::from(atlas)),
        ("row", Json::from(index)),
        ("rows", Json::from(tex::RAMP_ROWS.len())),
    ])
}

/// A rotation that turns -Z (the way glTF lights shine) towards unit `d`.
fn shine_along(d: DVec3) -> DQuat {
    let from = DVec3::NEG_Z;
    let c = from.cross(d);
    DQuat::from_xyzw(c.x, c.y, c.z, 1.0 + from.dot(d)).normalize()
}

fn quat(q: DQuat) -> Json {
    Json::nums([q.x, q.y, q.z, q.w])
}

fn vec3(v: DVec3) -> Json {
    Json::nums([v.x, v.y, v.z])
}

/// Builds the GLB and reports what is in it.
pub fn build_with_stats() -> Result<(Vec<u8>, Stats)> {
    let mut b = Builder::default();

    // Textures.
    let t_face = b.texture(
        "face_color",
        tex::paint_rgb(tex::FACE_TEXTURE_SIZE, tex::face_color)?,
        CLAMP,
    );
    let t_face_lines = b.texture(
        "face_lines",
        tex::paint_gray(tex::FACE_TEXTURE_SIZE, tex::face_lines)?,
        CLAMP,
    );
    let t_face_mask = b.texture(
        "face_shadow_mask",
        tex::paint_gray(tex::FACE_MAP_SIZE, tex::face_shadow_mask)?,
        CLAMP,
    );
    let map = tex::face_shadow_map()?;
    ensure!(
        map.report.is_monotone(),
        "face masks are not monotone: {:?}",
        map.report
    );
    let t_face_map = b.texture("face_shadow_map", tex::face_map_png(&map)?, CLAMP);
    let atlas = tex::ramp_atlas()?;
    let t_ramps = b.texture("ramps", tex::ramp_png(&atlas)?, CLAMP);
    let t_skin_ao = b.texture(
        "skin_ao",
        tex::paint_gray(tex::SKIN_AO_SIZE, tex::skin_ao)?,
        REPEAT,
    );
    let t_eye = b.texture(
        "eye_color",
        tex::paint_rgb(tex::EYE_TEXTURE_SIZE, tex::eye_color)?,
        CLAMP,
    );
    let t_hair = b.texture(
        "hair_color",
        tex::paint_rgb(tex::HAIR_TEXTURE_SIZE, tex::hair_color)?,
        REPEAT,
    );
    let t_highlight = b.texture(
        "hair_highlight",
        tex::paint_gray(tex::HAIR_TEXTURE_SIZE, tex::hair_highlight)?,
        REPEAT,
    );
    let t_cloth = b.texture(
        "cloth_color",
        tex::paint_rgb(tex::CLOTH_TEXTURE_SIZE, tex::cloth_color)?,
        REPEAT,
    );
    let t_cloth_ao = b.texture(
        "cloth_ao",
        tex::paint_gray(tex::CLOTH_TEXTURE_SIZE, tex::cloth_ao)?,
        REPEAT,
    );
    let t_cloth_mask = b.texture(
        "cloth_shadow_mask",
        tex::paint_gray(tex::CLOTH_TEXTURE_SIZE, tex::cloth_shadow_mask)?,
        REPEAT,
    );
    let t_collar = b.texture(
        "collar_color",
        tex::paint_rgb(tex::CLOTH_TEXTURE_SIZE, tex::collar_color)?,
        REPEAT,
    );

    // Materials.
    let outline_skin = lin3("#6b3a3a");
    let rim_skin = Json::nums([0.45, 0.3, 0.28]);
    let materials = vec![
        material(
            "Face",
            Ok(t_face),
            false,
            Json::obj([
                ("model", Json::from("face")),
                ("ramp", ramp(t_ramps, "skin")),
                ("faceShadowMap", info(t_face_map)),
                ("faceShadowSmoothing", Json::Num(0.015)),
                ("head", Json::from(HEAD_NAME)),
                ("shadowMask", info(t_face_mask)),
                ("shadowMaskAlpha", Json::Num(0.0)),
                ("linesMask", info(t_face_lines)),
                ("rimColor", rim_skin.clone()),
                ("rimExponent", Json::Num(4.0)),
                ("rimThreshold", Json::Num(0.5)),
                ("outlineColor", outline_skin.clone()),
                ("outlineWidth", Json::Num(1.6)),
            ]),
        ),
        material(
            "Skin",
            Err("#ffe9df"),
            false,
            Json::obj([
                ("model", Json::from("body")),
                ("ramp", ramp(t_ramps, "skin")),
                ("aoTexture", info(t_skin_ao)),
                ("aoIntensity", Json::Num(1.0)),
                ("rimColor", rim_skin),
                ("outlineColor", outline_skin),
                ("outlineWidth", Json::Num(1.6)),
            ]),
        ),
        material(
            "Eye",
            Ok(t_eye),
            false,
            Json::obj([
                ("model", Json::from("body")),
                ("ramp", ramp(t_ramps, "eye")),
                ("rimColor", Json::nums([0.0, 0.0, 0.0])),
                ("outlineColor", lin3("#2a1f33")),
                ("outlineWidth", Json::Num(1.2)),
            ]),
        ),
        material(
            "Eyebrow",
            Err("#3a2d52"),
            false,
            Json::obj([
                ("model", Json::from("eyebrow")),
                ("ramp", ramp(t_ramps, "hair")),
                ("rimColor", Json::nums([0.0, 0.0, 0.0])),
                ("outlineColor", lin3("#1e1630")),
                ("outlineWidth", Json::Num(1.0)),
            ]),
        ),
        material(
            "Hair",
            Ok(t_hair),
            true,
            Json::obj([
                ("model", Json::from("hair")),
                ("highlightMask", info(t_highlight)),
                ("highlightIntensity", Json::Num(1.0)),
                ("shininess", Json::Num(10.0)),
                ("highlightEdges", Json::nums([0.3, 0.5])),
                ("rimColor", Json::nums([0.32, 0.28, 0.5])),
                ("outlineColor", lin3("#1e1630")),
                ("outlineWidth", Json::Num(2.0)),
            ]),
        ),
        material(
            "Cloth",
            Ok(t_cloth),
            false,
            Json::obj([
                ("model", Json::from("body")),
                ("ramp", ramp(t_ramps, "cloth")),
                ("aoTexture", info(t_cloth_ao)),
                ("shadowMask", info(t_cloth_mask)),
                ("shadowMaskAlpha", Json::Num(0.25)),
                ("rimColor", Json::nums([0.22, 0.25, 0.45])),
                ("outlineColor", lin3("#10122a")),
                ("outlineWidth", Json::Num(2.0)),
            ]),
        ),
        material(
            "Collar",
            Ok(t_collar),
            true,
            Json::obj([
                ("model", Json::from("body")),
                ("ramp", ramp(t_ramps, "cloth")),
                ("rimColor", Json::nums([0.25, 0.25, 0.3])),
                ("outlineColor", lin3("#10122a")),
                ("outlineWidth", Json::Num(1.6)),
            ]),
        ),
        material(
            "Ribbon",
            Err("#d8334a"),
            false,
            Json::obj([
                ("model", Json::from("body")),
                ("ramp", ramp(t_ramps, "cloth")),
                ("rimColor", Json::nums([0.4, 0.15, 0.2])),
                ("outlineColor", lin3("#3a0a14")),
                ("outlineWidth", Json::Num(1.4)),
            ]),
        ),
    ];
    let (face, skin, eye, eyebrow, hair, cloth, collar, ribbon) = (0, 1, 2, 3, 4, 5, 6, 7);

    // Meshes.
    let (face_mesh, head_rest) = head_meshes();
    let mut eyes = eye_mesh(-1.0);
    eyes.append(&eye_mesh(1.0));
    let mut brows = eyebrow_mesh(-1.0);
    brows.append(&eyebrow_mesh(1.0));
    let groups: Vec<MeshGroup> = vec![
        (
            "Body",
            vec![
                ("Torso", torso_mesh(), cloth),
                ("Neck", neck_mesh(), skin),
                ("Collar", collar_mesh(), collar),
                ("Ribbon", ribbon_mesh(), ribbon),
            ],
        ),
        (
            "Face",
            vec![("Face", face_mesh, face), ("Head skin", head_rest, skin)],
        ),
        ("Eyes", vec![("Eyes", eyes, eye)]),
        ("Eyebrows", vec![("Eyebrows", brows, eyebrow)]),
        (
            "Hair",
            vec![
                ("Hair cap", cap_mesh(), hair),
                ("Hair strands", strands_mesh(), hair),
            ],
        ),
    ];
    let mut meshes = Vec::new();
    let mut primitives = Vec::new();
    let (mut triangles, mut vertices) = (0, 0);
    for (name, prims) in &groups {
        let mut list = Vec::new();
        for (pname, mesh, mat) in prims {
            list.push(b.primitive(mesh, *mat)?);
            triangles += mesh.triangle_count();
            vertices += mesh.positions.len();
            primitives.push((pname.to_string(), mesh.triangle_count()));
        }
        meshes.push(Json::obj([
            ("name", Json::from(*name)),
            ("primitives", Json::Arr(list)),
        ]));
    }

    // Nodes: 0 root, 1 body, 2 head (+ 3..=6 its meshes), 7 camera, 8..=10 lights.
    let node = |name: &str, extra: Vec<(&str, Json)>| {
        let mut n = Json::obj([("name", Json::from(name))]);
        for (k, v) in extra {
            n.push(k, v);
        }
        n
    };
    let mut nodes = vec![
        node(
            "Demo",
            vec![(
                "children",
                Json::Arr([1, 2, 7, 8, 9, 10].map(Json::from).to_vec()),
            )],
        ),
        node("Body", vec![("mesh", Json::from(0))]),
        node(
            "Head",
            vec![
                ("children", Json::Arr([3, 4, 5, 6].map(Json::from).to_vec())),
                ("translation", vec3(HEAD_CENTER)),
            ],
        ),
        node("Face", vec![("mesh", Json::from(1))]),
        node("Eyes", vec![("mesh", Json::from(2))]),
        node("Eyebrows", vec![("mesh", Json::from(3))]),
        node("Hair", vec![("mesh", Json::from(4))]),
        node(
            "Camera",
            vec![
                ("camera", Json::from(0)),
                ("translation", Json::nums(CAMERA_POSITION)),
            ],
        ),
    ];
    debug_assert_eq!(nodes.len(), 8);
    let mut lights = Vec::new();
    for (i, l) in LIGHTS.iter().enumerate() {
        let d = DVec3::from_array(l.direction).normalize();
        nodes.push(node(
            &format!("{} light", l.name),
            vec![
                ("rotation", quat(shine_along(d))),
                ("translation", vec3(HEAD_CENTER - d * 2.0)),
                (
                    "extensions",
                    Json::obj([("KHR_lights_punctual", Json::obj([("light", Json::from(i))]))]),
                ),
            ],
        ));
        lights.push(Json::obj([
            ("name", Json::from(l.name)),
            ("type", Json::from("directional")),
            ("color", Json::nums(l.color)),
            ("intensity", Json::Num(l.intensity)),
        ]));
    }
    ensure!(
        matches!(&nodes[HEAD_NODE], Json::Obj(p) if p[0].1 == Json::from("Head")),
        "the Head node moved"
    );

    let doc = Json::obj([
        (
            "asset",
            Json::obj([
                ("version", Json::from("2.0")),
                ("generator", Json::from("sumi-demo-character")),
                (
                    "copyright",
                    Json::from("generated by the sumi project's own code (tools/demo-character)"),
                ),
            ]),
        ),
        (
            "extensionsUsed",
            Json::Arr(vec![
                Json::from("KHR_lights_punctual"),
                Json::from("SUMI_materials_toon"),
            ]),
        ),
        (
            "extensions",
            Json::obj([
                (
                    "KHR_lights_punctual",
                    Json::obj([("lights", Json::Arr(lights))]),
                ),
                (
                    "SUMI_materials_toon",
                    Json::obj([(
                        "heads",
                        Json::Arr(vec![Json::obj([
                            ("name", Json::from(HEAD_NAME)),
                            ("node", Json::from(HEAD_NODE)),
                            ("front", Json::nums([0.0, 0.0, 1.0])),
                            ("right", Json::nums([-1.0, 0.0, 0.0])),
                        ])]),
                    )]),
                ),
            ]),
        ),
        ("scene", Json::from(0)),
        (
            "scenes",
            Json::Arr(vec![Json::obj([
                ("name", Json::from("Demo")),
                ("nodes", Json::Arr(vec![Json::from(0)])),
            ])]),
        ),
        ("nodes", Json::Arr(nodes)),
        (
            "cameras",
            Json::Arr(vec![Json::obj([
                ("name", Json::from("Portrait")),
                ("type", Json::from("perspective")),
                (
                    "perspective",
                    Json::obj([
                        ("yfov", Json::Num(CAMERA_YFOV)),
                        ("znear", Json::Num(0.05)),
                        ("zfar", Json::Num(20.0)),
                    ]),
                ),
            ])]),
        ),
        ("meshes", Json::Arr(meshes)),
        ("materials", Json::Arr(materials)),
        ("textures", Json::Arr(std::mem::take(&mut b.textures))),
        ("images", Json::Arr(std::mem::take(&mut b.images))),
        ("samplers", samplers()),
        ("accessors", Json::Arr(std::mem::take(&mut b.accessors))),
        ("bufferViews", Json::Arr(std::mem::take(&mut b.views))),
        (
            "buffers",
            Json::Arr(vec![Json::obj([("byteLength", Json::from(b.bin.len()))])]),
        ),
    ]);
    let bytes = glb(&doc, &b.bin);
    let stats = Stats {
        triangles,
        vertices,
        primitives,
        images: b.image_sizes,
        bytes: bytes.len(),
    };
    Ok((bytes, stats))
}
