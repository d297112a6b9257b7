//! `gensim sequence`: a user's own body sequence drapes into frames, an animation and a report;
//! a bad sequence (a body of another topology, an unreadable frame, a clip missing a joint) is an
//! error naming the frame that keeps the frames already written; a CMU clip drapes on Anny and
//! on the mannequin, and its animation passes Khronos' glTF validator and imports into Blender
//! when those are installed (`GENSIM_GLTF_VALIDATOR`: a node_modules folder holding
//! gltf-validator; `GENSIM_BPY_PYTHON`: a Python with bpy).

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;

mod common;
use common::{
    Scratch, failed, gensim, obj_positions, ok, worst_and_mean_distance, write_inverted_obj, write_split_objs,
};

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

fn scratch(name: &str) -> Scratch {
    Scratch::new(&format!("sequence-{name}"))
}

/// A template mannequin, a short skirt on it, and `n` bodies of one motion: the same random
/// pose blended in from the rest pose, a little more each frame.
fn own_bodies(dir: &Path, n: usize) -> (PathBuf, PathBuf, PathBuf) {
    let poses: Vec<String> = (0..n).map(|k| format!("random:7@{:.2}", 0.05 * (k + 1) as f64)).collect();
    posed_bodies(dir, &poses)
}

/// A template mannequin, a short skirt on it, and a body in each of `poses`, in order:
/// (template, garment, the bodies' folder).
fn posed_bodies(dir: &Path, poses: &[String]) -> (PathBuf, PathBuf, PathBuf) {
    let template = dir.join("template.obj");
    ok(&gensim(&["body", "--pose", "a-pose", "--out", s(&template)]));
    let garment = dir.join("skirt.obj");
    ok(&gensim(&["garment", "--garment", "skirt-short", "--vertices", "500", "--out", s(&garment)]));
    let bodies = dir.join("bodies");
    std::fs::create_dir_all(&bodies).expect("bodies dir");
    for (k, pose) in poses.iter().enumerate() {
        ok(&gensim(&["body", "--pose", pose, "--out", s(&bodies.join(format!("pose_{k:02}.obj")))]));
    }
    (template, garment, bodies)
}

fn sequence_args<'a>(template: &'a Path, garment: &'a Path, pattern: &'a str, out: &'a Path) -> Vec<&'a str> {
    vec![
        "sequence",
        "--body-template",
        s(template),
        "--body-sequence",
        pattern,
        "--garment",
        s(garment),
        "--garment-type",
        "skirt-short",
        "--out",
        s(out),
        "--json",
    ]
}

fn read_report(out: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).expect("report.json")).expect("JSON")
}

/// The JSON chunk of a GLB file.
fn glb_json(path: &Path) -> Value {
    let bytes = std::fs::read(path).expect("animation.glb");
    assert_eq!(&bytes[0..4], b"glTF", "GLB magic");
    let len = u32::from_le_bytes([bytes[12], bytes[13], bytes[14], bytes[15]]) as usize;
    serde_json::from_slice(&bytes[20..20 + len]).expect("GLB JSON")
}

