//! Scene loading of valid files: the shared third-party assets, a hand-built glTF with the
//! `SUMI_materials_toon` extension and a look file, and valid edge cases (strips, fans, u8
//! indices, no indices, generated normals and tangents). CPU only.

mod scene_support;

use glam::{Vec2, Vec3};
use scene_support::*;
use serde_json::json;
use sumi_gbuffer::scene::{
    self, AlphaMode, Filter, Limits, OutlineStyle, OutlineWidthMode, Scene, ToonMaterial,
    ToonModel, Wrap,
};

fn load(path: &std::path::Path) -> Scene {
    scene::load(path, None, &Limits::default())
        .unwrap_or_else(|e| panic!("{} did not load: {e}", path.display()))
}

/// Facts every loaded scene must satisfy.
fn check_invariants(s: &Scene) {
    assert!(!s.primitives.is_empty(), "no primitives");
    assert!(!s.instances.is_empty(), "no instances");
    for p in &s.primitives {
        assert!(p.material < s.materials.len(), "{}: material", p.name);
        assert_eq!(p.indices.len() % 3, 0, "{}: not a triangle list", p.name);
        assert!(
            p.indices.iter().all(|&i| (i as usize) < p.vertices.len()),
            "{}: index out of range",
            p.name
        );
        for v in &p.vertices {
            let n = Vec3::from_array(v.normal);
            assert!((n.length() - 1.0).abs() < 1e-3, "{}: normal {n}", p.name);
            let t = Vec3::from_slice(&v.tangent[..3]);
            assert!((t.length() - 1.0).abs() < 1e-3, "{}: tangent {t}", p.name);
            assert!(v.tangent[3] == 1.0 || v.tangent[3] == -1.0);
            assert!(v.position.iter().all(|c| c.is_finite()));
        }
        assert!(!p.bounds.is_empty());
    }
    for i in &s.instances {
        assert!(i.primitive < s.primitives.len() && i.node < s.nodes.len());
    }
    for t in &s.textures {
        assert!(t.image < s.images.len());
    }
    for img in &s.images {
        assert!(img.width > 0 && img.height > 0);
        assert_eq!(img.rgba8.len(), (img.width * img.height * 4) as usize);
    }
    for m in &s.materials {
        assert!(!m.name.is_empty());
        for t in [
            m.base_color_texture,
            m.metallic_roughness_texture,
            m.normal_texture,
            m.occlusion_texture,
            m.emissive_texture,
        ]
        .into_iter()
        .flatten()
        {
            assert!(t.texture < s.textures.len() && t.tex_coord <= 1);
        }
    }
    assert!(!s.bounds.is_empty());
    assert!(s.bounds.min.is_finite() && s.bounds.max.is_finite());
}

fn triangles(s: &Scene) -> usize {
    s.primitives.iter().map(|p| p.indices.len() / 3).sum()
}

#[test]
fn suzanne_with_separate_bin_and_pngs() {
    let Some(assets) = shared_assets() else {
        return;
    };
    let s = load(&assets.join("gltf/Suzanne/Suzanne.gltf"));
    check_invariants(&s);
    assert_eq!(s.primitives.len(), 1);
    assert_eq!(s.primitives[0].vertices.len(), 11808);
    assert_eq!(triangles(&s), 3936);
    let m = &s.materials[s.primitives[0].material];
    assert_eq!(m.name, "Suzanne");
    assert!(m.base_color_texture.is_some(), "base colour texture");
    assert!(
        m.metallic_roughness_texture.is_some(),
        "metallic-roughness texture"
    );
    assert_eq!(s.images.len(), 2);
    assert!(s
        .images
        .iter()
        .any(|i| i.name.contains("Suzanne_BaseColor.png")));
    // The monkey head is about 2.7 x 1.9 x 1.6 units.
    let size = s.bounds.max - s.bounds.min;
    assert!((size.x - 2.67).abs() < 0.05, "bounds {:?}", s.bounds);
    assert!(size.y > 1.0 && size.y < 3.0 && size.z > 1.0 && size.z < 3.0);
}

