use std::path::{Path, PathBuf};

use gensim_mesh::Vec3;
use sha2::{Digest, Sha256};

/// A disk cache of ARAP results, so epochs and reruns never redo them. The key is a SHA-256 of
/// everything the result depends on (garment template, pins, both bodies, ARAP config); a
/// file that does not parse or has the wrong length counts as a miss.
#[derive(Debug, Clone)]
pub struct ArapCache {
    dir: PathBuf,
}

/// Incremental key builder.
pub struct CacheKey(Sha256);

impl CacheKey {
    pub fn new() -> Self {
        Self(Sha256::new())
    }

    pub fn points(mut self, points: &[Vec3]) -> Self {
        for p in points {
            for v in p.iter() {
                self.0.update(v.to_le_bytes());
            }
        }
        self
    }

    pub fn indices(mut self, values: impl IntoIterator<Item = u32>) -> Self {
        for v in values {
            self.0.update(v.to_le_bytes());
        }
        self
    }

    pub fn text(mut self, text: &str) -> Self {
        self.0.update((text.len() as u64).to_le_bytes());
        self.0.update(text.as_bytes());
        self
    }

    pub fn finish(self) -> String {
        self.0.finalize().iter().map(|b| format!("{b:02x}")).collect()
    }
}

impl Default for CacheKey {
    fn default() -> Self {
        Self::new()
    }
}

impl ArapCache {
    pub fn new(dir: &Path) -> Self {
        Self { dir: dir.into() }
    }

    fn path(&self, key: &str) -> PathBuf {
        self.dir.join(format!("{key}.bin"))
    }

    /// The cached positions, if present and of `n` vertices.
    pub fn get(&self, key: &str, n: usize) -> Option<Vec<Vec3>> {
        let bytes = std::fs::read(self.path(key)).ok()?;
        if bytes.len() != n * 24 {
            return None;
        }
        let f = |i: usize| f64::from_le_bytes(bytes[8 * i..8 * i + 8].try_into().unwrap_or([0; 8]));
        let pts: Vec<Vec3> = (0..n).map(|v| Vec3::new(f(3 * v), f(3 * v + 1), f(3 * v + 2))).collect();
        pts.iter().all(|p| p.iter().all(|x| x.is_finite())).then_some(pts)
    }

    /// Stores positions (atomically: temp file + rename). Failures only cost a recomputation
    /// later, so they are returned for logging, not fatal.
    pub fn put(&self, key: &str, points: &[Vec3]) -> std::io::Result<()> {
        std::fs::create_dir_all(&self.dir)?;
        let mut bytes = Vec::with_capacity(points.len() * 24);
        for p in points {
            for v in p.iter() {
                bytes.extend_from_slice(&v.to_le_bytes());
            }
        }
        let path = self.path(key);
        let tmp = gensim_pen::temp_path(&path);
        std::fs::write(&tmp, bytes)?;
        std::fs::rename(tmp, path)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_misses() {
        let dir = std::env::temp_dir().join(format!("gensim-arap-cache-{}", std::process::id()));
        let cache = ArapCache::new(&dir);
        let pts = vec![Vec3::new(1.0, -2.5, 3.25), Vec3::new(0.1, 0.2, 0.3)];
        let key = CacheKey::new().points(&pts).text("cfg").finish();
        assert_ne!(key, CacheKey::new().points(&pts).text("cfg2").finish());
        assert!(cache.get(&key, 2).is_none());
        cache.put(&key, &pts).expect("put");
        assert_eq!(cache.get(&key, 2), Some(pts));
        assert!(cache.get(&key, 3).is_none(), "wrong length is a miss");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