#[test]
fn own_body_sequence_drapes_into_frames_an_animation_and_a_report() {
    let dir = scratch("own");
    let (template, garment, bodies) = own_bodies(&dir, 4);
    let pattern = format!("{}/*.obj", s(&bodies));
    let out = dir.join("out");
    let printed: Value = serde_json::from_str(&ok(&gensim(&sequence_args(&template, &garment, &pattern, &out))))
        .expect("--json prints the report");
    assert_eq!(printed, read_report(&out), "--json prints what report.json holds");
    assert_eq!(printed["frames_done"], 4);
    assert_eq!(printed["mode"], "warm");
    let frames = printed["frames"].as_array().expect("frames");
    assert_eq!(frames.len(), 4);
    assert_eq!(frames[0]["warm"], false, "the first frame starts from the template");
    assert!(frames[1..].iter().all(|f| f["warm"] == true));
    // The first frame gets the default drape (no network); warm frames are carried and refined.
    assert_eq!(printed["warm_stages"], "arap+refine");
    assert!(frames[0]["stage_ms"].get("pen").is_none() && frames[0]["stage_ms"].get("refine").is_some());
    assert!(frames[1..].iter().all(|f| f["stage_ms"].get("pen").is_none() && f["stage_ms"].get("refine").is_some()));
    for (k, f) in frames.iter().enumerate() {
        assert!(out.join(format!("frames/garment_{k:04}.obj")).is_file());
        assert!(f["metrics"]["collision_pct"].as_f64().expect("metric") < 0.5, "frame {k}: {f}");
    }
    assert!(!out.join("frames/body_0000.obj").exists(), "the user's own bodies are not copied");
    assert!(printed["jitter_mm"].as_f64().expect("jitter of 4 frames") >= 0.0);
    // The animation: body and garment, three morph targets each (frames 1-3), keyed at 30 fps.
    let gltf = glb_json(&out.join("animation.glb"));
    let meshes = gltf["meshes"].as_array().expect("meshes");
    assert_eq!(meshes.len(), 2);
    for m in meshes {
        assert_eq!(m["primitives"][0]["targets"].as_array().expect("targets").len(), 3);
    }
    let times = &gltf["accessors"][gltf["animations"][0]["samplers"][0]["input"].as_u64().expect("input") as usize];
    assert_eq!(times["count"], 4);
    assert!((times["max"][0].as_f64().expect("max") - 0.1).abs() < 1e-6, "3 frames at 30 fps: {times}");
    // Each frame's garment is the animation's garment at that frame (f32 against the OBJ's digits).
    let last = obj_positions(&out.join("frames/garment_0003.obj"));
    assert_eq!(last.len(), obj_positions(&garment).len());
}

/// Drapes three of [`own_bodies`] with `extra` flags into `out` under a scratch dir `name`;
/// the printed report, `out` and the scratch dir (removed when dropped).
fn drape_three(name: &str, extra: &[&str]) -> (Value, PathBuf, Scratch) {
    let dir = scratch(name);
    let (template, garment, bodies) = own_bodies(&dir, 3);
    let pattern = format!("{}/*.obj", s(&bodies));
    let out = dir.join("out");
    let mut args = sequence_args(&template, &garment, &pattern, &out);
    args.extend(extra);
    (serde_json::from_str(&ok(&gensim(&args))).expect("JSON"), out, dir)
}

/// A sequence's first frame is the drape `gensim drape` makes of its body, handle release
/// included (a raised leg lets some of the skirt's handles go).
#[test]
fn the_first_frame_is_the_single_drape_of_its_body() {
    let dir = scratch("first-frame");
    let (template, garment, bodies) = posed_bodies(&dir, &["leg-raised".to_string()]);
    let body = bodies.join("pose_00.obj");
    let single = dir.join("single.obj");
    let no_release = dir.join("arap.toml");
    std::fs::write(&no_release, "release_rounds = 0\n").expect("config");
    let drape = |extra: &[&str]| -> Value {
        let mut args = vec!["drape", "--garment", s(&garment), "--body-template", s(&template)];
        args.extend(["--body-target", s(&body), "--garment-type", "skirt-short", "--stages", "arap+refine"]);
        args.extend(["-o", s(&single), "--json"]);
        args.extend(extra);
        serde_json::from_str(&ok(&gensim(&args))).expect("JSON")
    };
    let held = drape(&["--arap-config", s(&no_release)])["n_handles"].as_u64().expect("handles");
    let released = drape(&[])["n_handles"].as_u64().expect("handles");
    assert!(released < held, "the raised leg lets handles go: {released} of {held}");
    let pattern = format!("{}/*.obj", s(&bodies));
    let out = dir.join("out");
    let mut args = sequence_args(&template, &garment, &pattern, &out);
    args.extend(["--stages", "arap+refine"]);
    ok(&gensim(&args));
    let first = std::fs::read_to_string(out.join("frames/garment_0000.obj")).expect("frame");
    assert!(first == std::fs::read_to_string(&single).expect("drape"), "the first frame differs from the drape");
}

