//! Node constraints: three-vrm's `cubes.gltf` loads its roll and rotation constraints and
//! they follow the source; aim points an axis at the source; constraints come out in
//! dependency order; cycles and bad fields are refused naming the field. CPU only.

mod scene_support;
mod spring_support;
mod vrm_support;

use glam::{Quat, Vec3};
use scene_support::{expect_error, shared_assets, write_json, TempDir};
use serde_json::{json, Value};
use spring_support::*;
use sumi_gbuffer::scene::motion::{apply_constraints, Pose};
use sumi_gbuffer::scene::{self, AimAxis, ConstraintKind, Limits, NodeConstraint, RollAxis, Scene};
use vrm_support::mutate_cube;

const CUBES: &str = "three-vrm/node-constraint/cubes.gltf";

fn close(a: Quat, b: Quat) -> bool {
    a.dot(b).abs() > 1.0 - 1e-5
}

#[test]
fn cubes_roll_and_rotation_follow_the_source() {
    let Some(scene) = load_shared(CUBES) else {
        return;
    };
    assert_eq!(scene.node_constraints.len(), 2);
    let roll = scene
        .node_constraints
        .iter()
        .find(|c| c.destination == 1)
        .unwrap();
    assert_eq!(roll.kind, ConstraintKind::Roll(RollAxis::Y));
    assert_eq!((roll.source, roll.weight), (0, 1.0));
    let rot = scene
        .node_constraints
        .iter()
        .find(|c| c.destination == 2)
        .unwrap();
    assert_eq!(rot.kind, ConstraintKind::Rotation);
    assert_eq!(rot.weight, 0.5);

    // A turn about Y is all roll: B copies it, C copies half.
    let mut pose = Pose::rest(&scene);
    pose.locals[0].rotation = Quat::from_rotation_y(1.0);
    apply_constraints(&scene, &mut pose);
    assert!(close(pose.locals[1].rotation, Quat::from_rotation_y(1.0)));
    assert!(close(pose.locals[2].rotation, Quat::from_rotation_y(0.5)));

    // A turn about X has no roll about Y: B stays; C still copies half.
    let mut pose = Pose::rest(&scene);
    pose.locals[0].rotation = Quat::from_rotation_x(1.0);
    apply_constraints(&scene, &mut pose);
    assert!(close(pose.locals[1].rotation, Quat::IDENTITY));
    assert!(close(pose.locals[2].rotation, Quat::from_rotation_x(0.5)));

    // A mixed turn: B keeps only the twist about Y.
    let mut pose = Pose::rest(&scene);
    pose.locals[0].rotation = Quat::from_rotation_y(0.7) * Quat::from_rotation_x(0.4);
    apply_constraints(&scene, &mut pose);
    let b = pose.locals[1].rotation;
    assert!(
        (b * Vec3::Y - Vec3::Y).length() < 1e-5,
        "B only turns about Y"
    );
    assert!(!close(b, Quat::IDENTITY));
}

#[test]
fn aim_turns_the_axis_toward_the_source() {
    let nodes = finish(vec![
        node("root", None, Vec3::ZERO, Quat::from_rotation_z(0.3)),
        node("aimer", Some(0), Vec3::ZERO, Quat::from_rotation_x(0.2)),
        node("target", Some(0), Vec3::new(1.0, 2.0, 0.5), Quat::IDENTITY),
    ]);
    let scene = Scene {
        nodes,
        node_constraints: vec![NodeConstraint {
            destination: 1,
            source: 2,
            weight: 1.0,
            kind: ConstraintKind::Aim(AimAxis::NegativeZ),
        }],
        ..Scene::default()
    };
    let mut pose = Pose::rest(&scene);
    pose.locals[2].translation = Vec3::new(-1.0, 0.5, 2.0);
    apply_constraints(&scene, &mut pose);
    let w = pose.world_transforms(&scene);
    let aim = w[1].transform_vector3(Vec3::NEG_Z).normalize();
    let to = (w[2].w_axis - w[1].w_axis).truncate().normalize();
    assert!((aim - to).length() < 1e-5, "{aim:?} vs {to:?}");
}

