use std::sync::OnceLock;

use gensim_scene::{BODY_SKIN, BODY_TARGET, BODY_TEMPLATE, FabricLibrary, GARMENT_TEMPLATE, SCENE_TOML, Scene};

use crate::{Outcome, scratch_file};

/// The files of a scene folder in the order a scene input holds them, NUL-separated (none of
/// them holds a NUL); a part left out is a file missing from the folder.
pub const SCENE_PARTS: [&str; 5] = [SCENE_TOML, BODY_TEMPLATE, BODY_TARGET, GARMENT_TEMPLATE, BODY_SKIN];

/// The parts of a scene input (see [`SCENE_PARTS`]).
pub fn split_scene(data: &[u8]) -> Vec<&[u8]> {
    data.split(|&b| b == 0).take(SCENE_PARTS.len()).collect()
}

/// A scene folder (`gensim drape --scene DIR`): its files written from the input's parts, then
/// read and checked as a drape reads them.
pub fn scene_folder(data: &[u8]) -> Outcome {
    static FABRICS: OnceLock<FabricLibrary> = OnceLock::new();
    let parts = split_scene(data);
    let mut dir = None;
    for (k, name) in SCENE_PARTS.iter().enumerate() {
        let path = scratch_file(&format!("scene/{name}"), parts.get(k).copied().unwrap_or_default());
        if k >= parts.len() {
            let _ = std::fs::remove_file(&path);
        }
        dir = path.parent().map(|p| p.to_path_buf());
    }
    let Some(dir) = dir else { return Outcome::Refused("no scratch folder".into()) };
    Scene::load(&dir, FABRICS.get_or_init(FabricLibrary::embedded)).map(|_| ()).into()
}
