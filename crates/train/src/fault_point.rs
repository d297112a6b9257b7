use std::sync::atomic::{AtomicUsize, Ordering};

/// The environment variable that arms [`fault_point`]: `N` aborts the run at its N-th point.
pub const ABORT_AT_ENV: &str = "GENSIM_TRAIN_ABORT_AT";

static PASSED: AtomicUsize = AtomicUsize::new(0);

/// A place between two durable writes of a checkpoint. With [`ABORT_AT_ENV`] set to `N`, the
/// N-th point a process reaches aborts it on the spot (no unwinding, no flush), as a kill there
/// would; tests use it to stop a run inside a checkpoint write at a known place. Unset, it costs
/// one environment lookup.
pub fn fault_point() {
    let Some(at) = std::env::var(ABORT_AT_ENV).ok().and_then(|v| v.parse::<usize>().ok()) else { return };
    if PASSED.fetch_add(1, Ordering::SeqCst) + 1 == at {
        std::process::abort();
    }
}