#[test]
fn texture_coordinate_test_glb() {
    let Some(assets) = shared_assets() else {
        return;
    };
    let s = load(&assets.join("gltf/TextureCoordinateTest.glb"));
    check_invariants(&s);
    let names: Vec<&str> = s.materials.iter().map(|m| m.name.as_str()).collect();
    for name in [
        "BackPlaneMat",
        "BottomLeftMat",
        "BottomRightMat",
        "TopLeftMat",
        "TopRightMat",
    ] {
        assert!(names.contains(&name), "{name} missing from {names:?}");
    }
    assert_eq!(s.images.len(), 1);
    assert!(s.instances.len() >= 5);
}

#[test]
fn fox_gets_flat_normals_and_ignores_its_skin() {
    let Some(assets) = shared_assets() else {
        return;
    };
    let s = load(&assets.join("gltf/Fox.glb"));
    check_invariants(&s);
    assert_eq!(s.materials[0].name, "fox_material");
    assert!(s.materials[0].base_color_texture.is_some());
    // No NORMAL: un-indexed, one vertex per corner, each with its face's normal.
    for p in &s.primitives {
        assert_eq!(p.vertices.len(), p.indices.len());
        for tri in p.vertices.chunks(3) {
            assert_eq!(tri[0].normal, tri[1].normal);
            assert_eq!(tri[0].normal, tri[2].normal);
        }
    }
    assert!(triangles(&s) > 500, "{} triangles", triangles(&s));
    assert_eq!(s.nodes.len(), 26);
}

#[test]
fn godette_vrm0() {
    let Some(assets) = shared_assets() else {
        return;
    };
    let s = load(&assets.join("vrm0/Godette_vrm_v4.vrm"));
    check_invariants(&s);
    for name in ["Face", "Body", "GodotLogo", "Backpack"] {
        assert!(s.material_by_name(name).is_some(), "material {name}");
    }
    assert_eq!(s.images.len(), 5);
    let vertices: usize = s.primitives.iter().map(|p| p.vertices.len()).sum();
    assert!(vertices > 1000, "{vertices} vertices");
    assert!(triangles(&s) > 1000);
    // A standing character, taller than wide, about human height.
    let size = s.bounds.max - s.bounds.min;
    assert!(size.y > 0.5 && size.y < 3.0, "bounds {:?}", s.bounds);
    assert!(size.y > size.x * 0.8);
    assert_eq!(s.nodes.len(), 71);
    assert!(s.node_by_name("head_Armature").is_some());
    assert_eq!(s.front, glam::Vec3::NEG_Z, "VRM 0.x avatars face -Z");
}

#[test]
fn mtoon_uv_animation_test_vrm1() {
    let Some(assets) = shared_assets() else {
        return;
    };
    let s = load(&assets.join("vrm1/VRMC_materials_mtoon_UV_Animation_Test.vrm"));
    check_invariants(&s);
    for name in ["ScrollX", "ScrollY", "ScrollRot"] {
        assert!(s.material_by_name(name).is_some(), "material {name}");
    }
    assert_eq!(s.images.len(), 3);
    assert_eq!(s.front, glam::Vec3::Z, "VRM 1.0 avatars face +Z");
}

#[test]
fn mtoon_cube_with_jpeg_normal_map_gets_tangents() {
    let Some(assets) = shared_assets() else {
        return;
    };
    let s = load(&assets.join("mtoon-cube/cube.gltf"));
    check_invariants(&s);
    let m = &s.materials[0];
    assert_eq!(m.name, "Cube Material");
    assert_eq!(m.metallic_factor, 0.0);
    assert_eq!(m.roughness_factor, 0.5);
    let normal = m.normal_texture.expect("normal map");
    let image = &s.images[s.textures[normal.texture].image];
    assert!(image.name.contains("normal-perlin.jpg"), "{}", image.name);
    let sampler = s.textures[normal.texture].sampler;
    assert_eq!(sampler.min, Filter::Linear);
    assert_eq!(sampler.mipmap, Some(Filter::Linear));
    assert_eq!(sampler.wrap_u, Wrap::Repeat);
    // No TANGENT in the file: generated, orthogonal to the normal.
    assert_eq!(triangles(&s), 12);
    for v in &s.primitives[0].vertices {
        let t = Vec3::from_slice(&v.tangent[..3]);
        assert!(t.dot(Vec3::from_array(v.normal)).abs() < 1e-4);
    }
    let size = s.bounds.max - s.bounds.min;
    assert!(size.min_element() > 0.1 && size.max_element() < 10.0);
}

