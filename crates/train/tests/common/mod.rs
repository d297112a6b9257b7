//! The train binary on a few scenes of `configs/smoke.toml`, for the tests of its runs.

#![allow(dead_code)] // each test file uses some of these

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use gensim_train::TrainConfig;

/// Writes a one-epoch, four-scene smoke config named `name` into `dir`, edited by `edit`.
pub fn smoke(dir: &Path, name: &str, edit: impl FnOnce(&mut TrainConfig)) -> PathBuf {
    let smoke = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/smoke.toml");
    let mut c = TrainConfig::load(&smoke).expect("smoke config");
    c.out_dir = dir.join(name);
    c.data.cache_dir = dir.join("cache");
    c.data.train_samples = 4;
    c.optim.epochs = 1;
    edit(&mut c);
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, c.to_toml()).expect("write config");
    path
}

/// `train --config CFG --quiet` with `extra` arguments.
pub fn run_with(cfg: &Path, extra: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_train"))
        .arg("--config")
        .arg(cfg)
        .arg("--quiet")
        .args(extra)
        .output()
        .expect("train runs")
}

/// `train --config CFG --quiet`.
pub fn run(cfg: &Path) -> Output {
    run_with(cfg, &[])
}
