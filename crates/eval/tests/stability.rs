//! The stability suite in its quick form (no 100k-vertex case; the default K): every
//! case meets the bound it states, and NaN input is an error that names the problem.

use gensim_drape::{PenRuntime, Stages};
use gensim_eval::{STABILITY_K, stability_suite};

#[test]
fn every_case_meets_its_bound() {
    let pen = Stages::DEFAULT.pen.then(|| PenRuntime::shipped(&gensim_tensor::cpu_device()).expect("shipped model"));
    let rows = stability_suite(pen.as_ref(), true, STABILITY_K).expect("suite runs");
    for r in &rows {
        eprintln!("{:<50} {:>8.0} ms  {:<40} {:?} {:?}", r.case, r.ms, r.outcome, r.collision_pct, r.edge_error_mm);
    }
    let failed: Vec<String> =
        rows.iter().filter(|r| !r.passed()).map(|r| format!("{}: {} ({:?})", r.case, r.bound, r.failure)).collect();
    assert!(failed.is_empty(), "cases that missed their bound: {failed:#?}");
    assert!(rows.iter().any(|r| r.case.contains("NaN")), "the NaN case ran");
}