/// A character-like document: three materials (two with toon data), a head node, two
/// textures (PNG files next to it), a root head frame.
fn toon_model(dir: &TempDir) -> std::path::PathBuf {
    dir.write("mask.png", png(4, 4, [255, 0, 0, 255]));
    dir.write("sdf.png", png(8, 8, [128, 128, 128, 255]));
    let mut b = Builder::default();
    let (attributes, indices) = quad(&mut b);
    let primitive = |material: usize| json!({"attributes": attributes.clone(), "indices": indices, "material": material});
    let doc = b.embed(json!({
        "extensionsUsed": ["SUMI_materials_toon", "KHR_texture_transform"],
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [
            {"name": "Armature", "children": [1], "translation": [0.0, 1.0, 0.0]},
            {"name": "J_Bip_C_Head", "mesh": 0, "translation": [0.0, 0.5, 0.0]}
        ],
        "meshes": [{"name": "Char", "primitives": [primitive(0), primitive(1), primitive(2)]}],
        "images": [{"uri": "mask.png"}, {"uri": "sdf.png"}],
        "samplers": [{"magFilter": 9728, "minFilter": 9728, "wrapS": 33071, "wrapT": 33648}],
        "textures": [{"source": 0, "sampler": 0}, {"source": 1}],
        "materials": [
            {"name": "Body"},
            {"name": "Face_Skin", "extensions": {"SUMI_materials_toon": {
                "model": "face",
                "head": "head",
                "faceShadowMap": {"index": 1, "extensions": {"KHR_texture_transform": {
                    "scale": [-1.0, 1.0], "texCoord": 1
                }}},
                "faceShadowSmoothing": 0.05,
                "rimColor": [1.0, 0.5, 0.25]
            }}},
            {"name": "Hair", "extensions": {"SUMI_materials_toon": {
                "model": "hair",
                "shininess": 64.0,
                "highlightMask": {"index": 0},
                "highlightEdges": [0.3, 0.7],
                "ramp": {"index": 0, "row": 2, "rows": 4},
                "outline": false
            }}}
        ],
        "extensions": {"SUMI_materials_toon": {"heads": [
            {"name": "head", "node": 1, "front": [0.0, 0.0, 1.0], "right": [-1.0, 0.0, 0.0]}
        ]}}
    }));
    write_json(dir, "char.gltf", &doc)
}

#[test]
fn toon_extension_and_root_heads() {
    let dir = TempDir::new("toon");
    let s = load(&toon_model(&dir));
    check_invariants(&s);
    let body = &s.materials[s.material_by_name("Body").unwrap()];
    assert!(body.toon.is_none());
    let face = s.materials[s.material_by_name("Face_Skin").unwrap()]
        .toon
        .clone()
        .unwrap();
    assert_eq!(face.model, ToonModel::Face);
    assert_eq!(face.head.as_deref(), Some("head"));
    assert_eq!(face.sdf_smoothing, 0.05);
    assert_eq!(face.rim_color, Vec3::new(1.0, 0.5, 0.25));
    let sdf = face.face_sdf.unwrap();
    assert_eq!((sdf.texture, sdf.tex_coord), (1, 1));
    assert_eq!(sdf.transform.scale, Vec2::new(-1.0, 1.0));
    // Defaults of the face model where the file says nothing.
    let defaults = ToonMaterial::new(ToonModel::Face);
    assert!(face.receives_hair_shadow && !face.receives_shadows);
    assert_eq!(face.shininess, defaults.shininess);
    assert_eq!(face.outline_width, defaults.outline_width);

    let hair = s.materials[s.material_by_name("Hair").unwrap()]
        .toon
        .clone()
        .unwrap();
    assert_eq!(hair.model, ToonModel::Hair);
    assert_eq!(hair.shininess, 64.0);
    assert_eq!(hair.highlight_edges, [0.3, 0.7]);
    assert!(hair.hair_mask && !hair.outline);
    let ramp = hair.ramp.unwrap();
    assert_eq!((ramp.texture, ramp.row, ramp.rows), (0, 2, 4));
    assert_eq!(hair.highlight_mask.unwrap().texture, 0);

    assert_eq!(s.heads.len(), 1);
    assert_eq!(s.heads[0].name, "head");
    assert_eq!(s.heads[0].node, s.node_by_name("J_Bip_C_Head").unwrap());
    // The sampler of texture 0: nearest, no mips, clamp / mirrored.
    let sampler = s.textures[0].sampler;
    assert_eq!(
        (sampler.mag, sampler.min, sampler.mipmap),
        (Filter::Nearest, Filter::Nearest, None)
    );
    assert_eq!(
        (sampler.wrap_u, sampler.wrap_v),
        (Wrap::ClampToEdge, Wrap::MirroredRepeat)
    );
    // World transforms: parent * local.
    let head = &s.nodes[s.heads[0].node];
    assert!((head.world.w_axis.truncate() - Vec3::new(0.0, 1.5, 0.0)).length() < 1e-6);
    assert!((s.bounds.min - Vec3::new(0.0, 1.5, 0.0)).length() < 1e-6);
}

