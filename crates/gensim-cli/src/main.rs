//! `gensim`: thin command line over the library crates. Parses arguments, calls one library
//! function per subcommand, prints results. Errors exit non-zero with a readable message.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};

/// mimalloc keeps freed pages for reuse, where the system allocator returns large blocks to the
/// kernel and a fresh process page-faults on every tensor buffer; built with `no_thp`, as
/// transparent huge pages made a fresh drape zero 2 MB pages on first touch
/// (docs/measurements/end-to-end.md).
#[global_allocator]
static ALLOCATOR: mimalloc::MiMalloc = mimalloc::MiMalloc;

#[derive(Parser)]
#[command(name = "gensim", version, about = "Drape any garment on any body, fast.")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The main job on the embedded default: drapes a long skirt and a t-shirt on the mannequin
    /// in the walk pose; writes OBJs and pictures to out/demo and prints the metrics.
    Demo {
        #[arg(short, long, default_value = "out/demo")]
        out: PathBuf,
        /// Pipelines to run, comma separated (see `drape --stages`; `arap+refine` is the default drape).
        #[arg(long, value_delimiter = ',', default_value = "arap,arap+pen,arap+refine,arap+pen+refine")]
        stages: Vec<String>,
        /// Model file (burnpack or safetensors); defaults to the shipped model.
        #[arg(long)]
        checkpoint: Option<PathBuf>,
        /// cpu (burn flex), ndarray, or gpu (gpu needs a build with `--features wgpu`).
        #[arg(long, default_value = "cpu")]
        device: String,
    },
    /// Drapes a garment on a target body and writes it as OBJ.
    Drape {
        /// Scene folder (body_template.obj, body_target.obj, garment_template.obj, scene.toml).
        #[arg(long, conflicts_with_all = ["garment", "body_template", "body_target"])]
        scene: Option<PathBuf>,
        /// Garment template OBJ (instead of --scene).
        #[arg(long, requires_all = ["body_template", "body_target"])]
        garment: Option<PathBuf>,
        /// Template body OBJ the garment rests on.
        #[arg(long)]
        body_template: Option<PathBuf>,
        /// Target body OBJ, same topology as the template.
        #[arg(long)]
        body_target: Option<PathBuf>,
        /// Fabric name (with --garment).
        #[arg(long, default_value = "cotton")]
        fabric: String,
        /// Garment type (with --garment), decides the pins when no --pins file is given.
        #[arg(long, default_value = "skirt-long")]
        garment_type: String,
        /// Pins file: one garment vertex index per line (with --garment).
        #[arg(long)]
        pins: Option<PathBuf>,
        /// Pipeline: lbs or arap, then optionally +pen, then optionally +refine
        /// (lbs, arap, lbs+pen, arap+pen, arap+pen+refine, arap+refine, ...). The default ends
        /// with refinement (a few tenths of a second for 3k vertices here); `arap+pen` is the network's
        /// one-pass drape.
        #[arg(long, default_value = gensim_drape::Stages::DEFAULT_NAME)]
        stages: String,
        #[command(flatten)]
        pipeline: PipelineArgs,
        #[arg(short, long)]
        out: Option<PathBuf>,
        /// Print the JSON report.
        #[arg(long)]
        json: bool,
    },
    /// Drapes every job of a manifest (JSON lines) on all cores into DIR: `garments/ID.obj` as
    /// each finishes and one line per job in `results.jsonl` (its report, or its error).
    Batch {
        /// One job a line: {"scene": DIR} or {"garment", "body_template", "body_target"} with
        /// optional "id", "fabric", "garment_type", "pins", "stages", "refine_iters"; relative
        /// paths from the manifest's folder.
        #[arg(long)]
        manifest: PathBuf,
        #[arg(short, long)]
        out: PathBuf,
        /// Take every N-th job from the I-th (0-based), e.g. `--shard $SLURM_ARRAY_TASK_ID/$N`.
        #[arg(long, default_value = "0/1")]
        shard: String,
        /// Skip the jobs whose result line is already in DIR/results.jsonl.
        #[arg(long)]
        resume: bool,
        // --refine-iters is the K of the jobs that give no "refine_iters".
        #[command(flatten)]
        pipeline: PipelineArgs,
        /// Print the summary as JSON, and no progress bar.
        #[arg(long)]
        json: bool,
    },
    /// Drapes every frame of a motion into DIR: frames/garment_NNNN.obj (and the generated
    /// bodies), animation.glb (the body and garment, frames as morph targets) and report.json.
    Sequence {
        #[command(flatten)]
        motion: Box<SequenceArgs>,
        #[arg(short, long)]
        out: PathBuf,
        /// Print the report as JSON, and no progress bar.
        #[arg(long)]
        json: bool,
    },
    /// Benchmarks; prints JSON (one object per size).
    Bench {
        #[command(subcommand)]
        what: BenchWhat,
    },
    /// The error-against-run-time report over held-out scenes (markdown table, JSON and a plot).
    Eval {
        #[arg(long, default_value = "configs/eval.toml")]
        config: PathBuf,
        /// Override the config's out_dir.
        #[arg(long)]
        out: Option<PathBuf>,
        #[arg(long, default_value = "cpu")]
        device: String,
        /// `methods` (the error-against-run-time table) or `stability` (the stability suite).
        #[arg(long, default_value = "methods")]
        suite: String,
        /// Redraw the table and plot from an `eval.json` instead of running the drapes.
        #[arg(long)]
        from_json: Option<PathBuf>,
    },
    /// Converts a trained model (a training run folder, its checkpoint folder, or a model file)
    /// to a model file in another format.
    Export {
        #[arg(long)]
        checkpoint: PathBuf,
        /// safetensors or burnpack.
        #[arg(long, default_value = "safetensors")]
        format: String,
        #[arg(short, long)]
        out: PathBuf,
    },
    /// Writes a scene folder (template body, target body, garment, scene.toml), or lists what
    /// scenes can be made of.
    Scene {
        /// Garment type (see --list).
        #[arg(long, default_value = "skirt-long")]
        garment: String,
        /// Garment resolution, vertices (about 1k to 30k).
        #[arg(long, default_value_t = 3000)]
        vertices: usize,
        /// Target pose: a library pose or `random`.
        #[arg(long, default_value = "walk")]
        pose: String,
        /// Target shape: `default`, `random` or `girth:FACTOR` (mannequin); `default` or
        /// `random` (a seeded adult phenotype) for Anny.
        #[arg(long, default_value = "default")]
        shape: String,
        #[arg(long, default_value = "cotton")]
        fabric: String,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        /// Body: `mannequin` (procedural, offline) or `anny` (MakeHuman, needs
        /// scripts/fetch-assets.sh).
        #[arg(long, default_value = "mannequin")]
        body: String,
        /// A BVH clip with CMU joint names (e.g. assets/cmu-bvh/01_01.bvh): the target body is
        /// its --frame, retargeted (Anny only; replaces --pose).
        #[arg(long)]
        motion: Option<PathBuf>,
        /// Frame of --motion (0-based).
        #[arg(long, default_value_t = 0, requires = "motion")]
        frame: usize,
        /// Fabric library to check the fabric against (defaults to the embedded configs/fabrics.toml).
        #[arg(long)]
        fabrics: Option<PathBuf>,
        #[arg(long, required_unless_present = "list")]
        out: Option<PathBuf>,
        /// List garment types, poses and fabrics, and exit.
        #[arg(long)]
        list: bool,
    },
    /// Writes the mannequin as OBJ in a shape and pose.
    Body {
        #[arg(long, default_value = "a-pose")]
        pose: String,
        /// `default`, `random`, or a girth factor like `girth:1.3`.
        #[arg(long, default_value = "default")]
        shape: String,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(short, long)]
        out: PathBuf,
    },
    /// Fits a garment template on the rest mannequin and writes it as OBJ.
    Garment {
        #[arg(long)]
        garment: String,
        #[arg(long, default_value_t = 3000)]
        vertices: usize,
        #[arg(short, long)]
        out: PathBuf,
    },
    /// Renders OBJ files to a PNG (first mesh = garment colour, second = body colour).
    Render {
        garment: PathBuf,
        body: Option<PathBuf>,
        #[arg(short, long)]
        out: PathBuf,
        /// Pixel height of each view.
        #[arg(long, default_value_t = 512)]
        size: usize,
    },
}

