//! `train --config configs/train.toml [--resume]`: trains the physics enforcing network;
//! `train --plot RUN_DIR` redraws a run's curves.

use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use gensim_train::{TrainConfig, TrainOptions, train};

#[derive(Parser)]
#[command(about = "Unsupervised training of the GenSim physics enforcing network")]
struct Args {
    /// Training config (TOML; every key has a default, unknown keys are errors).
    #[arg(long, default_value = "configs/train.toml")]
    config: PathBuf,
    /// Continue the run in the config's out_dir from its last checkpoint.
    #[arg(long)]
    resume: bool,
    /// Override the config's out_dir.
    #[arg(long)]
    out: Option<PathBuf>,
    /// No progress bars.
    #[arg(long)]
    quiet: bool,
    /// cpu (burn flex), ndarray, or gpu (burn-wgpu: a build with `--features wgpu`).
    #[arg(long, default_value = "cpu")]
    device: String,
    /// Only redraw RUN_DIR/curves.png from RUN_DIR/log.jsonl (no training).
    #[arg(long, value_name = "RUN_DIR")]
    plot: Option<PathBuf>,
}

fn main() -> ExitCode {
    let args = Args::parse();
    let run = || -> anyhow::Result<()> {
        if let Some(dir) = &args.plot {
            gensim_train::plot_curves(&dir.join("log.jsonl"), &dir.join("curves.png"))?;
            println!("wrote {}", dir.join("curves.png").display());
            return Ok(());
        }
        let mut config = TrainConfig::load(&args.config)?;
        if let Some(out) = &args.out {
            config.out_dir = out.clone();
        }
        let opts = TrainOptions { resume: args.resume, quiet: args.quiet, device: Some(args.device.clone()) };
        let s = train(&config, &opts)?;
        println!(
            "{}",
            serde_json::json!({
                "epochs": s.epochs_done, "steps": s.steps, "bad_steps": s.bad_steps, "seconds": s.seconds,
                "model": s.model_path, "val_arap": s.val_arap, "val_arap_pen": s.val_pen,
                "best_epoch": s.best_epoch, "best_val": s.best_val,
            })
        );
        Ok(())
    };
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
