//! `gensim batch`: a manifest of 40 generated jobs with two bad ones gives 38 drapes and 2
//! error lines; two shards together give the lines of one unsharded run; a killed run resumed
//! finishes without redoing the jobs it had finished.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use serde_json::Value;

/// Two generated scenes and a manifest of 40 jobs over them (scene folders and loose files,
/// four fabrics, several K); job 8 names a missing scene and job 24 lacks its target body.
mod common;
use common::{gensim, ok};

fn manifest(dir: &Path) -> PathBuf {
    for (name, garment, pose) in [("skirt", "skirt-short", "walk"), ("top", "top", "sit")] {
        let out = dir.join(name);
        ok(&gensim(&[
            "scene",
            "--garment",
            garment,
            "--vertices",
            "400",
            "--pose",
            pose,
            "--out",
            out.to_str().expect("utf-8"),
        ]));
    }
    let mut lines = Vec::new();
    for i in 0..40 {
        let (s, kind) = if i % 2 == 1 { ("skirt", "skirt-short") } else { ("top", "top") };
        let line = match i {
            7 => serde_json::json!({"scene": "no-such-scene"}),
            23 => {
                serde_json::json!({"garment": "skirt/garment_template.obj", "body_template": "skirt/body_template.obj"})
            }
            _ if i % 3 == 0 => {
                serde_json::json!({"scene": s, "stages": if i % 5 == 0 { "arap" } else { "arap+pen+refine" }})
            }
            _ => serde_json::json!({
                "id": format!("g{i}"),
                "garment": format!("{s}/garment_template.obj"),
                "body_template": format!("{s}/body_template.obj"),
                "body_target": format!("{s}/body_target.obj"),
                "fabric": FABRICS[i % 4],
                "garment_type": kind,
                "refine_iters": 5 + i,
            }),
        };
        lines.push(line.to_string());
    }
    let path = dir.join("jobs.jsonl");
    std::fs::write(&path, lines.join("\n") + "\n").expect("manifest");
    path
}

const FABRICS: [&str; 4] = ["silk", "cotton", "denim", "leather"];

/// Result lines by job, as text.
fn results(out: &Path) -> BTreeMap<u64, String> {
    let text = std::fs::read_to_string(out.join("results.jsonl")).unwrap_or_default();
    let mut by_job = BTreeMap::new();
    for line in text.lines() {
        let Ok(v) = serde_json::from_str::<Value>(line) else { continue };
        let job = v["job"].as_u64().expect("job number");
        assert!(by_job.insert(job, line.to_string()).is_none(), "job {job} has two result lines");
    }
    by_job
}

/// A result line without its timings (which differ from run to run).
fn without_timings(line: &str) -> Value {
    let mut v: Value = serde_json::from_str(line).expect("json");
    if let Some(r) = v.get_mut("report").and_then(Value::as_object_mut) {
        r.remove("stage_ms");
    }
    v
}

