use std::path::{Path, PathBuf};

/// `path` with `.tmp` appended (same directory, so the rename is atomic).
pub fn temp_path(path: &Path) -> PathBuf {
    let mut s = path.as_os_str().to_owned();
    s.push(".tmp");
    PathBuf::from(s)
}

/// Makes the finished file `tmp` (from [`temp_path`]) the file `path`, durably: `tmp` synced to
/// disk, renamed over `path`, then the folder synced, so that a crash leaves either the old
/// file or the whole new one (folders cannot be opened on Windows; there the rename stands).
pub fn replace_durably(tmp: &Path, path: &Path) -> std::io::Result<()> {
    std::fs::OpenOptions::new().write(true).open(tmp)?.sync_all()?;
    std::fs::rename(tmp, path)?;
    let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) else { return Ok(()) };
    match std::fs::File::open(dir) {
        Ok(d) => d.sync_all(),
        Err(_) if cfg!(windows) => Ok(()),
        Err(e) => Err(e),
    }
}
