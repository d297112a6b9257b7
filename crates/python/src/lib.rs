//! The Python package `gensim_rs` (module `gensim_rs._native`): drape NumPy meshes, scene
//! folders and scene-kit scenes. Meshes cross as `(vertices, faces)`: float64 (N, 3) and
//! integer (F, 3) arrays. Each call releases the GIL while it drapes, so Python threads drape
//! in parallel. Errors are `GensimError` with the CLI's messages.

use std::path::PathBuf;
use std::sync::OnceLock;

use gensim_drape::{DrapeInput, DrapeOptions, DrapeReport, PenRuntime, Stages};
use gensim_mesh::{TriMesh, Vec3};
use gensim_scene::{FabricLibrary, GarmentType, SceneSpec};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray2};
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;
use pyo3::types::PyDict;

create_exception!(_native, GensimError, PyException, "Bad input, or a drape that could not finish.");

fn err(e: impl std::fmt::Display) -> PyErr {
    GensimError::new_err(e.to_string())
}

/// The embedded fabric library and the shipped network, made once per process.
fn fabric_library() -> &'static FabricLibrary {
    static F: OnceLock<FabricLibrary> = OnceLock::new();
    F.get_or_init(FabricLibrary::embedded)
}

fn shipped_network() -> PyResult<&'static PenRuntime> {
    static PEN: OnceLock<Result<PenRuntime, String>> = OnceLock::new();
    PEN.get_or_init(|| PenRuntime::open(None, "cpu").map_err(|e| e.to_string())).as_ref().map_err(err)
}

/// Vertices (N, 3) of float64 or float32.
fn positions(a: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<Vec3>> {
    let rows: Vec<[f64; 3]> = if let Ok(v) = a.extract::<PyReadonlyArray2<'_, f64>>() {
        rows3(v.as_array().rows().into_iter().map(|r| r.to_vec()), what)?
    } else if let Ok(v) = a.extract::<PyReadonlyArray2<'_, f32>>() {
        rows3(v.as_array().rows().into_iter().map(|r| r.iter().map(|&x| f64::from(x)).collect()), what)?
    } else {
        return Err(err(format!("{what} vertices must be a float64 or float32 array of shape (N, 3)")));
    };
    Ok(rows.into_iter().map(|[x, y, z]| Vec3::new(x, y, z)).collect())
}

/// Faces (F, 3) of any integer type, each index in 0..2³².
fn faces(a: &Bound<'_, PyAny>, what: &str) -> PyResult<Vec<[u32; 3]>> {
    let rows: Vec<Vec<i128>> = if let Ok(v) = a.extract::<PyReadonlyArray2<'_, i64>>() {
        v.as_array().rows().into_iter().map(|r| r.iter().map(|&x| i128::from(x)).collect()).collect()
    } else if let Ok(v) = a.extract::<PyReadonlyArray2<'_, i32>>() {
        v.as_array().rows().into_iter().map(|r| r.iter().map(|&x| i128::from(x)).collect()).collect()
    } else if let Ok(v) = a.extract::<PyReadonlyArray2<'_, u32>>() {
        v.as_array().rows().into_iter().map(|r| r.iter().map(|&x| i128::from(x)).collect()).collect()
    } else if let Ok(v) = a.extract::<PyReadonlyArray2<'_, u64>>() {
        v.as_array().rows().into_iter().map(|r| r.iter().map(|&x| i128::from(x)).collect()).collect()
    } else {
        return Err(err(format!("{what} faces must be an integer array of shape (F, 3)")));
    };
    rows.into_iter()
        .enumerate()
        .map(|(f, r)| {
            let bad = || err(format!("{what} face {f} is not three vertex indices in 0..2^32"));
            if r.len() != 3 {
                return Err(bad());
            }
            let idx = |k: usize| u32::try_from(r[k]).map_err(|_| bad());
            Ok([idx(0)?, idx(1)?, idx(2)?])
        })
        .collect()
}

fn rows3(rows: impl Iterator<Item = Vec<f64>>, what: &str) -> PyResult<Vec<[f64; 3]>> {
    rows.map(|r| <[f64; 3]>::try_from(r).map_err(|_| err(format!("{what} vertices must have shape (N, 3)")))).collect()
}