#[derive(Subcommand)]
enum BenchWhat {
    /// Motion-aware ARAP on long skirts in the walk pose.
    Arap {
        /// Garment sizes, comma separated.
        #[arg(long, value_delimiter = ',', default_value = "3000,7000")]
        vertices: Vec<usize>,
        #[arg(long, default_value_t = 15)]
        runs: usize,
        #[arg(long)]
        arap_config: Option<PathBuf>,
        /// JSON output (the only format; kept for symmetry with drape).
        #[arg(long)]
        json: bool,
    },
    /// The physics enforcing network on long skirts (ARAP result, walk pose).
    Pen {
        #[arg(long, value_delimiter = ',', default_value = "3000")]
        vertices: Vec<usize>,
        /// Vertices of the mannequin the skirt is fitted on.
        #[arg(long, default_value_t = 14_000)]
        body_vertices: usize,
        #[arg(long, default_value_t = 15)]
        runs: usize,
        #[arg(long)]
        checkpoint: Option<PathBuf>,
        #[arg(long, default_value = "cpu")]
        device: String,
        #[arg(long)]
        json: bool,
    },
    /// Forward evaluation of the six physics losses (CPU: flex and burn-ndarray).
    Losses {
        #[arg(long, value_delimiter = ',', default_value = "3000")]
        vertices: Vec<usize>,
        #[arg(long, default_value_t = 15)]
        runs: usize,
        #[arg(long)]
        json: bool,
    },
    /// Test-time refinement (L-BFGS and Adam) from ARAP on the walk skirt.
    Refine {
        #[arg(long, value_delimiter = ',', default_value = "3000")]
        vertices: Vec<usize>,
        /// Refinement iterations K.
        #[arg(long, default_value_t = gensim_refine::DEFAULT_ITERATIONS)]
        iters: usize,
        #[arg(long, default_value_t = 9)]
        runs: usize,
        #[arg(long)]
        json: bool,
    },
    /// A whole sequence (`gensim sequence`, writing included) run several times; median frames/s.
    Sequence {
        #[command(flatten)]
        motion: Box<SequenceArgs>,
        #[arg(long, default_value_t = 3)]
        runs: usize,
        #[arg(long)]
        json: bool,
    },
    /// Closest-point / signed-distance queries against the mannequin.
    Query {
        #[arg(long, default_value_t = 10_000)]
        points: usize,
        #[arg(long, default_value_t = 15_000)]
        body_vertices: usize,
        #[arg(long, default_value_t = 15)]
        runs: usize,
        #[arg(long)]
        json: bool,
    },
}

