//! `sumi batch JOB.toml --slurm [--tasks N] [--dry-run]`: writes a Slurm job array of N
//! shard tasks (`--shard K/N`) and a merge job that runs after all of them succeed
//! (`--merge-shards N`) into `OUTPUT/slurm/`, then submits both with `sbatch --parsable`
//! (`docs/batch.md`).

use super::job::Job;
use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};
use std::process::Command;

/// Shard tasks of `--slurm` when `--tasks` is not given.
pub const DEFAULT_TASKS: usize = 4;

/// What the dry run prints in place of the array job's id.
const ARRAY_ID_PLACEHOLDER: &str = "ARRAY_JOB_ID";

/// Parses `--tasks`: 1..=100000 (Slurm's own `MaxArraySize` may allow fewer).
pub fn parse_tasks(text: &str) -> std::result::Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(n) if (1..=100_000).contains(&n) => Ok(n),
        _ => Err(format!("{text:?} is not a task count in 1..=100000")),
    }
}

/// `path` as UTF-8 (the scripts are text).
fn utf8(path: &Path) -> Result<&str> {
    path.to_str()
        .with_context(|| format!("--slurm: {} is not UTF-8", path.display()))
}

/// `text` quoted for a POSIX shell.
fn shell_quote(text: &str) -> String {
    format!("'{}'", text.replace('\'', r"'\''"))
}

/// `folder/pattern` as a double-quoted `#SBATCH` file-name argument: the folder's `%`
/// doubled (sbatch reads `%` as a replacement symbol there), the pattern's kept.
fn sbatch_file_arg(folder: &Path, pattern: &str) -> Result<String> {
    let text = utf8(folder)?;
    if text
        .chars()
        .any(|c| c == '"' || c == '\\' || c.is_control())
    {
        bail!(
            "--slurm: {text:?} has a quote, backslash or control character, which #SBATCH lines cannot carry"
        );
    }
    Ok(format!("\"{}/{pattern}\"", text.replace('%', "%%")))
}

/// A file-name-safe job name from the job file's stem.
fn job_name(job_file: &Path) -> String {
    let stem = job_file.file_stem().unwrap_or_default().to_string_lossy();
    super::slug(&stem)
}

/// The array script: task `i` of `0..tasks` renders shard `i + 1` of `tasks`.
fn array_script(
    exe: &Path,
    job_file: &Path,
    logs: &Path,
    tasks: usize,
    name: &str,
) -> Result<String> {
    let exe = shell_quote(utf8(exe)?);
    let job = shell_quote(utf8(job_file)?);
    let log = sbatch_file_arg(logs, "array-%A_%a.log")?;
    Ok(format!(
        "#!/bin/bash
# Written by `sumi batch --slurm`: task i of the array renders shard i+1 of {tasks}.
#SBATCH --job-name=sumi-{name}
#SBATCH --array=0-{last}
#SBATCH --output={log}
set -euo pipefail
exec {exe} batch {job} --shard \"$((SLURM_ARRAY_TASK_ID + 1))/{tasks}\"
",
        last = tasks - 1,
    ))
}

/// The merge script; `dependency` is the array job's id (or the dry run's placeholder).
fn merge_script(
    exe: &Path,
    job_file: &Path,
    logs: &Path,
    tasks: usize,
    name: &str,
    dependency: &str,
) -> Result<String> {
    let exe = shell_quote(utf8(exe)?);
    let job = shell_quote(utf8(job_file)?);
    let log = sbatch_file_arg(logs, "merge-%j.log")?;
    Ok(format!(
        "#!/bin/bash
# Written by `sumi batch --slurm`: merges the {tasks} shard manifests once every task of
# array job {dependency} has succeeded.
#SBATCH --job-name=sumi-{name}-merge
#SBATCH --dependency=afterok:{dependency}
#SBATCH --output={log}
set -euo pipefail
exec {exe} batch {job} --merge-shards {tasks}
"
    ))
}

/// Writes `text` to `path` atomically.
fn write_script(path: &Path, text: &str) -> Result<()> {
    sumi::capture::write_atomically(path, |f| {
        use std::io::Write;
        f.write_all(text.as_bytes())?;
        Ok(())
    })
}

/// The `sbatch` on `PATH`, if any.
fn find_sbatch() -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|dir| dir.join("sbatch"))
        .find(|p| p.is_file())
}