const LOOK: &str = r#"
# Heads by node name.
[[heads]]
node = "J_Bip_C_Head"

[[heads]]
name = "alt"
node = "Armature"
front = [0.0, 1.0, 0.0]
right = [1.0, 0.0, 0.0]

[[materials]]
match = "Bo*"
model = "body"
rim_exponent = 2.0
ramp = { image = "looks/ramps.png", row = 1, rows = 3 }

[[materials]]
match = "*"
outline_width = 3.5

[[materials]]
match = "Body"
rim_exponent = 5.0
shadow_mask = { image = "looks/mask.png", tex_coord = 1 }
ao = "looks/mask.png"
shadow_mask_alpha = 0.25

[[materials]]
match = "Hair"
model = "face"
head = "alt"
"#;

#[test]
fn look_file_assigns_models_with_precedence() {
    let dir = TempDir::new("look");
    let model = toon_model(&dir);
    dir.write("looks/ramps.png", png(16, 3, [10, 20, 30, 255]));
    dir.write("looks/mask.png", png(4, 4, [0, 255, 0, 255]));
    let look = dir.write("char.look.toml", LOOK);
    let s = scene::load(&model, Some(&look), &Limits::default()).unwrap();
    check_invariants(&s);

    // Body: no toon data in the glTF; the look's model, later keys win.
    let body = s.materials[s.material_by_name("Body").unwrap()]
        .toon
        .clone()
        .unwrap();
    assert_eq!(body.model, ToonModel::Body);
    assert_eq!(body.rim_exponent, 5.0, "the later entry wins");
    assert_eq!(body.outline_width, 3.5);
    assert_eq!(body.shadow_mask_alpha, 0.25);
    let ramp = body.ramp.unwrap();
    assert_eq!((ramp.row, ramp.rows), (1, 3));
    let ramp_image = &s.images[s.textures[ramp.texture].image];
    assert_eq!((ramp_image.width, ramp_image.height), (16, 3));
    assert_eq!(&ramp_image.rgba8[..4], &[10, 20, 30, 255]);
    assert_eq!(s.textures[ramp.texture].sampler.wrap_u, Wrap::ClampToEdge);
    let mask = body.shadow_mask.unwrap();
    assert_eq!(mask.tex_coord, 1);
    let ao = body.ao.unwrap();
    assert_eq!(ao.tex_coord, 0);
    // One image file, loaded once.
    assert_eq!(s.textures[mask.texture].image, s.textures[ao.texture].image);
    assert_eq!(s.images.len(), 4);

    // Face_Skin keeps its glTF toon data and gets the look's outline width.
    let face = s.materials[s.material_by_name("Face_Skin").unwrap()]
        .toon
        .clone()
        .unwrap();
    assert_eq!(face.model, ToonModel::Face);
    assert_eq!(face.sdf_smoothing, 0.05);
    assert_eq!(face.outline_width, 3.5);
    assert_eq!(face.face_sdf.unwrap().tex_coord, 1);

    // Hair: model changed by the look, its glTF values kept, model defaults re-derived.
    let hair = s.materials[s.material_by_name("Hair").unwrap()]
        .toon
        .clone()
        .unwrap();
    assert_eq!(hair.model, ToonModel::Face);
    assert_eq!(hair.shininess, 64.0);
    assert!(!hair.outline, "explicit glTF value kept");
    assert!(!hair.hair_mask && hair.receives_hair_shadow && !hair.receives_shadows);
    assert_eq!(hair.head.as_deref(), Some("alt"));

    // Heads: the glTF's "head", the look's head named after its node, and "alt".
    let names: Vec<&str> = s.heads.iter().map(|h| h.name.as_str()).collect();
    assert_eq!(names, ["head", "J_Bip_C_Head", "alt"]);
    let alt = &s.heads[2];
    assert_eq!(alt.node, s.node_by_name("Armature").unwrap());
    assert_eq!(alt.local_front, Vec3::Y);
    assert_eq!(alt.local_right, Vec3::X);
    assert_eq!(s.heads[1].local_front, Vec3::Z);
    assert_eq!(s.heads[1].local_right, Vec3::NEG_X);
}

