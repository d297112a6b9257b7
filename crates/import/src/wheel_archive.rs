use std::fs::File;
use std::io::Read;
use std::path::{Path, PathBuf};

use crate::ImportError;

/// A Python wheel (a zip archive) read in place: entries are decompressed on demand, nothing is
/// extracted to disk and no Python runs.
pub struct WheelArchive {
    path: PathBuf,
    zip: zip::ZipArchive<File>,
}

impl WheelArchive {
    pub fn open(path: &Path) -> Result<Self, ImportError> {
        if !path.exists() {
            return Err(ImportError::AssetsMissing { path: path.to_path_buf() });
        }
        let file = File::open(path).map_err(|source| ImportError::Io { path: path.to_path_buf(), source })?;
        let zip = zip::ZipArchive::new(file)
            .map_err(|e| ImportError::Archive { path: path.to_path_buf(), message: e.to_string() })?;
        Ok(Self { path: path.to_path_buf(), zip })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn contains(&self, entry: &str) -> bool {
        self.zip.index_for_name(entry).is_some()
    }

    /// The bytes of one entry.
    pub fn read(&mut self, entry: &str) -> Result<Vec<u8>, ImportError> {
        let archive = self.path.clone();
        let mut f = match self.zip.by_name(entry) {
            Ok(f) => f,
            Err(zip::result::ZipError::FileNotFound) => {
                return Err(ImportError::MissingEntry { archive, entry: entry.into() });
            }
            Err(e) => return Err(ImportError::Archive { path: archive, message: format!("{entry}: {e}") }),
        };
        let mut out = Vec::with_capacity(f.size() as usize);
        f.read_to_end(&mut out)
            .map_err(|e| ImportError::Archive { path: archive, message: format!("{entry}: {e}") })?;
        Ok(out)
    }

    /// One entry as UTF-8 text; `.gz` entries are gunzipped first.
    pub fn read_text(&mut self, entry: &str) -> Result<String, ImportError> {
        let bytes = self.read(entry)?;
        let bytes = if entry.ends_with(".gz") {
            let mut out = Vec::new();
            flate2::read::GzDecoder::new(&bytes[..]).read_to_end(&mut out).map_err(|e| ImportError::Archive {
                path: self.path.clone(),
                message: format!("{entry}: bad gzip data: {e}"),
            })?;
            out
        } else {
            bytes
        };
        String::from_utf8(bytes)
            .map_err(|_| ImportError::Archive { path: self.path.clone(), message: format!("{entry} is not UTF-8") })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_missing_wheel_names_the_fetch_script() {
        let err = WheelArchive::open(Path::new("/nonexistent/anny.whl")).err().expect("error");
        assert!(err.to_string().contains("fetch-assets.sh"), "{err}");
    }

    #[test]
    fn a_file_that_is_not_a_zip_is_a_clear_error() {
        let dir = std::env::temp_dir().join(format!("gensim-wheel-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let p = dir.join("bad.whl");
        std::fs::write(&p, b"not a zip").expect("write");
        let err = WheelArchive::open(&p).err().expect("error");
        assert!(matches!(err, ImportError::Archive { .. }), "{err}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
