use burn::tensor::Device;

use crate::DrapeError;

/// The device for `--device cpu|gpu`: cpu is burn's flex backend; gpu is burn-wgpu (Vulkan,
/// Metal or DX12; Mesa's lavapipe without a GPU), present only in builds with the `wgpu`
/// feature.
pub fn pick_device(name: &str) -> Result<Device, DrapeError> {
    match name {
        "cpu" => Ok(gensim_losses::cpu_device()),
        "gpu" => gpu_device(),
        other => Err(DrapeError::Invalid(format!("unknown device '{other}' (cpu or gpu)"))),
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
