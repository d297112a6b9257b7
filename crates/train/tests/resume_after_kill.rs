//! A training run killed mid-epoch resumes from its last checkpoint and finishes with the same
//! config and epoch count, and with the same weights to the bit as a run never killed, wherever
//! the kills fell (at random moments, or at each step of a checkpoint write); resuming with
//! another config, or with nothing to resume, fails cleanly.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use burn::module::{Module, ModuleVisitor, Param};
use burn::tensor::Tensor;
use gensim_train::{ABORT_AT_ENV, TrainConfig, TrainState};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn config(dir: &Path, epochs: usize) -> PathBuf {
    config_in(dir, &dir.join("run"), &dir.join("cache"), epochs)
}

fn config_in(dir: &Path, out: &Path, cache: &Path, epochs: usize) -> PathBuf {
    let smoke = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../configs/smoke.toml");
    let mut c = TrainConfig::load(&smoke).expect("smoke config");
    c.out_dir = out.into();
    c.data.cache_dir = cache.into();
    c.data.train_samples = 8;
    c.optim.epochs = epochs;
    let name = out.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, c.to_toml()).expect("write config");
    path
}

/// Every float parameter of a model file, as bits, in the module's order (the files themselves
/// differ: each parameter carries a random id).
fn weight_bits(path: &Path) -> Vec<u64> {
    struct Bits(Vec<u64>);
    impl ModuleVisitor for Bits {
        fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
            self.0.extend(gensim_tensor::to_vec(param.val()).iter().map(|v| v.to_bits()));
        }
    }
    let (model, _) = gensim_pen::load_model(path, &gensim_tensor::cpu_device()).expect("model file");
    let mut bits = Bits(Vec::new());
    model.visit(&mut bits);
    bits.0
}

fn log_lines(out: &Path) -> usize {
    std::fs::read_to_string(out.join("log.jsonl")).map(|t| t.lines().count()).unwrap_or(0)
}

/// Runs to the end, resuming after each death. `kill_at(attempt, lines)` says when to kill an
/// attempt that starts with `lines` log lines kept: once the log has that many lines and a
/// further delay passed (None: let it finish). Returns how many attempts died.
fn run_with_kills(cfg: &Path, out: &Path, mut kill_at: impl FnMut(usize, usize) -> Option<(usize, Duration)>) -> usize {
    for (deaths, attempt) in (0..50).enumerate() {
        let resume = TrainState::load(out).expect("state").is_some();
        let kept = match TrainState::load(out).expect("state") {
            Some(s) => s.step + s.epochs_done + s.bad_steps,
            None => 0,
        };
        let plan = kill_at(attempt, kept);
        let mut child = train(cfg, resume).spawn().expect("spawn train");
        let status = loop {
            if let Some(s) = child.try_wait().expect("wait") {
                break s;
            }
            if let Some((lines, delay)) = plan
                && log_lines(out) >= lines
            {
                std::thread::sleep(delay);
                let _ = child.kill();
                break child.wait().expect("wait");
            }
            std::thread::sleep(Duration::from_millis(1));
        };
        if status.success() && out.join("model.bpk").is_file() {
            return deaths;
        }
    }
    panic!("the run never finished")
}

#[test]
fn killed_runs_end_with_the_weights_of_an_uninterrupted_run_to_the_bit() {
    let dir = std::env::temp_dir().join(format!("gensim-train-bits-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    let cache = dir.join("cache");
    let epochs = 2;
    let reference = dir.join("reference");
    let cfg = config_in(&dir, &reference, &cache, epochs);
    assert!(train(&cfg, false).status().expect("train").success());
    let want = weight_bits(&reference.join("model.bpk"));
    let want_best = weight_bits(&reference.join("best.bpk"));
    assert!(!want.is_empty());
    // A second uninterrupted run, on the ARAP cache the first one filled, agrees and times a run.
    let again = dir.join("again");
    let cfg = config_in(&dir, &again, &cache, epochs);
    assert!(train(&cfg, false).status().expect("train").success());
    let total_lines = log_lines(&again);
    assert!(weight_bits(&again.join("model.bpk")) == want, "two uninterrupted runs differ");
    let check = |out: &Path, what: &str| {
        assert!(weight_bits(&out.join("model.bpk")) == want, "{what}: model.bpk differs from the uninterrupted run");
        assert!(weight_bits(&out.join("best.bpk")) == want_best, "{what}: best.bpk differs from the uninterrupted run");
        let state = TrainState::load(out).expect("state").expect("state");
        assert_eq!(state.epochs_done, epochs, "{what}");
        let left: Vec<_> = std::fs::read_dir(out.join("checkpoint")).expect("checkpoint").flatten().collect();
        assert_eq!(left.len(), 3, "{what}: stale checkpoint files left: {left:?}");
    };

    // Killed at random moments: three seeds, up to three kills each, each after a random
    // number of new log lines (steps and epochs) and a random delay, then left to finish.
    for seed in 1..=3u64 {
        let out = dir.join(format!("random-{seed}"));
        let cfg = config_in(&dir, &out, &cache, epochs);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let deaths = run_with_kills(&cfg, &out, |attempt, kept| {
            (attempt < 3 && kept + 1 < total_lines)
                .then(|| (rng.random_range(kept..total_lines), Duration::from_micros(rng.random_range(0..20_000))))
        });
        assert!(deaths >= 1, "seed {seed}: no kill landed");
        check(&out, &format!("killed at random (seed {seed})"));
    }

    // Aborted at every step of every checkpoint write (the N-th fault point), then resumed.
    let mut aborted = 0;
    for at in 1.. {
        let out = dir.join(format!("abort-{at}"));
        let cfg = config_in(&dir, &out, &cache, epochs);
        let first = train(&cfg, false).env(ABORT_AT_ENV, at.to_string()).status().expect("train");
        if first.success() {
            let _ = std::fs::remove_dir_all(&out);
            break;
        }
        aborted += 1;
        let resume = TrainState::load(&out).expect("state").is_some();
        assert!(train(&cfg, resume).status().expect("resume").success(), "resume after fault point {at}");
        check(&out, &format!("aborted at fault point {at}"));
        let _ = std::fs::remove_dir_all(&out);
    }
    // The config's temporary file; per epoch the model, the optimizer (temporary and renamed),
    // the state (same) and the best model when it improved; the final model.
    assert!(aborted >= 2 + 5 * epochs, "only {aborted} fault points were reached");
    let _ = std::fs::remove_dir_all(&dir);
}

fn train(cfg: &Path, resume: bool) -> Command {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_train"));
    cmd.arg("--config").arg(cfg).arg("--quiet").stdout(std::process::Stdio::null());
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
