use std::io::{BufRead, BufReader, Write};
use std::path::Path;

use crate::{MeshError, TriMesh, Vec3};

/// Reads a Wavefront OBJ file: positions, faces (polygons are fan-triangulated; a triangle that
/// repeats a vertex is left out) and UVs. All objects in the file are merged into one mesh.
/// Normals and materials are ignored.
pub fn read_obj(path: &Path) -> Result<TriMesh, MeshError> {
    let file = std::fs::File::open(path).map_err(|source| MeshError::Io { path: path.to_path_buf(), source })?;
    parse_obj(&mut BufReader::new(file)).map_err(|e| match e {
        MeshError::MalformedObj { reason, .. } => MeshError::MalformedObj { path: Some(path.to_path_buf()), reason },
        // Validation errors (NaN, bad or repeated indices, empty) name the file too.
        other => MeshError::InFile { path: path.to_path_buf(), error: Box::new(other) },
    })
}

/// Parses OBJ text from a reader; see [`read_obj`].
///
/// Own parser rather than tobj: tobj renumbers positions by first use in the faces, which would
/// break the vertex correspondence between a template and a target body, and pin indices.
/// Here vertex `i` of the file is vertex `i` of the mesh. Supports `v`, `vt`, `f` with
/// `v`, `v/vt`, `v//vn`, `v/vt/vn` corners, negative (relative) indices, polygons (fan
/// triangulation); other statements (`vn`, `o`, `g`, `s`, `usemtl`, `mtllib`, `l`, `p`) are skipped.
pub fn parse_obj(reader: &mut impl BufRead) -> Result<TriMesh, MeshError> {
    let bad =
        |line: usize, reason: String| MeshError::MalformedObj { path: None, reason: format!("line {line}: {reason}") };
    let mut mesh = TriMesh { positions: Vec::new(), faces: Vec::new(), uvs: Vec::new(), uv_faces: Vec::new() };
    let mut face_uvs: Vec<Option<[u32; 3]>> = Vec::new();
    let mut bytes = Vec::new();
    reader.read_to_end(&mut bytes).map_err(|e| MeshError::MalformedObj { path: None, reason: e.to_string() })?;
    // Not text: name the line (counted from 1) where the first invalid byte sits.
    let text = String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let line = 1 + e.as_bytes()[..at].iter().filter(|&&b| b == b'\n').count();
        bad(line, "not UTF-8 text (a binary file?)".into())
    })?;
    for (n, raw) in text.lines().enumerate() {
        let line_no = n + 1;
        let line = raw.split('#').next().unwrap_or("").trim();
        let mut it = line.split_whitespace();
        match it.next() {
            Some("v") => {
                let c: Vec<f64> = it
                    .take(3)
                    .map(|t| t.parse::<f64>())
                    .collect::<Result<_, _>>()
                    .map_err(|e| bad(line_no, format!("bad vertex coordinate ({e})")))?;
                if c.len() != 3 {
                    return Err(bad(line_no, "a vertex needs three coordinates".into()));
                }
                mesh.positions.push(Vec3::new(c[0], c[1], c[2]));
            }
            Some("vt") => {
                let c: Vec<f64> = it
                    .take(2)
                    .map(|t| t.parse::<f64>())
                    .collect::<Result<_, _>>()
                    .map_err(|e| bad(line_no, format!("bad texture coordinate ({e})")))?;
                if c.is_empty() {
                    return Err(bad(line_no, "a texture coordinate needs u (and v)".into()));
                }
                mesh.uvs.push([c[0], c.get(1).copied().unwrap_or(0.0)]);
            }
            Some("f") => {
                let mut corners: Vec<(u32, Option<u32>)> = Vec::new();
                for tok in it {
                    let mut parts = tok.split('/');
                    let resolve = |s: &str, count: usize, what: &str| -> Result<u32, MeshError> {
                        let i: i64 = s.parse().map_err(|_| bad(line_no, format!("bad {what} index '{s}'")))?;
                        let idx = if i > 0 {
                            i - 1
                        } else if i < 0 {
                            count as i64 + i
                        } else {
                            -1
                        };
                        if idx < 0 || idx >= count as i64 {
                            return Err(bad(line_no, format!("{what} index {i} is out of range (1..={count})")));
                        }
                        Ok(idx as u32)
                    };
                    let v = resolve(parts.next().unwrap_or(""), mesh.positions.len(), "vertex")?;
                    let t = match parts.next() {
                        Some(t) if !t.is_empty() => Some(resolve(t, mesh.uvs.len(), "texture")?),
                        _ => None,
                    };
                    corners.push((v, t));
                }
                if corners.len() < 3 {
                    return Err(bad(line_no, format!("a face needs at least 3 corners, got {}", corners.len())));
                }
                for k in 1..corners.len() - 1 {
                    let tri = [corners[0], corners[k], corners[k + 1]];
                    let [a, b, c] = tri.map(|c| c.0);
                    // A triangle that repeats a vertex covers nothing (exporters write a triangle
                    // as the quad `a b c c`): left out, as it adds no surface.
                    if a == b || b == c || a == c {
                        continue;
                    }
                    mesh.faces.push([a, b, c]);
                    face_uvs.push(match tri.map(|c| c.1) {
                        [Some(a), Some(b), Some(c)] => Some([a, b, c]),
                        _ => None,
                    });
                }
            }
            Some("vn" | "o" | "g" | "s" | "usemtl" | "mtllib" | "l" | "p" | "vp") | None => {}
            Some(other) => return Err(bad(line_no, format!("unknown statement '{other}'"))),
        }
    }
    // UVs are kept only when every face has them.
    if !face_uvs.is_empty() && face_uvs.iter().all(Option::is_some) {
        mesh.uv_faces = face_uvs.into_iter().flatten().collect();
    } else {
        mesh.uvs.clear();
    }
    mesh.validate()?;
    Ok(mesh)
}