fn load_arap_config(path: Option<&Path>) -> Result<gensim_arap::ArapConfig> {
    Ok(path.map(gensim_arap::ArapConfig::load).transpose()?.unwrap_or_default())
}

/// The network when `needed`, from `--checkpoint` or the shipped one, on `--device`.
/// The drape options `drape` and `batch` share.
#[derive(clap::Args, Debug)]
struct PipelineArgs {
    /// Iterations K of +refine (test-time minimisation of the physics energy).
    #[arg(long, default_value_t = gensim_refine::DEFAULT_ITERATIONS)]
    refine_iters: usize,
    /// Optimiser of +refine: lbfgs (preconditioned, the default) or adam.
    #[arg(long, default_value = "lbfgs")]
    refine_method: String,
    /// Model file (burnpack or safetensors); defaults to the shipped model.
    #[arg(long)]
    checkpoint: Option<PathBuf>,
    /// cpu (burn flex), ndarray, or gpu (gpu needs a build with `--features wgpu`).
    #[arg(long, default_value = "cpu")]
    device: String,
    /// TOML with ARAP settings (keys of configs/arap.toml).
    #[arg(long)]
    arap_config: Option<PathBuf>,
    /// Take the network's correction as it is, without the PEN guard (which keeps only as
    /// much of it as lowers the physics energy, and no move into the body).
    #[arg(long)]
    no_pen_guard: bool,
    /// Leave the vertices refinement left inside the body where they are (by default each
    /// one within 5 cm of the body's outer surface is moved out onto it).
    #[arg(long)]
    no_push_out: bool,
}

