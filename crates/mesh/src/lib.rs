//! Triangle meshes for gensim-rs: the [`TriMesh`] type, OBJ I/O, topology, geometric operators
//! and fast signed-distance queries against a body.
//!
//! Architecture invariant: this crate knows nothing about burn or tensors. Geometry is f64.

mod body_query;
mod boundary_loops;
mod cell_order;
mod closest_point_on_triangle;
mod connected_components;
mod cotan_laplacian;
mod dihedral_angles;
mod error;
mod face_bounds;
mod face_bvh;
mod face_geometry;
mod face_orientation;
mod interior_edges;
mod manifold;
mod obj;
mod rotation_between;
mod self_crossings;
mod topology;
mod tri_mesh;
mod vertex_mass;
mod winding_number;
mod winding_tree;

pub use body_query::{BodyQuery, ClosestPoint};
pub use boundary_loops::boundary_loops;
pub use closest_point_on_triangle::{TriangleFeature, closest_point_on_triangle};
pub use connected_components::connected_components;
pub use cotan_laplacian::{COT_CLAMP, CotanWeights, cotan_laplacian, cotan_weights};
pub use dihedral_angles::{dihedral_angles, mesh_dihedral_angles};
pub use error::MeshError;
pub use face_geometry::{face_areas, face_normals, vertex_normals};
pub use face_orientation::{Reorientation, orient_outward, same_winding};
pub use interior_edges::{Hinge, interior_edges};
pub use manifold::{ManifoldReport, manifold_report};
pub use obj::{parse_obj, read_obj, write_obj, write_obj_to};
pub use rotation_between::rotation_between;
pub use self_crossings::self_crossed_faces;
pub use topology::Topology;
pub use tri_mesh::{TriMesh, bounding_box};
pub use vertex_mass::{edge_areas, vertex_areas, vertex_masses};
pub use winding_number::winding_number;
pub use winding_tree::WindingTree;

/// Positions are f64 3-vectors throughout the geometry crates.
pub type Vec3 = nalgebra::Vector3<f64>;
