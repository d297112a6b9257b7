use burn::tensor::{Device, Int, Tensor, TensorData};
use gensim_mesh::Vec3;

/// f64 values → f32 tensor of shape [n].
pub fn floats(values: &[f64], device: &Device) -> Tensor<1> {
    let v: Vec<f32> = values.iter().map(|&x| x as f32).collect();
    let n = v.len();
    Tensor::from_data(TensorData::new(v, [n]), device)
}

/// Points → f32 tensor of shape [n, 3].
pub fn positions(points: &[Vec3], device: &Device) -> Tensor<2> {
    let v: Vec<f32> = points.iter().flat_map(|p| [p.x as f32, p.y as f32, p.z as f32]).collect();
    Tensor::from_data(TensorData::new(v, [points.len(), 3]), device)
}

/// Indices → int tensor of shape [n].
pub fn ints(values: &[u32], device: &Device) -> Tensor<1, Int> {
    let v: Vec<i64> = values.iter().map(|&x| x as i64).collect();
    let n = v.len();
    Tensor::from_data(TensorData::new(v, [n]), device)
}

/// Any float tensor's values as f64 (row-major).
pub fn to_vec<const D: usize>(t: Tensor<D>) -> Vec<f64> {
    t.into_data().convert::<f32>().try_to_vec::<f32>().unwrap_or_default().into_iter().map(f64::from).collect()
}

/// An [n, 3] tensor's rows as points (the inverse of [`positions`]).
pub fn points(t: Tensor<2>) -> Vec<Vec3> {
    to_vec(t).chunks_exact(3).map(|c| Vec3::new(c[0], c[1], c[2])).collect()
}