#[test]
fn look_applies_to_a_loaded_scene_directly() {
    let dir = TempDir::new("apply");
    let model = toon_model(&dir);
    let look = dir.write(
        "l.toml",
        "[[materials]]\nmatch = \"Body\"\nmodel = \"eyebrow\"\n",
    );
    let mut s = load(&model);
    scene::apply_look(&mut s, &look, &Limits::default()).unwrap();
    let body = &s.materials[s.material_by_name("Body").unwrap()];
    assert_eq!(body.toon.as_ref().unwrap().model, ToonModel::Eyebrow);
}

#[test]
fn look_model_authored_keeps_the_model_files_own_material() {
    let dir = TempDir::new("authored");
    let model = toon_model(&dir);
    let plain = load(&model);
    let look = dir.write(
        "l.toml",
        "[[materials]]\nmatch = \"*\"\nmodel = \"eyebrow\"\n\n\
         [[materials]]\nmatch = \"{Body,Face_Skin}\"\nmodel = \"authored\"\n\
         rim_exponent = 7.0\n",
    );
    let s = scene::load(&model, Some(&look), &Limits::default()).unwrap();
    for name in ["Body", "Face_Skin"] {
        let i = s.material_by_name(name).unwrap();
        assert_eq!(
            s.materials[i].toon, plain.materials[i].toon,
            "{name} keeps its own"
        );
    }
    let hair = &s.materials[s.material_by_name("Hair").unwrap()];
    assert_eq!(hair.toon.as_ref().unwrap().model, ToonModel::Eyebrow);
}

fn one_primitive(doc: serde_json::Value) -> Scene {
    let dir = TempDir::new("edge");
    let path = write_json(&dir, "m.gltf", &doc);
    let s = load(&path);
    check_invariants(&s);
    s
}

/// A document with one primitive over 5 vertices of a zig-zag strip in the XY plane.
fn strip_doc(mode: u32, indices: Option<(Vec<u32>, u32)>, normals: bool) -> serde_json::Value {
    let mut b = Builder::default();
    let positions = [
        0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 1.0, 1.0, 0.0, 2.0, 0.0, 0.0,
    ];
    let pos = b.floats(&positions, 3);
    let mut attributes = json!({"POSITION": pos});
    if normals {
        attributes["NORMAL"] = json!(b.floats(&[0.0, 0.0, 1.0].repeat(5), 3));
    }
    let mut primitive = json!({"attributes": attributes, "mode": mode});
    if let Some((values, component)) = indices {
        primitive["indices"] = json!(b.indices(&values, component));
    }
    b.embed(json!({
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [primitive]}]
    }))
}

#[test]
fn triangle_strip_becomes_a_list() {
    let s = one_primitive(strip_doc(5, None, true));
    assert_eq!(s.primitives[0].indices, [0, 1, 2, 1, 3, 2, 2, 3, 4]);
}

#[test]
fn triangle_fan_becomes_a_list_with_u8_indices() {
    let s = one_primitive(strip_doc(6, Some((vec![0, 1, 3, 4], 5121)), true));
    assert_eq!(s.primitives[0].indices, [1, 3, 0, 3, 4, 0]);
}

#[test]
fn u32_indices_and_no_scene_uses_root_nodes() {
    let s = one_primitive(strip_doc(4, Some((vec![0, 2, 1, 2, 4, 3], 5125)), true));
    assert_eq!(s.primitives[0].indices, [0, 2, 1, 2, 4, 3]);
    assert_eq!(s.instances.len(), 1);
    // No material: the default one, appended once.
    assert_eq!(s.materials.len(), 1);
    assert_eq!(s.materials[0].name, "default");
    assert_eq!(s.materials[0].alpha_mode, AlphaMode::Opaque);
}