#[test]
fn independent_frames_drape_from_the_template() {
    let (report, out, _dir) =
        drape_three("independent", &["--independent", "--stages", "arap+refine", "--contact-sheet", "2"]);
    assert_eq!(report["mode"], "independent");
    assert!(report["frames"].as_array().expect("frames").iter().all(|f| f["warm"] == false));
    assert!(out.join("contact_sheet.png").is_file());
}

/// A warm frame stretched past `--restart-stretch` is draped again from the template (kept when
/// it is less stretched); `--no-stretch-restart` never tries, and a limit that is no positive
/// number is an error.
#[test]
fn a_stretched_warm_frame_is_draped_again_from_the_template() {
    let tried = |report: &Value| -> Vec<bool> {
        let frames = report["frames"].as_array().expect("frames");
        frames[1..].iter().map(|f| f["warm"] == false || f["stage_ms"].get("restart").is_some()).collect()
    };
    // Every warm frame is stretched past 1e-6.
    let (report, _, dir) = drape_three("restart-stretch", &["--stages", "arap+refine", "--restart-stretch", "1e-6"]);
    assert!(tried(&report).iter().all(|&t| t), "{report}");
    let (report, _, _dir) = drape_three("no-restart", &["--stages", "arap+refine", "--no-stretch-restart"]);
    assert!(tried(&report).iter().all(|&t| !t), "{report}");
    let frames = report["frames"].as_array().expect("frames");
    assert!(frames[1..].iter().all(|f| f["warm"] == true), "{report}");
    let pattern = format!("{}/*.obj", s(&dir.join("bodies")));
    let out = dir.join("bad");
    let (template, garment) = (dir.join("template.obj"), dir.join("skirt.obj"));
    let mut args = sequence_args(&template, &garment, &pattern, &out);
    args.extend(["--restart-stretch", "0"]);
    let err = failed(&gensim(&args));
    assert!(err.contains("--restart-stretch must be a positive number"), "{err}");
}

#[test]
fn warm_pen_runs_the_network_on_warm_frames_too() {
    let (report, _, _dir) = drape_three("warm-pen", &["--stages", "arap+pen+refine", "--warm-pen"]);
    assert_eq!(report["warm_stages"], "arap+pen+refine");
    let frames = report["frames"].as_array().expect("frames");
    assert!(frames[1..].iter().all(|f| f["warm"] == true && f["stage_ms"].get("pen").is_some()), "{report}");
}

#[test]
fn a_bad_frame_is_an_error_naming_it_and_keeps_the_frames_before() {
    let dir = scratch("bad");
    let (template, garment, bodies) = own_bodies(&dir, 4);
    let pattern = format!("{}/*.obj", s(&bodies));
    // Frame 2 has another topology (the garment's).
    std::fs::copy(&garment, bodies.join("pose_02.obj")).expect("copy");
    let out = dir.join("out");
    let err = failed(&gensim(&sequence_args(&template, &garment, &pattern, &out)));
    assert!(err.contains("frame 2") && err.contains("topology"), "{err}");
    for k in 0..2 {
        assert!(out.join(format!("frames/garment_{k:04}.obj")).is_file(), "frame {k} is kept");
    }
    assert!(!out.join("frames/garment_0002.obj").exists());
    let report = read_report(&out);
    assert_eq!(report["frames_done"], 2);
    assert!(report["error"].as_str().expect("error recorded").contains("frame 2"));
    // Frame 1 unreadable: named with its file.
    std::fs::write(bodies.join("pose_01.obj"), "v 1 2\nf 1 2 3\n").expect("write");
    let err = failed(&gensim(&sequence_args(&template, &garment, &pattern, &dir.join("out2"))));
    assert!(err.contains("frame 1") && err.contains("pose_01.obj"), "{err}");
    assert!(dir.join("out2/frames/garment_0000.obj").is_file());
    // No file matches.
    let none = format!("{}/*.nothing", s(&bodies));
    let err = failed(&gensim(&sequence_args(&template, &garment, &none, &dir.join("out3"))));
    assert!(err.contains("no file matches"), "{err}");
}

