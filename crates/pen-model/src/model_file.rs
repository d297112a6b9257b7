use std::path::Path;

use burn::store::{BurnpackStore, ModuleSnapshot, SafetensorsStore, burn_pack::Reader};
use burn::tensor::Device;

use crate::atomic_file::{replace_durably, temp_path};
use crate::{PenConfig, PenError, PenModel};

/// Metadata key that carries the model's [`PenConfig`] (TOML) inside a model file, so a file
/// is enough to rebuild the network.
pub const CONFIG_KEY: &str = "gensim.pen_config";

/// On-disk formats of a trained network.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelFormat {
    /// Burn's own format (`.bpk`).
    Burnpack,
    /// Hugging Face safetensors (`.safetensors`), readable from Python and other frameworks.
    Safetensors,
}

impl ModelFormat {
    pub fn parse(text: &str) -> Option<Self> {
        match text {
            "burnpack" | "bpk" => Some(Self::Burnpack),
            "safetensors" => Some(Self::Safetensors),
            _ => None,
        }
    }

    /// From the file's first bytes: safetensors starts with a little-endian u64 header length
    /// followed by `{`; anything else is read as burnpack.
    fn sniff(path: &Path) -> Result<Self, PenError> {
        let bytes = std::fs::read(path).map_err(|source| PenError::Io { path: path.into(), source })?;
        Ok(if bytes.len() > 8 && bytes[8] == b'{' { Self::Safetensors } else { Self::Burnpack })
    }
}

/// Writes the model (weights + config) atomically and durably: to a temporary file beside
/// `path`, synced to disk, then a rename and a sync of the folder, so a crash never leaves a
/// half-written model under the final name.
pub fn save_model(model: &PenModel, config: &PenConfig, path: &Path, format: ModelFormat) -> Result<(), PenError> {
    let tmp = temp_path(path);
    let err = |message: String| PenError::Checkpoint { path: path.into(), message };
    let _ = std::fs::remove_file(&tmp);
    match format {
        ModelFormat::Burnpack => {
            let mut store = BurnpackStore::from_file(&tmp)
                .auto_extension(false)
                .overwrite(true)
                .metadata(CONFIG_KEY, config.to_toml());
            model.save_into(&mut store).map_err(|e| err(e.to_string()))?;
        }
        ModelFormat::Safetensors => {
            let mut store = SafetensorsStore::from_file(&tmp).overwrite(true).metadata(CONFIG_KEY, config.to_toml());
            model.save_into(&mut store).map_err(|e| err(e.to_string()))?;
        }
    }
    replace_durably(&tmp, path).map_err(|source| PenError::Io { path: path.into(), source })
}

/// Reads a model file written by [`save_model`] (either format, recognised by its content).
pub fn load_model(path: &Path, device: &Device) -> Result<(PenModel, PenConfig), PenError> {
    if !path.is_file() {
        return Err(PenError::MissingCheckpoint { path: path.into() });
    }
    let err = |message: String| PenError::Checkpoint { path: path.into(), message };
    let format = ModelFormat::sniff(path)?;
    let config_text = match format {
        ModelFormat::Burnpack => {
            let reader = Reader::from_file(path).map_err(|e| err(format!("not a model file: {e}")))?;
            reader.metadata().get(CONFIG_KEY).cloned()
        }
        ModelFormat::Safetensors => safetensors_metadata(path)?,
    }
    .ok_or_else(|| err(format!("no `{CONFIG_KEY}` metadata: not a gensim PEN model")))?;
    let config = PenConfig::parse(&config_text, path)?;
    let mut model = config.init(device);
    let result = match format {
        ModelFormat::Burnpack => {
            let mut store = BurnpackStore::from_file(path).auto_extension(false);
            model.load_from(&mut store).map_err(|e| err(e.to_string()))?
        }
        ModelFormat::Safetensors => {
            let mut store = SafetensorsStore::from_file(path);
            model.load_from(&mut store).map_err(|e| err(e.to_string()))?
        }
    };
    if !result.missing.is_empty() || !result.errors.is_empty() {
        return Err(err(format!(
            "weights do not match the config: missing {:?}, errors {:?}",
            result.missing, result.errors
        )));
    }
    Ok((model, config))
}

/// A burnpack model compiled into the binary (`include_bytes!`) with its config, for a binary
/// that must run with no file at hand.
pub fn load_model_static(bytes: &'static [u8], config: &PenConfig, device: &Device) -> Result<PenModel, PenError> {
    let err = |message: String| PenError::Checkpoint { path: "<embedded model>".into(), message };
    let mut model = config.init(device);
    let mut store = BurnpackStore::from_static(bytes);
    let result = model.load_from(&mut store).map_err(|e| err(e.to_string()))?;
    if !result.missing.is_empty() || !result.errors.is_empty() {
        return Err(err(format!("weights do not match the config: missing {:?}", result.missing)));
    }
    Ok(model)
}

/// The `__metadata__` entry `CONFIG_KEY` of a safetensors header.
fn safetensors_metadata(path: &Path) -> Result<Option<String>, PenError> {
    let bytes = std::fs::read(path).map_err(|source| PenError::Io { path: path.into(), source })?;
    let bad = || PenError::Checkpoint { path: path.into(), message: "malformed safetensors header".into() };
    let len = u64::from_le_bytes(bytes.get(..8).and_then(|b| b.try_into().ok()).ok_or_else(bad)?) as usize;
    let header = bytes.get(8..8usize.saturating_add(len)).ok_or_else(bad)?;
    let json: serde_json::Value = serde_json::from_slice(header).map_err(|_| bad())?;
    Ok(json.get("__metadata__").and_then(|m| m.get(CONFIG_KEY)).and_then(|v| v.as_str()).map(String::from))
}
