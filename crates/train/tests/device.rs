//! `train --device`: the ndarray backend trains and logs its steps a second; a device the
//! build lacks, or an unknown one, is a readable error before any file is written.

mod common;

use common::{run_with, smoke};

#[test]
fn trains_on_the_device_named_and_refuses_one_it_lacks() {
    let dir = std::env::temp_dir().join(format!("gensim-train-device-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    let out = run_with(&smoke(&dir, "ndarray", |_| {}), &["--device", "ndarray"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let log = std::fs::read_to_string(dir.join("ndarray/log.jsonl")).expect("log");
    let epoch: serde_json::Value = log
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .find(|v| v["kind"] == "epoch")
        .expect("an epoch line");
    assert_eq!(epoch["device"], "ndarray");
    assert!(epoch["steps_per_s"].as_f64().is_some_and(|s| s > 0.0 && s.is_finite()), "{epoch}");
    for (device, says) in [("tpu", "unknown device"), ("gpu", "--features wgpu")] {
        if device == "gpu" && cfg!(feature = "wgpu") {
            continue;
        }
        let out = run_with(&smoke(&dir, device, |_| {}), &["--device", device]);
        assert!(!out.status.success());
        let msg = String::from_utf8_lossy(&out.stderr);
        assert!(msg.contains(says), "{msg}");
        assert!(!dir.join(device).exists(), "a refused run wrote {device}/");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
