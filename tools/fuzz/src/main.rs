//! `sumi-fuzz --seconds N [--seed S] [--out DIR] [--corpus DIR] [--shared DIR] [--demo FILE]
//! [--execs N]`: fuzzes the scene loader, saves findings under the corpus folder and writes
//! `summary.json` to the output folder. See `docs/fuzzing.md`.

use std::path::PathBuf;
use std::time::Duration;
use sumi_fuzz::run::{fuzz, Config};

#[global_allocator]
static ALLOC: sumi_fuzz::alloc::Counting = sumi_fuzz::alloc::Counting;

const USAGE: &str = "usage: sumi-fuzz --seconds N [--seed S] [--out DIR] [--corpus DIR] \
                     [--shared DIR|none] [--demo FILE] [--execs N] [--check-seeds] [--sample DIR] [--replay FILE]...";

fn main() {
    let mut seconds = None;
    let mut execs = None;
    let mut seed = 1u64;
    let mut out = PathBuf::from("target/fuzz");
    let mut corpus = PathBuf::from("tests/fuzz_corpus");
    let mut shared = Some(PathBuf::from("../shared/assets"));
    let mut demo = PathBuf::from("assets/demo.glb");
    let mut check_seeds = false;
    let mut sample = None;
    let mut replay = Vec::new();
    let mut args = std::env::args().skip(1);
    while let Some(arg) = args.next() {
        let mut value = || {
            args.next()
                .unwrap_or_else(|| fail(&format!("{arg} needs a value")))
        };
        match arg.as_str() {
            "--seconds" => {
                seconds = Some(value().parse().unwrap_or_else(|_| fail("bad --seconds")))
            }
            "--execs" => execs = Some(value().parse().unwrap_or_else(|_| fail("bad --execs"))),
            "--seed" => seed = value().parse().unwrap_or_else(|_| fail("bad --seed")),
            "--out" => out = PathBuf::from(value()),
            "--corpus" => corpus = PathBuf::from(value()),
            "--shared" => {
                let v = value();
                shared = (v != "none").then(|| PathBuf::from(v));
            }
            "--demo" => demo = PathBuf::from(value()),
            "--check-seeds" => check_seeds = true,
            "--sample" => sample = Some(PathBuf::from(value())),
            "--replay" => replay.push(PathBuf::from(value())),
            "-h" | "--help" => {
                println!("{USAGE}");
                return;
            }
            other => fail(&format!("unknown argument {other}")),
        }
    }
    if seconds.is_none() && execs.is_none() && !check_seeds && sample.is_none() && replay.is_empty()
    {
        fail("give --seconds or --execs");
    }
    let shared = shared.filter(|s| {
        let ok = s.is_dir();
        if !ok {
            eprintln!(
                "note: shared assets {} not found; generated seeds only",
                s.display()
            );
        }
        ok
    });
    let demo = demo.is_file().then_some(demo);
    if !replay.is_empty() {
        let mut config = config_for(seconds, execs, seed, &out, &corpus, demo.clone());
        config.scratch = out.join("replay-scratch");
        let mut runner = sumi_fuzz::run::Runner::new(config);
        for path in &replay {
            let exec = runner.replay(path);
            println!(
                "{}: {:?} in {:.2} s, peak {} bytes, largest allocation {} bytes",
                path.display(),
                exec.outcome,
                exec.elapsed.as_secs_f64(),
                exec.usage.peak,
                exec.usage.largest
            );
        }
        return;
    }
    let seeds = sumi_fuzz::seeds::load(demo.as_deref(), shared.as_deref(), Some(&corpus));
    eprintln!("sumi-fuzz: {} seeds, seed {seed}", seeds.len());
    let config = config_for(seconds, execs, seed, &out, &corpus, demo);
    if let Some(dir) = sample {
        let mut runner = sumi_fuzz::run::Runner::new(config.clone());
        for path in sumi_fuzz::run::write_samples(&mut runner, &seeds, &dir) {
            println!("{}", path.display());
        }
        return;
    }
    if check_seeds {
        let mut runner = sumi_fuzz::run::Runner::new(config.clone());
        for (i, seed) in seeds.iter().enumerate() {
            let case = sumi_fuzz::case::Case {
                seed: i,
                mutations: Vec::new(),
            };
            let exec = runner.run(&sumi_fuzz::case::build(&seeds, &case));
            println!("{}: {:?}", seed.name, exec.outcome);
        }
        return;
    }
    // Seeds that do not load unmutated (corpus findings, samples) are dropped: their
    // mutations would only ever reach the same error.
    let mut runner = sumi_fuzz::run::Runner::new(config.clone());
    let keep: Vec<bool> = (0..seeds.len())
        .map(|i| {
            let case = sumi_fuzz::case::Case {
                seed: i,
                mutations: Vec::new(),
            };
            let exec = runner.run(&sumi_fuzz::case::build(&seeds, &case));
            exec.outcome == sumi_fuzz::run::Outcome::Accepted
        })
        .collect();
    drop(runner);
    let seeds: Vec<_> = seeds
        .into_iter()
        .zip(keep)
        .filter(|(_, k)| *k)
        .map(|(s, _)| s)
        .collect();
    eprintln!(
        "sumi-fuzz: {} seeds load unmutated and are used",
        seeds.len()
    );
    std::fs::create_dir_all(&out).expect("creating the output folder");
    let summary = fuzz(&config, &seeds);
    print!("{}", summary.text());
    let path = out.join(format!("summary-seed{seed}.json"));
    summary.write(&path);
    eprintln!("summary written to {}", path.display());
}

fn config_for(
    seconds: Option<f64>,
    execs: Option<u64>,
    seed: u64,
    out: &std::path::Path,
    corpus: &std::path::Path,
    demo: Option<PathBuf>,
) -> Config {
    Config {
        seconds,
        max_execs: execs,
        seed,
        scratch: out.join("scratch"),
        save: corpus.to_path_buf(),
        large: out.join("large-findings"),
        max_save_bytes: 64 << 10,
        demo,
        hang_after: Duration::from_secs(10),
        limits: Default::default(),
        verbose: true,
        summary: Some(out.join(format!("summary-seed{seed}.json"))),
    }
}

fn fail(message: &str) -> ! {
    eprintln!("sumi-fuzz: {message}\n{USAGE}");
    std::process::exit(2);
}
