use std::collections::{BTreeMap, BTreeSet};
use std::io::Write;
use std::path::Path;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use gensim_arap::ArapConfig;
use gensim_scene::FabricLibrary;
use serde_json::{Value, json};

use crate::{BatchJob, DrapeError, DrapeOptions, PenRuntime, RefineConfig, drape};

/// The results file of a batch's output folder: one JSON line per finished job.
pub const RESULTS_FILE: &str = "results.jsonl";
/// The folder of the draped garments, inside a batch's output folder.
pub const GARMENTS_DIR: &str = "garments";

/// Every `count`-th job from the `index`-th (`--shard I/N`), so that the tasks of an array job
/// split a manifest with no coordinator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

impl Shard {
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Reads `I/N` with I < N.
    pub fn parse(text: &str) -> Result<Self, DrapeError> {
        let bad = || DrapeError::Invalid(format!("--shard '{text}' is not I/N with 0 <= I < N"));
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count) = (i.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if count == 0 || index >= count {
            return Err(bad());
        }
        Ok(Self { index, count })
    }

    pub fn takes(&self, job: usize) -> bool {
        job % self.count == self.index
    }
}

/// How a batch runs; each job's own stages and K override the defaults here.
#[derive(Debug, Clone)]
pub struct BatchOptions<'a> {
    pub shard: Shard,
    /// Skip the jobs whose result line is already in the output folder.
    pub resume: bool,
    pub pen: Option<&'a PenRuntime>,
    pub pen_guard: bool,
    pub arap: ArapConfig,
    pub refine: RefineConfig,
    /// After refinement, move what is left inside the body out ([`DrapeOptions::push_out`]).
    pub push_out: bool,
}

/// What a batch did.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct BatchSummary {
    /// Jobs in the manifest, and in this shard.
    pub jobs: usize,
    pub in_shard: usize,
    /// Jobs of this shard skipped as already done (`--resume`).
    pub skipped: usize,
    pub draped: usize,
    pub failed: usize,
    pub seconds: f64,
}

/// What a batch reports as it goes (for a progress bar).
#[derive(Debug, Clone)]
pub enum BatchEvent {
    /// The number of jobs left to drape, once known.
    Planned(usize),
    /// A job finished: its line number in the manifest (from 1), and its error if it failed.
    Finished { job: usize, error: Option<String> },
}

/// Drapes the jobs of `manifest` (JSON lines, see [`BatchJob`]) that fall in the shard, on all
/// cores, into `out`: `garments/ID.obj` as each job finishes, then its line in
/// `results.jsonl` (`{"job", "id", "garment", "report"}` or `{"job", "id", "error"}`). A job
/// that fails is a result line, never the end of the batch.
pub fn run_batch(
    manifest: &Path,
    out: &Path,
    fabrics: &FabricLibrary,
    opts: &BatchOptions<'_>,
    on_event: &(dyn Fn(BatchEvent) + Sync),
) -> Result<BatchSummary, DrapeError> {
    let t0 = Instant::now();
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |e: std::io::Error| DrapeError::Invalid(format!("{}: {e}", path.display()))
    };
    let text = std::fs::read_to_string(manifest).map_err(io(manifest))?;
    let base = manifest.parent().unwrap_or(Path::new("")).to_path_buf();
    // Job numbers are manifest line numbers: the same in every shard and every resume.
    let lines: Vec<(usize, &str)> =
        text.lines().enumerate().map(|(i, l)| (i + 1, l.trim())).filter(|(_, l)| !l.is_empty()).collect();
    let garments = out.join(GARMENTS_DIR);
    std::fs::create_dir_all(&garments).map_err(io(&garments))?;
    let results_path = out.join(RESULTS_FILE);
    let done = previous_results(&results_path, opts.resume)?;

    let mut summary = BatchSummary { jobs: lines.len(), ..Default::default() };
    let mut todo = Vec::new();
    let mut names: BTreeMap<String, usize> = BTreeMap::new();
    for (k, &(job, line)) in lines.iter().enumerate() {
        // Names are claimed by every job, in or out of the shard, so that they agree everywhere.
        let parsed = BatchJob::parse(line);
        let name = match &parsed {
            Ok(j) => j.id.clone().unwrap_or_else(|| format!("job-{job:06}")),
            Err(_) => format!("job-{job:06}"),
        };
        let claimed = names.insert(name.clone(), job);
        if !opts.shard.takes(k) {
            continue;
        }
        summary.in_shard += 1;
        if done.contains(&job) {
            summary.skipped += 1;
            continue;
        }
        let parsed = match (parsed, claimed) {
            (Ok(j), Some(other)) => {
                Err(DrapeError::Invalid(format!("id '{}' is also job {other}'s", j.id.unwrap_or_default())))
            }
            (Ok(_), None) if !is_file_name(&name) => {
                Err(DrapeError::Invalid(format!("id '{name}' is not a plain file name")))
            }
            (p, _) => p,
        };
        todo.push((job, name, parsed.map_err(|e| e.to_string())));
    }

    on_event(BatchEvent::Planned(todo.len()));
    let results = Mutex::new(
        std::fs::OpenOptions::new().create(true).append(true).open(&results_path).map_err(io(&results_path))?,
    );
    // Jobs run on plain threads, one per core, and each drape uses rayon inside: a drape blocks
    // on work it hands to rayon's pool, which must not be busy with other blocked drapes.
    let next = AtomicUsize::new(0);
    let (draped, failed) = (AtomicUsize::new(0), AtomicUsize::new(0));
    let fatal: Mutex<Option<DrapeError>> = Mutex::new(None);
    let workers = std::thread::available_parallelism().map_or(1, |n| n.get()).min(todo.len()).max(1);
    let work = || {
        loop {
            let k = next.fetch_add(1, Ordering::SeqCst);
            let Some((job, name, parsed)) = todo.get(k) else { break };
            if fatal.lock().map_or(true, |f| f.is_some()) {
                break;
            }
            let garment_rel = format!("{GARMENTS_DIR}/{name}.obj");
            let result = match parsed {
                Ok(j) => drape_job(j, &base, &out.join(&garment_rel), fabrics, opts),
                Err(message) => Err(DrapeError::Invalid(message.clone())),
            };
            let (line, error) = match result {
                Ok(report) => (json!({"job": job, "id": name, "garment": garment_rel, "report": report}), None),
                Err(e) => {
                    let message = e.to_string();
                    (json!({"job": job, "id": name, "error": message}), Some(message))
                }
            };
            let mut bytes = serde_json::to_vec(&line).unwrap_or_default();
            bytes.push(b'\n');
            let written = results.lock().map_err(|_| ()).and_then(|mut f| f.write_all(&bytes).map_err(|_| ()));
            if written.is_err() {
                if let Ok(mut f) = fatal.lock() {
                    f.get_or_insert(DrapeError::Invalid(format!("cannot write {}", results_path.display())));
                }
                break;
            }
            if error.is_some() { &failed } else { &draped }.fetch_add(1, Ordering::SeqCst);
            on_event(BatchEvent::Finished { job: *job, error });
        }
    };
    std::thread::scope(|s| {
        for _ in 0..workers {
            s.spawn(work);
        }
    });
    if let Some(e) = fatal.into_inner().ok().flatten() {
        return Err(e);
    }
    summary.draped = draped.into_inner();
    summary.failed = failed.into_inner();
    summary.seconds = t0.elapsed().as_secs_f64();
    Ok(summary)
}

