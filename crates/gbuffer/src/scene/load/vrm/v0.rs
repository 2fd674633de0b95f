//! VRM 0.x: the `VRM` root extension (meta, humanoid, firstPerson with its lookAt; the
//! blend-shape groups are in [`super::v0_expressions`]). Names are mapped to VRM 1.0's.

use super::bones::{self, Entry};
use super::json::Obj;
use super::{v0_expressions, MAX_LIST};
use crate::scene::load::Ctx;
use crate::scene::{
    AnnotationTarget, Avatar, FirstPerson, FirstPersonType, HumanBone, Humanoid, Licence,
    LicenceV0, LookAt, LookAtType, MeshAnnotation, Meta, Node, RangeMap, SceneError, VrmVersion,
};
use glam::Vec3;
use gltf::json::Root;
use serde_json::Value;

/// The extension's name.
pub(crate) const EXTENSION: &str = "VRM";

/// Reads the `VRM` object `value`.
pub(crate) fn read(
    value: &Value,
    root: &Root,
    nodes: &[Node],
    ctx: &Ctx,
) -> Result<Avatar, SceneError> {
    let ext = Obj::new(value, EXTENSION.into(), ctx)?;
    let spec_version: String = ext.opt("specVersion")?.unwrap_or_default();
    let meta = match ext.child("meta")? {
        Some(m) => meta(&m, root)?,
        None => meta_absent(),
    };
    let humanoid = humanoid(&ext.req_child("humanoid")?, nodes)?;
    let expressions = match ext.child("blendShapeMaster")? {
        Some(b) => v0_expressions::read(&b, root)?,
        None => Vec::new(),
    };
    let fp = ext.child("firstPerson")?;
    let (look_at, first_person) = match &fp {
        Some(fp) => (look_at(fp)?, first_person(fp, root)?),
        None => (look_at_absent(), FirstPerson::default()),
    };
    Ok(Avatar {
        version: VrmVersion::V0 { spec_version },
        meta,
        humanoid,
        expressions,
        look_at,
        first_person,
    })
}

/// An optional index at `o.key` where 0.x exporters write -1 for "none".
fn opt_index_or_unset(
    o: &Obj,
    key: &str,
    count: usize,
    what: &str,
) -> Result<Option<usize>, SceneError> {
    match o.opt::<i64>(key)? {
        None | Some(-1) => Ok(None),
        Some(_) => o.opt_index(key, count, what),
    }
}

/// A string field where 0.x exporters write `""` for "none".
fn opt_text(o: &Obj, key: &str) -> Result<Option<String>, SceneError> {
    Ok(o.opt::<String>(key)?.filter(|s| !s.is_empty()))
}

fn meta_absent() -> Meta {
    Meta {
        name: String::new(),
        version: None,
        authors: Vec::new(),
        contact: None,
        references: Vec::new(),
        thumbnail_image: None,
        licence: Licence::V0(LicenceV0::default()),
    }
}

fn meta(m: &Obj, root: &Root) -> Result<Meta, SceneError> {
    let licence = LicenceV0 {
        allowed_user: m.name("allowedUserName")?,
        violent_usage: m.name("violentUssageName")?,
        sexual_usage: m.name("sexualUssageName")?,
        commercial_usage: m.name("commercialUssageName")?,
        other_permission_url: opt_text(m, "otherPermissionUrl")?,
        license_name: m.name("licenseName")?,
        other_license_url: opt_text(m, "otherLicenseUrl")?,
    };
    let thumbnail_image = match opt_index_or_unset(m, "texture", root.textures.len(), "texture")? {
        None => None,
        Some(t) => {
            let image = root.textures[t].source.value();
            if image >= root.images.len() {
                return Err(m.fail(
                    "texture",
                    format!("texture {t} names image {image}, which does not exist"),
                ));
            }
            Some(image)
        }
    };
    Ok(Meta {
        name: m.opt("title")?.unwrap_or_default(),
        version: opt_text(m, "version")?,
        authors: opt_text(m, "author")?.into_iter().collect(),
        contact: opt_text(m, "contactInformation")?,
        references: opt_text(m, "reference")?.into_iter().collect(),
        thumbnail_image,
        licence: Licence::V0(licence),
    })
}

