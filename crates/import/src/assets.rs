use std::path::PathBuf;

/// The Anny wheel `scripts/fetch-assets.sh` downloads.
pub const ANNY_WHEEL: &str = "anny-0.6.2-py3-none-any.whl";

/// The assets folder: `$GENSIM_ASSETS` when set, else `assets/` under the current directory,
/// else the workspace's `assets/` (where the fetch script puts them).
pub fn assets_dir() -> PathBuf {
    if let Some(p) = std::env::var_os("GENSIM_ASSETS") {
        return PathBuf::from(p);
    }
    let here = PathBuf::from("assets");
    if here.join(ANNY_WHEEL).exists() {
        return here;
    }
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets")
}

pub fn anny_wheel_path() -> PathBuf {
    assets_dir().join(ANNY_WHEEL)
}

/// Folder of the CMU BVH clips (`01_01.bvh`, `01_03.bvh`, ...).
pub fn cmu_bvh_dir() -> PathBuf {
    assets_dir().join("cmu-bvh")
}
