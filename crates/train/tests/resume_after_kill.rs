//! A training run killed mid-epoch resumes from its last checkpoint and finishes with the same
//! config and epoch count; resuming with another config, or with nothing to resume, fails
//! cleanly.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use gensim_train::{TrainConfig, TrainState};

fn config(dir: &Path, epochs: usize) -> PathBuf {
    let smoke = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/smoke.toml");
    let mut c = TrainConfig::load(&smoke).expect("smoke config");
    c.out_dir = dir.join("run");
    c.data.cache_dir = dir.join("cache");
    c.data.train_samples = 8;
    c.optim.epochs = epochs;
    let path = dir.join("train.toml");
    std::fs::write(&path, c.to_toml()).expect("write config");
    path
}

fn train(cfg: &Path, resume: bool) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_train"));
    cmd.arg("--config").arg(cfg).arg("--quiet");
    if resume {
        cmd.arg("--resume");
    }
    cmd
}

#[test]
fn killed_run_resumes_and_finishes() {
    let dir = std::env::temp_dir().join(format!("gensim-train-resume-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    let epochs = 8;
    let cfg = config(&dir, epochs);
    let out = dir.join("run");
    let mut child = train(&cfg, false).spawn().expect("spawn train");
    let t0 = Instant::now();
    loop {
        if let Ok(Some(s)) = TrainState::load(&out)
            && s.epochs_done >= 1
        {
            break;
        }
        assert!(t0.elapsed() < Duration::from_secs(600), "no checkpoint after 10 minutes");
        assert!(child.try_wait().expect("wait").is_none(), "train exited before its first checkpoint");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().expect("kill");
    let _ = child.wait();
    let killed = TrainState::load(&out).expect("state").expect("a checkpoint");
    assert!(killed.epochs_done < epochs, "the run finished before it could be killed");
    let config_before = std::fs::read_to_string(out.join("config.toml")).expect("config");

    let status = train(&cfg, true).status().expect("resume");
    assert!(status.success());
    let done = TrainState::load(&out).expect("state").expect("state");
    assert_eq!(done.epochs_done, epochs);
    assert!(done.step > killed.step);
    assert_eq!(std::fs::read_to_string(out.join("config.toml")).expect("config"), config_before);
    assert!(out.join("model.bpk").is_file() && out.join("curves.png").is_file());
    // One log line per epoch, none repeated by the resume.
    let log = std::fs::read_to_string(out.join("log.jsonl")).expect("log");
    let epochs_logged: Vec<u64> = log
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .filter(|v| v["kind"] == "epoch")
        .filter_map(|v| v["epoch"].as_u64())
        .collect();
    assert_eq!(epochs_logged, (0..epochs as u64).collect::<Vec<_>>());

    // Resuming under a different config is refused; so is resuming nothing.
    let other = config(&dir, epochs + 1);
    let o = train(&other, true).output().expect("run");
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("config differs"), "{}", String::from_utf8_lossy(&o.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn resuming_nothing_is_a_clear_error() {
    let dir = std::env::temp_dir().join(format!("gensim-train-nothing-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    let cfg = config(&dir, 2);
    let o = train(&cfg, true).output().expect("run");
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("no checkpoint"), "{}", String::from_utf8_lossy(&o.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}
