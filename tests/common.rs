//! Meshes and scenes shared by the property tests: several kinds of surface (closed sphere,
//! open tube, the mannequin, garment templates) so each property is checked on more than one.

use gensim_mesh::{TriMesh, Vec3};
use gensim_scene::{GarmentType, Mannequin, build_garment};

/// Subdivided octahedron projected on a sphere of radius `r` (closed, outward).
pub fn sphere(r: f64, subdivisions: usize) -> TriMesh {
    let mut pos = vec![Vec3::x(), -Vec3::x(), Vec3::y(), -Vec3::y(), Vec3::z(), -Vec3::z()];
    let mut faces: Vec<[u32; 3]> =
        vec![[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]];
    for _ in 0..subdivisions {
        let mut mid = std::collections::HashMap::new();
        let mut next = Vec::new();
        for t in &faces {
            let m: [u32; 3] = std::array::from_fn(|k| {
                let (a, b) = (t[k], t[(k + 1) % 3]);
                *mid.entry((a.min(b), a.max(b))).or_insert_with(|| {
                    pos.push((pos[a as usize] + pos[b as usize]).normalize());
                    (pos.len() - 1) as u32
                })
            });
            next.extend([[t[0], m[0], m[2]], [m[0], t[1], m[1]], [m[2], m[1], t[2]], [m[0], m[1], m[2]]]);
        }
        faces = next;
    }
    TriMesh::new(pos.into_iter().map(|p| p * r).collect(), faces).expect("valid sphere")
}

/// An open cylinder (tube) around the y axis: `rings` × `segments` vertices, slightly irregular.
pub fn tube(radius: f64, height: f64, rings: usize, segments: usize) -> TriMesh {
    let mut pos = Vec::new();
    for i in 0..rings {
        for j in 0..segments {
            let a = 2.0 * std::f64::consts::PI * (j as f64 + 0.5 * (i % 2) as f64) / segments as f64;
            let wobble = 1.0 + 0.05 * (3.0 * a).sin();
            pos.push(Vec3::new(radius * wobble * a.cos(), height * i as f64 / (rings - 1) as f64, radius * a.sin()));
        }
    }
    let mut faces = Vec::new();
    for i in 0..rings - 1 {
        for j in 0..segments {
            let (a, b) = ((i * segments + j) as u32, (i * segments + (j + 1) % segments) as u32);
            let (c, d) = (a + segments as u32, b + segments as u32);
            faces.push([a, c, b]);
            faces.push([b, c, d]);
        }
    }
    TriMesh::new(pos, faces).expect("valid tube")
}

pub fn mannequin() -> &'static Mannequin {
    Mannequin::standard().expect("the mannequin builds")
}

/// A garment of each family at low resolution on the rest mannequin.
pub fn garment(kind: GarmentType, vertices: usize) -> TriMesh {
    let m = mannequin();
    build_garment(kind, vertices, &m.shape, &m.mesh).expect("garment builds").mesh
}

/// The meshes most properties are checked on.
pub fn test_meshes() -> Vec<(&'static str, TriMesh)> {
    vec![
        ("sphere", sphere(0.3, 3)),
        ("tube", tube(0.2, 0.5, 12, 24)),
        ("mannequin", mannequin().mesh.clone()),
        ("skirt", garment(GarmentType::SkirtLong, 1500)),
        ("t-shirt", garment(GarmentType::TShirt, 1500)),
    ]
}
