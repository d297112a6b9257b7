//! Smoke test of the outside reference (`tools/reference/`): when a Python with Newton is
//! there (`GENSIM_REFERENCE_PYTHON`, else `python3`), a small scene is simulated for a short
//! while and a drape of it scored; otherwise the test says that it skipped.

use std::path::Path;
use std::process::Command;

#[test]
fn reference_tool_simulates_and_scores_a_small_scene() {
    let python = std::env::var("GENSIM_REFERENCE_PYTHON").unwrap_or_else(|_| "python3".into());
    let has_newton =
        Command::new(&python).args(["-c", "import newton, warp"]).output().is_ok_and(|o| o.status.success());
    if !has_newton {
        eprintln!("skipped: no Python with the `newton` package ({python}; set GENSIM_REFERENCE_PYTHON)");
        return;
    }
    let tools = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../tools/reference");
    let dir = std::env::temp_dir().join(format!("gensim-reference-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let scene = dir.join("scene");
    let gensim = env!("CARGO_BIN_EXE_gensim");
    let s = scene.to_str().expect("utf-8 path");
    let ok = |out: std::process::Output, what: &str| {
        assert!(out.status.success(), "{what} failed: {}", String::from_utf8_lossy(&out.stderr));
        out
    };
    ok(
        Command::new(gensim)
            .args(["scene", "--garment", "skirt-short", "--vertices", "400", "--out", s])
            .output()
            .expect("runs"),
        "gensim scene",
    );
    let sim = ok(
        Command::new(&python)
            .arg(tools.join("simulate.py"))
            .args([s, "--max-seconds", "0.3", "--snapshot-seconds", "0.2", "--quiet"])
            .output()
            .expect("python runs"),
        "simulate.py",
    );
    let stats = String::from_utf8_lossy(&sim.stdout);
    assert!(stats.contains("\"finite\": true") && scene.join("reference.obj").is_file(), "{stats}");
    assert!(scene.join("state_at_0.2s.obj").is_file(), "no snapshot at 0.2 s: {stats}");
    let draped = dir.join("draped.obj");
    ok(
        Command::new(gensim)
            .args(["drape", "--scene", s, "--stages", "arap", "-o"])
            .arg(&draped)
            .output()
            .expect("runs"),
        "gensim drape",
    );
    let score = ok(
        Command::new(&python).arg(tools.join("score.py")).arg(&scene).arg(&draped).output().expect("runs"),
        "score.py",
    );
    let text = String::from_utf8_lossy(&score.stdout);
    let chamfer: f64 = text
        .split("\"chamfer_mm\": ")
        .nth(1)
        .and_then(|t| t.split([',', '}']).next())
        .and_then(|v| v.trim().parse().ok())
        .expect("a chamfer distance");
    // 0.3 s of simulated time: the body has barely moved, so ARAP and the simulator are close.
    assert!(chamfer.is_finite() && chamfer < 30.0, "{text}");
    let _ = std::fs::remove_dir_all(&dir);
}