/// Writes a mesh as OBJ (positions, UVs when present, 1-based faces). The file is written to a
/// temporary name first and renamed, so a failed write never leaves half a file behind.
pub fn write_obj(mesh: &TriMesh, path: &Path) -> Result<(), MeshError> {
    let io = |source| MeshError::Io { path: path.to_path_buf(), source };
    let tmp = path.with_extension("obj.tmp");
    {
        let file = std::fs::File::create(&tmp).map_err(io)?;
        let mut w = std::io::BufWriter::new(file);
        write_obj_to(mesh, &mut w).map_err(io)?;
        w.flush().map_err(io)?;
    }
    std::fs::rename(&tmp, path).map_err(io)
}

/// Writes OBJ text to any writer; see [`write_obj`].
pub fn write_obj_to(mesh: &TriMesh, w: &mut impl Write) -> std::io::Result<()> {
    writeln!(w, "# gensim-rs: {} vertices, {} faces", mesh.n_vertices(), mesh.n_faces())?;
    let mut line = Vec::with_capacity(64);
    for p in &mesh.positions {
        // 9 decimals of a metre = a nanometre: enough for round trips of real meshes.
        line.clear();
        line.push(b'v');
        for c in [p.x, p.y, p.z] {
            line.push(b' ');
            push_fixed9(&mut line, c);
        }
        line.push(b'\n');
        w.write_all(&line)?;
    }
    let with_uv = !mesh.uv_faces.is_empty();
    if with_uv {
        for t in &mesh.uvs {
            writeln!(w, "vt {:.6} {:.6}", t[0], t[1])?;
        }
    }
    let mut int = itoa::Buffer::new();
    for (k, f) in mesh.faces.iter().enumerate() {
        line.clear();
        line.push(b'f');
        for c in 0..3 {
            line.push(b' ');
            line.extend_from_slice(int.format(f[c] as u64 + 1).as_bytes());
            if with_uv {
                line.push(b'/');
                line.extend_from_slice(int.format(mesh.uv_faces[k][c] as u64 + 1).as_bytes());
            }
        }
        line.push(b'\n');
        w.write_all(&line)?;
    }
    Ok(())
}

