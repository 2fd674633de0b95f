//! Spring bones: a chain built in code settles under gravity, stays out of a collider and
//! simulates deterministically; the three-vrm collider test files and Godette load and
//! simulate sensibly; malformed spring-bone JSON is refused naming the field. CPU only.

mod scene_support;
mod spring_support;
mod vrm_support;

use glam::{Quat, Vec3};
use scene_support::{expect_error, shared_assets, TempDir};
use serde_json::{json, Value};
use spring_support::*;
use sumi_gbuffer::scene::motion::{Pose, SpringSimulation, SPRING_STEP};
use sumi_gbuffer::scene::{
    self, Collider, ColliderGroup, ColliderShape, Limits, Scene, Spring, SpringBones,
};
use vrm_support::{mutate_cube, mutate_glb, GODETTE};

/// A horizontal chain of `n` segments 0.5 long along +X from a fixed anchor at the origin,
/// one spring over it with stiffness `stiffness` and gravity `gravity`, and the colliders
/// `colliders` (all in one group on the anchor).
fn chain(n: usize, stiffness: f32, gravity: f32, colliders: Vec<ColliderShape>) -> Scene {
    let mut nodes = vec![node("anchor", None, Vec3::ZERO, Quat::IDENTITY)];
    for i in 0..=n {
        let t = if i == 0 { Vec3::ZERO } else { Vec3::X * 0.5 };
        nodes.push(node(&format!("bone{i}"), Some(i), t, Quat::IDENTITY));
    }
    let joints = (1..=n)
        .map(|i| joint(i, i + 1, stiffness, gravity, 0.05))
        .collect();
    let count = colliders.len();
    Scene {
        nodes: finish(nodes),
        spring_bones: SpringBones {
            groups: vec!["chain".into()],
            springs: vec![Spring {
                group: 0,
                joints,
                collider_groups: if count > 0 { vec![0] } else { vec![] },
                center: None,
            }],
            colliders: colliders
                .into_iter()
                .map(|shape| Collider { node: 0, shape })
                .collect(),
            collider_groups: vec![ColliderGroup {
                name: String::new(),
                colliders: (0..count).collect(),
            }],
        },
        ..Scene::default()
    }
}

/// How far a tail may end inside a collider: each push-out is followed by moving the tail
/// back onto the sphere of the bone's length around its head, which can re-enter the
/// collider; the repeated passes shrink that to this.
const TOLERANCE: f32 = 1e-3;

fn bits(pose: &Pose) -> Vec<u32> {
    pose.locals
        .iter()
        .flat_map(|t| t.rotation.to_array())
        .map(f32::to_bits)
        .collect()
}

#[test]
fn chain_settles_below_its_root_under_gravity() {
    let scene = chain(4, 0.0, 1.0, Vec::new());
    let mut sim = SpringSimulation::new(&scene).expect("has springs");
    let mut pose = Pose::rest(&scene);
    for _ in 0..1200 {
        pose = Pose::rest(&scene);
        sim.step(&scene, &mut pose, SPRING_STEP);
    }
    let tip = *sim.tails().last().unwrap();
    let speed = (tip.current - tip.prev).length() / SPRING_STEP;
    assert!(speed < 1e-3, "tip still moves at {speed} m/s");
    assert!(
        tip.current.y < -1.9,
        "tip at {:?} hangs below the root",
        tip.current
    );
    // The pose agrees with the tails: the tip node sits at the last tail.
    let worlds = pose.world_transforms(&scene);
    let tip_node = worlds[5].w_axis.truncate();
    assert!(
        (tip_node - tip.current).length() < 1e-3,
        "{tip_node:?} vs {:?}",
        tip.current
    );
}

#[test]
fn stiffness_holds_a_chain_that_gravity_pulls() {
    let stiff = chain(4, 4.0, 1.0, Vec::new());
    let loose = chain(4, 0.0, 1.0, Vec::new());
    let run = |scene: &Scene| {
        let mut sim = SpringSimulation::new(scene).unwrap();
        for _ in 0..600 {
            sim.step(scene, &mut Pose::rest(scene), SPRING_STEP);
        }
        sim.tails().last().unwrap().current.y
    };
    assert!(run(&stiff) > run(&loose) + 0.1);
}

