//! The run: each input is written to a scratch folder and loaded on a worker thread under
//! `catch_unwind`; a watchdog flags inputs slower than the hang time, the counting allocator
//! flags inputs whose largest allocation is over [`allocation_budget`]. Findings are
//! minimised (mutations dropped while the finding stays) and saved.

use crate::alloc::{self, Usage};
use crate::case::{self, Case, Files};
use crate::report::{Finding, Summary};
use crate::rng::Rng;
use crate::seeds::Seed;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::sync::{Mutex, Once};
use std::time::{Duration, Instant};
use sumi_gbuffer::scene::{self, Limits, Vertex};

/// How a run is set up.
#[derive(Debug, Clone)]
pub struct Config {
    /// Stop after this much wall time.
    pub seconds: Option<f64>,
    /// Stop after this many executions.
    pub max_execs: Option<u64>,
    /// The PRNG seed: the same seed and seeds give the same inputs.
    pub seed: u64,
    /// Scratch folder for the input being run.
    pub scratch: PathBuf,
    /// Where findings (minimised) are saved when small.
    pub save: PathBuf,
    /// Where findings larger than `max_save_bytes` are saved.
    pub large: PathBuf,
    /// Largest finding saved under `save`, in bytes (all its files together).
    pub max_save_bytes: usize,
    /// The demo model looks are applied to.
    pub demo: Option<PathBuf>,
    /// An input slower than this is a hang.
    pub hang_after: Duration,
    /// The loader's limits.
    pub limits: Limits,
    /// Print progress lines.
    pub verbose: bool,
    /// Where the summary JSON is rewritten every minute while the run goes on.
    pub summary: Option<PathBuf>,
}

/// The largest single allocation an input may make: what [`Limits`] allow, the largest of
/// `max_file_bytes` (a file or buffer read whole), an RGBA8 image of `max_image_side`²,
/// `max_vertices` vertices and `max_indices` 32-bit indices.
pub fn allocation_budget(limits: &Limits) -> u64 {
    let side = u64::from(limits.max_image_side);
    [
        limits.max_file_bytes,
        side * side * 4,
        limits
            .max_vertices
            .saturating_mul(std::mem::size_of::<Vertex>() as u64),
        limits.max_indices.saturating_mul(4),
    ]
    .into_iter()
    .max()
    .unwrap_or(0)
}

/// What loading one input did.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Outcome {
    /// Loaded.
    Accepted,
    /// Refused with an error (first line).
    Refused(String),
    /// Panicked (message and location).
    Panicked(String),
    /// Ran past the hang time.
    Hung,
}

/// One execution's result.
#[derive(Debug, Clone)]
pub struct Exec {
    /// What happened.
    pub outcome: Outcome,
    /// Wall time of the load.
    pub elapsed: Duration,
    /// Heap use of the load.
    pub usage: Usage,
}

struct Job {
    model: PathBuf,
    look: Option<PathBuf>,
    limits: Limits,
}

const WORKER: &str = "sumi-fuzz-worker";
static PANIC: Mutex<Option<String>> = Mutex::new(None);

/// Routes worker-thread panics to [`PANIC`] (quietly); other threads keep the old hook.
fn install_panic_hook() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if std::thread::current().name() == Some(WORKER) {
                let payload = info
                    .payload()
                    .downcast_ref::<&str>()
                    .map(|s| (*s).to_string())
                    .or_else(|| info.payload().downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "(non-string panic)".into());
                let at = info
                    .location()
                    .map(|l| format!(" at {}:{}", l.file(), l.line()))
                    .unwrap_or_default();
                if let Ok(mut slot) = PANIC.lock() {
                    *slot = Some(format!("{payload}{at}"));
                }
            } else {
                previous(info);
            }
        }));
    });
}

/// A loader thread fed through a channel; replaced when it hangs.
struct Worker {
    jobs: Sender<Job>,
    results: Receiver<Exec>,
}

impl Worker {
    fn spawn() -> Worker {
        let (jobs, job_rx) = mpsc::channel::<Job>();
        let (result_tx, results) = mpsc::channel();
        std::thread::Builder::new()
            .name(WORKER.into())
            .spawn(move || {
                while let Ok(job) = job_rx.recv() {
                    let baseline = alloc::reset();
                    let start = Instant::now();
                    let result = std::panic::catch_unwind(|| {
                        scene::load(&job.model, job.look.as_deref(), &job.limits)
                            .map(|_| ())
                            .map_err(|e| e.to_string())
                    });
                    let elapsed = start.elapsed();
                    let usage = alloc::read(baseline);
                    let outcome = match result {
                        Ok(Ok(())) => Outcome::Accepted,
                        Ok(Err(e)) => Outcome::Refused(e.lines().next().unwrap_or("").into()),
                        Err(_) => Outcome::Panicked(
                            PANIC
                                .lock()
                                .ok()
                                .and_then(|mut p| p.take())
                                .unwrap_or_else(|| "(no message)".into()),
                        ),
                    };
                    if result_tx
                        .send(Exec {
                            outcome,
                            elapsed,
                            usage,
                        })
                        .is_err()
                    {
                        break;
                    }
                }
            })
            .expect("spawning the worker thread");
        Worker { jobs, results }
    }
}

