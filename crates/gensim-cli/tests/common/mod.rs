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

/// The `f` lines of an OBJ file as triangles of 0-based vertex indices (texture indices dropped).
pub fn obj_faces(path: &std::path::Path) -> Vec<[usize; 3]> {
    std::fs::read_to_string(path)
        .expect("OBJ")
        .lines()
        .filter_map(|l| l.strip_prefix("f "))
        .map(|l| {
            let v: Vec<usize> =
                l.split_whitespace().map(|t| t.split('/').next().expect("index").parse().expect("index")).collect();
            [v[0] - 1, v[1] - 1, v[2] - 1]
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

/// Copies OBJ files of one topology (`(from, to)` pairs) with the mesh cut in two at x = 0 on
/// the first: the faces on its +x side get their own copies of the vertices they share with the
/// others (as files written with a seam split are), in every file alike.
pub fn write_split_objs(pairs: &[(std::path::PathBuf, std::path::PathBuf)]) {
    let first = &pairs[0].0;
    let decider = obj_positions(first);
    let tris = obj_faces(first);
    let plus: Vec<bool> = tris.iter().map(|t| t.iter().map(|&v| decider[v][0]).sum::<f64>() > 0.0).collect();
    let (mut on_plus, mut on_minus) = (vec![false; decider.len()], vec![false; decider.len()]);
    for (t, &p) in tris.iter().zip(&plus) {
        for &v in t {
            if p { on_plus[v] = true } else { on_minus[v] = true }
        }
    }
    let shared: Vec<usize> = (0..decider.len()).filter(|&v| on_plus[v] && on_minus[v]).collect();
    assert!(shared.len() > 20, "the cut crosses the mesh");
    let copy_of: std::collections::HashMap<usize, usize> =
        shared.iter().enumerate().map(|(k, &v)| (v, decider.len() + k)).collect();
    for (from, to) in pairs {
        let positions = obj_positions(from);
        let mut out = String::new();
        for p in positions.iter().chain(shared.iter().map(|&v| &positions[v])) {
            out += &format!("v {} {} {}\n", p[0], p[1], p[2]);
        }
        for (t, &p) in tris.iter().zip(&plus) {
            let t = t.map(|v| if p { copy_of.get(&v).copied().unwrap_or(v) } else { v } + 1);
            out += &format!("f {} {} {}\n", t[0], t[1], t[2]);
        }
        std::fs::write(to, out).expect("write");
    }
}