/// Runs `sbatch --parsable ARGS SCRIPT` and returns the job id it prints.
fn sbatch(sbatch: &Path, args: &[String], script: &Path) -> Result<String> {
    let out = Command::new(sbatch)
        .arg("--parsable")
        .args(args)
        .arg(script)
        .output()
        .with_context(|| format!("running {}", sbatch.display()))?;
    let stdout = String::from_utf8_lossy(&out.stdout);
    if !out.status.success() {
        let stderr = String::from_utf8_lossy(&out.stderr);
        let why = stderr
            .lines()
            .map(str::trim)
            .find(|l| !l.is_empty())
            .unwrap_or("no message");
        bail!("sbatch {} failed ({}): {why}", script.display(), out.status);
    }
    // `--parsable` prints `id` or `id;cluster`.
    let id = stdout.trim().split(';').next().unwrap_or("").trim();
    if id.is_empty() || !id.bytes().all(|b| b.is_ascii_digit()) {
        bail!(
            "sbatch {}: expected a job id, got {:?}",
            script.display(),
            stdout.trim()
        );
    }
    Ok(id.to_string())
}

/// The sbatch command line, as printed.
fn command_line(args: &[String], script: &Path) -> String {
    let mut words = vec!["sbatch".to_string(), "--parsable".to_string()];
    words.extend(args.iter().cloned());
    words.push(shell_quote(&script.to_string_lossy()));
    words.join(" ")
}

/// Runs `sumi batch JOB --slurm`: writes the scripts into `OUTPUT/slurm/` and submits them
/// (or, with `dry_run`, prints the sbatch commands instead).
pub fn submit(job: &Job, job_file: &Path, tasks: usize, dry_run: bool) -> Result<()> {
    let sbatch_exe = match (dry_run, find_sbatch()) {
        (true, _) => None,
        (false, Some(found)) => Some(found),
        (false, None) => bail!(
            "--slurm: sbatch is not on PATH (install Slurm, or use --dry-run to only write the scripts)"
        ),
    };
    let exe = std::env::current_exe().context("--slurm: locating the sumi executable")?;
    let job_file = std::fs::canonicalize(job_file)
        .with_context(|| format!("--slurm: resolving {}", job_file.display()))?;
    let output = std::fs::canonicalize(&job.output)
        .with_context(|| format!("--slurm: resolving {}", job.output.display()))?;
    let folder = output.join("slurm");
    std::fs::create_dir_all(&folder).with_context(|| format!("creating {}", folder.display()))?;
    let (array, merge) = (folder.join("array.sbatch"), folder.join("merge.sbatch"));
    let name = job_name(&job_file);
    write_script(
        &array,
        &array_script(&exe, &job_file, &folder, tasks, &name)?,
    )?;
    let merge_text = |id: &str| merge_script(&exe, &job_file, &folder, tasks, &name, id);
    let Some(sbatch_exe) = sbatch_exe else {
        write_script(&merge, &merge_text(ARRAY_ID_PLACEHOLDER)?)?;
        let dependency = [format!("--dependency=afterok:{ARRAY_ID_PLACEHOLDER}")];
        println!("{}", command_line(&[], &array));
        println!("{}", command_line(&dependency, &merge));
        eprintln!(
            "slurm: dry run, nothing submitted ({tasks} shard tasks; scripts in {})",
            folder.display()
        );
        return Ok(());
    };
    let array_id = sbatch(&sbatch_exe, &[], &array)?;
    write_script(&merge, &merge_text(&array_id)?)?;
    let dependency = [format!("--dependency=afterok:{array_id}")];
    let merge_id = sbatch(&sbatch_exe, &dependency, &merge)
        .with_context(|| format!("array job {array_id} was submitted, its merge job was not"))?;
    println!("array job {array_id}: {tasks} shard tasks");
    println!("merge job {merge_id}: --merge-shards {tasks} after array job {array_id}");
    eprintln!(
        "slurm: scripts and logs in {}; outputs in {}",
        folder.display(),
        output.display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoting() {
        assert_eq!(shell_quote("a b"), "'a b'");
        assert_eq!(shell_quote("it's"), r"'it'\''s'");
        assert_eq!(
            sbatch_file_arg(Path::new("/o/50%"), "x-%j.log").unwrap(),
            "\"/o/50%%/x-%j.log\""
        );
        assert!(sbatch_file_arg(Path::new("/o/\"q\""), "x.log").is_err());
    }
}
