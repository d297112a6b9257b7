//! The `gensim` binary as a user meets it: help, scenes, drapes, and clear errors on bad input.

use std::path::Path;
use std::process::Output;

mod common;
use common::{
    Scratch, gensim, obj_faces, obj_positions, ok, worst_and_mean_distance, write_inverted_obj, write_split_objs,
};

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

fn tmp(name: &str) -> Scratch {
    Scratch::new(&format!("cli-{name}"))
}

fn fails_with(out: &Output, needle: &str) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "succeeded, stderr: {err}");
    assert!(err.contains(needle), "stderr does not mention '{needle}': {err}");
    assert!(!err.contains("panicked"), "panicked: {err}");
}

#[test]
fn help_and_list_work() {
    let out = gensim(&["--help"]);
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    for cmd in ["scene", "drape", "bench", "demo", "render"] {
        assert!(text.contains(cmd), "--help lacks {cmd}");
    }
    let out = gensim(&["scene", "--list"]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success() && text.contains("skirt-flared") && text.contains("crouch") && text.contains("leather")
    );
}

#[test]
fn scene_then_drape_prints_the_json_report() {
    let dir = tmp("drape");
    let scene = dir.join("scene");
    let s = scene.to_str().expect("utf-8 path");
    let out = gensim(&[
        "scene",
        "--garment",
        "skirt-long",
        "--vertices",
        "1200",
        "--pose",
        "walk",
        "--shape",
        "random",
        "--seed",
        "3",
        "--out",
        s,
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    for f in ["body_template.obj", "body_target.obj", "garment_template.obj", "scene.toml"] {
        assert!(scene.join(f).exists(), "{f} missing");
    }
    // The default stages end with refinement; either method runs.
    for method in ["lbfgs", "adam"] {
        let obj = dir.join(format!("default-{method}.obj"));
        let args = ["drape", "--scene", s, "--refine-iters", "5", "--refine-method", method, "--json", "-o"];
        let out = gensim(&[&args[..], &[obj.to_str().expect("utf-8")]].concat());
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
        assert_eq!(v["stages"], "arap+refine", "{method}");
        assert!(v["stage_ms"]["refine"].as_f64().is_some_and(|x| x >= 0.0), "{method}");
    }
    for (stages, keys) in [
        ("arap", &["arap"][..]),
        ("lbs", &["lbs"][..]),
        ("arap+pen", &["arap", "pen"][..]),
        ("lbs+pen+refine", &["lbs", "pen", "refine"][..]),
    ] {
        let obj = dir.join(format!("{stages}.obj"));
        let out = gensim(&[
            "drape",
            "--scene",
            s,
            "--stages",
            stages,
            "--refine-iters",
            "5",
            "-o",
            obj.to_str().expect("utf-8"),
            "--json",
        ]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
        for key in keys.iter().chain(&["load", "write", "total"]) {
            assert!(v["stage_ms"][key].as_f64().is_some_and(|x| x >= 0.0), "{stages}: stage_ms.{key}");
        }
        for absent in ["pen", "refine"] {
            if !keys.contains(&absent) {
                assert!(v["stage_ms"].get(absent).is_none(), "{stages}: stage {absent} did not run");
            }
        }
        assert!(v["n_vertices"].as_u64().is_some_and(|n| n > 800));
        assert!(v["metrics"]["edge_error_mm"].as_f64().is_some_and(f64::is_finite));
        let crossed = v["metrics"]["self_crossed_pct"].as_f64().expect("self_crossed_pct");
        assert!((0.0..=100.0).contains(&crossed), "{stages}: self_crossed_pct {crossed}");
        assert!(obj.exists());
        // The PEN guard reports what it kept whenever the network ran, and never more
        // vertices inside the body than the alignment had.
        if keys.contains(&"pen") {
            let g = &v["pen_guard"];
            assert!(g["candidate"].is_string() || g["candidate"].is_object(), "{stages}: {g}");
            assert!(g["inside"].as_u64() <= g["inside_aligned"].as_u64(), "{stages}: {g}");
            assert!(v["stage_ms"]["pen_guard"].as_f64().is_some(), "{stages}");
        } else {
            assert!(v.get("pen_guard").is_none(), "{stages}");
        }
    }
    // Without the guard: the network's output as it is, no guard report.
    let out = gensim(&["drape", "--scene", s, "--stages", "arap+pen", "--no-pen-guard", "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON object");
    assert!(v.get("pen_guard").is_none() && v["stage_ms"].get("pen_guard").is_none());
    assert!(v["stage_ms"]["pen"].as_f64().is_some());
    // Loose files instead of a scene folder, with a pins file.
    std::fs::write(dir.join("pins.txt"), "# waistband\n0\n5\n").expect("pins");
    let p = |f: &str| scene.join(f).to_str().expect("utf-8").to_string();
    let out = gensim(&[
        "drape",
        "--garment",
        &p("garment_template.obj"),
        "--body-template",
        &p("body_template.obj"),
        "--body-target",
        &p("body_target.obj"),
        "--fabric",
        "denim",
        "--pins",
        dir.join("pins.txt").to_str().expect("utf-8"),
        "--json",
    ]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_input_gives_a_message_and_a_non_zero_exit() {
    let dir = tmp("bad");
    let d = |f: &str| dir.join(f).to_str().expect("utf-8").to_string();
    fails_with(&gensim(&["drape", "--scene", &d("nowhere")]), "cannot access");
    std::fs::write(dir.join("bad.obj"), "v 0 0 0\nv 1 0 0\nf 1 2 9\n").expect("write");
    std::fs::write(dir.join("nan.obj"), "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n").expect("write");
    std::fs::write(dir.join("ok.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n")
        .expect("write");
    std::fs::write(dir.join("other.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").expect("write");
    let drape = |g: &str, t: &str, b: &str| {
        gensim(&["drape", "--garment", &d(g), "--body-template", &d(t), "--body-target", &d(b)])
    };
    fails_with(&drape("bad.obj", "ok.obj", "ok.obj"), "out of range");
    fails_with(&drape("nan.obj", "ok.obj", "ok.obj"), "non-finite");
    fails_with(&drape("nan.obj", "ok.obj", "ok.obj"), "nan.obj");
    // A body in millimetres, and a garment nowhere near the body.
    std::fs::write(
        dir.join("mm.obj"),
        "v 0 0 0\nv 1000 0 0\nv 0 1000 0\nv 0 0 1000\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n",
    )
    .expect("write");
    fails_with(&drape("ok.obj", "mm.obj", "mm.obj"), "metres");
    std::fs::write(dir.join("away.obj"), "v 9 0 0\nv 10 0 0\nv 9 1 0\nf 1 2 3\n").expect("write");
    fails_with(&drape("away.obj", "ok.obj", "ok.obj"), "m from the template body");
    fails_with(&drape("away.obj", "ok.obj", "ok.obj"), "away.obj");
    fails_with(&drape("other.obj", "ok.obj", "other.obj"), "do not correspond");
    fails_with(&gensim(&["drape", "--scene", &d("x"), "--stages", "magic"]), "unknown stages");
    fails_with(&gensim(&["drape", "--scene", &d("x"), "--refine-method", "newton"]), "unknown refinement method");
    std::fs::write(dir.join("arap.toml"), "n_stepz = 3\n").expect("write");
    fails_with(
        &gensim(&["bench", "arap", "--vertices", "500", "--runs", "1", "--arap-config", &d("arap.toml")]),
        "unknown field",
    );
    fails_with(&gensim(&["scene", "--garment", "cape", "--out", &d("s")]), "unknown garment type");
    let missing = ["drape", "--scene", &d("x"), "--checkpoint", &d("missing.bpk")];
    fails_with(&gensim(&[&missing[..], &["--stages", "arap+pen"]].concat()), "does not exist");
    // The default drape runs no network: a model given to it is pointed out, not ignored.
    fails_with(&gensim(&missing), "do not run the network");
    std::fs::write(dir.join("junk.bpk"), "not a model").expect("write");
    fails_with(&gensim(&["export", "--checkpoint", &d("junk.bpk"), "-o", &d("m.safetensors")]), "junk.bpk");
    fails_with(
        &gensim(&["export", "--checkpoint", &d("junk.bpk"), "--format", "onnx", "-o", &d("m")]),
        "unknown format",
    );
    fails_with(&gensim(&["scene", "--pose", "moonwalk", "--out", &d("s")]), "unknown pose");
    fails_with(&gensim(&["scene", "--fabric", "tweed", "--out", &d("s")]), "unknown fabric");
    fails_with(&gensim(&["scene", "--vertices", "5", "--out", &d("s")]), "resolution");
    let _ = std::fs::remove_dir_all(Path::new(&dir));
}

#[test]
fn export_converts_the_model_and_drape_reads_both_formats() {
    let dir = tmp("export");
    let d = |f: &str| dir.join(f).to_str().expect("utf-8").to_string();
    let model = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../checkpoints/pen.bpk");
    let m = model.to_str().expect("utf-8");
    for (format, file) in [("safetensors", "m.safetensors"), ("burnpack", "m.bpk")] {
        let out = gensim(&["export", "--checkpoint", m, "--format", format, "-o", &d(file)]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    }
    let out = gensim(&["scene", "--garment", "shorts", "--vertices", "900", "--pose", "sit", "--out", &d("scene")]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let mut results = Vec::new();
    for file in ["m.safetensors", "m.bpk"] {
        let (obj, stages) = (d(&format!("{file}.obj")), "arap+pen+refine");
        let out = gensim(&["drape", "--scene", &d("scene"), "--stages", stages, "--checkpoint", &d(file), "-o", &obj]);
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        results.push(std::fs::read_to_string(dir.join(format!("{file}.obj"))).expect("obj"));
    }
    assert_eq!(results[0], results[1], "both formats give the same drape");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Needs `scripts/fetch-assets.sh` (the README test command runs it first).
#[test]
fn anny_scene_from_a_cmu_frame_drapes() {
    let dir = tmp("anny");
    let clip = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/cmu-bvh/01_01.bvh");
    assert!(clip.exists(), "{} is missing: run scripts/fetch-assets.sh", clip.display());
    let clip_arg = clip.to_str().expect("path");
    let anny_scene = |frame: &str, out: &Path| {
        gensim(&[
            "scene",
            "--body",
            "anny",
            "--motion",
            clip_arg,
            "--frame",
            frame,
            "--garment",
            "skirt-long",
            "--vertices",
            "1500",
            "--out",
            out.to_str().expect("path"),
        ])
    };
    let scene = dir.join("scene");
    let out = anny_scene("120", &scene);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let target = std::fs::read_to_string(scene.join("body_target.obj")).expect("target");
    assert_eq!(target.lines().filter(|l| l.starts_with("v ")).count(), 13_380);
    let toml = std::fs::read_to_string(scene.join("scene.toml")).expect("scene.toml");
    assert!(toml.contains("--frame 120"), "{toml}");
    let draped = dir.join("draped.obj");
    let out =
        gensim(&["drape", "--scene", scene.to_str().expect("path"), "-o", draped.to_str().expect("path"), "--json"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).expect("json");
    assert!(report["metrics"]["energy_total"].as_f64().is_some_and(f64::is_finite));
    // Out-of-range frames and clips on the mannequin are clear errors.
    let bad = anny_scene("99999", &dir.join("bad"));
    fails_with(&bad, "out of range");
    let bad =
        gensim(&["scene", "--motion", clip.to_str().expect("path"), "--out", dir.join("bad2").to_str().expect("path")]);
    fails_with(&bad, "--body anny");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn hostile_files_name_the_file_the_line_and_the_reason_once() {
    let dir = tmp("hostile");
    let d = |f: &str| dir.join(f).to_str().expect("utf-8").to_string();
    std::fs::write(dir.join("ok.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n")
        .expect("write");
    let drape = |g: &str| {
        gensim(&["drape", "--garment", &d(g), "--body-template", &d("ok.obj"), "--body-target", &d("ok.obj")])
    };
    // Random bytes: the line of the first byte that is not text, counted from 1.
    let mut bytes = b"v 0 0 0\nv 1 0 0\n".to_vec();
    bytes.extend([0xff, 0xfe, 0x00, 0x9c, b'\n', 0x80]);
    std::fs::write(dir.join("random.obj"), &bytes).expect("write");
    fails_with(&drape("random.obj"), "line 3: not UTF-8");
    // A missing file: the OS reason once, not twice.
    let out = drape("missing.obj");
    fails_with(&out, "missing.obj");
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.matches("No such file").count(), 1, "{err}");
    // Coordinates beyond any body's scale: an input error naming the file, before any stage.
    std::fs::write(dir.join("huge.obj"), "v 1e308 0.5 0.5\nv 0.5 0.5 0.5\nv 0.5 0.6 0.5\nf 1 2 3\n").expect("write");
    fails_with(&drape("huge.obj"), "huge.obj: a garment vertex is 1.000e308 m from the template body");
    // Two bodies in one body file.
    std::fs::write(
        dir.join("two.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nv 0 2 0\nv 1 2 0\nv 0 3 0\nv 0 2 1\n\
         f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\nf 5 7 6\nf 5 6 8\nf 5 8 7\nf 6 7 8\n",
    )
    .expect("write");
    let two =
        gensim(&["drape", "--garment", &d("ok.obj"), "--body-template", &d("two.obj"), "--body-target", &d("two.obj")]);
    fails_with(&two, "2 separate bodies");
}

/// The scene folder `from`'s garment and `scene.toml` copied into a new folder `to`, for the
/// caller to write its own bodies there.
fn copy_scene_but_bodies(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).expect("dir");
    for f in ["garment_template.obj", "scene.toml"] {
        std::fs::copy(from.join(f), to.join(f)).expect("copy");
    }
}

#[test]
fn body_faces_that_repeat_a_vertex_are_left_out() {
    // Bodies written with triangles as quads `a b c c` and with collapsed faces among the
    // others: the drape is the clean bodies' to the bit.
    let dir = tmp("repeated-vertex");
    let clean = dir.join("clean");
    let c = clean.to_str().expect("utf-8 path");
    ok(&gensim(&["scene", "--garment", "skirt-short", "--vertices", "800", "--pose", "walk", "--out", c]));
    let padded = dir.join("padded");
    copy_scene_but_bodies(&clean, &padded);
    for f in ["body_template.obj", "body_target.obj"] {
        let text = std::fs::read_to_string(clean.join(f)).expect("read");
        let mut out = String::new();
        for (k, line) in text.lines().enumerate() {
            match line.strip_prefix("f ") {
                Some(face) if k % 2 == 0 => {
                    let last = face.split_whitespace().last().expect("a corner");
                    out.push_str(&format!("f {face} {last}\n"));
                }
                Some(face) if k % 7 == 0 => {
                    let corners: Vec<&str> = face.split_whitespace().collect();
                    out.push_str(&format!("{line}\nf {0} {0} {1}\n", corners[0], corners[1]));
                }
                _ => out.push_str(&format!("{line}\n")),
            }
        }
        std::fs::write(padded.join(f), out).expect("write");
    }
    let drape = |scene: &Path| {
        let out = scene.join("draped.obj");
        ok(&gensim(&["drape", "--scene", scene.to_str().expect("utf-8"), "-o", out.to_str().expect("utf-8")]));
        obj_positions(&out)
    };
    assert_eq!(drape(&clean), drape(&padded));
}

/// Copies a scene's bodies without the faces whose centroid on the template lies within
/// `radius` of `centre` (the same faces of both: a scan with a hole).
fn write_bodies_with_a_hole(from: &Path, to: &Path, centre: [f64; 3], radius: f64) {
    copy_scene_but_bodies(from, to);
    let template = obj_positions(&from.join("body_template.obj"));
    let dropped: Vec<bool> = obj_faces(&from.join("body_template.obj"))
        .iter()
        .map(|t| {
            let mid = |k: usize| t.iter().map(|&v| template[v][k]).sum::<f64>() / 3.0;
            (0..3).map(|k| (mid(k) - centre[k]).powi(2)).sum::<f64>() < radius * radius
        })
        .collect();
    assert!(dropped.iter().any(|&d| d), "no face near the hole's centre");
    for f in ["body_template.obj", "body_target.obj"] {
        let text = std::fs::read_to_string(from.join(f)).expect("read");
        let mut face = 0;
        let mut out = String::new();
        for line in text.lines() {
            if line.starts_with("f ") {
                face += 1;
                if dropped[face - 1] {
                    continue;
                }
            }
            out.push_str(line);
            out.push('\n');
        }
        std::fs::write(to.join(f), out).expect("write");
    }
}

#[test]
fn a_body_with_holes_drapes_as_the_closed_one() {
    // Scanned bodies have holes. One far from the garment (the top of the head) changes
    // nothing; one under it (the hip) moves the cloth by a fraction of a millimetre on average.
    let dir = tmp("holes");
    let closed = dir.join("closed");
    ok(&gensim(&["scene", "--garment", "skirt-short", "--vertices", "800", "--pose", "walk", "--out", s(&closed)]));
    let top = obj_positions(&closed.join("body_template.obj")).iter().map(|p| p[1]).fold(f64::MIN, f64::max);
    let (head, hip) = (dir.join("head"), dir.join("hip"));
    write_bodies_with_a_hole(&closed, &head, [0.0, top, 0.0], 0.06);
    write_bodies_with_a_hole(&closed, &hip, [0.18, 0.95, 0.0], 0.05);
    let drape = |scene: &Path| {
        let out = scene.join("draped.obj");
        let report: serde_json::Value =
            serde_json::from_str(&ok(&gensim(&["drape", "--scene", s(scene), "--json", "-o", s(&out)]))).expect("json");
        (obj_positions(&out), report["metrics"]["collision_pct"].as_f64().expect("collision"))
    };
    let (reference, _) = drape(&closed);
    assert_eq!(drape(&head).0, reference);
    let (holed, inside) = drape(&hip);
    let (worst, mean) = worst_and_mean_distance(&holed, &reference);
    assert!(mean < 2e-3 && worst < 3e-2 && inside == 0.0, "mean {mean} m, worst {worst} m, {inside} % inside");
}

#[test]
fn a_body_with_inverted_faces_drapes_as_the_body_facing_out() {
    let dir = tmp("inverted");
    let clean = dir.join("clean");
    let c = clean.to_str().expect("utf-8 path");
    ok(&gensim(&["scene", "--garment", "skirt-short", "--vertices", "800", "--pose", "sit", "--out", c]));
    // The same scene with every body face wound the other way.
    let inverted = dir.join("inverted");
    copy_scene_but_bodies(&clean, &inverted);
    for f in ["body_template.obj", "body_target.obj"] {
        write_inverted_obj(&clean.join(f), &inverted.join(f));
    }
    let drape = |scene: &Path, stages: &str| {
        let out = scene.join(format!("{stages}.obj"));
        let args = ["drape", "--scene", scene.to_str().expect("utf-8"), "--stages", stages, "--json", "-o"];
        let report: serde_json::Value =
            serde_json::from_str(&ok(&gensim(&[&args[..], &[out.to_str().expect("utf-8")]].concat()))).expect("json");
        (obj_positions(&out), report["metrics"]["collision_pct"].as_f64().expect("collision"), report)
    };
    // ARAP with body contact: taken inside out, its contacts held the cloth inside the body,
    // centimetres from where it hangs on the body facing out.
    let ((a, _, clean_report), (b, _, inverted_report)) = (drape(&clean, "arap"), drape(&inverted, "arap"));
    // The report says what was repaired, and only when something was.
    assert!(clean_report.get("body_repair").is_none(), "{clean_report}");
    let turned = inverted_report["body_repair"]["turned_faces"].as_u64().expect("turned faces");
    assert!(turned > 1000 && inverted_report["body_repair"]["welded_vertices"] == 0, "{inverted_report}");
    let (worst, _) = worst_and_mean_distance(&a, &b);
    assert!(worst < 2e-3, "ARAP on the inverted body is up to {worst} m from the clean one's");
    let ((_, clean_inside, _), (_, inverted_inside, _)) =
        (drape(&clean, "arap+pen+refine"), drape(&inverted, "arap+pen+refine"));
    assert!(inverted_inside <= clean_inside + 0.5, "{inverted_inside} % inside against {clean_inside} %");
}

/// The scene folder `from` copied to `to` with its bodies cut in two at x = 0
/// ([`write_split_objs`]).
fn split_bodies_at_the_middle(from: &Path, to: &Path) {
    copy_scene_but_bodies(from, to);
    let pair = |name: &str| (from.join(name), to.join(name));
    write_split_objs(&[pair("body_template.obj"), pair("body_target.obj")]);
}

#[test]
fn a_body_split_along_a_seam_drapes_as_the_whole_body() {
    let dir = tmp("split");
    let clean = dir.join("clean");
    ok(&gensim(&["scene", "--garment", "t-shirt", "--vertices", "800", "--pose", "walk", "--out", s(&clean)]));
    let split = dir.join("split");
    split_bodies_at_the_middle(&clean, &split);
    // Its halves no longer read as two bodies: the seam is welded again.
    let arap = |scene: &Path| {
        let out = scene.join("arap.obj");
        ok(&gensim(&["drape", "--scene", s(scene), "--stages", "arap", "-o", s(&out)]));
        obj_positions(&out)
    };
    let (worst, _) = worst_and_mean_distance(&arap(&clean), &arap(&split));
    assert!(worst < 1e-6, "ARAP on the welded body is up to {worst} m from the whole body's");
    // A seam that opens on the target is not welded: the halves read as two bodies again.
    let open = dir.join("open");
    split_bodies_at_the_middle(&clean, &open);
    let text = std::fs::read_to_string(open.join("body_target.obj")).expect("obj");
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let last_vertex = lines.iter().rposition(|l| l.starts_with("v ")).expect("vertices");
    let coords: Vec<f64> = lines[last_vertex][2..].split_whitespace().map(|t| t.parse().expect("number")).collect();
    lines[last_vertex] = format!("v {} {} {}", coords[0], coords[1], coords[2] + 0.01);
    std::fs::write(open.join("body_target.obj"), lines.join("\n") + "\n").expect("write"); // the last copy 1 cm off
    fails_with(&gensim(&["drape", "--scene", s(&open), "-o", s(&dir.join("x.obj"))]), "2 separate bodies");
}
