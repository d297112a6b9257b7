use burn::tensor::Device;

use crate::DrapeError;

/// The device for `--device cpu|ndarray|gpu`: cpu is burn's flex backend (the default);
/// ndarray is burn-ndarray (kept for comparison); gpu is burn-wgpu (Vulkan, Metal or DX12;
/// Mesa's lavapipe without a GPU), present only in builds with the `wgpu` feature.
pub fn pick_device(name: &str) -> Result<Device, DrapeError> {
    match name {
        "cpu" => Ok(gensim_losses::cpu_device()),
        "ndarray" => Ok(gensim_losses::ndarray_device()),
        "gpu" => gpu_device(),
        other => Err(DrapeError::Invalid(format!("unknown device '{other}' (cpu, ndarray or gpu)"))),
    }
}

#[cfg(feature = "wgpu")]
fn gpu_device() -> Result<Device, DrapeError> {
    Ok(Device::wgpu(burn::tensor::DeviceKind::DefaultDevice))
}

#[cfg(not(feature = "wgpu"))]
fn gpu_device() -> Result<Device, DrapeError> {
    Err(DrapeError::Invalid("this build has no GPU backend: rebuild with `--features wgpu`".into()))
}
