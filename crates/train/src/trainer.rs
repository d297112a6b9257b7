use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

use burn::grad_clipping::GradientClippingConfig;
use burn::module::Module;
use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::Device;
use gensim_pen::{ModelFormat, load_model, save_model};
use gensim_scene::FabricLibrary;
use gensim_tensor::pick_device;
use indicatif::{ProgressBar, ProgressStyle};
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use serde_json::json;

use gensim_scene_draw::Split;

use crate::{
    LossBatch, RunningMeans, TermValues, TrainConfig, TrainError, TrainSample, TrainState, build_samples,
    checkpoint_dir, draw_specs, evaluate, fault_point, gradients_are_finite, plot_curves, term_values, write_atomic,
};

/// Mixed into the seed of each epoch's random draws (a stream apart from the initial weights').
const EPOCH_SEED_STREAM: u64 = 0x5eed_e90c_0000_0000;

/// How to run.
#[derive(Debug, Clone, Default)]
pub struct TrainOptions {
    /// Continue the run in `config.out_dir` from its last checkpoint.
    pub resume: bool,
    /// No progress bars.
    pub quiet: bool,
    /// `cpu` (burn flex), `ndarray` or `gpu` (burn-wgpu, in builds with the `wgpu` feature);
    /// `None`: cpu. A run may resume on another device.
    pub device: Option<String>,
}

/// The outcome of a run.
#[derive(Debug, Clone)]
pub struct TrainSummary {
    pub epochs_done: usize,
    pub steps: usize,
    pub bad_steps: usize,
    /// Mean validation terms of ARAP alone and of ARAP + PEN after the last epoch.
    pub val_arap: TermValues,
    pub val_pen: TermValues,
    /// Epoch (1-based) and validation loss of `best.bpk`.
    pub best_epoch: usize,
    pub best_val: f64,
    /// The final model (burnpack, with its config).
    pub model_path: PathBuf,
    pub seconds: f64,
}