#[test]
fn tails_stay_out_of_a_sphere_collider() {
    let (centre, radius) = (Vec3::new(0.4, -0.5, 0.0), 0.25);
    let sphere = ColliderShape::Sphere {
        offset: centre,
        radius,
        inside: false,
    };
    let scene = chain(4, 0.0, 1.0, vec![sphere]);
    let mut sim = SpringSimulation::new(&scene).unwrap();
    let mut worst = f32::MAX;
    for step in 0..600 {
        sim.step(&scene, &mut Pose::rest(&scene), SPRING_STEP);
        for (k, t) in sim.tails().iter().enumerate() {
            let margin = (t.current - centre).length() - (radius + 0.05);
            worst = worst.min(margin);
            assert!(
                margin > -TOLERANCE,
                "step {step}: tail {k} inside by {margin}"
            );
        }
    }
    eprintln!("closest approach {worst}");
    assert!(worst < 0.01, "the collider was touched ({worst})");
}

/// Steps `sim` `n` times from `pose(step)`, the anchor swaying, returning the final pose.
fn run_swaying(scene: &Scene, sim: &mut SpringSimulation, from: usize, n: usize) -> Pose {
    let mut pose = Pose::rest(scene);
    for step in from..from + n {
        pose = Pose::rest(scene);
        let t = step as f32 * SPRING_STEP;
        pose.locals[0].translation.x = 0.3 * (t * 3.0).sin();
        sim.step(scene, &mut pose, SPRING_STEP);
    }
    pose
}

#[test]
fn simulation_is_deterministic_and_a_pure_function_of_its_inputs() {
    let scene = chain(4, 1.0, 1.0, Vec::new());
    let mut a = SpringSimulation::new(&scene).unwrap();
    let mut b = SpringSimulation::new(&scene).unwrap();
    let pa = run_swaying(&scene, &mut a, 0, 200);
    let pb = run_swaying(&scene, &mut b, 0, 200);
    assert_eq!(bits(&pa), bits(&pb));
    assert_eq!(a, b);

    // A run with another history, reset, equals a fresh run step for step.
    let mut dirty = SpringSimulation::new(&scene).unwrap();
    run_swaying(&scene, &mut dirty, 17, 90);
    dirty.reset(&scene, &Pose::rest(&scene));
    let fresh = SpringSimulation::new(&scene).unwrap();
    assert_eq!(dirty, fresh);
    let mut fresh = fresh;
    let p1 = run_swaying(&scene, &mut dirty, 0, 50);
    let p2 = run_swaying(&scene, &mut fresh, 0, 50);
    assert_eq!(bits(&p1), bits(&p2));
    assert_eq!(dirty, fresh);

    // Pre-roll: frames 50..80 rendered alone (reset at the clip start and stepped through
    // 0..50) equal frames 50..80 of one long run.
    let mut long = SpringSimulation::new(&scene).unwrap();
    run_swaying(&scene, &mut long, 0, 50);
    let mut chunk = SpringSimulation::new(&scene).unwrap();
    run_swaying(&scene, &mut chunk, 0, 50);
    for step in 50..80 {
        let pl = run_swaying(&scene, &mut long, step, 1);
        let pc = run_swaying(&scene, &mut chunk, step, 1);
        assert_eq!(bits(&pl), bits(&pc), "frame {step}");
    }
}

#[test]
fn bad_step_lengths_change_nothing() {
    let scene = chain(2, 1.0, 1.0, Vec::new());
    let mut sim = SpringSimulation::new(&scene).unwrap();
    let before = sim.clone();
    for dt in [0.0, -1.0, f32::NAN, f32::INFINITY] {
        sim.step(&scene, &mut Pose::rest(&scene), dt);
    }
    assert_eq!(sim, before);
    assert!(SpringSimulation::new(&Scene::default()).is_none());
}

