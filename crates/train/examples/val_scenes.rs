//! Lists the held-out scenes of a training config with their ARAP-only energy and collision
//! (`cargo run --release -p gensim-train --example val_scenes -- configs/train.toml`): finds
//! scenes that would dominate the validation loss.
use gensim_drape::{DrapeOptions, Stages, run_stages, scene_metrics};
use gensim_scene::FabricLibrary;
use gensim_train::{Split, TrainConfig, draw_specs, scene_of};

fn main() -> anyhow::Result<()> {
    let path = std::env::args().nth(1).unwrap_or_else(|| "configs/train.toml".into());
    let config = TrainConfig::load(std::path::Path::new(&path))?;
    let fabrics = FabricLibrary::embedded();
    for spec in draw_specs(&config, Split::Validation)? {
        let scene = scene_of(&spec, &fabrics)?;
        let mut opts = DrapeOptions::new(Stages::parse("arap")?, None);
        opts.arap = config.arap.clone();
        let r = run_stages(&scene, &opts)?;
        let m = scene_metrics(&scene, &r.positions)?;
        println!("{:>12.1} {:>6.2}%  {}", m.energy_total, m.collision_pct, spec.describe());
    }
    Ok(())
}
