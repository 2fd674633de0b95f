//! VRM 1.0: the `VRMC_vrm` root extension (meta, humanoid, lookAt, firstPerson; the
//! expressions are in [`super::v1_expressions`]).

use super::bones::{self, Entry};
use super::json::Obj;
use super::{targets, v1_expressions, MAX_LIST};
use crate::scene::load::Ctx;
use crate::scene::{
    AnnotationTarget, Avatar, FirstPerson, FirstPersonType, HumanBone, Humanoid, Licence,
    LicenceV1, LookAt, LookAtType, MeshAnnotation, Meta, Node, RangeMap, SceneError, VrmVersion,
};
use glam::Vec3;
use gltf::json::Root;
use serde_json::Value;

/// The extension's name.
pub(crate) const EXTENSION: &str = "VRMC_vrm";

/// Reads the `VRMC_vrm` object `value`.
pub(crate) fn read(
    value: &Value,
    root: &Root,
    nodes: &[Node],
    ctx: &Ctx,
) -> Result<Avatar, SceneError> {
    let ext = Obj::new(value, EXTENSION.into(), ctx)?;
    let spec: String = ext.req("specVersion")?;
    if spec != "1.0" {
        tracing::warn!(
            "{}: {EXTENSION}.specVersion is {spec:?}, read as 1.0",
            ctx.path.display()
        );
    }
    let meta = meta(&ext.req_child("meta")?, root)?;
    let humanoid = humanoid(&ext.req_child("humanoid")?, nodes)?;
    let expressions = match ext.child("expressions")? {
        Some(e) => v1_expressions::read(&e, root)?,
        None => Vec::new(),
    };
    let look_at = look_at(ext.child("lookAt")?.as_ref())?;
    let first_person = match ext.child("firstPerson")? {
        Some(fp) => first_person(&fp, root)?,
        None => FirstPerson::default(),
    };
    Ok(Avatar {
        version: VrmVersion::V1,
        meta,
        humanoid,
        expressions,
        look_at,
        first_person,
    })
}

fn meta(m: &Obj, root: &Root) -> Result<Meta, SceneError> {
    let name: String = m.req("name")?;
    let authors: Vec<String> = m.req("authors")?;
    if authors.iter().all(|a| a.is_empty()) {
        return Err(m.fail("authors", "needs at least one non-empty entry"));
    }
    let licence = LicenceV1 {
        avatar_permission: m.name("avatarPermission")?.unwrap_or_default(),
        allow_excessively_violent_usage: m.flag("allowExcessivelyViolentUsage")?,
        allow_excessively_sexual_usage: m.flag("allowExcessivelySexualUsage")?,
        commercial_usage: m.name("commercialUsage")?.unwrap_or_default(),
        allow_political_or_religious_usage: m.flag("allowPoliticalOrReligiousUsage")?,
        allow_antisocial_or_hate_usage: m.flag("allowAntisocialOrHateUsage")?,
        credit_notation: m.name("creditNotation")?.unwrap_or_default(),
        allow_redistribution: m.flag("allowRedistribution")?,
        modification: m.name("modification")?.unwrap_or_default(),
        license_url: m.req("licenseUrl")?,
        third_party_licenses: m.opt("thirdPartyLicenses")?,
        other_license_url: m.opt("otherLicenseUrl")?,
        copyright_information: m.opt("copyrightInformation")?,
    };
    Ok(Meta {
        name,
        version: m.opt("version")?,
        authors,
        contact: m.opt("contactInformation")?,
        references: m.opt("references")?.unwrap_or_default(),
        thumbnail_image: m.opt_index("thumbnailImage", root.images.len(), "image")?,
        licence: Licence::V1(licence),
    })
}

fn humanoid(h: &Obj, nodes: &[Node]) -> Result<Humanoid, SceneError> {
    let mut entries = Vec::new();
    for (name, bone) in h.entries("humanBones", MAX_LIST)? {
        let Some(b) = HumanBone::from_name(name) else {
            return Err(h.fail("humanBones", format!("unknown bone name {name:?}")));
        };
        let node = bone.index("node", nodes.len(), "node")?;
        entries.push(Entry {
            bone: b,
            node,
            path: bone.at("node"),
        });
    }
    if h.raw("humanBones").is_none() {
        return Err(h.fail("humanBones", "missing (required)"));
    }
    bones::humanoid(entries, nodes, h, false)
}

/// A range map at `o.key`: `inputMaxValue` finite and > 0, `outputScale` finite and ≥ 0.
pub(crate) fn range_map(
    o: Option<&Obj>,
    key: &str,
    default_scale: f32,
) -> Result<RangeMap, SceneError> {
    let Some(r) = o.map(|o| o.child(key)).transpose()?.flatten() else {
        return Ok(RangeMap {
            input_max_value: 90.0,
            output_scale: default_scale,
            curve: Vec::new(),
        });
    };
    let input = r.num("inputMaxValue", 90.0)?;
    if input <= 0.0 {
        return Err(r.fail("inputMaxValue", format!("{input} must be greater than 0")));
    }
    let output = r.num("outputScale", default_scale)?;
    if output < 0.0 {
        return Err(r.fail("outputScale", format!("{output} must be at least 0")));
    }
    Ok(RangeMap {
        input_max_value: input,
        output_scale: output,
        curve: Vec::new(),
    })
}

fn look_at(l: Option<&Obj>) -> Result<LookAt, SceneError> {
    let kind = match l {
        Some(l) => l.name("type")?.unwrap_or_default(),
        None => LookAtType::Bone,
    };
    let scale = match kind {
        LookAtType::Bone => 10.0,
        LookAtType::Expression => 1.0,
    };
    let offset = match l {
        Some(l) => l.nums::<3>("offsetFromHeadBone")?.unwrap_or([0.0; 3]),
        None => [0.0; 3],
    };
    Ok(LookAt {
        kind,
        offset_from_head_bone: Vec3::from_array(offset),
        horizontal_inner: range_map(l, "rangeMapHorizontalInner", scale)?,
        horizontal_outer: range_map(l, "rangeMapHorizontalOuter", scale)?,
        vertical_down: range_map(l, "rangeMapVerticalDown", scale)?,
        vertical_up: range_map(l, "rangeMapVerticalUp", scale)?,
    })
}

fn first_person(fp: &Obj, root: &Root) -> Result<FirstPerson, SceneError> {
    let mut annotations = Vec::new();
    for a in fp.list("meshAnnotations", MAX_LIST)? {
        let node = a.index("node", root.nodes.len(), "node")?;
        targets::mesh_of_node(&a, "node", root, node)?;
        let kind: FirstPersonType = a
            .name("type")?
            .ok_or_else(|| a.fail("type", "missing (required)"))?;
        annotations.push(MeshAnnotation {
            target: AnnotationTarget::Node(node),
            kind,
        });
    }
    Ok(FirstPerson {
        annotations,
        first_person_bone: None,
        first_person_bone_offset: None,
    })
}