impl PipelineArgs {
    /// The ARAP settings, the refinement settings and whether the PEN guard is on.
    fn settings(&self) -> Result<(gensim_arap::ArapConfig, gensim_drape::RefineConfig, bool)> {
        let refine = gensim_drape::RefineConfig {
            iterations: self.refine_iters,
            method: gensim_refine::RefineMethod::parse(&self.refine_method)?,
            ..Default::default()
        };
        Ok((load_arap_config(self.arap_config.as_deref())?, refine, !self.no_pen_guard))
    }
}

/// What `sequence` and `bench sequence` drape: the bodies, the garment and the pipeline.
#[derive(clap::Args, Debug)]
struct SequenceArgs {
    /// Body a --motion moves: mannequin or anny (anny needs scripts/fetch-assets.sh).
    #[arg(long, default_value = "mannequin")]
    body: String,
    /// A BVH clip with CMU joint names, e.g. assets/cmu-bvh/01_01.bvh.
    #[arg(long, conflicts_with_all = ["body_template", "body_sequence"])]
    motion: Option<PathBuf>,
    /// Frames of --motion: START:END:STEP, END included (`0:240:2`); `START:` runs to the end.
    #[arg(long, default_value = "0:")]
    frames: String,
    /// Your own bodies instead of --motion: the template body the garment rests on...
    #[arg(long, requires_all = ["body_sequence", "garment"])]
    body_template: Option<PathBuf>,
    /// ...and a file pattern of posed bodies with its topology, draped in name order
    /// (quote it: 'bodies/*.obj').
    #[arg(long, requires = "body_template")]
    body_sequence: Option<String>,
    /// Frame rate of --body-sequence.
    #[arg(long, default_value_t = 30.0)]
    fps: f64,
    /// Garment OBJ resting on the template body (default: a scene-kit garment of --garment-type).
    #[arg(long)]
    garment: Option<PathBuf>,
    /// Garment type: the scene-kit garment made, or the pins of --garment.
    #[arg(long, default_value = "skirt-long")]
    garment_type: String,
    /// Vertices of the scene-kit garment.
    #[arg(long, default_value_t = 3000)]
    vertices: usize,
    #[arg(long, default_value = "cotton")]
    fabric: String,
    /// Pins file for --garment: one garment vertex index per line.
    #[arg(long, requires = "garment")]
    pins: Option<PathBuf>,
    /// Pipeline of each frame (see `drape --stages`).
    #[arg(long, default_value = gensim_drape::Stages::DEFAULT_NAME)]
    stages: String,
    #[command(flatten)]
    pipeline: PipelineArgs,
    /// Drape every frame from the template, not from the previous frame's drape.
    #[arg(long)]
    independent: bool,
    /// Run the network (when --stages has it) on frames started from the previous frame's drape
    /// too, not only on the first frame and after cuts.
    #[arg(long)]
    warm_pen: bool,
    /// Refinement iterations on a frame started from the previous frame's drape.
    #[arg(long, default_value_t = 15)]
    warm_refine_iters: usize,
    /// Motion-aware ARAP steps carrying the previous frame's drape to the next body.
    #[arg(long, default_value_t = 1)]
    warm_arap_steps: usize,
    /// Drape a warm frame again from the template when it leaves more than this % of the
    /// garment inside the body (less cloth inside, more jitter at each restart).
    #[arg(long)]
    restart_inside_pct: Option<f64>,
    /// Drape a warm frame again from the template when the 99th percentile of its edges'
    /// stretch |l − l0|/l0 exceeds this (torn cloth: a warm frame keeps the handle release of the
    /// last frame draped from the template, which stops fitting once the pose moves far).
    #[arg(long, default_value_t = gensim_drape::DEFAULT_RESTART_STRETCH)]
    restart_stretch: f64,
    /// Never restart a warm frame for its stretch.
    #[arg(long)]
    no_stretch_restart: bool,
    /// Also write contact_sheet.png: every K-th frame in a row.
    #[arg(long, value_name = "K")]
    contact_sheet: Option<usize>,
}

