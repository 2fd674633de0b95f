//! Malformed VRM avatars: the real test files with one field broken in their JSON. Each
//! must be refused with an error naming the file, the extension and the field, never a
//! panic. CPU only.

mod scene_support;
mod vrm_support;

use scene_support::{expect_error, shared_assets, TempDir};
use serde_json::{json, Value};
use std::path::Path;
use sumi_gbuffer::scene::{self, Limits};
use vrm_support::*;

/// A broken copy of a test file and the substrings its error must contain.
struct Case {
    name: &'static str,
    edit: fn(&mut Value),
    expect: &'static [&'static str],
}

fn run(source: &str, cases: &[Case]) {
    let Some(assets) = shared_assets() else {
        return;
    };
    let source = assets.join(source);
    let tmp = TempDir::new("vrm-malformed");
    for case in cases {
        let file = format!("{}.vrm", case.name);
        let path = if source.extension().is_some_and(|e| e == "gltf") {
            let file = format!("{}.gltf", case.name);
            mutate_cube(&source, tmp.path(), &file, case.edit)
        } else {
            mutate_glb(&source, tmp.path(), &file, case.edit)
        };
        let shown = path.file_name().unwrap().to_string_lossy().into_owned();
        let message = expect_error(load(&path), &shown, case.expect);
        eprintln!("{}: {message}", case.name);
    }
}

fn load(path: &Path) -> Result<scene::Scene, scene::SceneError> {
    scene::load(path, None, &Limits::default())
}

fn bones(j: &mut Value) -> &mut Value {
    &mut j["extensions"]["VRMC_vrm"]["humanoid"]["humanBones"]
}

fn aa(j: &mut Value) -> &mut Value {
    &mut j["extensions"]["VRMC_vrm"]["expressions"]["preset"]["aa"]
}

#[test]
fn vrm1_humanoid_and_meta() {
    run(
        VRM1,
        &[
            Case {
                name: "bone_node_out_of_range",
                edit: |j| bones(j)["leftHand"]["node"] = json!(99999),
                expect: &[
                    "VRMC_vrm.humanoid.humanBones.leftHand.node",
                    "node 99999 does not exist (58 nodes)",
                ],
            },
            Case {
                name: "missing_humanoid",
                edit: |j| {
                    j["extensions"]["VRMC_vrm"]
                        .as_object_mut()
                        .unwrap()
                        .remove("humanoid");
                },
                expect: &["VRMC_vrm.humanoid", "missing"],
            },
            Case {
                name: "missing_hips",
                edit: |j| {
                    bones(j).as_object_mut().unwrap().remove("hips");
                },
                expect: &[
                    "VRMC_vrm.humanoid.humanBones",
                    "required bone hips is missing",
                ],
            },
            Case {
                name: "two_bones_one_node",
                edit: |j| bones(j)["leftEye"]["node"] = json!(1),
                expect: &[
                    "VRMC_vrm.humanoid.humanBones.rightEye.node",
                    "already bone leftEye",
                ],
            },
            Case {
                name: "bone_chain_cycle",
                edit: |j| {
                    bones(j)["hips"]["node"] = json!(43);
                    bones(j)["spine"]["node"] = json!(52);
                },
                expect: &[
                    "VRMC_vrm.humanoid.humanBones.spine.node",
                    "contradicts the node hierarchy",
                ],
            },
            Case {
                name: "unknown_bone",
                edit: |j| bones(j)["tail"] = json!({"node": 0}),
                expect: &["VRMC_vrm.humanoid.humanBones", "unknown bone name \"tail\""],
            },
            Case {
                name: "wrong_json_type",
                edit: |j| bones(j)["head"]["node"] = json!("2"),
                expect: &[
                    "VRMC_vrm.humanoid.humanBones.head.node",
                    "invalid type: string",
                ],
            },
            Case {
                name: "meta_enum",
                edit: |j| j["extensions"]["VRMC_vrm"]["meta"]["commercialUsage"] = json!("always"),
                expect: &["VRMC_vrm.meta.commercialUsage", "unknown value \"always\""],
            },
            Case {
                name: "meta_missing_licence",
                edit: |j| {
                    j["extensions"]["VRMC_vrm"]["meta"]
                        .as_object_mut()
                        .unwrap()
                        .remove("licenseUrl");
                },
                expect: &["VRMC_vrm.meta.licenseUrl", "missing"],
            },
            Case {
                name: "not_an_object",
                edit: |j| j["extensions"]["VRMC_vrm"] = json!(3),
                expect: &["VRMC_vrm", "expected an object"],
            },
        ],
    );
}

