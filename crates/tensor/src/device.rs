use burn::tensor::Device;

use crate::TensorError;

/// The device for `--device cpu|ndarray|gpu`: cpu is burn's flex backend (the default);
/// ndarray is burn-ndarray (kept for comparison); gpu is burn-wgpu (Vulkan, Metal or DX12;
/// Mesa's lavapipe without a GPU), present only in builds with the `wgpu` feature.
pub fn pick_device(name: &str) -> Result<Device, TensorError> {
    match name {
        "cpu" => Ok(cpu_device()),
        "ndarray" => Ok(ndarray_device()),
        "gpu" => gpu_device(),
        other => Err(TensorError::UnknownDevice(other.into())),
    }
}

#[cfg(feature = "wgpu")]
fn gpu_device() -> Result<Device, TensorError> {
    Ok(Device::wgpu(burn::tensor::DeviceKind::DefaultDevice))
}

#[cfg(not(feature = "wgpu"))]
fn gpu_device() -> Result<Device, TensorError> {
    Err(TensorError::NoGpuBackend)
}

/// The default CPU device: burn's flex backend, faster than burn-ndarray on the losses
/// (`gensim bench losses`) and the one burn 0.22 recommends.
pub fn cpu_device() -> Device {
    Device::flex()
}

/// burn-ndarray, the backend the project was first specified with; kept, tested and measured.
#[allow(deprecated)]
pub fn ndarray_device() -> Device {
    Device::ndarray()
}