/// The bodies and garment a [`SequenceArgs`] names.
struct SequenceSource {
    bodies: Box<dyn gensim_scene::BodyFrames>,
    template: gensim_mesh::TriMesh,
    garment: gensim_mesh::TriMesh,
    pins: Option<Vec<u32>>,
}

impl SequenceArgs {
    fn source(&self) -> Result<SequenceSource> {
        let kind = gensim_scene::GarmentType::from_name(&self.garment_type)?;
        let user_garment = || -> Result<(gensim_mesh::TriMesh, Option<Vec<u32>>)> {
            let path = self.garment.as_deref().context("--body-template needs --garment (an OBJ on that body)")?;
            let pins = self.pins.as_deref().map(gensim_drape::read_pins).transpose()?;
            Ok((gensim_mesh::read_obj(path)?, pins))
        };
        match (&self.motion, &self.body_template, &self.body_sequence) {
            (Some(clip), None, None) => {
                let range = gensim_scene_draw::FrameRange::parse(&self.frames)?;
                let body = gensim_scene_draw::BodySource::from_name(&self.body)?;
                let motion = gensim_scene_draw::MotionBodies::load(body, clip, &range)?;
                let template = motion.template_body();
                let (garment, pins) = match &self.garment {
                    Some(_) => user_garment()?,
                    None => {
                        let g = motion.garment(kind, self.vertices)?;
                        (g.mesh, Some(g.pins))
                    }
                };
                Ok(SequenceSource { bodies: Box::new(motion), template, garment, pins })
            }
            (None, Some(template), Some(pattern)) => {
                let bodies = gensim_drape::BodyFiles::from_pattern(pattern, self.fps)?;
                let (garment, pins) = user_garment()?;
                Ok(SequenceSource {
                    bodies: Box::new(bodies),
                    template: gensim_mesh::read_obj(template)?,
                    garment,
                    pins,
                })
            }
            _ => anyhow::bail!("give either --motion CLIP.bvh or --body-template T.obj --body-sequence 'bodies/*.obj'"),
        }
    }

    /// Drapes the sequence into `out`; `on_event` sees the progress.
    fn run(
        &self,
        out: &Path,
        on_event: &(dyn Fn(gensim_drape::SequenceEvent) + Sync),
    ) -> Result<gensim_drape::SequenceReport> {
        let src = self.source()?;
        let stages = gensim_drape::Stages::parse(&self.stages)?;
        let pen = pen_if(stages.pen, self.pipeline.checkpoint.as_deref(), &self.pipeline.device)?;
        let mut drape = gensim_drape::DrapeOptions::new(stages, pen.as_ref());
        (drape.arap, drape.refine, drape.pen_guard) = self.pipeline.settings()?;
        drape.push_out = !self.pipeline.no_push_out;
        let mut opts = gensim_drape::SequenceOptions::new(drape);
        opts.independent = self.independent;
        opts.warm_pen = self.warm_pen;
        opts.warm_refine_iters = self.warm_refine_iters;
        opts.warm_arap_steps = self.warm_arap_steps;
        opts.restart_inside_pct = self.restart_inside_pct;
        if !(self.restart_stretch > 0.0) {
            anyhow::bail!("--restart-stretch must be a positive number, got {}", self.restart_stretch);
        }
        opts.restart_stretch = (!self.no_stretch_restart).then_some(self.restart_stretch);
        opts.contact_sheet_every = self.contact_sheet;
        let input = gensim_drape::SequenceInput {
            garment: src.garment,
            body_template: src.template,
            garment_type: gensim_scene::GarmentType::from_name(&self.garment_type)?,
            fabric: self.fabric.clone(),
            pins: src.pins,
            bodies: src.bodies.as_ref(),
        };
        Ok(gensim_drape::drape_sequence(&input, &gensim_scene::FabricLibrary::embedded(), &opts, out, on_event)?)
    }
}