/// Loads a three-vrm collider file, sways its root along X for 300 steps, and checks
/// `inside_limit(tail_world, collider_world)` (the margin, ≥ 0 when satisfied) after
/// every step. Returns how far the tip moved from rest at most.
fn three_vrm(file: &str, margin: impl Fn(Vec3, &glam::Mat4) -> f32) -> Option<f32> {
    let scene = spring_support::load_shared(&format!("three-vrm/springbone/{file}"))?;
    let bones = &scene.spring_bones;
    assert_eq!(bones.group_count(), 1);
    assert_eq!(bones.joint_count(), 4, "5 joints make 4 head-tail pairs");
    let mut sim = SpringSimulation::new(&scene).expect("springs");
    let rest_tip = sim.tails().last().unwrap().current;
    let mut moved: f32 = 0.0;
    let mut worst = f32::MAX;
    for step in 0..300 {
        let mut pose = Pose::rest(&scene);
        pose.locals[0].translation.x = 0.4 * (step as f32 * SPRING_STEP * 4.0).sin();
        sim.step(&scene, &mut pose, SPRING_STEP);
        let worlds = pose.world_transforms(&scene);
        assert!(pose.locals.iter().all(|t| t.rotation.is_finite()));
        for (k, t) in sim.world_tails(&worlds).iter().enumerate() {
            let m = margin(*t, &worlds[5]);
            assert!(
                m > -TOLERANCE,
                "{file} step {step}: tail {k} violates the collider by {m}"
            );
        }
        moved = moved.max((sim.tails().last().unwrap().current - rest_tip).length());
        worst = worst.min(
            sim.world_tails(&worlds)
                .iter()
                .map(|t| margin(*t, &worlds[5]))
                .fold(f32::MAX, f32::min),
        );
    }
    eprintln!("{file}: closest approach {worst}, tip moved {moved}");
    Some(moved)
}

#[test]
fn three_vrm_sphere_collider() {
    let moved = three_vrm("sphere-collider.gltf", |t, w| {
        (t - w.w_axis.truncate()).length() - 0.75
    });
    if let Some(m) = moved {
        assert!(m > 0.05, "the chain sways ({m})");
    }
}

#[test]
fn three_vrm_plane_collider() {
    // The plane through the collider node with its local +Z (world +X) as normal.
    let moved = three_vrm("plane-collider.gltf", |t, w| {
        let n = w.transform_vector3(Vec3::Z).normalize();
        (t - w.w_axis.truncate()).dot(n) - 0.25
    });
    if let Some(m) = moved {
        assert!(m > 0.05, "the chain sways ({m})");
    }
}

#[test]
fn three_vrm_inside_collider() {
    let Some(scene) = spring_support::load_shared("three-vrm/springbone/inside-collider.gltf")
    else {
        return;
    };
    assert!(matches!(
        scene.spring_bones.colliders[0].shape,
        ColliderShape::Sphere { inside: true, radius, .. } if radius == 1.25
    ));
    let moved = three_vrm("inside-collider.gltf", |t, w| {
        1.0 - (t - w.w_axis.truncate()).length()
    });
    assert!(moved.unwrap() > 0.05);
}

#[test]
fn godette_springs_load_and_stay_finite() {
    let Some(scene) = spring_support::load_shared(GODETTE) else {
        return;
    };
    let bones = &scene.spring_bones;
    assert_eq!(bones.group_count(), 3);
    assert!(bones.joint_count() > 0);
    assert!(bones.springs.iter().all(|s| s.group < 3));
    let mut sim = SpringSimulation::new(&scene).expect("springs");
    let mut pose = Pose::rest(&scene);
    for _ in 0..120 {
        pose = Pose::rest(&scene);
        sim.step(&scene, &mut pose, SPRING_STEP);
    }
    assert!(pose.locals.iter().all(|t| t.rotation.is_finite()));
    assert!(sim.tails().iter().all(|t| t.current.is_finite()));
}

/// A broken copy of a test file and the substrings its error must contain.
struct Case {
    name: &'static str,
    edit: fn(&mut Value),
    expect: &'static [&'static str],
}

fn refuse(source: &str, cases: &[Case]) {
    let Some(assets) = shared_assets() else {
        return;
    };
    let source = assets.join(source);
    let tmp = TempDir::new("spring-malformed");
    for case in cases {
        let path = if source.extension().is_some_and(|e| e == "gltf") {
            mutate_cube(
                &source,
                tmp.path(),
                &format!("{}.gltf", case.name),
                case.edit,
            )
        } else {
            mutate_glb(
                &source,
                tmp.path(),
                &format!("{}.vrm", case.name),
                case.edit,
            )
        };
        let shown = path.file_name().unwrap().to_string_lossy().into_owned();
        let result = scene::load(&path, None, &Limits::default());
        let message = expect_error(result, &shown, case.expect);
        eprintln!("{}: {message}", case.name);
    }
}

