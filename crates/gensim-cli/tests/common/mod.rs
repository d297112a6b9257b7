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

/// A fresh scratch folder under the system's temporary one, removed when dropped unless the
/// test is failing (so that what it wrote can be looked at).
pub struct Scratch(std::path::PathBuf);

impl Scratch {
    pub fn new(name: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("gensim-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("scratch dir");
        Self(dir)
    }
}

impl std::ops::Deref for Scratch {
    type Target = std::path::Path;
    fn deref(&self) -> &std::path::Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

impl AsRef<std::path::Path> for Scratch {
    fn as_ref(&self) -> &std::path::Path {
        &self.0
    }
}

impl AsRef<std::ffi::OsStr> for Scratch {
    fn as_ref(&self) -> &std::ffi::OsStr {
        self.0.as_os_str()
    }
}

/// The `v` lines of an OBJ file.
pub fn obj_positions(path: &std::path::Path) -> Vec<[f64; 3]> {
    std::fs::read_to_string(path)
        .expect("OBJ")
        .lines()
        .filter_map(|l| l.strip_prefix("v "))
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().expect("number")).collect();
            [v[0], v[1], v[2]]
        })
        .collect()
}

/// Copies an OBJ file with every face wound the other way (normals pointing in, as some
/// exporters write them).
pub fn write_inverted_obj(from: &std::path::Path, to: &std::path::Path) {
    let text = std::fs::read_to_string(from).expect("OBJ");
    let flipped: Vec<String> = text
        .lines()
        .map(|l| match l.strip_prefix("f ") {
            Some(rest) => {
                let t: Vec<&str> = rest.split_whitespace().collect();
                format!("f {} {} {}", t[0], t[2], t[1])
            }
            None => l.to_string(),
        })
        .collect();
    std::fs::write(to, flipped.join("\n") + "\n").expect("write");
}

/// Largest and mean distance between corresponding points.
pub fn worst_and_mean_distance(a: &[[f64; 3]], b: &[[f64; 3]]) -> (f64, f64) {
    assert_eq!(a.len(), b.len());
    let d: Vec<f64> = a.iter().zip(b).map(|(p, q)| (0..3).map(|k| (p[k] - q[k]).powi(2)).sum::<f64>().sqrt()).collect();
    (d.iter().copied().fold(0.0, f64::max), d.iter().sum::<f64>() / d.len().max(1) as f64)
}
