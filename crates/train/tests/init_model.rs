//! A run can start from a model file's weights (fine-tuning); a model of another network
//! config, or a missing file, is refused with a readable error.

mod common;

use common::{run, smoke};

#[test]
fn fine_tuning_starts_from_a_model_file_of_the_same_network() {
    let dir = std::env::temp_dir().join(format!("gensim-train-init-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    assert!(run(&smoke(&dir, "base", |_| {})).status.success());
    let base = dir.join("base/model.bpk");
    assert!(base.is_file());
    let tuned = run(&smoke(&dir, "tuned", |c| c.init_model = Some(base.clone())));
    assert!(tuned.status.success(), "{}", String::from_utf8_lossy(&tuned.stderr));
    assert!(dir.join("tuned/model.bpk").is_file());
    // Another network config: refused, naming the file.
    let other = run(&smoke(&dir, "other", |c| {
        c.init_model = Some(base.clone());
        c.model.latent /= 2;
    }));
    assert!(!other.status.success());
    let msg = String::from_utf8_lossy(&other.stderr);
    assert!(msg.contains("init_model") && msg.contains("model.bpk"), "{msg}");
    // A missing file: refused.
    let missing = run(&smoke(&dir, "missing", |c| c.init_model = Some(dir.join("nope.bpk"))));
    assert!(!missing.status.success());
    assert!(String::from_utf8_lossy(&missing.stderr).contains("nope.bpk"));
    let _ = std::fs::remove_dir_all(&dir);
}
