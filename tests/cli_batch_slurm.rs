//! `sumi batch JOB --slurm` without Slurm: the dry run's scripts (array range, shard
//! arguments, merge dependency, absolute paths) and printed sbatch commands; a submission
//! through a fake `sbatch` that records its arguments; a failing sbatch, a missing sbatch
//! and flags that do not go together as one-line errors. `tools/slurm/test.sh` runs the
//! real thing on a one-node Slurm.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn fresh_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sumi-slurm-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("bin")).unwrap();
    dir
}

/// A one-model job (2 views) into `out`.
fn job(dir: &Path) -> PathBuf {
    let quad = [("Panel", [0.0f32, 0.0, 0.0], 0.5f32, 0.8f32)];
    std::fs::write(dir.join("a.glb"), common::glb::quads_glb(&quad)).unwrap();
    let path = dir.join("job.toml");
    std::fs::write(
        &path,
        "version = 1\noutput = \"out\"\nsize = [16, 16]\n[[models]]\npath = \"a.glb\"\n\
         [[views]]\norbit = { count = 2 }\n",
    )
    .unwrap();
    path
}

/// `sumi batch ARGS` with `PATH` set to `path` only.
fn batch(path: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sumi"))
        .env("SUMI_VALIDATION", "1")
        .env("SUMI_PIPELINE_CACHE", "0")
        .env("PATH", path)
        .arg("batch")
        .args(args)
        .output()
        .expect("the sumi binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Asserts a failure with exactly one stderr line containing `needle`.
fn one_line_error(out: &Output, needle: &str) {
    let stderr = text(&out.stderr);
    assert!(!out.status.success(), "should fail: {stderr}");
    assert_eq!(stderr.trim_end().lines().count(), 1, "one line: {stderr}");
    assert!(stderr.contains(needle), "{needle:?} in {stderr}");
}

fn canonical(path: &Path) -> String {
    std::fs::canonicalize(path)
        .unwrap()
        .to_string_lossy()
        .into_owned()
}

#[test]
fn a_dry_run_writes_the_array_and_merge_scripts_and_prints_the_sbatch_commands() {
    let dir = fresh_dir("dry");
    let job = job(&dir);
    // No sbatch on PATH: a dry run does not need one.
    let out = batch(
        &dir.join("bin"),
        &[
            job.to_str().unwrap(),
            "--slurm",
            "--tasks",
            "3",
            "--dry-run",
        ],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let slurm = dir.join("out/slurm");
    let exe = canonical(Path::new(env!("CARGO_BIN_EXE_sumi")));
    let job_abs = canonical(&job);
    let slurm_abs = canonical(&slurm);

    let array = std::fs::read_to_string(slurm.join("array.sbatch")).unwrap();
    assert!(array.starts_with("#!/bin/bash\n"), "{array}");
    assert!(array.contains("\n#SBATCH --array=0-2\n"), "{array}");
    assert!(
        array.contains(&format!(
            "\n#SBATCH --output=\"{slurm_abs}/array-%A_%a.log\"\n"
        )),
        "{array}"
    );
    assert!(
        array.contains(&format!(
            "exec '{exe}' batch '{job_abs}' --shard \"$((SLURM_ARRAY_TASK_ID + 1))/3\"\n"
        )),
        "{array}"
    );

    let merge = std::fs::read_to_string(slurm.join("merge.sbatch")).unwrap();
    assert!(
        merge.contains("\n#SBATCH --dependency=afterok:ARRAY_JOB_ID\n"),
        "{merge}"
    );
    assert!(
        merge.contains(&format!(
            "exec '{exe}' batch '{job_abs}' --merge-shards 3\n"
        )),
        "{merge}"
    );

    let stdout = text(&out.stdout);
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(
        lines,
        [
            format!("sbatch --parsable '{slurm_abs}/array.sbatch'"),
            format!(
                "sbatch --parsable --dependency=afterok:ARRAY_JOB_ID '{slurm_abs}/merge.sbatch'"
            ),
        ],
        "{stdout}"
    );
    assert!(
        !dir.join("out/manifest.jsonl").exists() && !dir.join("out/m0000_a").exists(),
        "nothing rendered"
    );

    // Four tasks by default.
    let out = batch(
        &dir.join("bin"),
        &[job.to_str().unwrap(), "--slurm", "--dry-run"],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let array = std::fs::read_to_string(slurm.join("array.sbatch")).unwrap();
    assert!(array.contains("\n#SBATCH --array=0-3\n"), "{array}");
    assert!(array.contains("))/4\"\n"), "{array}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A fake `sbatch` in `dir/bin` that appends its arguments to `dir/sbatch.args` and prints
/// `41;cluster` the first time, `42` after (or fails with `message` when given).
fn fake_sbatch(dir: &Path, message: Option<&str>) {
    let body = match message {
        Some(m) => format!("echo '{m}' >&2\nexit 1\n"),
        None => format!(
            "echo \"$@\" >> '{d}/sbatch.args'\n\
             if [ -e '{d}/sbatch.seen' ]; then echo 42; else : > '{d}/sbatch.seen'; echo '41;cluster'; fi\n",
            d = dir.display()
        ),
    };
    let path = dir.join("bin/sbatch");
    std::fs::write(&path, format!("#!/bin/sh\n{body}")).unwrap();
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755)).unwrap();
}

#[test]
fn a_submission_passes_the_array_job_id_to_the_merge_job() {
    let dir = fresh_dir("submit");
    let job = job(&dir);
    fake_sbatch(&dir, None);
    let out = batch(
        &dir.join("bin"),
        &[job.to_str().unwrap(), "--slurm", "--tasks", "2"],
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_eq!(
        text(&out.stdout),
        "array job 41: 2 shard tasks\nmerge job 42: --merge-shards 2 after array job 41\n"
    );
    let slurm = canonical(&dir.join("out/slurm"));
    assert_eq!(
        std::fs::read_to_string(dir.join("sbatch.args")).unwrap(),
        format!(
            "--parsable {slurm}/array.sbatch\n\
             --parsable --dependency=afterok:41 {slurm}/merge.sbatch\n"
        )
    );
    let merge = std::fs::read_to_string(dir.join("out/slurm/merge.sbatch")).unwrap();
    assert!(
        merge.contains("\n#SBATCH --dependency=afterok:41\n"),
        "{merge}"
    );

    fake_sbatch(
        &dir,
        Some("sbatch: error: invalid partition specified: gpu"),
    );
    let out = batch(&dir.join("bin"), &[job.to_str().unwrap(), "--slurm"]);
    one_line_error(
        &out,
        "failed (exit status: 1): sbatch: error: invalid partition",
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn no_sbatch_and_flags_that_do_not_go_together_are_refused() {
    let dir = fresh_dir("bad");
    let job = job(&dir);
    let j = job.to_str().unwrap();
    let out = batch(&dir.join("bin"), &[j, "--slurm"]);
    one_line_error(&out, "sbatch is not on PATH");
    assert!(
        !dir.join("out/slurm").exists(),
        "no scripts without an sbatch"
    );

    for args in [
        &[j, "--tasks", "3"][..],
        &[j, "--dry-run"],
        &[j, "--slurm", "--shard", "1/2"],
        &[j, "--slurm", "--merge-shards", "2"],
        &[j, "--slurm", "--tasks", "0"],
    ] {
        let out = batch(&dir.join("bin"), args);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            text(&out.stderr)
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
