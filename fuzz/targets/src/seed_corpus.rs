use std::io::Write;
use std::path::Path;

use gensim_mesh::{TriMesh, Vec3, write_obj_to};
use gensim_scene::{FabricLibrary, GarmentType, Mannequin, Scene, SceneConfig, build_garment};

/// A BVH clip of our own: a root and one leg, two frames.
const TOY_BVH: &str = "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition \
Zrotation Xrotation Yrotation\n  JOINT LeftUpLeg\n  {\n    OFFSET 0.1 0 0\n    CHANNELS 3 Zrotation Xrotation \
Yrotation\n    End Site\n    {\n      OFFSET 0 -0.4 0\n    }\n  }\n}\nMOTION\nFrames: 2\nFrame Time: 0.0083333\n\
0 0.9 0 0 0 0 0 0 0\n0 0.9 0 10 20 30 5 0 0\n";

/// An OBJ with the features a user's export has: comments, normals, UVs, a quad, negative indices.
const FEATURE_OBJ: &str = "# exported\no cloth\nv 0 1 0\nv 0.1 1 0\nv 0.1 1.1 0\nv 0 1.1 0\nvt 0 0\nvt 1 0\n\
vt 1 1\nvt 0 1\nvn 0 0 1\ns off\nf 1/1/1 2/2/1 3/3/1 4/4/1\nf -4 -2 -1\n";

fn put(dir: &Path, target: &str, name: &str, bytes: &[u8]) -> std::io::Result<()> {
    let d = dir.join(target);
    std::fs::create_dir_all(&d)?;
    std::fs::write(d.join(name), bytes)
}

fn obj_bytes(mesh: &TriMesh) -> Vec<u8> {
    let mut out = Vec::new();
    let _ = write_obj_to(mesh, &mut out);
    out
}

/// Writes the seed corpus of every target into `dir/<target>/`: small valid inputs of each
/// kind, made here (a coarse mannequin scene, a tiny network in both formats, a synthetic
/// wheel) or taken from `configs/`, so that none is a downloaded file. With `assets`, the CMU
/// clips found there are added, cut to three frames.
pub fn write_seed_corpus(dir: &Path, assets: Option<&Path>) -> Result<(), String> {
    let io = |e: std::io::Error| e.to_string();
    let fabrics = FabricLibrary::embedded();

    // A coarse scene (body, posed body, short skirt) gives the OBJ seed; a tiny one (a box body,
    // a band of 16 vertices) the scene folder's, so that the fuzzer runs it thousands of times
    // a second.
    let m = Mannequin::build(0.05).map_err(|e| e.to_string())?;
    let garment = build_garment(GarmentType::SkirtShort, 300, &m.shape, &m.mesh).map_err(|e| e.to_string())?;
    put(dir, "obj", "garment.obj", &obj_bytes(&garment.mesh)).map_err(io)?;
    put(dir, "obj", "features.obj", FEATURE_OBJ.as_bytes()).map_err(io)?;
    let scene = tiny_scene(&fabrics)?;
    let mut config = scene.config.clone();
    config.pins = Some(scene.pins.clone());
    let toml = toml_text(&config)?;
    let mut packed = Vec::new();
    for (k, part) in
        [toml.into_bytes(), obj_bytes(&scene.body_template), obj_bytes(&scene.body_target), obj_bytes(&scene.garment)]
            .iter()
            .enumerate()
    {
        if k > 0 {
            packed.push(0);
        }
        packed.extend_from_slice(part);
    }
    put(dir, "scene_folder", "band.scene", &packed).map_err(io)?;

    put(dir, "bvh", "toy.bvh", TOY_BVH.as_bytes()).map_err(io)?;
    if let Some(assets) = assets
        && let Ok(entries) = std::fs::read_dir(assets.join("cmu-bvh"))
    {
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if name.ends_with(".bvh")
                && let Ok(text) = std::fs::read_to_string(e.path())
            {
                put(dir, "bvh", &name, cut_bvh(&text, 3).as_bytes()).map_err(io)?;
            }
        }
    }

    for (target, name, text) in [
        ("train_config", "smoke.toml", include_str!("../../../configs/smoke.toml")),
        ("train_config", "train.toml", include_str!("../../../configs/train.toml")),
        ("eval_config", "eval.toml", include_str!("../../../configs/eval.toml")),
        ("arap_config", "arap.toml", include_str!("../../../configs/arap.toml")),
        ("fabrics", "fabrics.toml", include_str!("../../../configs/fabrics.toml")),
        ("pins", "pins.txt", "# waistband\n0\n1\n2  # front\n\n17\n"),
    ] {
        put(dir, target, name, text.as_bytes()).map_err(io)?;
    }

    // A tiny network in both formats.
    let pen = gensim_pen::PenConfig {
        latent: 4,
        message_steps: 1,
        point_features: 4,
        garment_centres: 4,
        body_centres: 4,
        group_size: 2,
        ..Default::default()
    };
    let model = pen.init(&gensim_tensor::cpu_device());
    for (name, format) in
        [("tiny.bpk", gensim_pen::ModelFormat::Burnpack), ("tiny.safetensors", gensim_pen::ModelFormat::Safetensors)]
    {
        let d = dir.join("model_file");
        std::fs::create_dir_all(&d).map_err(io)?;
        gensim_pen::save_model(&model, &pen, &d.join(name), format).map_err(|e| e.to_string())?;
    }

    put(dir, "anny_wheel", "tiny.whl", &tiny_wheel()?).map_err(io)?;
    Ok(())
}

