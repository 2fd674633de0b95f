//! `sumi`: the facade over sumi's crates and the frame capture used by the `sumi` CLI.
#![warn(missing_docs)]

pub mod capture;

pub use sumi_core as core;
