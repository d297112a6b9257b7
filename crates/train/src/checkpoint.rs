use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::TrainError;

/// Where a run stands after a finished epoch (`checkpoint/state.json`). The model and optimizer
/// files it names are written before it, each atomically, and the state itself last, so a kill
/// at any moment leaves the previous complete checkpoint in force.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainState {
    /// Epochs finished.
    pub epochs_done: usize,
    /// Optimisation steps taken (skipped bad steps not counted).
    pub step: usize,
    /// Steps skipped for a NaN/Inf loss so far.
    pub bad_steps: usize,
    /// File names inside the checkpoint folder.
    pub model_file: String,
    pub optimizer_file: String,
    /// The epoch (1-based) whose model had the lowest validation loss, and that loss; its
    /// model is `best.bpk` in the run folder.
    #[serde(default)]
    pub best_epoch: usize,
    #[serde(default = "infinity")]
    pub best_val: f64,
}

fn infinity() -> f64 {
    f64::INFINITY
}

pub fn checkpoint_dir(out: &Path) -> PathBuf {
    out.join("checkpoint")
}

pub fn state_path(out: &Path) -> PathBuf {
    checkpoint_dir(out).join("state.json")
}

/// Writes bytes atomically and durably ([`gensim_pen::replace_durably`]): a crash leaves either
/// the old file or the whole new one.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), TrainError> {
    let tmp = gensim_pen::temp_path(path);
    let io = |source| TrainError::Io { path: path.into(), source };
    std::fs::write(&tmp, bytes).map_err(io)?;
    crate::fault_point();
    gensim_pen::replace_durably(&tmp, path).map_err(io)
}

impl TrainState {
    pub fn load(out: &Path) -> Result<Option<Self>, TrainError> {
        let path = state_path(out);
        match std::fs::read_to_string(&path) {
            Ok(text) => serde_json::from_str(&text)
                .map(Some)
                .map_err(|e| TrainError::Checkpoint { path, message: e.to_string() }),
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
            Err(source) => Err(TrainError::Io { path, source }),
        }
    }

    pub fn save(&self, out: &Path) -> Result<(), TrainError> {
        let text = serde_json::to_string_pretty(self).unwrap_or_default();
        write_atomic(&state_path(out), text.as_bytes())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_writes_replace_the_whole_file_and_leave_no_temporary() {
        let dir = std::env::temp_dir().join(format!("gensim-atomic-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        let path = dir.join("state.json");
        write_atomic(&path, b"first").expect("writes");
        write_atomic(&path, b"second, longer").expect("overwrites");
        assert_eq!(std::fs::read(&path).expect("reads"), b"second, longer");
        assert!(!gensim_pen::temp_path(&path).exists());
        let missing = dir.join("no-such-folder").join("x");
        assert!(write_atomic(&missing, b"x").is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