fn humanoid(h: &Obj, nodes: &[Node]) -> Result<Humanoid, SceneError> {
    if h.raw("humanBones").is_none() {
        return Err(h.fail("humanBones", "missing (required)"));
    }
    let mut entries = Vec::new();
    for b in h.list("humanBones", MAX_LIST)? {
        let name: String = b.req("bone")?;
        let Some(bone) = HumanBone::from_v0_name(&name) else {
            return Err(b.fail("bone", format!("unknown bone name {name:?}")));
        };
        let node = b.index("node", nodes.len(), "node")?;
        entries.push(Entry {
            bone,
            node,
            path: b.at("node"),
        });
    }
    bones::humanoid(entries, nodes, h, true)
}

/// A 0.x degree map at `fp.key`: `xRange` → input max, `yRange` → output scale, `curve`.
fn degree_map(fp: &Obj, key: &str) -> Result<RangeMap, SceneError> {
    let Some(d) = fp.child(key)? else {
        return Ok(RangeMap {
            input_max_value: 90.0,
            output_scale: 10.0,
            curve: Vec::new(),
        });
    };
    let input = d.num("xRange", 90.0)?;
    if input <= 0.0 {
        return Err(d.fail("xRange", format!("{input} must be greater than 0")));
    }
    let output = d.num("yRange", 10.0)?;
    if output < 0.0 {
        return Err(d.fail("yRange", format!("{output} must be at least 0")));
    }
    let raw: Vec<f32> = d.opt("curve")?.unwrap_or_default();
    if raw.len() % 4 != 0 || raw.iter().any(|v| !v.is_finite()) {
        return Err(d.fail(
            "curve",
            "must be finite numbers in groups of 4 (time, value, in, out)",
        ));
    }
    Ok(RangeMap {
        input_max_value: input,
        output_scale: output,
        curve: raw
            .chunks_exact(4)
            .map(|c| [c[0], c[1], c[2], c[3]])
            .collect(),
    })
}

fn look_at_absent() -> LookAt {
    let map = || RangeMap {
        input_max_value: 90.0,
        output_scale: 10.0,
        curve: Vec::new(),
    };
    LookAt {
        kind: LookAtType::Bone,
        offset_from_head_bone: Vec3::ZERO,
        horizontal_inner: map(),
        horizontal_outer: map(),
        vertical_down: map(),
        vertical_up: map(),
    }
}

fn vec3(o: &Obj, key: &str) -> Result<Option<Vec3>, SceneError> {
    let Some(v) = o.child(key)? else {
        return Ok(None);
    };
    Ok(Some(Vec3::new(
        v.num("x", 0.0)?,
        v.num("y", 0.0)?,
        v.num("z", 0.0)?,
    )))
}

fn look_at(fp: &Obj) -> Result<LookAt, SceneError> {
    let kind = match fp.opt::<String>("lookAtTypeName")?.as_deref() {
        None | Some("Bone") => LookAtType::Bone,
        Some("BlendShape") => LookAtType::Expression,
        Some(other) => {
            return Err(fp.fail(
                "lookAtTypeName",
                format!("unknown value {other:?} (expected one of: Bone, BlendShape)"),
            ))
        }
    };
    Ok(LookAt {
        kind,
        offset_from_head_bone: vec3(fp, "firstPersonBoneOffset")?.unwrap_or(Vec3::ZERO),
        horizontal_inner: degree_map(fp, "lookAtHorizontalInner")?,
        horizontal_outer: degree_map(fp, "lookAtHorizontalOuter")?,
        vertical_down: degree_map(fp, "lookAtVerticalDown")?,
        vertical_up: degree_map(fp, "lookAtVerticalUp")?,
    })
}

fn first_person(fp: &Obj, root: &Root) -> Result<FirstPerson, SceneError> {
    let mut annotations = Vec::new();
    for a in fp.list("meshAnnotations", MAX_LIST)? {
        let mesh = a.index("mesh", root.meshes.len(), "mesh")?;
        let flag: String = a.opt("firstPersonFlag")?.unwrap_or_else(|| "Auto".into());
        let kind = FirstPersonType::from_v0_name(&flag).ok_or_else(|| {
            a.fail(
                "firstPersonFlag",
                format!("unknown value {flag:?} (expected one of: Auto, Both, ThirdPersonOnly, FirstPersonOnly)"),
            )
        })?;
        annotations.push(MeshAnnotation {
            target: AnnotationTarget::Mesh(mesh),
            kind,
        });
    }
    Ok(FirstPerson {
        annotations,
        first_person_bone: opt_index_or_unset(fp, "firstPersonBone", root.nodes.len(), "node")?,
        first_person_bone_offset: vec3(fp, "firstPersonBoneOffset")?,
    })
}
