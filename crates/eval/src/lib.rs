//! How good and how fast the drape is: the benchmarks (`gensim bench`), the demo
//! (`gensim demo`), the stability suite and the error-against-run-time report (`gensim eval`);
//! `examples/fit_energy.rs` fits refinement against an outside cloth simulator's drapes
//! (`tools/reference/`).
//!
//! Architecture invariant: measures the pipeline through the public API of `gensim-drape` and
//! the stage crates; nothing here is part of a drape.

mod bench;
mod demo;
mod error;
mod evaluation;
mod stability;

pub use bench::{
    BenchRow, bench_arap, bench_losses, bench_pen, bench_query, bench_refine, median, sequence_bench_row,
    walk_skirt_scene,
};
pub use demo::{DemoGarment, run_demo, stages_file_name};
pub use error::EvalError;
pub use evaluation::{
    EvalConfig, EvalRow, SceneScore, error_vs_time_plot, eval_table, evaluate_methods, held_out_specs, read_rows,
    write_report,
};
pub use stability::{Expect, STABILITY_K, StabilityRow, stability_report, stability_suite, stability_table};
