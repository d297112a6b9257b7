/// Why a device could not be had.
#[derive(Debug, thiserror::Error)]
pub enum TensorError {
    #[error("unknown device '{0}' (cpu, ndarray or gpu)")]
    UnknownDevice(String),
    #[error("this build has no GPU backend: rebuild with `--features wgpu`")]
    NoGpuBackend,
}