#[test]
fn a_batch_drapes_its_shards_and_resumes_after_a_kill() {
    let dir = std::env::temp_dir().join(format!("gensim-batch-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    let jobs = manifest(&dir);
    let m = jobs.to_str().expect("utf-8");
    let out_of = |name: &str| dir.join(name).to_str().expect("utf-8").to_string();

    // One run: 38 drapes, each garment written, and 2 error lines naming what is wrong.
    let summary: Value =
        serde_json::from_str(&ok(&gensim(&["batch", "--manifest", m, "--out", &out_of("all"), "--json"])))
            .expect("summary");
    assert_eq!((summary["draped"].as_u64(), summary["failed"].as_u64()), (Some(38), Some(2)), "{summary}");
    let all = results(&dir.join("all"));
    assert_eq!(all.len(), 40);
    for (job, line) in &all {
        let v: Value = serde_json::from_str(line).expect("json");
        match *job {
            8 => assert!(v["error"].as_str().is_some_and(|e| e.contains("no-such-scene")), "{line}"),
            24 => assert!(v["error"].as_str().is_some_and(|e| e.contains("body_target")), "{line}"),
            _ => {
                let garment = dir.join("all").join(v["garment"].as_str().expect("garment"));
                assert!(garment.is_file(), "job {job}: {} missing", garment.display());
                assert!(v["report"]["n_vertices"].as_u64().is_some_and(|n| n > 300), "{line}");
            }
        }
    }
    // Without --resume an output folder with results is refused, and left as it was.
    let again = gensim(&["batch", "--manifest", m, "--out", &out_of("all")]);
    assert!(!again.status.success() && String::from_utf8_lossy(&again.stderr).contains("--resume"));
    assert_eq!(results(&dir.join("all")), all);

    // Two shards: together exactly the unsharded run's lines (timings aside) and garments.
    let mut sharded = BTreeMap::new();
    for shard in ["0/2", "1/2"] {
        let name = format!("shard-{}", &shard[..1]);
        ok(&gensim(&["batch", "--manifest", m, "--out", &out_of(&name), "--shard", shard, "--json"]));
        for (job, line) in results(&dir.join(&name)) {
            assert!(sharded.insert(job, (name.clone(), line)).is_none(), "job {job} in both shards");
        }
    }
    assert_eq!(sharded.len(), 40);
    for (job, (shard, line)) in &sharded {
        assert_eq!(without_timings(line), without_timings(&all[job]), "job {job}");
        if let Some(g) = without_timings(line)["garment"].as_str() {
            let a = std::fs::read(dir.join("all").join(g)).expect("garment");
            assert!(a == std::fs::read(dir.join(shard).join(g)).expect("garment"), "job {job}: garments differ");
        }
    }

    // Killed after ten results, then resumed: the finished lines stay as they were.
    let killed = dir.join("killed");
    let mut child = Command::new(env!("CARGO_BIN_EXE_gensim"))
        .args(["batch", "--manifest", m, "--out", &out_of("killed"), "--json"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawn");
    let t0 = Instant::now();
    while results(&killed).len() < 10 {
        assert!(child.try_wait().expect("wait").is_none(), "the batch finished before it could be killed");
        assert!(t0.elapsed() < Duration::from_secs(600), "no results after 10 minutes");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().expect("kill");
    let _ = child.wait();
    let before = results(&killed);
    assert!(before.len() < 40, "the batch finished before it was killed");
    let summary: Value = serde_json::from_str(&ok(&gensim(&[
        "batch",
        "--manifest",
        m,
        "--out",
        &out_of("killed"),
        "--resume",
        "--json",
    ])))
    .expect("summary");
    let after = results(&killed);
    assert_eq!(after.len(), 40);
    let redone = 40 - summary["skipped"].as_u64().expect("skipped") as usize;
    assert_eq!(redone, 40 - before.len(), "{summary}");
    for (job, line) in &before {
        assert_eq!(&after[job], line, "job {job} was done again");
    }
    for (job, line) in &after {
        assert_eq!(without_timings(line), without_timings(&all[job]), "job {job}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_shards_and_manifests_are_clear_errors() {
    let dir = std::env::temp_dir().join(format!("gensim-batch-bad-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("dir");
    let m = dir.join("jobs.jsonl");
    std::fs::write(&m, "{\"scene\": \"x\"}\nnot json\n{\"scene\": \"x\", \"colour\": 1}\n").expect("write");
    let ms = m.to_str().expect("utf-8");
    let out = dir.join("out");
    let os = out.to_str().expect("utf-8");
    for shard in ["2/2", "1", "a/b", "0/0"] {
        let o = gensim(&["batch", "--manifest", ms, "--out", os, "--shard", shard]);
        assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).contains("--shard"), "{shard}");
    }
    let missing = gensim(&["batch", "--manifest", &format!("{ms}.missing"), "--out", os]);
    assert!(!missing.status.success() && String::from_utf8_lossy(&missing.stderr).contains("jobs.jsonl.missing"));
    // Bad lines are result lines, not the end of the batch.
    let summary: Value =
        serde_json::from_str(&ok(&gensim(&["batch", "--manifest", ms, "--out", os, "--json"]))).expect("summary");
    assert_eq!(summary["failed"].as_u64(), Some(3), "{summary}");
    let text = std::fs::read_to_string(out.join("results.jsonl")).expect("results");
    assert!(text.contains("not a job") && text.contains("colour"), "{text}");
    let _ = std::fs::remove_dir_all(&dir);
}
