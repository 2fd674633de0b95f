//! The batch issue's data-set run on the shared models: 3 models (Godette, the VRM 1.0 test
//! avatar, the MToon cube) x 8 orbit views x 2 poses (rest, A-pose) at 768x768 with colour,
//! normal, depth and ID layers. The manifest lists every item (the cube cannot take the
//! A-pose: skipped), every output exists with its checksum, and for every view points of
//! the model (triangle centroids), posed as the item says and reprojected with the
//! sidecar's matrices, land on their pixels at their depth, the OpenCV and the OpenGL
//! conventions agreeing.

mod common;

use common::cli::sumi;
use glam::{Mat4, Vec3};
use std::path::Path;
use sumi_gbuffer::scene::motion::{deform_instance, HumanoidPose, MotionPlayer, MotionSpec};
use sumi_gbuffer::scene::{Limits, Playback, Pose, Scene};

const SIZE: usize = 768;

fn matrix(v: &serde_json::Value) -> Mat4 {
    let mut rows = [[0.0f32; 4]; 4];
    for (r, row) in rows.iter_mut().enumerate() {
        for (c, x) in row.iter_mut().enumerate() {
            *x = v[r][c].as_f64().unwrap() as f32;
        }
    }
    Mat4::from_cols_array_2d(&rows).transpose()
}

/// World positions of every triangle's centroid of `scene` in `pose` (inside the surface,
/// unlike vertices, which sit on silhouettes).
fn posed_centroids(scene: &Scene, pose: &Pose) -> Vec<Vec3> {
    let worlds = pose.world_transforms(scene);
    let mut out = Vec::new();
    for (i, inst) in scene.instances.iter().enumerate() {
        let Some(p) = scene.primitives.get(inst.primitive) else {
            continue;
        };
        let skinned = inst.skin.is_some() && p.skin.is_some();
        let to_world = if skinned {
            Mat4::IDENTITY
        } else {
            worlds[inst.node]
        };
        let posed = deform_instance(scene, i, pose, &worlds);
        for t in p.indices.chunks_exact(3) {
            let c = t
                .iter()
                .map(|&k| Vec3::from_array(posed[k as usize].position))
                .sum::<Vec3>()
                / 3.0;
            out.push(to_world.transform_point3(c));
        }
    }
    out
}

fn pose_of(scene: &Scene, name: &str) -> Pose {
    match name {
        "apose" => {
            let spec = MotionSpec {
                animation: None,
                playback: Playback::Loop,
                pose: Some(HumanoidPose::apose()),
                clip: None,
                expressions: Vec::new(),
                springs: false,
            };
            MotionPlayer::new(scene, spec)
                .unwrap()
                .pose_at(scene, 0.0, None)
                .unwrap()
        }
        _ => Pose::rest(scene),
    }
}

/// Checks one output against its sidecar; returns how many triangle centroids were seen at
/// their depth, and whether the image shows the model at all.
fn check_view(out: &Path, entry: &serde_json::Value, scene: &Scene) -> (usize, bool) {
    let outputs = entry["outputs"].as_array().unwrap();
    let exr = out.join(outputs[0]["path"].as_str().unwrap());
    let side: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join(outputs[1]["path"].as_str().unwrap())).unwrap(),
    )
    .unwrap();
    let pose = pose_of(scene, side["pose"].as_str().unwrap());
    let n = matrix(&side["normalization"]);
    let cv = matrix(&side["world_to_camera_opencv"]);
    let gl = matrix(&side["world_to_camera_opengl"]);
    let proj = matrix(&side["projection_opengl"]);
    let k = &side["k"];
    let f = |r: usize, c: usize| k[r][c].as_f64().unwrap() as f32;
    let z = common::forward::exr_channel(&exr, "Z");
    let object = common::forward::exr_channel(&exr, "object.id");
    let mut seen = 0;
    for p in posed_centroids(scene, &pose) {
        let world = n.transform_point3(p);
        let c = cv.transform_point3(world);
        if c.z <= 0.0 {
            continue;
        }
        let (u, v) = (f(0, 0) * c.x / c.z + f(0, 2), f(1, 1) * c.y / c.z + f(1, 2));
        let clip = proj * gl.transform_point3(world).extend(1.0);
        let (gx, gy) = (
            (clip.x / clip.w + 1.0) * 0.5 * SIZE as f32 - 0.5,
            (1.0 - clip.y / clip.w) * 0.5 * SIZE as f32 - 0.5,
        );
        assert!(
            (u - gx).abs() < 0.02 && (v - gy).abs() < 0.02,
            "{u},{v} vs {gx},{gy}"
        );
        let (x, y) = (u.round(), v.round());
        if x < 0.0 || y < 0.0 || x >= SIZE as f32 || y >= SIZE as f32 {
            continue;
        }
        let i = y as usize * SIZE + x as usize;
        if object[i] > 0.0 && (z[i] - c.z).abs() < 0.01 * c.z {
            seen += 1;
        }
    }
    (seen, object.iter().any(|&o| o > 0.0))
}