#[test]
fn vrm1_expressions() {
    run(
        CUBE,
        &[
            Case {
                name: "huge_weight",
                edit: |j| aa(j)["morphTargetBinds"][0]["weight"] = json!(1e39),
                expect: &[
                    "VRMC_vrm.expressions.preset.aa.morphTargetBinds[0].weight",
                    "out of range",
                ],
            },
            Case {
                name: "morph_index_beyond_targets",
                edit: |j| aa(j)["morphTargetBinds"][0]["index"] = json!(7),
                expect: &[
                    "VRMC_vrm.expressions.preset.aa.morphTargetBinds[0].index",
                    "morph target 7 does not exist",
                ],
            },
            Case {
                name: "expression_node_without_mesh",
                edit: |j| aa(j)["morphTargetBinds"][0]["node"] = json!(3),
                expect: &[
                    "VRMC_vrm.expressions.preset.aa.morphTargetBinds[0].node",
                    "node 3 has no mesh",
                ],
            },
            Case {
                name: "material_999",
                edit: |j| {
                    aa(j)["materialColorBinds"] =
                        json!([{"material": 999, "type": "color", "targetValue": [1, 0, 0, 1]}])
                },
                expect: &[
                    "VRMC_vrm.expressions.preset.aa.materialColorBinds[0].material",
                    "material 999 does not exist",
                ],
            },
            Case {
                name: "material_bind_type",
                edit: |j| {
                    aa(j)["materialColorBinds"] = json!([{"material": 0, "type": "sparkleColor", "targetValue": [1, 0, 0, 1]}])
                },
                expect: &[
                    "VRMC_vrm.expressions.preset.aa.materialColorBinds[0].type",
                    "unknown value \"sparkleColor\"",
                ],
            },
            Case {
                name: "override_enum",
                edit: |j| aa(j)["overrideBlink"] = json!("sometimes"),
                expect: &[
                    "VRMC_vrm.expressions.preset.aa.overrideBlink",
                    "unknown value",
                ],
            },
            Case {
                name: "unknown_preset",
                edit: |j| j["extensions"]["VRMC_vrm"]["expressions"]["preset"]["smirk"] = json!({}),
                expect: &["VRMC_vrm.expressions.preset", "unknown preset \"smirk\""],
            },
            Case {
                name: "huge_expression_list",
                edit: |j| {
                    let custom: serde_json::Map<String, Value> =
                        (0..5000).map(|i| (format!("x{i}"), json!({}))).collect();
                    j["extensions"]["VRMC_vrm"]["expressions"]["custom"] = Value::Object(custom);
                },
                expect: &["VRMC_vrm.expressions.custom", "cap of 4096"],
            },
            Case {
                name: "texture_transform_inf",
                edit: |j| {
                    aa(j)["textureTransformBinds"] = json!([{"material": 0, "scale": [1e39, 1]}])
                },
                expect: &[
                    "VRMC_vrm.expressions.preset.aa.textureTransformBinds[0].scale",
                    "finite",
                ],
            },
        ],
    );
}

#[test]
fn vrm1_look_at_and_first_person() {
    run(
        CUBE,
        &[
            Case {
                name: "range_map_negative",
                edit: |j| {
                    j["extensions"]["VRMC_vrm"]["lookAt"]["rangeMapVerticalUp"]["outputScale"] =
                        json!(-1.0)
                },
                expect: &[
                    "VRMC_vrm.lookAt.rangeMapVerticalUp.outputScale",
                    "at least 0",
                ],
            },
            Case {
                name: "range_map_inf",
                edit: |j| {
                    j["extensions"]["VRMC_vrm"]["lookAt"]["rangeMapHorizontalInner"]
                        ["inputMaxValue"] = json!(1e39)
                },
                expect: &[
                    "VRMC_vrm.lookAt.rangeMapHorizontalInner.inputMaxValue",
                    "finite",
                ],
            },
            Case {
                name: "look_at_type",
                edit: |j| j["extensions"]["VRMC_vrm"]["lookAt"]["type"] = json!("eyes"),
                expect: &["VRMC_vrm.lookAt.type", "unknown value \"eyes\""],
            },
            Case {
                name: "first_person_node",
                edit: |j| {
                    j["extensions"]["VRMC_vrm"]["firstPerson"]["meshAnnotations"][0]["node"] =
                        json!(500)
                },
                expect: &[
                    "VRMC_vrm.firstPerson.meshAnnotations[0].node",
                    "node 500 does not exist",
                ],
            },
            Case {
                name: "first_person_type",
                edit: |j| {
                    j["extensions"]["VRMC_vrm"]["firstPerson"]["meshAnnotations"][0]["type"] =
                        json!("never")
                },
                expect: &[
                    "VRMC_vrm.firstPerson.meshAnnotations[0].type",
                    "unknown value",
                ],
            },
        ],
    );
}