fn v1(j: &mut Value) -> &mut Value {
    &mut j["extensions"]["VRMC_springBone"]
}

fn v0(j: &mut Value) -> &mut Value {
    &mut j["extensions"]["VRM"]["secondaryAnimation"]
}

#[test]
fn malformed_vrmc_spring_bone() {
    refuse(
        "three-vrm/springbone/plane-collider.gltf",
        &[
            Case {
                name: "joint_node_out_of_range",
                edit: |j| v1(j)["springs"][0]["joints"][1]["node"] = json!(99),
                expect: &[
                    "VRMC_springBone.springs[0].joints[1].node",
                    "node 99 does not exist",
                ],
            },
            Case {
                name: "collider_group_out_of_range",
                edit: |j| v1(j)["springs"][0]["colliderGroups"] = json!([0, 3]),
                expect: &[
                    "VRMC_springBone.springs[0].colliderGroups[1]",
                    "collider group 3",
                ],
            },
            Case {
                name: "collider_out_of_range",
                edit: |j| v1(j)["colliderGroups"][0]["colliders"] = json!([1]),
                expect: &[
                    "VRMC_springBone.colliderGroups[0].colliders[0]",
                    "collider 1",
                ],
            },
            Case {
                name: "negative_radius",
                edit: |j| v1(j)["colliders"][0]["shape"]["sphere"]["radius"] = json!(-1.0),
                expect: &[
                    "VRMC_springBone.colliders[0].shape.sphere.radius",
                    "at least 0",
                ],
            },
            Case {
                name: "infinite_stiffness",
                edit: |j| v1(j)["springs"][0]["joints"][0]["stiffness"] = json!(1e39),
                expect: &["VRMC_springBone.springs[0].joints[0].stiffness", "finite"],
            },
            Case {
                name: "negative_hit_radius",
                edit: |j| v1(j)["springs"][0]["joints"][2]["hitRadius"] = json!(-0.5),
                expect: &["springs[0].joints[2].hitRadius", "at least 0"],
            },
            Case {
                name: "joints_not_a_chain",
                edit: |j| v1(j)["springs"][0]["joints"][2]["node"] = json!(5),
                expect: &["springs[0].joints[2].node", "not a descendant"],
            },
            Case {
                name: "zero_plane_normal",
                edit: |j| {
                    v1(j)["colliders"][0]["extensions"]["VRMC_springBone_extended_collider"]
                        ["shape"]["plane"]["normal"] = json!([0, 0, 0])
                },
                expect: &["extended_collider.shape.plane.normal", "zero"],
            },
            Case {
                name: "center_not_an_ancestor",
                edit: |j| v1(j)["springs"][0]["center"] = json!(5),
                expect: &["VRMC_springBone.springs[0].center", "ancestors"],
            },
        ],
    );
}

#[test]
fn malformed_vrm0_secondary_animation() {
    refuse(
        GODETTE,
        &[
            Case {
                name: "v0_bone_out_of_range",
                edit: |j| v0(j)["boneGroups"][0]["bones"][0] = json!(99999),
                expect: &[
                    "VRM.secondaryAnimation.boneGroups[0].bones[0]",
                    "does not exist",
                ],
            },
            Case {
                name: "v0_collider_group_out_of_range",
                edit: |j| v0(j)["boneGroups"][0]["colliderGroups"] = json!([999]),
                expect: &["boneGroups[0].colliderGroups[0]", "collider group 999"],
            },
            Case {
                name: "v0_collider_node_out_of_range",
                edit: |j| v0(j)["colliderGroups"][0]["node"] = json!(99999),
                expect: &[
                    "VRM.secondaryAnimation.colliderGroups[0].node",
                    "does not exist",
                ],
            },
            Case {
                name: "v0_negative_radius",
                edit: |j| v0(j)["colliderGroups"][0]["colliders"][0]["radius"] = json!(-0.1),
                expect: &["colliderGroups[0].colliders[0].radius", "at least 0"],
            },
            Case {
                name: "v0_infinite_stiffiness",
                edit: |j| v0(j)["boneGroups"][1]["stiffiness"] = json!(1e39),
                expect: &["VRM.secondaryAnimation.boneGroups[1].stiffiness", "finite"],
            },
        ],
    );
}
