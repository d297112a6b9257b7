use crate::Outcome;

/// An OBJ file (bodies and garments): parsed and validated; an accepted mesh must write and
/// read back to the same mesh.
pub fn obj(data: &[u8]) -> Outcome {
    let mesh = match gensim_mesh::parse_obj(&mut &data[..]) {
        Ok(m) => m,
        Err(e) => return Outcome::Refused(e.to_string()),
    };
    let mut text = Vec::new();
    if gensim_mesh::write_obj_to(&mesh, &mut text).is_err() {
        return Outcome::Refused("could not write the mesh back".into());
    }
    match gensim_mesh::parse_obj(&mut &text[..]) {
        Ok(back) => {
            assert_eq!(back.faces, mesh.faces, "faces changed on a write and read");
            assert_eq!(back.n_vertices(), mesh.n_vertices(), "vertex count changed on a write and read");
            Outcome::Accepted
        }
        Err(e) => panic!("an accepted mesh did not read back: {e}"),
    }
}