fn drape_job(
    job: &BatchJob,
    base: &Path,
    garment_path: &Path,
    fabrics: &FabricLibrary,
    opts: &BatchOptions<'_>,
) -> Result<Value, DrapeError> {
    let input = job.input(base)?;
    let mut d = DrapeOptions::new(job.stages()?, opts.pen);
    d.arap = opts.arap.clone();
    d.pen_guard = opts.pen_guard;
    d.refine = opts.refine.clone();
    d.push_out = opts.push_out;
    if let Some(k) = job.refine_iters {
        d.refine.iterations = k;
    }
    // Written under a temporary name and renamed: a garment file is always whole.
    let tmp = gensim_pen::temp_path(garment_path);
    let (report, _) = drape(&input, fabrics, &d, Some(&tmp))?;
    std::fs::rename(&tmp, garment_path).map_err(|e| DrapeError::Invalid(format!("{}: {e}", garment_path.display())))?;
    serde_json::to_value(&report).map_err(|e| DrapeError::Invalid(e.to_string()))
}

/// A name that stays inside the garments folder.
fn is_file_name(name: &str) -> bool {
    !name.is_empty()
        && name != "."
        && name != ".."
        && !name.contains(['/', '\\', '\0'])
        && Path::new(name).file_name().is_some_and(|f| f == name)
}

/// The jobs already done in `path` when resuming (its torn last line, from a kill, dropped);
/// without `resume`, an error if it holds results, so that nothing is overwritten.
fn previous_results(path: &Path, resume: bool) -> Result<BTreeSet<usize>, DrapeError> {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(BTreeSet::new()),
        Err(e) => return Err(DrapeError::Invalid(format!("{}: {e}", path.display()))),
    };
    if !resume {
        if text.trim().is_empty() {
            return Ok(BTreeSet::new());
        }
        return Err(DrapeError::Invalid(format!(
            "{} already holds results: add --resume to go on, or give another --out",
            path.display()
        )));
    }
    let dir = path.parent().unwrap_or(Path::new(""));
    let mut kept = String::new();
    let mut done = BTreeSet::new();
    for line in text.lines() {
        let Ok(v) = serde_json::from_str::<Value>(line) else { continue };
        let Some(job) = v.get("job").and_then(Value::as_u64) else { continue };
        // A drape counts once its garment is there; an error counts as it is.
        let whole =
            v.get("error").is_some() || v.get("garment").and_then(Value::as_str).is_some_and(|g| dir.join(g).is_file());
        if whole {
            done.insert(job as usize);
            kept.push_str(line);
            kept.push('\n');
        }
    }
    let tmp = gensim_pen::temp_path(path);
    std::fs::write(&tmp, kept)
        .and_then(|()| gensim_pen::replace_durably(&tmp, path))
        .map_err(|e| DrapeError::Invalid(format!("{}: {e}", path.display())))?;
    Ok(done)
}