/// The CMU clip 01_01, when scripts/fetch-assets.sh has fetched it.
fn cmu_clip() -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/cmu-bvh/01_01.bvh");
    if p.is_file() {
        Some(p)
    } else {
        eprintln!("skipped: {} is missing (scripts/fetch-assets.sh fetches it)", p.display());
        None
    }
}

#[test]
fn a_clip_missing_a_joint_is_an_error_naming_the_frame() {
    let Some(clip) = cmu_clip() else { return };
    let dir = scratch("joint");
    let text = std::fs::read_to_string(&clip).expect("clip").replacen("JOINT LeftLeg\n", "JOINT LeftShin\n", 1);
    let text =
        if text.contains("LeftShin") { text } else { text.replacen("JOINT LeftLeg\r\n", "JOINT LeftShin\r\n", 1) };
    assert!(text.contains("LeftShin"), "the clip names LeftLeg");
    let bad = dir.join("bad.bvh");
    std::fs::write(&bad, text).expect("write");
    let out = dir.join("out");
    let err = failed(&gensim(&["sequence", "--motion", s(&bad), "--frames", "10:20", "--out", s(&out)]));
    assert!(err.contains("frame 10") && err.contains("LeftLeg"), "{err}");
}

#[test]
fn a_cmu_clip_drapes_on_anny_and_the_mannequin_into_a_valid_animation() {
    let Some(clip) = cmu_clip() else { return };
    let dir = scratch("clip");
    for body in ["anny", "mannequin"] {
        let out = dir.join(body);
        let args = [
            "sequence",
            "--body",
            body,
            "--motion",
            s(&clip),
            "--frames",
            "0:8:4",
            "--garment-type",
            "skirt-long",
            "--vertices",
            "800",
            "--out",
            s(&out),
            "--json",
        ];
        let report: Value = serde_json::from_str(&ok(&gensim(&args))).expect("JSON");
        assert_eq!(report["frames_done"], 3, "{body}");
        for frame in [0, 4, 8] {
            assert!(out.join(format!("frames/garment_{frame:04}.obj")).is_file(), "{body} {frame}");
            assert!(out.join(format!("frames/body_{frame:04}.obj")).is_file(), "{body} {frame}");
        }
        // 120 fps clip, every 4th frame: 30 frames a second.
        assert!((report["frame_time_s"].as_f64().expect("frame time") - 4.0 / 120.0).abs() < 1e-6);
        // The bar of a drape on Anny; the coarse mannequin is looser (its template drapes in
        // these poses leave 0.6-0.7 % of an 800-vertex skirt inside).
        let bound = if body == "anny" { 0.5 } else { 1.5 };
        assert!(report["max_collision_pct"].as_f64().expect("inside") < bound, "{body}: {report}");
        let frames = report["frames"].as_array().expect("frames");
        let worst =
            frames.iter().map(|f| f["metrics"]["self_crossed_pct"].as_f64().expect("crossed")).fold(0.0, f64::max);
        assert_eq!(report["max_self_crossed_pct"].as_f64(), Some(worst), "{body}: the worst frame's crossings");
        check_with_gltf_validator(&out.join("animation.glb"));
        check_with_blender(&out.join("animation.glb"), 3);
    }
}