/// Runs inputs; owns the worker and the scratch folder.
pub struct Runner {
    config: Config,
    worker: Worker,
}

impl Runner {
    /// A runner for `config` (creates the scratch folder).
    pub fn new(config: Config) -> Runner {
        install_panic_hook();
        std::fs::create_dir_all(&config.scratch).expect("creating the scratch folder");
        Runner {
            config,
            worker: Worker::spawn(),
        }
    }

    /// Loads the file at `path` as it is (a `.toml` as a look on the demo model).
    pub fn replay(&mut self, path: &Path) -> Exec {
        let look = path.extension().is_some_and(|e| e == "toml");
        let (model, look) = match (&self.config.demo, look) {
            (Some(demo), true) => (demo.clone(), Some(path.to_path_buf())),
            _ => (path.to_path_buf(), None),
        };
        self.submit(Job {
            model,
            look,
            limits: self.config.limits,
        })
    }

    /// Writes `files` to the scratch folder and loads them.
    pub fn run(&mut self, files: &Files) -> Exec {
        let dir = self.config.scratch.join("current");
        let _ = std::fs::remove_dir_all(&dir);
        write_files(&dir, files);
        let main = dir.join(&files.main);
        let (model, look) = match (&self.config.demo, files.look) {
            (Some(demo), true) => (demo.clone(), Some(main)),
            _ => (main, None),
        };
        self.submit(Job {
            model,
            look,
            limits: self.config.limits,
        })
    }

    fn submit(&mut self, job: Job) -> Exec {
        if self.worker.jobs.send(job).is_err() {
            self.worker = Worker::spawn();
            return Exec {
                outcome: Outcome::Panicked("worker thread died".into()),
                elapsed: Duration::ZERO,
                usage: Usage::default(),
            };
        }
        match self.worker.results.recv_timeout(self.config.hang_after) {
            Ok(exec) => exec,
            Err(RecvTimeoutError::Timeout | RecvTimeoutError::Disconnected) => {
                // The stuck thread is abandoned; it exits when its load ends.
                self.worker = Worker::spawn();
                Exec {
                    outcome: Outcome::Hung,
                    elapsed: self.config.hang_after,
                    usage: Usage::default(),
                }
            }
        }
    }
}

/// Writes every file of `files` under `dir` (subfolders created).
pub fn write_files(dir: &Path, files: &Files) {
    for (name, bytes) in &files.files {
        let path = dir.join(name);
        if let Some(parent) = path.parent() {
            std::fs::create_dir_all(parent).expect("creating an input folder");
        }
        std::fs::write(&path, bytes).expect("writing an input file");
    }
}

/// The class of a finding, if `exec` is one.
pub fn finding_class(exec: &Exec, budget: u64) -> Option<&'static str> {
    match exec.outcome {
        Outcome::Panicked(_) => Some("panic"),
        Outcome::Hung => Some("hang"),
        _ if exec.usage.largest as u64 > budget => Some("over-limit"),
        _ => None,
    }
}

/// Drops mutations one at a time while the input keeps its finding class.
fn minimise(
    runner: &mut Runner,
    seeds: &[Seed],
    case: &Case,
    class: &str,
    budget: u64,
) -> (Case, Exec) {
    let mut best = case.clone();
    let mut best_exec = runner.run(&case::build(seeds, &best));
    let mut i = 0;
    while i < best.mutations.len() && best.mutations.len() > 1 {
        let mut fewer = best.clone();
        fewer.mutations.remove(i);
        let exec = runner.run(&case::build(seeds, &fewer));
        if finding_class(&exec, budget) == Some(class) {
            best = fewer;
            best_exec = exec;
        } else {
            i += 1;
        }
    }
    (best, best_exec)
}

/// A file-name-safe short form of `s`.
fn slug(s: &str) -> String {
    let s: String = s
        .rsplit('/')
        .next()
        .unwrap_or(s)
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect();
    s.trim_matches('-').chars().take(24).collect()
}

fn save_finding(config: &Config, files: &Files, name: &str) -> PathBuf {
    let total: usize = files.files.iter().map(|f| f.1.len()).sum();
    let dir = if total <= config.max_save_bytes {
        &config.save
    } else {
        &config.large
    };
    std::fs::create_dir_all(dir).expect("creating the findings folder");
    if files.files.len() == 1 {
        let ext = Path::new(&files.main)
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("bin");
        let path = dir.join(format!("{name}.{ext}"));
        std::fs::write(&path, &files.files[0].1).expect("writing a finding");
        path
    } else {
        let path = dir.join(name);
        let _ = std::fs::remove_dir_all(&path);
        write_files(&path, files);
        path
    }
}