/// A `(vertices, faces)` pair as a validated mesh.
fn mesh(pair: &Bound<'_, PyAny>, what: &str) -> PyResult<TriMesh> {
    let (v, f): (Bound<'_, PyAny>, Bound<'_, PyAny>) =
        pair.extract().map_err(|_| err(format!("{what} must be a (vertices, faces) pair of arrays")))?;
    TriMesh::new(positions(&v, what)?, faces(&f, what)?).map_err(|e| err(format!("{what}: {e}")))
}

fn vertices_array<'py>(py: Python<'py>, points: &[Vec3]) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let flat: Vec<f64> = points.iter().flat_map(|p| [p.x, p.y, p.z]).collect();
    Ok(Array2::from_shape_vec((points.len(), 3), flat).map_err(err)?.into_pyarray(py))
}

fn faces_array<'py>(py: Python<'py>, faces: &[[u32; 3]]) -> PyResult<Bound<'py, PyArray2<i64>>> {
    let flat: Vec<i64> = faces.iter().flat_map(|f| f.map(i64::from)).collect();
    Ok(Array2::from_shape_vec((faces.len(), 3), flat).map_err(err)?.into_pyarray(py))
}

/// A mesh as `(vertices, faces)` NumPy arrays.
type MeshArrays<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<i64>>);

fn mesh_pair<'py>(py: Python<'py>, m: &TriMesh) -> PyResult<MeshArrays<'py>> {
    Ok((vertices_array(py, &m.positions)?, faces_array(py, &m.faces)?))
}

fn report_dict<'py>(py: Python<'py>, report: &DrapeReport) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(report).map_err(err)?;
    py.import("json")?.call_method1("loads", (text,))
}

/// Runs a drape with the GIL released.
fn run_drape(py: Python<'_>, input: DrapeInput, stages: &str, refine_iters: usize) -> PyResult<(DrapeReport, TriMesh)> {
    let stages = Stages::parse(stages).map_err(err)?;
    let pen = if stages.pen { Some(shipped_network()?) } else { None };
    py.detach(move || {
        let mut opts = DrapeOptions::new(stages, pen);
        opts.refine.iterations = refine_iters;
        gensim_drape::drape(&input, fabric_library(), &opts, None).map_err(|e| e.to_string())
    })
    .map_err(err)
}

/// Drapes `garment` (resting on `body_template`) onto `body_target` (the template's vertices
/// in another pose or shape, same faces). Each mesh is a `(vertices, faces)` pair. Returns the
/// draped garment's vertices (its faces are the garment's) and the drape's report as a dict.
#[pyfunction]
#[pyo3(signature = (garment, body_template, body_target, *, fabric = "cotton", garment_type = "skirt-long", pins = None, stages = gensim_drape::Stages::DEFAULT_NAME, refine_iters = gensim_refine::DEFAULT_ITERATIONS))]
#[allow(clippy::too_many_arguments)]
fn drape<'py>(
    py: Python<'py>,
    garment: &Bound<'py, PyAny>,
    body_template: &Bound<'py, PyAny>,
    body_target: &Bound<'py, PyAny>,
    fabric: &str,
    garment_type: &str,
    pins: Option<Vec<u32>>,
    stages: &str,
    refine_iters: usize,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyAny>)> {
    let input = DrapeInput::Meshes {
        garment: mesh(garment, "garment")?,
        body_template: mesh(body_template, "body_template")?,
        body_target: mesh(body_target, "body_target")?,
        fabric: fabric.into(),
        garment_type: GarmentType::from_name(garment_type).map_err(err)?,
        pins,
    };
    let (report, draped) = run_drape(py, input, stages, refine_iters)?;
    Ok((vertices_array(py, &draped.positions)?, report_dict(py, &report)?))
}