#[test]
fn no_indices_and_no_normals_give_flat_normals() {
    let s = one_primitive(strip_doc(4, None, false));
    let p = &s.primitives[0];
    // Vertices 0..3 are one triangle; the 4th and 5th do not make a triangle.
    assert_eq!(p.indices, [0, 1, 2]);
    assert_eq!(p.vertices.len(), 3);
    for v in &p.vertices {
        // (0,1,0)-(0,0,0) x (1,0,0)-(0,0,0) = -Z.
        assert_eq!(v.normal, [0.0, 0.0, -1.0]);
        assert_eq!(v.color, [1.0; 4]);
        assert_eq!(v.uv1, v.uv0);
    }
}

#[test]
fn materials_extensions_and_defaults() {
    let doc = one_quad(json!({"material": 1}));
    let mut doc = doc;
    doc["images"] =
        json!([{"uri": format!("data:image/png;base64,{}", base64(&png(2, 2, [1, 2, 3, 4])))}]);
    doc["textures"] = json!([{"source": 0}]);
    doc["materials"] = json!([
        {},
        {
            "pbrMetallicRoughness": {
                "baseColorFactor": [0.5, 0.25, 1.0, 0.75],
                "baseColorTexture": {"index": 0, "extensions": {"KHR_texture_transform": {
                    "offset": [0.5, 0.0], "rotation": 1.0, "scale": [2.0, 2.0], "texCoord": 1
                }}},
                "metallicFactor": 0.1,
                "roughnessFactor": 0.2,
                "metallicRoughnessTexture": {"index": 0}
            },
            "normalTexture": {"index": 0, "scale": 0.5, "extensions": {"KHR_texture_transform": {
                "offset": [0.0, 0.25]
            }}},
            "occlusionTexture": {"index": 0, "strength": 0.3},
            "emissiveTexture": {"index": 0},
            "emissiveFactor": [1.0, 0.5, 0.0],
            "alphaMode": "MASK",
            "alphaCutoff": 0.3,
            "doubleSided": true,
            "extensions": {
                "KHR_materials_unlit": {},
                "KHR_materials_emissive_strength": {"emissiveStrength": 4.0}
            }
        }
    ]);
    let s = one_primitive(doc);
    assert_eq!(s.materials[0].name, "material 0");
    let m = &s.materials[1];
    assert_eq!(m.name, "material 1");
    assert_eq!(m.base_color_factor.to_array(), [0.5, 0.25, 1.0, 0.75]);
    let bc = m.base_color_texture.unwrap();
    assert_eq!(bc.tex_coord, 1);
    assert_eq!(bc.transform.offset, Vec2::new(0.5, 0.0));
    assert_eq!(bc.transform.rotation, 1.0);
    assert_eq!(bc.transform.scale, Vec2::splat(2.0));
    assert_eq!((m.metallic_factor, m.roughness_factor), (0.1, 0.2));
    assert!(m.metallic_roughness_texture.is_some());
    assert_eq!(m.normal_scale, 0.5);
    assert_eq!(
        m.normal_texture.unwrap().transform.offset,
        Vec2::new(0.0, 0.25)
    );
    assert_eq!(m.occlusion_strength, 0.3);
    assert!(m.emissive_texture.is_some());
    assert_eq!(m.emissive_factor, Vec3::new(4.0, 2.0, 0.0));
    assert_eq!((m.alpha_mode, m.alpha_cutoff), (AlphaMode::Mask, 0.3));
    assert!(m.double_sided && m.unlit);
    assert_eq!(s.images[0].rgba8[..4], [1, 2, 3, 4]);
    // The normal map and no TANGENT: generated; the quad is upright (v down = -Y), w = +1.
    for v in &s.primitives[0].vertices {
        assert_eq!(v.tangent, [1.0, 0.0, 0.0, 1.0]);
    }
}