/// Writes one small refused input per mutation kind (on the generated GLB seed, or the
/// first look seed for look kinds) under `dir` as `sample-KIND`: corpus entries that keep
/// each hostile-input path of the loader exercised by `tests/fuzz_corpus.rs`.
pub fn write_samples(runner: &mut Runner, seeds: &[Seed], dir: &Path) -> Vec<PathBuf> {
    use crate::case::{Kind, Mutation};
    use crate::seeds::Body;
    let model = seeds.iter().position(|s| s.name == "gen-embedded.glb");
    let look = seeds
        .iter()
        .position(|s| matches!(s.body, Body::Look { .. }));
    let kinds = [
        Kind::Json,
        Kind::Targeted,
        Kind::Extension,
        Kind::Hierarchy,
        Kind::DataUri,
        Kind::Bin,
        Kind::Image,
        Kind::Framing,
        Kind::Toml,
        Kind::TomlText,
    ];
    let mut out = Vec::new();
    for kind in kinds {
        let seed = if matches!(kind, Kind::Toml | Kind::TomlText) {
            look
        } else {
            model
        };
        let Some(seed) = seed else { continue };
        for sub in 0..200u64 {
            let case = Case {
                seed,
                mutations: vec![Mutation { kind, seed: sub }],
            };
            let files = case::build(seeds, &case);
            let total: usize = files.files.iter().map(|f| f.1.len()).sum();
            let refused = matches!(runner.run(&files).outcome, Outcome::Refused(_));
            if refused && total <= 16 << 10 {
                let config = Config {
                    save: dir.to_path_buf(),
                    max_save_bytes: usize::MAX,
                    ..runner.config.clone()
                };
                out.push(save_finding(
                    &config,
                    &files,
                    &format!("sample-{}", kind.name()),
                ));
                break;
            }
        }
    }
    out
}

/// Runs the fuzzer with `config` over `seeds`.
pub fn fuzz(config: &Config, seeds: &[Seed]) -> Summary {
    assert!(!seeds.is_empty(), "no seeds");
    let budget = allocation_budget(&config.limits);
    let mut runner = Runner::new(config.clone());
    let mut rng = Rng::new(config.seed);
    let mut summary = Summary::new(config.seed, budget, alloc::installed());
    let scratch = config.scratch.join("current").display().to_string();
    let start = Instant::now();
    let mut last_print = Instant::now();
    loop {
        let done_time = config
            .seconds
            .is_some_and(|s| start.elapsed().as_secs_f64() >= s);
        let done_execs = config.max_execs.is_some_and(|n| summary.execs >= n);
        if done_time || done_execs {
            break;
        }
        let case = case::plan(&mut rng, seeds);
        // A mutator bug must not end the run: it is counted and the input skipped.
        let Ok(files) = std::panic::catch_unwind(|| case::build(seeds, &case)) else {
            summary.engine_errors += 1;
            continue;
        };
        let exec = runner.run(&files);
        let what = case::describe(seeds, &case);
        summary.record(&exec, &what, &scratch);
        if let Some(class) = finding_class(&exec, budget) {
            let detail = match &exec.outcome {
                Outcome::Panicked(m) => m.clone(),
                Outcome::Hung => format!("over {:?}", config.hang_after),
                _ => format!("largest allocation {} bytes", exec.usage.largest),
            };
            // Panics are told apart by message; hangs and over-limit inputs by seed and kinds.
            let key = match exec.outcome {
                Outcome::Panicked(_) => format!("{class}: {}", crate::report::shape(&detail)),
                _ => format!("{class}: {}", case::describe(seeds, &case)),
            };
            if !summary.has_finding(&key) {
                let (small, small_exec) = minimise(&mut runner, seeds, &case, class, budget);
                let small_files = case::build(seeds, &small);
                let name = format!(
                    "{class}-{}-{:08x}",
                    slug(&seeds[small.seed].name),
                    rng.next_u64() as u32
                );
                let saved = save_finding(config, &small_files, &name);
                if config.verbose {
                    eprintln!(
                        "FOUND {class}: {detail} ({}) -> {}",
                        case::describe(seeds, &small),
                        saved.display()
                    );
                }
                summary.findings.push(Finding {
                    key,
                    class: class.into(),
                    detail,
                    input: case::describe(seeds, &small),
                    mutations: small
                        .mutations
                        .iter()
                        .map(|m| format!("{}:{:#x}", m.kind.name(), m.seed))
                        .collect(),
                    saved: saved.display().to_string(),
                    largest: small_exec.usage.largest,
                });
            } else {
                summary.repeat_finding(&key);
            }
        }
        if config.verbose && last_print.elapsed() > Duration::from_secs(60) {
            last_print = Instant::now();
            eprintln!("{}", summary.progress_line(start.elapsed()));
            if let Some(path) = &config.summary {
                summary.wall = start.elapsed();
                summary.write(path);
            }
        }
    }
    summary.wall = start.elapsed();
    summary
}