/// A glTF of `n` plain nodes (all roots) where `constraints` lists (node, constraint JSON).
fn nodes_doc(n: usize, constraints: &[(usize, Value)]) -> Value {
    let mut nodes: Vec<Value> = (0..n).map(|i| json!({ "name": format!("n{i}") })).collect();
    for (i, c) in constraints {
        nodes[*i]["extensions"] =
            json!({ "VRMC_node_constraint": { "specVersion": "1.0", "constraint": c } });
    }
    json!({
        "asset": { "version": "2.0" },
        "extensionsUsed": ["VRMC_node_constraint"],
        "scenes": [{ "nodes": (0..n).collect::<Vec<_>>() }],
        "nodes": nodes,
    })
}

#[test]
fn constraints_are_ordered_after_what_they_depend_on() {
    let tmp = TempDir::new("constraint-order");
    // n0 follows n1, which follows n2: n1's constraint must run first.
    let doc = nodes_doc(
        3,
        &[
            (0, json!({ "rotation": { "source": 1 } })),
            (1, json!({ "rotation": { "source": 2 } })),
        ],
    );
    let path = write_json(&tmp, "order.gltf", &doc);
    let scene = scene::load(&path, None, &Limits::default()).unwrap_or_else(|e| panic!("{e}"));
    let order: Vec<usize> = scene
        .node_constraints
        .iter()
        .map(|c| c.destination)
        .collect();
    assert_eq!(order, [1, 0]);
    let mut pose = Pose::rest(&scene);
    pose.locals[2].rotation = Quat::from_rotation_z(0.8);
    apply_constraints(&scene, &mut pose);
    assert!(close(pose.locals[0].rotation, Quat::from_rotation_z(0.8)));
}

#[test]
fn malformed_constraints_are_refused() {
    let tmp = TempDir::new("constraint-malformed");
    let cases: &[(&str, Value, &[&str])] = &[
        (
            "cycle",
            nodes_doc(
                3,
                &[
                    (0, json!({ "rotation": { "source": 1 } })),
                    (1, json!({ "roll": { "source": 2, "rollAxis": "X" } })),
                    (2, json!({ "rotation": { "source": 0 } })),
                ],
            ),
            &["VRMC_node_constraint.constraint", "circular"],
        ),
        (
            "source_out_of_range",
            nodes_doc(2, &[(1, json!({ "rotation": { "source": 7 } }))]),
            &[
                "nodes[1].extensions.VRMC_node_constraint.constraint.rotation.source",
                "node 7",
            ],
        ),
        (
            "source_is_itself",
            nodes_doc(
                2,
                &[(1, json!({ "aim": { "source": 1, "aimAxis": "PositiveY" } }))],
            ),
            &["constraint.aim.source", "itself"],
        ),
        (
            "bad_axis",
            nodes_doc(
                2,
                &[(1, json!({ "roll": { "source": 0, "rollAxis": "W" } }))],
            ),
            &["constraint.roll.rollAxis", "\"W\""],
        ),
        (
            "two_kinds",
            nodes_doc(
                2,
                &[(
                    1,
                    json!({ "rotation": { "source": 0 }, "roll": { "source": 0, "rollAxis": "X" } }),
                )],
            ),
            &[
                "nodes[1].extensions.VRMC_node_constraint.constraint",
                "exactly one",
            ],
        ),
        (
            "infinite_weight",
            nodes_doc(
                2,
                &[(1, json!({ "rotation": { "source": 0, "weight": 1e39 } }))],
            ),
            &["constraint.rotation.weight", "finite"],
        ),
    ];
    for (name, doc, expect) in cases {
        let file = format!("{name}.gltf");
        let path = write_json(&tmp, &file, doc);
        let message = expect_error(scene::load(&path, None, &Limits::default()), &file, expect);
        eprintln!("{name}: {message}");
    }
    // The shared file with a broken source.
    let Some(assets) = shared_assets() else {
        return;
    };
    let path = mutate_cube(&assets.join(CUBES), tmp.path(), "cubes.gltf", |j| {
        j["nodes"][2]["extensions"]["VRMC_node_constraint"]["constraint"]["rotation"]["source"] =
            json!(-1)
    });
    expect_error(
        scene::load(&path, None, &Limits::default()),
        "cubes.gltf",
        &["nodes[2].extensions.VRMC_node_constraint.constraint.rotation.source"],
    );
}
