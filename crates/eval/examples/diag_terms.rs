//! Every physics term of ARAP and ARAP + PEN (shipped model) on each held-out scene of an
//! evaluation config, with another seed if given
//! (`cargo run --release -p gensim-eval --example diag_terms -- [SEED] [CONFIG]`): finds the
//! scenes and terms behind a mean in `gensim eval`.
use gensim_drape::{DrapeOptions, PenRuntime, Stages, run_stages, scene_metrics};
use gensim_eval::{EvalConfig, held_out_specs};
use gensim_scene::FabricLibrary;
use gensim_tensor::pick_device;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().collect();
    let path = args.get(2).map_or("configs/eval.toml", String::as_str);
    let mut config = EvalConfig::load(std::path::Path::new(path))?;
    if let Some(seed) = args.get(1) {
        config.seed = seed.parse()?;
    }
    let fabrics = FabricLibrary::embedded();
    let pen = PenRuntime::shipped(&pick_device("cpu")?)?;
    for spec in held_out_specs(&config)? {
        let scene = spec.scene(&fabrics)?;
        println!("{}", spec.describe());
        for stages in ["arap", "arap+pen"] {
            let mut opts = DrapeOptions::new(Stages::parse(stages)?, Some(&pen));
            opts.arap = config.arap.clone();
            let m = scene_metrics(&scene, &run_stages(&scene, &opts)?.positions)?;
            println!(
                "  {stages:<9} energy {:>9.1}  {:.2} % inside, deepest {:.0} mm  {:?}",
                m.energy_total, m.collision_pct, m.penetration_mm_max, m.energy
            );
        }
    }
    Ok(())
}
