//! Counting executions and outcomes, and the summary (printed and as JSON).

use crate::run::{Exec, Outcome};
use serde_json::json;
use std::collections::BTreeMap;
use std::time::Duration;

/// A message's shape: its first line with every run of digits replaced by `N`, so that
/// messages differing only by an index or size count together.
pub fn shape(message: &str) -> String {
    let line = message.lines().next().unwrap_or("");
    let mut out = String::with_capacity(line.len());
    let mut in_digits = false;
    for c in line.chars() {
        if c.is_ascii_digit() {
            if !in_digits {
                out.push('N');
            }
            in_digits = true;
        } else {
            out.push(c);
            in_digits = false;
        }
    }
    out
}

/// A panic, hang or over-limit input.
#[derive(Debug, Clone)]
pub struct Finding {
    /// Class and message shape: findings with the same key are counted once.
    pub key: String,
    /// `panic`, `hang` or `over-limit`.
    pub class: String,
    /// The panic message, or the hang time, or the allocation.
    pub detail: String,
    /// Seed and mutation kinds of the minimised input.
    pub input: String,
    /// The minimised input's mutations (`kind:seed`).
    pub mutations: Vec<String>,
    /// Where it was saved.
    pub saved: String,
    /// Its largest allocation, in bytes.
    pub largest: usize,
}

/// The figures of a run.
#[derive(Debug, Clone)]
pub struct Summary {
    /// The PRNG seed.
    pub seed: u64,
    /// Wall time.
    pub wall: Duration,
    /// Inputs run (minimisation reruns not counted).
    pub execs: u64,
    /// Inputs loaded without error.
    pub accepted: u64,
    /// Inputs refused with an error.
    pub refused: u64,
    /// Inputs that panicked.
    pub panics: u64,
    /// Inputs that hung.
    pub hangs: u64,
    /// Inputs over the allocation budget.
    pub over_limit: u64,
    /// The allocation budget, in bytes.
    pub budget: u64,
    /// Whether the counting allocator was installed (else the heap figures are zero).
    pub counted: bool,
    /// Error messages by shape (see [`shape`]), counted.
    pub errors: BTreeMap<String, u64>,
    /// Executions and acceptances by seed.
    pub by_seed: BTreeMap<String, (u64, u64)>,
    /// The highest peak live heap of one input, and the input.
    pub peak_live: (usize, String),
    /// The largest single allocation of one input, and the input.
    pub largest: (usize, String),
    /// The slowest input, and the input.
    pub slowest: (Duration, String),
    /// The findings, first of each key.
    pub findings: Vec<Finding>,
    /// Findings by key, counted (repeats included).
    pub finding_counts: BTreeMap<String, u64>,
    /// Inputs skipped because a mutator panicked (a fuzzer bug, not a loader one).
    pub engine_errors: u64,
}

impl Summary {
    /// An empty summary.
    pub fn new(seed: u64, budget: u64, counted: bool) -> Summary {
        Summary {
            seed,
            wall: Duration::ZERO,
            execs: 0,
            accepted: 0,
            refused: 0,
            panics: 0,
            hangs: 0,
            over_limit: 0,
            budget,
            counted,
            errors: BTreeMap::new(),
            by_seed: BTreeMap::new(),
            peak_live: (0, String::new()),
            largest: (0, String::new()),
            slowest: (Duration::ZERO, String::new()),
            findings: Vec::new(),
            finding_counts: BTreeMap::new(),
            engine_errors: 0,
        }
    }

    /// Counts one execution of input `what`; `scratch` is replaced in messages.
    pub fn record(&mut self, exec: &Exec, what: &str, scratch: &str) {
        self.execs += 1;
        let seed = what.split(" [").next().unwrap_or(what).to_string();
        let entry = self.by_seed.entry(seed).or_default();
        entry.0 += 1;
        match &exec.outcome {
            Outcome::Accepted => {
                self.accepted += 1;
                entry.1 += 1;
            }
            Outcome::Refused(m) => {
                self.refused += 1;
                *self
                    .errors
                    .entry(shape(&m.replace(scratch, "<input>")))
                    .or_default() += 1;
            }
            Outcome::Panicked(_) => self.panics += 1,
            Outcome::Hung => self.hangs += 1,
        }
        if exec.usage.largest as u64 > self.budget {
            self.over_limit += 1;
        }
        if exec.usage.peak > self.peak_live.0 {
            self.peak_live = (exec.usage.peak, what.to_string());
        }
        if exec.usage.largest > self.largest.0 {
            self.largest = (exec.usage.largest, what.to_string());
        }
        if exec.elapsed > self.slowest.0 {
            self.slowest = (exec.elapsed, what.to_string());
        }
    }