#[test]
fn cameras_and_lights_follow_their_nodes() {
    let mut doc = one_quad(json!({}));
    doc["scenes"] = json!([{"nodes": [0, 1, 2]}]);
    let h = std::f32::consts::FRAC_1_SQRT_2;
    doc["nodes"] = json!([
        {"mesh": 0},
        {"camera": 0, "translation": [0.0, 0.0, 5.0]},
        {"name": "sun", "rotation": [-h, 0.0, 0.0, h],
         "extensions": {"KHR_lights_punctual": {"light": 0}}}
    ]);
    doc["cameras"] = json!([{"type": "perspective", "perspective": {"yfov": 0.8, "znear": 0.1}}]);
    doc["extensionsUsed"] = json!(["KHR_lights_punctual"]);
    doc["extensions"] = json!({"KHR_lights_punctual": {"lights": [
        {"type": "directional", "color": [1.0, 0.9, 0.8], "intensity": 3.0}
    ]}});
    let s = one_primitive(doc);
    assert_eq!(s.cameras.len(), 1);
    assert_eq!(s.cameras[0].name, "camera 0");
    assert!((s.cameras[0].world.w_axis.truncate() - Vec3::new(0.0, 0.0, 5.0)).length() < 1e-6);
    assert!(matches!(
        s.cameras[0].projection,
        scene::Projection::Perspective { yfov, zfar: None, .. } if yfov == 0.8
    ));
    assert_eq!(s.lights.len(), 1);
    let l = &s.lights[0];
    assert_eq!(l.name, "light 0");
    assert_eq!(l.intensity, 3.0);
    // Rotated -90 degrees about X: -Z turns into -Y (the sun points down).
    assert!(
        (l.direction - Vec3::NEG_Y).length() < 1e-5,
        "{}",
        l.direction
    );
}

#[test]
fn sparse_accessors_with_and_without_a_buffer_view() {
    let mut b = Builder::default();
    let (mut attributes, indices) = quad(&mut b);
    // POSITION: vertex 2 moved to (5, 5, 0) by a sparse substitution.
    let sparse_indices = b.view(&[2u8]);
    let sparse_values = b.view(
        &[5.0f32, 5.0, 0.0]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect::<Vec<u8>>(),
    );
    b.accessors[attributes["POSITION"].as_u64().unwrap() as usize]["sparse"] = json!({
        "count": 1,
        "indices": {"bufferView": sparse_indices, "componentType": 5121},
        "values": {"bufferView": sparse_values}
    });
    // TEXCOORD_0: no buffer view (all zeros) except vertex 1.
    let uv_indices = b.view(&1u16.to_le_bytes());
    let uv_values = b.view(
        &[0.5f32, 0.25]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect::<Vec<u8>>(),
    );
    b.accessors.push(json!({
        "componentType": 5126, "count": 4, "type": "VEC2",
        "sparse": {
            "count": 1,
            "indices": {"bufferView": uv_indices, "componentType": 5123},
            "values": {"bufferView": uv_values}
        }
    }));
    attributes["TEXCOORD_0"] = json!(b.accessors.len() - 1);
    let doc = b.embed(json!({
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": attributes, "indices": indices}]}]
    }));
    let s = one_primitive(doc);
    let v = &s.primitives[0].vertices;
    assert_eq!(v[2].position, [5.0, 5.0, 0.0]);
    assert_eq!(v[1].position, [1.0, 0.0, 0.0]);
    assert_eq!(v[0].uv0, [0.0, 0.0]);
    assert_eq!(v[1].uv0, [0.5, 0.25]);
    assert_eq!(s.primitives[0].bounds.max, Vec3::new(5.0, 5.0, 0.0));
}

#[test]
fn normalised_uvs_and_colours() {
    let mut b = Builder::default();
    let (mut attributes, indices) = quad(&mut b);
    let uv1: Vec<u8> = [0u16, 65535, 65535, 65535, 65535, 0, 0, 0]
        .iter()
        .flat_map(|v| v.to_le_bytes())
        .collect();
    attributes["TEXCOORD_1"] = json!(b.raw(&uv1, 5123, 4, "VEC2", true));
    let colors = [
        255u8, 0, 0, 255, 0, 255, 0, 128, 0, 0, 255, 0, 255, 255, 255, 255,
    ];
    attributes["COLOR_0"] = json!(b.raw(&colors, 5121, 4, "VEC4", true));
    let doc = b.embed(json!({
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": attributes, "indices": indices}]}]
    }));
    let s = one_primitive(doc);
    let v = &s.primitives[0].vertices;
    assert_eq!(v[0].uv1, [0.0, 1.0]);
    assert_eq!(v[2].uv1, [1.0, 0.0]);
    assert_eq!(v[0].uv0, [0.0, 1.0], "UV0 from the float accessor");
    assert_eq!(v[0].color, [1.0, 0.0, 0.0, 1.0]);
    assert!((v[1].color[3] - 128.0 / 255.0).abs() < 1e-6);

    // COLOR_0 as float VEC3: alpha 1.
    let mut b = Builder::default();
    let (mut attributes, indices) = quad(&mut b);
    attributes["COLOR_0"] = json!(b.floats(&[0.5, 0.25, 0.125].repeat(4), 3));
    let doc = b.embed(json!({
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": attributes, "indices": indices}]}]
    }));
    let s = one_primitive(doc);
    assert_eq!(s.primitives[0].vertices[3].color, [0.5, 0.25, 0.125, 1.0]);
}