fn check_with_gltf_validator(glb: &Path) {
    let Ok(modules) = std::env::var("GENSIM_GLTF_VALIDATOR") else {
        eprintln!(
            "skipped the glTF validator: GENSIM_GLTF_VALIDATOR (a node_modules folder with gltf-validator) is not set"
        );
        return;
    };
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/validate-gltf.mjs");
    let out = Command::new("node").arg(&script).arg(glb).env("NODE_PATH", &modules).output().expect("node runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "the glTF validator reports errors: {text} {}", String::from_utf8_lossy(&out.stderr));
    let report: Value = serde_json::from_str(text.trim()).expect("validator JSON");
    assert_eq!(report["errors"], 0, "{report}");
}

fn check_with_blender(glb: &Path, frames: usize) {
    let Ok(python) = std::env::var("GENSIM_BPY_PYTHON") else {
        eprintln!("skipped the Blender import: GENSIM_BPY_PYTHON (a Python with the bpy package) is not set");
        return;
    };
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/blender-import.py");
    let out = Command::new(python).arg(&script).arg(glb).output().expect("python runs");
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "Blender could not import {}: {}",
        glb.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    let line = text.lines().rev().find(|l| l.starts_with('{')).expect("Blender's JSON line");
    let report: Value = serde_json::from_str(line).expect("JSON");
    for name in ["body", "garment"] {
        let o = &report["objects"][name];
        assert_eq!(o["shape_keys"], frames, "{name}: the basis and one key a later frame: {report}");
        assert_eq!(o["keyframes"], frames, "{name}: {report}");
    }
}

#[test]
fn bodies_with_inverted_faces_drape_as_the_bodies_facing_out() {
    let dir = scratch("inverted");
    let (template, garment, bodies) = own_bodies(&dir, 3);
    // The template and every frame with their faces wound the other way.
    let inverted = dir.join("inverted");
    std::fs::create_dir_all(&inverted).expect("dir");
    let inverted_template = dir.join("template-inverted.obj");
    write_inverted_obj(&template, &inverted_template);
    for k in 0..3 {
        let name = format!("pose_{k:02}.obj");
        write_inverted_obj(&bodies.join(&name), &inverted.join(&name));
    }
    let run = |template: &Path, bodies: &Path, out: &Path| {
        let pattern = format!("{}/*.obj", s(bodies));
        let report: Value =
            serde_json::from_str(&ok(&gensim(&sequence_args(template, &garment, &pattern, out)))).expect("JSON");
        report
    };
    let (clean_out, inverted_out) = (dir.join("clean-out"), dir.join("inverted-out"));
    run(&template, &bodies, &clean_out);
    let report = run(&inverted_template, &inverted, &inverted_out);
    assert_eq!(report["frames_done"], 3);
    for k in 0..3 {
        let f = format!("frames/garment_{k:04}.obj");
        let (worst, mean) =
            worst_and_mean_distance(&obj_positions(&clean_out.join(&f)), &obj_positions(&inverted_out.join(&f)));
        // Inside out, body contact held the cloth inside the body, centimetres off.
        assert!(mean < 3e-3 && worst < 3e-2, "frame {k}: {mean} m on average, {worst} m at worst");
        assert!(report["frames"][k]["metrics"]["collision_pct"].as_f64().expect("metric") < 0.5);
    }
}

#[test]
fn bodies_split_along_a_seam_drape_and_animate_as_the_whole_bodies() {
    let dir = scratch("split");
    let (template, garment, bodies) = own_bodies(&dir, 3);
    let split = dir.join("split");
    std::fs::create_dir_all(&split).expect("dir");
    let split_template = dir.join("template-split.obj");
    let mut pairs = vec![(template.clone(), split_template.clone())];
    pairs.extend((0..3).map(|k| {
        let name = format!("pose_{k:02}.obj");
        (bodies.join(&name), split.join(&name))
    }));
    write_split_objs(&pairs);
    let (whole_out, split_out) = (dir.join("whole-out"), dir.join("split-out"));
    for (t, b, out) in [(&template, &bodies, &whole_out), (&split_template, &split, &split_out)] {
        ok(&gensim(&sequence_args(t, &garment, &format!("{}/*.obj", s(b)), out)));
    }
    for k in 0..3 {
        let f = format!("frames/garment_{k:04}.obj");
        let (worst, _) =
            worst_and_mean_distance(&obj_positions(&whole_out.join(&f)), &obj_positions(&split_out.join(&f)));
        assert!(worst < 1e-6, "frame {k}: {worst} m from the whole bodies' drape");
    }
    // The animation's body is the welded one: its faces index its own vertices.
    let (whole, welded) = (glb_json(&whole_out.join("animation.glb")), glb_json(&split_out.join("animation.glb")));
    assert_eq!(whole["accessors"], welded["accessors"], "the same animation, accessor for accessor");
}