fn progress_bar(hidden: bool, what: &str) -> indicatif::ProgressBar {
    let bar = if hidden { indicatif::ProgressBar::hidden() } else { indicatif::ProgressBar::new(0) };
    if let Ok(style) = indicatif::ProgressStyle::with_template(&format!(
        "{{bar:30}} {{pos}}/{{len}} {what} {{elapsed_precise}} {{msg}}"
    )) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar
}

fn pen_if(needed: bool, checkpoint: Option<&Path>, device: &str) -> Result<Option<gensim_drape::PenRuntime>> {
    // A model the stages would not use is a mistake to point out, not to ignore.
    if let (false, Some(path)) = (needed, checkpoint) {
        anyhow::bail!(
            "--checkpoint {} is given but the stages do not run the network: add +pen (e.g. --stages arap+pen+refine)",
            path.display()
        );
    }
    Ok(if needed { Some(gensim_drape::PenRuntime::open(checkpoint, device)?) } else { None })
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Demo { out, stages, checkpoint, device } => demo(&out, &stages, checkpoint.as_deref(), &device),
        Command::Drape {
            scene,
            garment,
            body_template,
            body_target,
            fabric,
            garment_type,
            pins,
            stages,
            pipeline,
            out,
            json,
        } => {
            let input = match (scene, garment, body_template, body_target) {
                (Some(dir), None, None, None) => gensim_drape::DrapeInput::SceneDir(dir),
                (None, Some(garment), Some(body_template), Some(body_target)) => {
                    let garment_type = gensim_scene::GarmentType::from_name(&garment_type)?;
                    gensim_drape::DrapeInput::Files { garment, body_template, body_target, fabric, garment_type, pins }
                }
                _ => anyhow::bail!("give either --scene DIR or --garment, --body-template and --body-target"),
            };
            let stages = gensim_drape::Stages::parse(&stages)?;
            let pen = pen_if(stages.pen, pipeline.checkpoint.as_deref(), &pipeline.device)?;
            let mut opts = gensim_drape::DrapeOptions::new(stages, pen.as_ref());
            (opts.arap, opts.refine, opts.pen_guard) = pipeline.settings()?;
            opts.push_out = !pipeline.no_push_out;
            let (report, _) =
                gensim_drape::drape(&input, &gensim_scene::FabricLibrary::embedded(), &opts, out.as_deref())?;
            if json {
                println!("{}", serde_json::to_string(&report)?);
            } else {
                println!("{}", report.summary());
            }
            Ok(())
        }
        Command::Batch { manifest, out, shard, resume, pipeline, json } => {
            let pen = gensim_drape::PenRuntime::open(pipeline.checkpoint.as_deref(), &pipeline.device)?;
            let (arap, refine, pen_guard) = pipeline.settings()?;
            let opts = gensim_drape::BatchOptions {
                shard: gensim_drape::Shard::parse(&shard)?,
                resume,
                pen: Some(&pen),
                pen_guard,
                arap,
                refine,
                push_out: !pipeline.no_push_out,
            };
            let bar = progress_bar(json, "jobs");
            let failed = std::sync::atomic::AtomicUsize::new(0);
            let on_event = |e: gensim_drape::BatchEvent| match e {
                gensim_drape::BatchEvent::Planned(n) => bar.set_length(n as u64),
                gensim_drape::BatchEvent::Finished { error, .. } => {
                    if error.is_some() {
                        let n = failed.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                        bar.set_message(format!("{n} failed"));
                    }
                    bar.inc(1);
                }
            };
            let fabrics = gensim_scene::FabricLibrary::embedded();
            let summary = gensim_drape::run_batch(&manifest, &out, &fabrics, &opts, &on_event)?;
            bar.finish_and_clear();
            if json {
                println!("{}", serde_json::to_string(&summary)?);
            } else {
                println!(
                    "{} jobs in this shard: {} draped, {} failed, {} already done; {:.1} s (results in {})",
                    summary.in_shard,
                    summary.draped,
                    summary.failed,
                    summary.skipped,
                    summary.seconds,
                    out.join(gensim_drape::RESULTS_FILE).display()
                );
            }
            Ok(())
        }
        Command::Sequence { motion, out, json } => {
            let bar = progress_bar(json, "frames");
            let on_event = |e: gensim_drape::SequenceEvent| match e {
                gensim_drape::SequenceEvent::Planned(n) => bar.set_length(n as u64),
                gensim_drape::SequenceEvent::Finished(frame) => {
                    bar.set_message(format!("frame {frame}"));
                    bar.inc(1);
                }
            };
            let report = motion.run(&out, &on_event);
            bar.finish_and_clear();
            let report = report?;
            if json {
                println!("{}", serde_json::to_string(&report)?);
            } else {
                println!("{}", report.summary());
                println!(
                    "wrote {}/{{frames/, {}, {}}}",
                    out.display(),
                    gensim_drape::ANIMATION_FILE,
                    gensim_drape::SEQUENCE_REPORT
                );
            }
            Ok(())
        }
        Command::Bench { what } => {
            let rows = match what {
                BenchWhat::Arap { vertices, runs, arap_config, json: _ } => {
                    gensim_eval::bench_arap(&vertices, runs, &load_arap_config(arap_config.as_deref())?)?
                }
                BenchWhat::Losses { vertices, runs, json: _ } => gensim_eval::bench_losses(&vertices, runs)?,
                BenchWhat::Refine { vertices, iters, runs, json: _ } => {
                    gensim_eval::bench_refine(&vertices, iters, runs)?
                }
                BenchWhat::Pen { vertices, body_vertices, runs, checkpoint, device, json: _ } => {
                    let pen = gensim_drape::PenRuntime::open(checkpoint.as_deref(), &device)?;
                    gensim_eval::bench_pen(&vertices, body_vertices, runs, &pen)?
                }
                BenchWhat::Sequence { motion, runs, json: _ } => {
                    let dir = std::env::temp_dir().join(format!("gensim-bench-sequence-{}", std::process::id()));
                    let mut reports = Vec::new();
                    for _ in 0..runs.max(1) {
                        let _ = std::fs::remove_dir_all(&dir);
                        reports.push(motion.run(&dir, &|_| {})?);
                    }
                    let _ = std::fs::remove_dir_all(&dir);
                    vec![gensim_eval::sequence_bench_row(&reports)]
                }
                BenchWhat::Query { points, body_vertices, runs, json: _ } => {
                    gensim_eval::bench_query(points, body_vertices, runs)?
                }
            };
            println!("{}", serde_json::to_string_pretty(&rows)?);
            Ok(())
        }
        Command::Eval { config, out, device, suite, from_json } => {
            eval(&config, out, &device, &suite, from_json.as_deref())
        }
        Command::Export { checkpoint, format, out } => {
            let format = gensim_pen::ModelFormat::parse(&format)
                .with_context(|| format!("unknown format '{format}' (safetensors or burnpack)"))?;
            let n = gensim_drape::export_model(&checkpoint, &out, format)?;
            println!("wrote {} ({n} parameters)", out.display());
            Ok(())
        }
        Command::Scene { garment, vertices, pose, shape, fabric, seed, body, motion, frame, fabrics, out, list } => {
            let fabrics = match fabrics {
                Some(p) => gensim_scene::FabricLibrary::load(&p)?,
                None => gensim_scene::FabricLibrary::embedded(),
            };
            if list {
                print_scene_kit(&fabrics);
                return Ok(());
            }
            let out = out.context("--out is required")?;
            let request = gensim_scene_draw::SceneRequest {
                body: gensim_scene_draw::BodySource::from_name(&body)?,
                spec: gensim_scene::SceneSpec {
                    garment: gensim_scene::GarmentType::from_name(&garment)?,
                    vertices,
                    pose,
                    shape,
                    fabric,
                    seed,
                },
                motion: motion.map(|m| (m, frame)),
            };
            let scene = request.build(&fabrics)?;
            scene.write(&out)?;
            let (n, pins, body) = (scene.garment.n_vertices(), scene.pins.len(), scene.body_target.n_vertices());
            println!("wrote scene {} (garment {n} vertices, {pins} pins; body {body} vertices)", out.display());
            Ok(())
        }
        Command::Body { pose, shape, seed, out } => {
            let m = gensim_scene::Mannequin::standard()?;
            let body = m.body(&gensim_scene::parse_shape(&shape, seed)?, &gensim_scene::parse_pose(&pose, seed)?)?;
            gensim_mesh::write_obj(&body, &out)?;
            println!("wrote {} ({} vertices)", out.display(), body.n_vertices());
            Ok(())
        }
        Command::Garment { garment, vertices, out } => {
            let m = gensim_scene::Mannequin::standard()?;
            let kind = gensim_scene::GarmentType::from_name(&garment)?;
            let g = gensim_scene::build_garment(kind, vertices, &m.shape, &m.mesh)?;
            gensim_mesh::write_obj(&g.mesh, &out)?;
            println!("wrote {} ({} vertices, {} pins)", out.display(), g.mesh.n_vertices(), g.pins.len());
            Ok(())
        }
        Command::Render { garment, body, out, size } => {
            let g = gensim_mesh::read_obj(&garment)?;
            let b = body.as_deref().map(gensim_mesh::read_obj).transpose()?;
            gensim_render::render_files(&g, b.as_ref(), size, &out)
                .with_context(|| format!("writing {}", out.display()))?;
            println!("wrote {}", out.display());
            Ok(())
        }
    }
}

