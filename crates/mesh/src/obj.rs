use std::io::{BufRead, BufReader, Write};
use std::path::Path;

use crate::{MeshError, TriMesh, Vec3};

/// Reads a Wavefront OBJ file: positions, faces (polygons are fan-triangulated by tobj) and UVs.
/// All objects in the file are merged into one mesh. Normals and materials are ignored.
pub fn read_obj(path: &Path) -> Result<TriMesh, MeshError> {
    let file = std::fs::File::open(path).map_err(|source| MeshError::Io { path: path.to_path_buf(), source })?;
    parse_obj(&mut BufReader::new(file)).map_err(|e| match e {
        MeshError::MalformedObj { reason, .. } => MeshError::MalformedObj { path: Some(path.to_path_buf()), reason },
        other => other,
    })
}

/// Parses OBJ text from a reader; see [`read_obj`].
pub fn parse_obj(reader: &mut impl BufRead) -> Result<TriMesh, MeshError> {
    let options = tobj::LoadOptions { triangulate: true, single_index: false, ignore_points: true, ignore_lines: true };
    let (models, _) = tobj::load_obj_buf(reader, &options, |_| Err(tobj::LoadError::OpenFileFailed))
        .map_err(|e| MeshError::MalformedObj { path: None, reason: e.to_string() })?;
    let mut mesh = TriMesh { positions: Vec::new(), faces: Vec::new(), uvs: Vec::new(), uv_faces: Vec::new() };
    let mut any_uv = false;
    let mut all_uv = true;
    for model in &models {
        let m = &model.mesh;
        if m.positions.len() % 3 != 0 || m.indices.len() % 3 != 0 {
            return Err(MeshError::MalformedObj { path: None, reason: "truncated position or face data".into() });
        }
        let v0 = mesh.positions.len() as u32;
        let t0 = mesh.uvs.len() as u32;
        mesh.positions.extend(m.positions.chunks_exact(3).map(|c| Vec3::new(c[0], c[1], c[2])));
        mesh.uvs.extend(m.texcoords.chunks_exact(2).map(|c| [c[0], c[1]]));
        let has_uv = !m.texcoord_indices.is_empty() && m.texcoord_indices.len() == m.indices.len();
        any_uv |= has_uv;
        all_uv &= has_uv || m.indices.is_empty();
        for (k, f) in m.indices.chunks_exact(3).enumerate() {
            mesh.faces.push([f[0] + v0, f[1] + v0, f[2] + v0]);
            if has_uv {
                let t = &m.texcoord_indices[3 * k..3 * k + 3];
                mesh.uv_faces.push([t[0] + t0, t[1] + t0, t[2] + t0]);
            }
        }
    }
    if any_uv && !all_uv {
        // Some objects carry UVs and some do not: keep the geometry, drop the partial UVs.
        mesh.uvs.clear();
        mesh.uv_faces.clear();
    }
    if !any_uv {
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
    for p in &mesh.positions {
        // 9 significant decimals of a metre = a nanometre: enough for round trips of real meshes.
        writeln!(w, "v {:.9} {:.9} {:.9}", p.x, p.y, p.z)?;
    }
    let with_uv = !mesh.uv_faces.is_empty();
    if with_uv {
        for t in &mesh.uvs {
            writeln!(w, "vt {:.6} {:.6}", t[0], t[1])?;
        }
    }
    for (k, f) in mesh.faces.iter().enumerate() {
        if with_uv {
            let t = mesh.uv_faces[k];
            writeln!(w, "f {}/{} {}/{} {}/{}", f[0] + 1, t[0] + 1, f[1] + 1, t[1] + 1, f[2] + 1, t[2] + 1)?;
        } else {
            writeln!(w, "f {} {} {}", f[0] + 1, f[1] + 1, f[2] + 1)?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(s: &str) -> Result<TriMesh, MeshError> {
        parse_obj(&mut s.as_bytes())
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
    fn malformed_files_are_errors() {
        // (input, what must be reported)
        let cases: &[(&str, fn(&MeshError) -> bool)] = &[
            ("", |e| matches!(e, MeshError::NoVertices)),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\n", |e| matches!(e, MeshError::NoFaces | MeshError::NoVertices)),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n", |e| {
                matches!(e, MeshError::MalformedObj { .. } | MeshError::IndexOutOfRange { .. })
            }),
            ("v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n", |e| matches!(e, MeshError::NonFinite { vertex: 2, .. })),
            ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2\n", |e| matches!(e, MeshError::RepeatedVertexInFace { .. })),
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
    fn missing_file_is_io_error() {
        assert!(matches!(read_obj(Path::new("/nonexistent/x.obj")), Err(MeshError::Io { .. })));
    }
}