/// Trains the network from `config`; see the crate docs for the files it writes.
pub fn train(config: &TrainConfig, opts: &TrainOptions) -> Result<TrainSummary, TrainError> {
    let t0 = Instant::now();
    // The device first: a build without it fails before any file is written.
    let device_name = opts.device.as_deref().unwrap_or("cpu");
    let plain: Device = pick_device(device_name)?;
    let out = config.out_dir.clone();
    let ckpt = checkpoint_dir(&out);
    std::fs::create_dir_all(&ckpt).map_err(|source| TrainError::Io { path: ckpt.clone(), source })?;
    let config_path = out.join("config.toml");
    let log_path = out.join("log.jsonl");
    let resumed = if opts.resume {
        let saved = TrainConfig::load(&config_path).map_err(|_| TrainError::NothingToResume(out.clone()))?;
        if saved != *config {
            return Err(TrainError::ConfigChanged(out.clone()));
        }
        Some(TrainState::load(&out)?.ok_or_else(|| TrainError::NothingToResume(out.clone()))?)
    } else {
        // Config first: a run is reproducible from its folder alone.
        write_atomic(&config_path, config.to_toml().as_bytes())?;
        let _ = std::fs::remove_file(&log_path);
        let _ = std::fs::remove_file(crate::state_path(&out));
        None
    };
    if let Some(state) = &resumed {
        truncate_log(&log_path, state)?;
        remove_stale_checkpoints(&ckpt, state);
    }
    let mut log = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&log_path)
        .map_err(|source| TrainError::Io { path: log_path.clone(), source })?;

    // Data: drawn, built, ARAP cached on disk.
    let fabrics = FabricLibrary::embedded();
    let train_specs = draw_specs(config, Split::Train)?;
    let val_specs = draw_specs(config, Split::Validation)?;
    let bar = progress(train_specs.len() + val_specs.len(), "scenes", opts.quiet);
    let tick = || bar.inc(1);
    let train_set = build_samples(&train_specs, config, &config.model, &fabrics, &tick)?;
    let val_set = build_samples(&val_specs, config, &config.model, &fabrics, &tick)?;
    bar.finish_and_clear();

    let device = plain.clone().autodiff();
    // The network's initial weights come from the config's seed, and every epoch's random draws
    // from (seed, epoch), so that a resumed run repeats an uninterrupted one to the bit.
    device.seed(config.seed);
    let weights = &config.loss;
    let lambda = config.target.weight;
    let o = &config.optim;
    let mut adam = AdamConfig::new();
    if o.grad_clip_norm > 0.0 {
        adam = adam.with_grad_clipping(Some(GradientClippingConfig::Norm(o.grad_clip_norm as f32)));
    }
    let mut optim = adam.init();
    let mut state = resumed.clone().unwrap_or(TrainState {
        epochs_done: 0,
        step: 0,
        bad_steps: 0,
        model_file: String::new(),
        optimizer_file: String::new(),
        best_epoch: 0,
        best_val: f64::INFINITY,
    });
    let mut model = match &resumed {
        Some(s) => {
            let (m, _) = load_model(&ckpt.join(&s.model_file), &device)?;
            let path = ckpt.join(&s.optimizer_file);
            optim = optim.load(&path).map_err(|e| TrainError::Checkpoint { path, message: e.to_string() })?;
            m
        }
        None => match &config.init_model {
            Some(path) => {
                let (m, init_config) = load_model(path, &device)?;
                if init_config != config.model {
                    return Err(TrainError::Config {
                        path: path.clone(),
                        message: "init_model has another network config than [model]".into(),
                    });
                }
                m
            }
            None => config.model.init(&device),
        },
    };
    let val_arap = evaluate(None, &val_set, o.batch_size, weights, lambda, &plain)?;
    let mut val_pen: Option<TermValues> = None;
    let steps_per_epoch = train_set.len().div_ceil(o.batch_size);
    for epoch in state.epochs_done..o.epochs {
        let te = Instant::now();
        let lr = o.learning_rate_at(epoch);
        device.seed(config.seed ^ EPOCH_SEED_STREAM ^ epoch as u64);
        let mut order: Vec<usize> = (0..train_set.len()).collect();
        order.shuffle(&mut ChaCha8Rng::seed_from_u64(config.seed.wrapping_add(1000 + epoch as u64)));
        let bar = progress(steps_per_epoch, &format!("epoch {}/{}", epoch + 1, o.epochs), opts.quiet);
        let mut means = RunningMeans::default();
        let (steps_before, ts) = (state.step, Instant::now());
        for chunk in order.chunks(o.batch_size) {
            let refs: Vec<&TrainSample> = chunk.iter().map(|&i| &train_set[i]).collect();
            let batch = LossBatch::new(&refs, &device)?;
            let loss = batch.losses(Some(&model), weights, lambda);
            let values = term_values(&loss);
            let total = loss.total;
            let loss = values.total;
            if !loss.is_finite() {
                state.bad_steps += 1;
                writeln_json(
                    &mut log,
                    &log_path,
                    json!({"kind": "bad_step", "epoch": epoch, "step": state.step, "loss": format!("{loss}")}),
                )?;
                if state.bad_steps > o.max_bad_steps {
                    return Err(TrainError::TooManyBadSteps { count: state.bad_steps, limit: o.max_bad_steps });
                }
                bar.inc(1);
                continue;
            }
            let grads = GradientsParams::from_grads(total.backward(), &model);
            if !gradients_are_finite(&model, &grads) {
                state.bad_steps += 1;
                writeln_json(
                    &mut log,
                    &log_path,
                    json!({"kind": "bad_step", "epoch": epoch, "step": state.step, "loss": loss, "gradient": "non-finite"}),
                )?;
                if state.bad_steps > o.max_bad_steps {
                    return Err(TrainError::TooManyBadSteps { count: state.bad_steps, limit: o.max_bad_steps });
                }
                bar.inc(1);
                continue;
            }
            model = optim.step(lr, model, grads);
            state.step += 1;
            means.add(&values);
            writeln_json(
                &mut log,
                &log_path,
                json!({"kind": "step", "epoch": epoch, "step": state.step, "lr": lr, "terms": values}),
            )?;
            let m = means.means();
            bar.set_message(format!(
                "loss {:.4} (restrain {:.3}, collision {:.4})",
                m.total, m.terms.restrain, m.terms.collision
            ));
            bar.inc(1);
        }
        bar.finish_and_clear();
        // Optimiser steps a second on this device (the validation pass and the checkpoint not
        // included).
        let steps_per_s = (state.step - steps_before) as f64 / ts.elapsed().as_secs_f64().max(1e-9);
        let val = evaluate(Some(&model.valid()), &val_set, o.batch_size, weights, lambda, &plain)?;
        val_pen = Some(val);
        let train_means = means.means();
        writeln_json(
            &mut log,
            &log_path,
            json!({"kind": "epoch", "epoch": epoch, "step": state.step, "lr": lr, "seconds": te.elapsed().as_secs_f64(),
                   "device": device_name, "steps_per_s": steps_per_s,
                   "train": train_means, "val": val, "val_arap": val_arap}),
        )?;
        if !opts.quiet {
            eprintln!(
                "epoch {:>3}/{}: train {:.4}  val {:.4}  (val ARAP alone {:.4})  {:.0} s, {steps_per_s:.2} steps/s on {device_name}",
                epoch + 1,
                o.epochs,
                train_means.total,
                val.total,
                val_arap.total,
                te.elapsed().as_secs_f64()
            );
        }
        // Checkpoint: model and optimizer under new names, then the state that points at them.
        state.epochs_done = epoch + 1;
        state.model_file = format!("model-e{:03}.bpk", epoch + 1);
        state.optimizer_file = format!("optimizer-e{:03}.bpk", epoch + 1);
        save_model(&model.valid(), &config.model, &ckpt.join(&state.model_file), ModelFormat::Burnpack)?;
        fault_point();
        let bytes =
            optim.into_bytes().map_err(|e| TrainError::Checkpoint { path: ckpt.clone(), message: e.to_string() })?;
        write_atomic(&ckpt.join(&state.optimizer_file), &bytes)?;
        fault_point();
        let val_total = val.total;
        if val_total < state.best_val {
            // Model selection on the validation split; reports use other scenes (`gensim eval`).
            state.best_val = val_total;
            state.best_epoch = epoch + 1;
            save_model(&model.valid(), &config.model, &out.join("best.bpk"), ModelFormat::Burnpack)?;
            fault_point();
        }
        state.save(&out)?;
        fault_point();
        remove_stale_checkpoints(&ckpt, &state);
        let _ = plot_curves(&log_path, &out.join("curves.png"));
    }
    let model_path = out.join("model.bpk");
    fault_point();
    let (final_model, _) = load_model(&ckpt.join(&state.model_file), &plain)?;
    save_model(&final_model, &config.model, &model_path, ModelFormat::Burnpack)?;
    let val_pen = match val_pen {
        Some(v) => v,
        None => evaluate(Some(&final_model), &val_set, o.batch_size, weights, lambda, &plain)?,
    };
    let _ = plot_curves(&log_path, &out.join("curves.png"));
    Ok(TrainSummary {
        epochs_done: state.epochs_done,
        steps: state.step,
        bad_steps: state.bad_steps,
        val_arap,
        val_pen,
        best_epoch: state.best_epoch,
        best_val: state.best_val,
        model_path,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

fn progress(len: usize, what: &str, quiet: bool) -> ProgressBar {
    let bar = if quiet { ProgressBar::hidden() } else { ProgressBar::new(len as u64) };
    if let Ok(style) = ProgressStyle::with_template("{prefix} [{bar:30}] {pos}/{len} {elapsed_precise} {msg}") {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_prefix(what.to_string());
    bar
}

fn writeln_json(log: &mut std::fs::File, path: &Path, value: serde_json::Value) -> Result<(), TrainError> {
    writeln!(log, "{value}").map_err(|source| TrainError::Io { path: path.into(), source })
}

/// Removes checkpoint files that `state` does not name: those of an epoch whose checkpoint a
/// kill interrupted, or of the previous epoch when a kill came before their removal.
fn remove_stale_checkpoints(ckpt: &Path, state: &TrainState) {
    let Ok(entries) = std::fs::read_dir(ckpt) else { return };
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let ours = name.starts_with("model-e") || name.starts_with("optimizer-e") || name.ends_with(".tmp");
        if ours && name != state.model_file && name != state.optimizer_file {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// Drops log lines written after the checkpoint a resumed run restarts from.
fn truncate_log(path: &Path, state: &TrainState) -> Result<(), TrainError> {
    let Ok(text) = std::fs::read_to_string(path) else { return Ok(()) };
    let kept: Vec<&str> = text
        .lines()
        .filter(|line| {
            // A line cut short by a kill does not parse and goes too.
            let Ok(v) = serde_json::from_str::<serde_json::Value>(line) else { return false };
            v.get("epoch").and_then(|e| e.as_u64()).is_some_and(|e| (e as usize) < state.epochs_done)
        })
        .collect();
    let mut body = kept.join("\n");
    if !body.is_empty() {
        body.push('\n');
    }
    write_atomic(path, body.as_bytes())
}