fn demo(out: &Path, stages: &[String], checkpoint: Option<&Path>, device: &str) -> Result<()> {
    let stages = stages.iter().map(|s| gensim_drape::Stages::parse(s)).collect::<Result<Vec<_>, _>>()?;
    let pen = pen_if(stages.iter().any(|s| s.pen), checkpoint, device)?;
    for row in gensim_eval::run_demo(out, &stages, pen.as_ref())? {
        println!("{}", row.summary());
    }
    println!("wrote OBJs and pictures to {}", out.display());
    Ok(())
}

fn eval(config: &Path, out: Option<PathBuf>, device: &str, suite: &str, from_json: Option<&Path>) -> Result<()> {
    let mut cfg = gensim_eval::EvalConfig::load(config)?;
    if let Some(out) = out {
        cfg.out_dir = out;
    }
    match suite {
        "stability" => {
            let stages = gensim_drape::Stages::DEFAULT;
            let pen = if stages.pen { Some(cfg.pen(device)?) } else { None };
            let rows = gensim_eval::stability_report(pen.as_ref(), &cfg.out_dir)?;
            println!("{}", serde_json::to_string_pretty(&rows)?);
            let missed: Vec<&str> = rows.iter().filter(|r| !r.passed()).map(|r| r.case.as_str()).collect();
            anyhow::ensure!(missed.is_empty(), "stability cases missed their bounds: {}", missed.join("; "));
        }
        "methods" => {
            let rows = match from_json {
                Some(path) => gensim_eval::read_rows(path)?,
                None => gensim_eval::evaluate_methods(&cfg, &cfg.pen(device)?, &|msg| eprintln!("{msg}"))?,
            };
            let command = format!("gensim eval --config {}", config.display());
            gensim_eval::write_report(&rows, &cfg, &command, &cfg.out_dir)?;
            println!("{}", serde_json::to_string_pretty(&rows)?);
            println!("wrote {}/eval.md, eval.json, error_vs_time.png", cfg.out_dir.display());
        }
        other => anyhow::bail!("unknown suite '{other}' (methods or stability)"),
    }
    Ok(())
}

fn print_scene_kit(fabrics: &gensim_scene::FabricLibrary) {
    println!("garment types: {}", gensim_scene::GarmentType::ALL.map(|g| g.name()).join(", "));
    println!("poses: {}, random, random:SEED, random:SEED@STRENGTH", gensim_scene::POSE_NAMES.join(", "));
    println!("shapes: default, random, random:SEED, girth:FACTOR (girth: mannequin only)");
    println!("bodies: mannequin, anny (scripts/fetch-assets.sh; --motion CLIP.bvh --frame N)");
    println!("fabrics: {}", fabrics.names().join(", "));
}