/// A box body 1.7 m tall, the same box moved 1 cm as the target, and a band around its middle
/// pinned along its top ring.
fn tiny_scene(fabrics: &FabricLibrary) -> Result<Scene, String> {
    let err = |e: &dyn std::fmt::Display| e.to_string();
    let mut corners = Vec::new();
    for i in 0..8 {
        let (x, y, z) = (i & 1, (i >> 1) & 1, (i >> 2) & 1);
        corners.push(Vec3::new(if x == 1 { 0.2 } else { -0.2 }, 1.7 * y as f64, if z == 1 { 0.15 } else { -0.15 }));
    }
    let faces = vec![
        [0, 1, 3],
        [0, 3, 2],
        [4, 6, 7],
        [4, 7, 5],
        [0, 4, 5],
        [0, 5, 1],
        [2, 3, 7],
        [2, 7, 6],
        [0, 2, 6],
        [0, 6, 4],
        [1, 5, 7],
        [1, 7, 3],
    ];
    let body = TriMesh::new(corners, faces).map_err(|e| err(&e))?;
    let target = body
        .with_positions(body.positions.iter().map(|p| p + Vec3::new(0.01, 0.0, 0.0)).collect())
        .map_err(|e| err(&e))?;
    let n = 8u32;
    let mut ring = Vec::new();
    for y in [1.2, 1.0] {
        for k in 0..n {
            let a = std::f64::consts::TAU * f64::from(k) / f64::from(n);
            ring.push(Vec3::new(0.3 * a.cos(), y, 0.25 * a.sin()));
        }
    }
    let mut band = Vec::new();
    for k in 0..n {
        let (a, b) = (k, (k + 1) % n);
        band.push([a, b, n + b]);
        band.push([a, n + b, n + a]);
    }
    let garment = TriMesh::new(ring, band).map_err(|e| err(&e))?;
    let config = SceneConfig {
        garment_type: GarmentType::SkirtShort,
        fabric: "cotton".into(),
        pins: Some((0..n).collect()),
        generated_by: None,
    };
    Scene::new(config, body, target, garment, fabrics, None).map_err(|e| err(&e))
}

fn toml_text(config: &SceneConfig) -> Result<String, String> {
    toml::to_string(config).map_err(|e| e.to_string())
}

/// The header of a BVH clip and its first `frames` frames.
fn cut_bvh(text: &str, frames: usize) -> String {
    let mut out = String::new();
    let mut in_motion = false;
    let mut kept = 0;
    for line in text.lines() {
        let t = line.trim_start();
        if in_motion && !t.starts_with("Frame") {
            if kept == frames {
                break;
            }
            kept += 1;
        }
        if t.starts_with("Frames:") {
            out.push_str(&format!("Frames: {frames}\n"));
            continue;
        }
        if t.starts_with("Frame Time:") {
            in_motion = true;
        }
        out.push_str(line);
        out.push('\n');
    }
    out
}

/// A wheel of the entries the Anny reader needs, with a six-vertex body, one bone and one
/// offset per shape target: stored uncompressed, so that mutations reach the parsers.
fn tiny_wheel() -> Result<Vec<u8>, String> {
    let data = "anny/data/mpfb2";
    let obj = "v 0 5 0\nv 0 15 0\nv 5 10 0\nv -5 10 0\nv 0 10 5\nv 0 10 -5\nv 0 6 0\nv 0 7 0\nv 0 13 0\nv 0 14 0\n\
f 1 3 5\nf 3 2 5\nf 2 4 5\nf 4 1 5\nf 3 1 6\nf 2 3 6\nf 4 2 6\nf 1 4 6\n";
    let groups = r#"{"body": [[0, 5]], "joint-hips": [[6, 7]], "joint-spine": [[8, 9]]}"#;
    let rig = r#"{"Hips": {"head": {"cube_name": "joint-hips", "strategy": "CUBE"}, "tail": {"cube_name": "joint-spine", "strategy": "CUBE"}, "parent": ""}}"#;
    let weights = r#"{"weights": {"Hips": [[0, 1.0], [1, 1.0], [2, 1.0], [3, 1.0], [4, 1.0], [5, 1.0]]}}"#;
    let mut entries: Vec<(String, Vec<u8>)> = vec![
        (format!("{data}/3dobjs/base.obj"), obj.into()),
        (format!("{data}/mesh_metadata/basemesh_vertex_groups.json"), groups.into()),
        (format!("{data}/rigs/standard/rig.{}.json", gensim_import::ANNY_RIG), rig.into()),
        (format!("{data}/rigs/standard/weights.{}.json", gensim_import::ANNY_RIG), weights.into()),
    ];
    let targets = gensim_import::Phenotype::default().target_weights().map_err(|e| e.to_string())?;
    for (name, _) in targets {
        let mut gz = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
        gz.write_all(b"# one offset\n4 0.1 0 0\n").map_err(|e| e.to_string())?;
        entries.push((format!("{data}/targets/macrodetails/{name}"), gz.finish().map_err(|e| e.to_string())?));
    }
    let mut zip = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default().compression_method(zip::CompressionMethod::Stored);
    for (name, bytes) in entries {
        zip.start_file(name, options).map_err(|e| e.to_string())?;
        zip.write_all(&bytes).map_err(|e| e.to_string())?;
    }
    Ok(zip.finish().map_err(|e| e.to_string())?.into_inner())
}
