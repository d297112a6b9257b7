//! Running the `gensim` binary from the CLI tests.

#![allow(dead_code)] // each test file uses some of these

use std::process::{Command, Output};

/// `gensim ARGS`, waited for.
pub fn gensim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gensim")).args(args).output().expect("gensim runs")
}

/// The standard output of a run that must succeed.
pub fn ok(out: &Output) -> String {
    assert!(out.status.success(), "failed: {}", String::from_utf8_lossy(&out.stderr));
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The standard error of a run that must fail.
pub fn failed(out: &Output) -> String {
    assert!(!out.status.success(), "should have failed: {}", String::from_utf8_lossy(&out.stdout));
    String::from_utf8_lossy(&out.stderr).into_owned()
}