#[test]
fn percent_encoded_file_names_and_glb_images() {
    let dir = TempDir::new("percent");
    dir.write("my tex.png", png(3, 2, [9, 8, 7, 255]));
    let mut doc = one_quad(json!({"material": 0}));
    doc["images"] = json!([{"uri": "my%20tex.png"}]);
    doc["textures"] = json!([{"source": 0}]);
    doc["materials"] = json!([{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]);
    let path = write_json(&dir, "m.gltf", &doc);
    let s = load(&path);
    assert_eq!((s.images[0].width, s.images[0].height), (3, 2));
    assert!(s.images[0].name.contains("my%20tex.png"));

    // The same as a GLB: the buffer in the BIN chunk, the image in a buffer view.
    let mut b = Builder::default();
    let (attributes, indices) = quad(&mut b);
    let image_view = b.view(&png(5, 1, [1, 1, 1, 255]));
    let mut doc = b.embed(json!({
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{"attributes": attributes, "indices": indices}]}],
        "images": [{"bufferView": image_view, "mimeType": "image/png"}]
    }));
    doc["buffers"] = json!([{"byteLength": b.bin.len()}]);
    let path = dir.write("m.glb", glb(&doc, &b.bin));
    let s = load(&path);
    check_invariants(&s);
    assert_eq!((s.images[0].width, s.images[0].height), (5, 1));
    assert_eq!(s.images[0].name, "image 0");
}

#[test]
fn look_outlines_choose_each_materials_outline_style_and_hull_values() {
    let dir = TempDir::new("outlines");
    let model = toon_model(&dir);
    let look = dir.write(
        "o.toml",
        "[[outlines]]\nmatch = \"*\"\nstyle = \"none\"\n\n\
         [[outlines]]\nmatch = \"Body\"\nstyle = \"both\"\nwidth_mode = \"world\"\nwidth = 0.004\ncolor = [0.1, 0.2, 0.3]\n",
    );
    let mut s = load(&model);
    let hair = s.material_by_name("Hair").unwrap();
    s.materials[hair].toon.as_mut().expect("toon hair").outline = true;
    assert_eq!(
        s.materials[hair].outline_style(),
        OutlineStyle::Post,
        "a toon material's default"
    );
    scene::apply_look(&mut s, &look, &Limits::default()).unwrap();
    assert_eq!(s.materials[hair].outline_style(), OutlineStyle::None);
    assert!(s.materials[hair].hull_outline().is_none());
    let body = &s.materials[s.material_by_name("Body").unwrap()];
    assert_eq!(body.outline_style(), OutlineStyle::Both);
    let hull = body.hull_outline().expect("a hull");
    assert_eq!(hull.mode, OutlineWidthMode::WorldCoordinates);
    assert_eq!(hull.width, 0.004);
    assert_eq!(hull.color, Vec3::new(0.1, 0.2, 0.3));
}

#[test]
fn bad_look_outlines_are_errors_naming_the_entry_and_the_problem() {
    let dir = TempDir::new("bad-outlines");
    let model = toon_model(&dir);
    for (text, expect) in [
        (
            "[[outlines]]\nmatch = \"Body\"\nstyle = \"thick\"\n",
            "thick",
        ),
        (
            "[[outlines]]\nmatch = \"Body\"\nstyle = \"hull\"\nwidth = 2.0\n",
            "outlines[0]: width = 2",
        ),
        (
            "[[outlines]]\nmatch = \"Body\"\nstyle = \"hull\"\nwidth = nan\n",
            "outlines[0]: width = NaN",
        ),
        (
            "[[outlines]]\nmatch = \"Nope*\"\nstyle = \"post\"\n",
            "outlines[0]: match \"Nope*\" matches no material",
        ),
        (
            "[[outlines]]\nmatch = \"Body\"\nstyle = \"post\"\nwidht = 1\n",
            "widht",
        ),
    ] {
        let look = dir.write("bad.toml", text);
        let mut s = load(&model);
        let e = scene::apply_look(&mut s, &look, &Limits::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains(expect), "{text:?}: {e}");
        assert!(e.contains("bad.toml"), "{e}");
    }
}
