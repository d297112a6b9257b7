use std::path::PathBuf;

use gensim_mesh::{TriMesh, read_obj};
use gensim_scene::{BodyFrames, SceneError};

/// A user's own body sequence: OBJ files matching a pattern (`bodies/*.obj`), in name order,
/// one a frame, read as they are draped.
#[derive(Debug, Clone)]
pub struct BodyFiles {
    pub paths: Vec<PathBuf>,
    pub frame_time_s: f64,
}

impl BodyFiles {
    /// The files matching `pattern` (glob syntax), sorted by name, played at `fps` frames a second.
    pub fn from_pattern(pattern: &str, fps: f64) -> Result<Self, SceneError> {
        if !(fps.is_finite() && fps > 0.0) {
            return Err(SceneError::Invalid(format!("--fps {fps} is not a positive number")));
        }
        let bad = |m: String| SceneError::Invalid(format!("--body-sequence '{pattern}': {m}"));
        let mut paths = Vec::new();
        for entry in glob::glob(pattern).map_err(|e| bad(e.to_string()))? {
            let path = entry.map_err(|e| bad(e.to_string()))?;
            if path.is_file() {
                paths.push(path);
            }
        }
        if paths.is_empty() {
            return Err(bad("no file matches".into()));
        }
        paths.sort();
        Ok(Self { paths, frame_time_s: 1.0 / fps })
    }
}

impl BodyFrames for BodyFiles {
    fn len(&self) -> usize {
        self.paths.len()
    }

    fn frame_number(&self, i: usize) -> usize {
        i
    }

    fn frame_time_s(&self) -> f64 {
        self.frame_time_s
    }

    fn body(&self, i: usize) -> Result<TriMesh, SceneError> {
        let path = self.paths.get(i).ok_or_else(|| SceneError::Invalid(format!("no frame {i}")))?;
        Ok(read_obj(path)?)
    }

    fn generated(&self) -> bool {
        false
    }
}