/// Drapes a scene folder (as `gensim drape --scene`). Returns the draped garment's vertices,
/// its faces and the report.
#[pyfunction]
#[pyo3(signature = (path, *, stages = gensim_drape::Stages::DEFAULT_NAME, refine_iters = gensim_refine::DEFAULT_ITERATIONS))]
#[allow(clippy::type_complexity)]
fn drape_scene<'py>(
    py: Python<'py>,
    path: PathBuf,
    stages: &str,
    refine_iters: usize,
) -> PyResult<(Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<i64>>, Bound<'py, PyAny>)> {
    let (report, draped) = run_drape(py, DrapeInput::SceneDir(path), stages, refine_iters)?;
    let (v, f) = mesh_pair(py, &draped)?;
    Ok((v, f, report_dict(py, &report)?))
}

/// A scene of the scene kit on the mannequin (as `gensim scene`): a dict of `garment`,
/// `body_template`, `body_target` (each a `(vertices, faces)` pair), `pins`, `garment_type`
/// and `fabric`; written as a scene folder too when `out` is given.
#[pyfunction]
#[pyo3(signature = (garment = "skirt-long", *, vertices = 3000, pose = "walk", shape = "default", fabric = "cotton", seed = 0, out = None))]
#[allow(clippy::too_many_arguments)]
fn make_scene<'py>(
    py: Python<'py>,
    garment: &str,
    vertices: usize,
    pose: &str,
    shape: &str,
    fabric: &str,
    seed: u64,
    out: Option<PathBuf>,
) -> PyResult<Bound<'py, PyDict>> {
    let spec = SceneSpec {
        garment: GarmentType::from_name(garment).map_err(err)?,
        vertices,
        pose: pose.into(),
        shape: shape.into(),
        fabric: fabric.into(),
        seed,
    };
    let scene = py
        .detach(|| {
            let scene = gensim_scene::generate_scene(&spec, fabric_library())?;
            if let Some(dir) = &out {
                scene.write(dir)?;
            }
            Ok::<_, gensim_scene::SceneError>(scene)
        })
        .map_err(err)?;
    let d = PyDict::new(py);
    d.set_item("garment", mesh_pair(py, &scene.garment)?)?;
    d.set_item("body_template", mesh_pair(py, &scene.body_template)?)?;
    d.set_item("body_target", mesh_pair(py, &scene.body_target)?)?;
    d.set_item("pins", scene.pins.clone())?;
    d.set_item("garment_type", scene.config.garment_type.name())?;
    d.set_item("fabric", scene.config.fabric.clone())?;
    Ok(d)
}

/// Reads an OBJ file as `(vertices, faces)` (polygons fanned, vertex order kept).
#[pyfunction]
fn read_obj<'py>(py: Python<'py>, path: PathBuf) -> PyResult<MeshArrays<'py>> {
    let m = py.detach(|| gensim_mesh::read_obj(&path)).map_err(err)?;
    mesh_pair(py, &m)
}

/// Writes `(vertices, faces)` as an OBJ file.
#[pyfunction]
fn write_obj(path: PathBuf, vertices: &Bound<'_, PyAny>, faces: &Bound<'_, PyAny>) -> PyResult<()> {
    let m = TriMesh::new(positions(vertices, "mesh")?, self::faces(faces, "mesh")?).map_err(err)?;
    gensim_mesh::write_obj(&m, &path).map_err(err)
}

/// The fabrics of the embedded library.
#[pyfunction]
fn fabrics() -> Vec<String> {
    fabric_library().names().into_iter().map(String::from).collect()
}

/// The garment types of the scene kit.
#[pyfunction]
fn garment_types() -> Vec<&'static str> {
    GarmentType::ALL.iter().map(|g| g.name()).collect()
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("GensimError", m.py().get_type::<GensimError>())?;
    m.add_function(wrap_pyfunction!(drape, m)?)?;
    m.add_function(wrap_pyfunction!(drape_scene, m)?)?;
    m.add_function(wrap_pyfunction!(make_scene, m)?)?;
    m.add_function(wrap_pyfunction!(read_obj, m)?)?;
    m.add_function(wrap_pyfunction!(write_obj, m)?)?;
    m.add_function(wrap_pyfunction!(fabrics, m)?)?;
    m.add_function(wrap_pyfunction!(garment_types, m)?)?;
    Ok(())
}