fn vrm0(j: &mut Value) -> &mut Value {
    &mut j["extensions"]["VRM"]
}

#[test]
fn vrm0_fields() {
    run(
        GODETTE,
        &[
            Case {
                name: "v0_group_mesh",
                edit: |j| {
                    vrm0(j)["blendShapeMaster"]["blendShapeGroups"][1]["binds"][0]["mesh"] =
                        json!(7)
                },
                expect: &[
                    "VRM.blendShapeMaster.blendShapeGroups[1].binds[0].mesh",
                    "mesh 7 does not exist (2 meshes)",
                ],
            },
            Case {
                name: "v0_group_weight",
                edit: |j| {
                    vrm0(j)["blendShapeMaster"]["blendShapeGroups"][1]["binds"][0]["weight"] =
                        json!(-50000)
                },
                expect: &[
                    "VRM.blendShapeMaster.blendShapeGroups[1].binds[0].weight",
                    "out of range",
                ],
            },
            Case {
                name: "v0_group_morph_index",
                edit: |j| {
                    vrm0(j)["blendShapeMaster"]["blendShapeGroups"][1]["binds"][0]["index"] =
                        json!(15)
                },
                expect: &[
                    "VRM.blendShapeMaster.blendShapeGroups[1].binds[0].index",
                    "mesh 0 has 15 morph targets",
                ],
            },
            Case {
                name: "v0_material_name",
                edit: |j| {
                    vrm0(j)["blendShapeMaster"]["blendShapeGroups"][1]["materialValues"] = json!([
                        {"materialName": "nope", "propertyName": "_Color", "targetValue": [1, 1, 1, 1]}
                    ])
                },
                expect: &[
                    "VRM.blendShapeMaster.blendShapeGroups[1].materialValues[0].materialName",
                    "no material is named \"nope\"",
                ],
            },
            Case {
                name: "v0_first_person_bone",
                edit: |j| vrm0(j)["firstPerson"]["firstPersonBone"] = json!(99999),
                expect: &[
                    "VRM.firstPerson.firstPersonBone",
                    "node 99999 does not exist",
                ],
            },
            Case {
                name: "v0_look_at_type",
                edit: |j| vrm0(j)["firstPerson"]["lookAtTypeName"] = json!("Eyes"),
                expect: &["VRM.firstPerson.lookAtTypeName", "unknown value"],
            },
            Case {
                name: "v0_curve",
                edit: |j| vrm0(j)["firstPerson"]["lookAtVerticalDown"]["curve"] = json!([0, 1, 2]),
                expect: &["VRM.firstPerson.lookAtVerticalDown.curve", "groups of 4"],
            },
            Case {
                name: "v0_meta_enum",
                edit: |j| vrm0(j)["meta"]["licenseName"] = json!("WTFPL"),
                expect: &["VRM.meta.licenseName", "unknown value \"WTFPL\""],
            },
            Case {
                name: "v0_unknown_bone",
                edit: |j| vrm0(j)["humanoid"]["humanBones"][3]["bone"] = json!("tail"),
                expect: &["VRM.humanoid.humanBones[3].bone", "unknown bone name"],
            },
            Case {
                name: "v0_missing_chest",
                edit: |j| {
                    let list = vrm0(j)["humanoid"]["humanBones"].as_array_mut().unwrap();
                    list.retain(|b| b["bone"] != "chest");
                },
                expect: &["VRM.humanoid.humanBones", "required bone chest is missing"],
            },
            Case {
                name: "v0_bone_node",
                edit: |j| vrm0(j)["humanoid"]["humanBones"][0]["node"] = json!(-3),
                expect: &["VRM.humanoid.humanBones[0].node", "invalid value"],
            },
            Case {
                name: "v0_annotation_mesh",
                edit: |j| vrm0(j)["firstPerson"]["meshAnnotations"][0]["mesh"] = json!(9),
                expect: &[
                    "VRM.firstPerson.meshAnnotations[0].mesh",
                    "mesh 9 does not exist",
                ],
            },
        ],
    );
}