/// Appends `x` with 9 decimals, as `{:.9}` writes it (up to the last decimal's rounding, which
/// goes through `x · 10⁹` here: half away from zero, and off by one in rare ties).
fn push_fixed9(out: &mut Vec<u8>, x: f64) {
    const SCALE: f64 = 1e9;
    let scaled = (x.abs() * SCALE).round();
    if !(scaled < 9e18) {
        out.extend_from_slice(format!("{x:.9}").as_bytes());
        return;
    }
    let n = scaled as u64;
    if x.is_sign_negative() {
        out.push(b'-');
    }
    let mut int = itoa::Buffer::new();
    out.extend_from_slice(int.format(n / 1_000_000_000).as_bytes());
    out.push(b'.');
    let frac = n % 1_000_000_000;
    let digits = int.format(frac).as_bytes();
    out.extend(std::iter::repeat_n(b'0', 9 - digits.len()));
    out.extend_from_slice(digits);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(s: &str) -> Result<TriMesh, MeshError> {
        parse_obj(&mut s.as_bytes())
    }

    #[test]
    fn coordinates_are_written_as_with_nine_decimals() {
        let values =
            [0.0, -0.0, 1.0, -1.5, 0.123456789, -2.000000001, 1e-12, -3e-10, 0.9999999996, 123.25, 1e30, f64::NAN];
        for x in values {
            let mut out = Vec::new();
            push_fixed9(&mut out, x);
            assert_eq!(String::from_utf8(out).expect("ascii"), format!("{x:.9}"), "{x}");
        }
        // Any coordinate: the same text, or its last decimal one off.
        let mut state = 0x2545f4914f6cdd1du64;
        let mut differ = 0;
        for _ in 0..100_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let x = (state >> 11) as f64 / (1u64 << 53) as f64 * 4.0 - 2.0;
            let mut out = Vec::new();
            push_fixed9(&mut out, x);
            let ours = String::from_utf8(out).expect("ascii");
            let std = format!("{x:.9}");
            if ours != std {
                differ += 1;
                let (a, b): (f64, f64) = (ours.parse().expect("number"), std.parse().expect("number"));
                assert!((a - b).abs() < 1.5e-9, "{ours} against {std}");
            }
        }
        assert!(differ < 10, "{differ} of 100000 differ");
    }

    #[test]
    fn quad_is_triangulated_with_uvs() {
        let m = parse("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3 4/4\n")
            .expect("valid quad");
        assert_eq!(m.n_faces(), 2);
        assert_eq!(m.uv_faces.len(), 2);
        assert_eq!(m.uvs.len(), 4);
    }

    #[test]
    fn triangles_that_repeat_a_vertex_are_left_out_and_the_uvs_stay_aligned() {
        // A triangle written as the quad `1 2 3 3` (fans to 1 2 3 and 1 3 3), a lone collapsed
        // face, and a real quad.
        let text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\n\
                    f 1/1 2/2 3/3 3/3\nf 2/2 2/2 4/4\nf 2/2 4/4 3/3 1/1\n";
        let m = parse(text).expect("parses");
        assert_eq!(m.faces, vec![[0, 1, 2], [1, 3, 2], [1, 2, 0]]);
        assert_eq!(m.uv_faces, vec![[0, 1, 2], [1, 3, 2], [1, 2, 0]]);
        assert_eq!(m.positions.len(), 4, "vertices are kept, in file order");
    }

    #[test]
    fn malformed_files_are_errors() {
        // (input, what must be reported)
        type Expect = fn(&MeshError) -> bool;
        let cases: &[(&str, Expect)] = &[
            ("", |e| matches!(e, MeshError::NoVertices)),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\n", |e| matches!(e, MeshError::NoFaces)),
            ("v 0 0 0\nv 1 0 0\nf 1 2\n", |e| matches!(e, MeshError::MalformedObj { .. })),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nbogus 1\n", |e| matches!(e, MeshError::MalformedObj { .. })),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n", |e| {
                matches!(e, MeshError::MalformedObj { .. } | MeshError::IndexOutOfRange { .. })
            }),
            ("v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n", |e| matches!(e, MeshError::NonFinite { vertex: 2, .. })),
            // Its one face repeats a vertex and is left out: nothing is left.
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2\n", |e| matches!(e, MeshError::NoFaces)),
            ("v 0 zero 0\nf 1 2 3\n", |e| matches!(e, MeshError::MalformedObj { .. })),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", |e| matches!(e, MeshError::MalformedObj { .. })),
        ];
        for (text, expected) in cases {
            match parse(text) {
                Ok(_) => panic!("accepted malformed OBJ {text:?}"),
                Err(e) => assert!(expected(&e), "{text:?} gave {e}"),
            }
        }
    }

    #[test]
    fn round_trip_keeps_positions_faces_and_uvs() {
        let src =
            "v 0 0 0\nv 1 0 0\nv 1 1 0.5\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nf 1/1 2/2 3/3\nf 1/1 3/3 4/4\n";
        let a = parse(src).expect("valid");
        let mut buf = Vec::new();
        write_obj_to(&a, &mut buf).expect("write to memory");
        let b = parse_obj(&mut buf.as_slice()).expect("re-read");
        assert_eq!(a.faces, b.faces);
        assert_eq!(a.uv_faces, b.uv_faces);
        for (p, q) in a.positions.iter().zip(&b.positions) {
            assert!((p - q).norm() < 1e-9);
        }
    }

    #[test]
    fn vertex_order_is_kept_and_negative_indices_work() {
        let m = parse("v 0 0 0\nv 5 5 5\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\n").expect("valid");
        assert_eq!(m.n_vertices(), 4);
        assert_eq!(m.faces, vec![[1, 2, 3]]);
        assert_eq!(m.positions[1], Vec3::new(5.0, 5.0, 5.0));
    }

    #[test]
    fn missing_file_is_io_error() {
        assert!(matches!(read_obj(Path::new("/nonexistent/x.obj")), Err(MeshError::Io { .. })));
        // A file that parses but fails validation: the message names the file and the fault.
        let path = std::env::temp_dir().join(format!("gensim-nan-{}.obj", std::process::id()));
        std::fs::write(&path, "v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n").expect("temp file");
        let e = read_obj(&path).expect_err("NaN vertex");
        let _ = std::fs::remove_file(&path);
        assert!(
            matches!(&e, MeshError::InFile { error, .. } if matches!(**error, MeshError::NonFinite { vertex: 2, .. }))
        );
        let text = e.to_string();
        assert!(text.contains("gensim-nan-") && text.contains("non-finite"), "{text}");
    }
}