#[test]
fn three_models_eight_views_two_poses_with_sidecars_that_reproject() {
    let Some(assets) = common::gbuffer::shared_assets() else {
        return;
    };
    let dir = common::cli::fresh_dir("batch-shared");
    let models = [
        assets.join("vrm0/Godette_vrm_v4.vrm"),
        assets.join("vrm1/VRMC_materials_mtoon_UV_Animation_Test.vrm"),
        assets.join("mtoon-cube/cube.gltf"),
    ];
    let mut job = format!(
        "version = 1\noutput = \"out\"\nsize = [{SIZE}, {SIZE}]\nlayers = [\"normal\", \"depth\", \"object\", \"bone\", \"material\"]\nnormalize = \"unit-box\"\n\n"
    );
    for m in &models {
        job += &format!("[[models]]\npath = {:?}\n\n", m.to_str().unwrap());
    }
    job += "[[views]]\norbit = { count = 8, elevation = 15.0 }\n\n[[poses]]\npose = \"rest\"\n\n[[poses]]\npose = \"apose\"\n";
    let job_path = dir.join("job.toml");
    std::fs::write(&job_path, job).unwrap();
    let run = sumi(&["batch", job_path.to_str().unwrap()]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    assert!(
        !stderr.contains("VUID") && !stderr.contains("THREADING"),
        "{stderr}"
    );
    let out = dir.join("out");
    let entries: Vec<serde_json::Value> = common::cli::read_jsonl(&out.join("manifest.jsonl"));
    assert_eq!(entries.len(), 48, "3 models x 2 poses x 8 views");
    let scenes: Vec<Scene> = models
        .iter()
        .map(|m| sumi_gbuffer::scene::load(m, None, &Limits::default()).unwrap())
        .collect();
    for (i, e) in entries.iter().enumerate() {
        let (model, pose) = (i / 16, i / 8 % 2);
        if model == 2 && pose == 1 {
            assert_eq!(e["status"], "skipped", "the cube has no humanoid");
            continue;
        }
        assert_eq!(e["status"], "ok", "{e}");
        for o in e["outputs"].as_array().unwrap() {
            let path = out.join(o["path"].as_str().unwrap());
            let sha = sumi_batch_sha(&path);
            assert_eq!(o["sha256"].as_str().unwrap(), sha, "{path:?}");
        }
        let (seen, shown) = check_view(&out, e, &scenes[model]);
        // Godette has thousands of triangles; the VRM 1.0 test's three quads vanish edge-on.
        let want = if model == 0 { 50 } else { usize::from(shown) };
        assert!(
            seen >= want,
            "item {i}: {seen} centroids seen at their depth"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// SHA-256 of a file as `sha256sum` prints it.
fn sumi_batch_sha(path: &Path) -> String {
    let out = std::process::Command::new("sha256sum")
        .arg(path)
        .output()
        .unwrap();
    String::from_utf8_lossy(&out.stdout)
        .split_whitespace()
        .next()
        .unwrap_or_default()
        .to_string()
}

#[test]
fn light_setups_and_vrma_clips_are_job_axes() {
    let Some(assets) = common::gbuffer::shared_assets() else {
        return;
    };
    let dir = common::cli::fresh_dir("batch-axes");
    let job = format!(
        "version = 1\noutput = \"out\"\nsize = [96, 96]\nlights = [\"rig\", \"peer\"]\n\n\
         [[models]]\npath = {:?}\n\n[[views]]\nfixed = {{ yaw = 20.0, pitch = 5.0 }}\n\n\
         [[poses]]\npose = \"rest\"\n\n[[poses]]\npose = \"rest\"\nclip = {:?}\ntime = 0.5\n",
        assets.join("vrm0/Godette_vrm_v4.vrm").to_str().unwrap(),
        assets.join("three-vrm/test.vrma").to_str().unwrap(),
    );
    let job_path = dir.join("job.toml");
    std::fs::write(&job_path, job).unwrap();
    common::cli::sumi_ok(&["batch", job_path.to_str().unwrap()]);
    let out = dir.join("out");
    let entries: Vec<serde_json::Value> = common::cli::read_jsonl(&out.join("manifest.jsonl"));
    assert_eq!(entries.len(), 4, "2 light setups x 2 poses x 1 view");
    let beauty = |i: usize| {
        let path = entries[i]["outputs"][0]["path"]
            .as_str()
            .unwrap()
            .to_string();
        (
            path.clone(),
            common::forward::exr_channel(&out.join(&path), "R"),
        )
    };
    let (rig_rest, a) = beauty(0);
    let (rig_clip, b) = beauty(1);
    let (peer_rest, c) = beauty(2);
    assert!(
        rig_rest.contains("l00_rig/") && peer_rest.contains("l01_peer/"),
        "{rig_rest} {peer_rest}"
    );
    assert_eq!(entries[0]["lights"], "rig");
    assert_eq!(entries[2]["lights"], "peer");
    let differ = |x: &[f32], y: &[f32]| {
        x.iter()
            .zip(y)
            .filter(|(p, q)| (*p - *q).abs() > 0.02)
            .count()
    };
    assert!(differ(&a, &b) > 50, "{rig_clip}: the clip moves the avatar");
    assert!(differ(&a, &c) > 50, "the light setups light it differently");
    let _ = std::fs::remove_dir_all(&dir);
}