    /// Whether a finding with `key` was seen (and counts it once more when it was added).
    pub fn has_finding(&mut self, key: &str) -> bool {
        let seen = self.finding_counts.contains_key(key);
        if !seen {
            self.finding_counts.insert(key.to_string(), 1);
        }
        seen
    }

    /// Counts a repeat of a finding.
    pub fn repeat_finding(&mut self, key: &str) {
        *self.finding_counts.entry(key.to_string()).or_default() += 1;
    }

    /// Executions per second.
    pub fn rate(&self) -> f64 {
        self.execs as f64 / self.wall.as_secs_f64().max(1e-9)
    }

    /// One line of progress at `elapsed`.
    pub fn progress_line(&self, elapsed: Duration) -> String {
        format!(
            "[{:>6.0}s] {} execs ({:.1}/s), {} accepted, {} refused, {} panics, {} hangs, {} over-limit",
            elapsed.as_secs_f64(),
            self.execs,
            self.execs as f64 / elapsed.as_secs_f64().max(1e-9),
            self.accepted,
            self.refused,
            self.panics,
            self.hangs,
            self.over_limit
        )
    }

    /// The summary as text: figures, findings, the 25 most common error shapes.
    pub fn text(&self) -> String {
        let mut out = String::new();
        out += &format!(
            "sumi-fuzz seed {}: {:.1} s, {} executions ({:.1}/s)\n",
            self.seed,
            self.wall.as_secs_f64(),
            self.execs,
            self.rate()
        );
        out += &format!(
            "  accepted {}, refused with an error {}, panics {}, hangs {}, over-limit {}\n",
            self.accepted, self.refused, self.panics, self.hangs, self.over_limit
        );
        out += &format!(
            "  allocation budget {} MiB; peak live heap {:.1} MiB ({}); largest allocation {:.1} MiB ({}){}\n",
            self.budget >> 20,
            self.peak_live.0 as f64 / 1048576.0,
            self.peak_live.1,
            self.largest.0 as f64 / 1048576.0,
            self.largest.1,
            if self.counted { "" } else { " [allocator not installed]" }
        );
        out += &format!(
            "  slowest input {:.2} s ({})\n",
            self.slowest.0.as_secs_f64(),
            self.slowest.1
        );
        out += &format!("  distinct error shapes: {}\n", self.errors.len());
        let mut errors: Vec<_> = self.errors.iter().collect();
        errors.sort_by(|a, b| b.1.cmp(a.1).then(a.0.cmp(b.0)));
        for (message, n) in errors.iter().take(25) {
            out += &format!("    {n:>7}  {message}\n");
        }
        out += &format!("  findings: {}\n", self.findings.len());
        for f in &self.findings {
            out += &format!(
                "    {} x{}: {} ({}) -> {}\n",
                f.class,
                self.finding_counts.get(&f.key).copied().unwrap_or(1),
                f.detail,
                f.input,
                f.saved
            );
        }
        out
    }

    /// Writes [`Summary::json`] to `path`.
    pub fn write(&self, path: &std::path::Path) {
        let text = serde_json::to_string_pretty(&self.json()).expect("summary as JSON");
        std::fs::write(path, text).expect("writing the summary");
    }

    /// The summary as JSON (every error shape included).
    pub fn json(&self) -> serde_json::Value {
        let mut errors: Vec<_> = self.errors.iter().collect();
        errors.sort_by(|a, b| b.1.cmp(a.1).then(a.0.cmp(b.0)));
        json!({
            "seed": self.seed,
            "wall_seconds": self.wall.as_secs_f64(),
            "executions": self.execs,
            "executions_per_second": self.rate(),
            "accepted": self.accepted,
            "refused": self.refused,
            "panics": self.panics,
            "hangs": self.hangs,
            "over_limit": self.over_limit,
            "engine_errors": self.engine_errors,
            "allocation_budget_bytes": self.budget,
            "allocator_counted": self.counted,
            "peak_live_heap_bytes": self.peak_live.0,
            "peak_live_heap_input": self.peak_live.1,
            "largest_allocation_bytes": self.largest.0,
            "largest_allocation_input": self.largest.1,
            "slowest_seconds": self.slowest.0.as_secs_f64(),
            "slowest_input": self.slowest.1,
            "by_seed": self.by_seed.iter().map(|(k, v)| (k.clone(), json!({"executions": v.0, "accepted": v.1}))).collect::<serde_json::Map<_, _>>(),
            "distinct_error_shapes": self.errors.len(),
            "errors": errors.iter().map(|(m, n)| json!({"count": n, "message": m})).collect::<Vec<_>>(),
            "findings": self.findings.iter().map(|f| json!({
                "class": f.class, "detail": f.detail, "input": f.input, "mutations": f.mutations,
                "saved": f.saved, "largest_allocation_bytes": f.largest,
                "count": self.finding_counts.get(&f.key).copied().unwrap_or(1),
            })).collect::<Vec<_>>(),
        })
    }
}
