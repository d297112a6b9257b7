//! The stability suite in its quick form: every extreme case gives finite output or a clear
//! error, never a panic; NaN input is an error that names the problem.

use gensim_drape::{PenRuntime, stability_suite};

#[test]
fn extreme_cases_are_finite_or_clear_errors() {
    let pen = PenRuntime::shipped(&gensim_losses::cpu_device()).expect("shipped model");
    let rows = stability_suite(&pen, true, 5).expect("suite runs");
    for r in &rows {
        eprintln!("{:<50} {:>8.0} ms  {}", r.case, r.ms, r.outcome);
        assert!(r.is_acceptable(), "{}: {}", r.case, r.outcome);
        if r.outcome == "ok" {
            assert!(r.energy_total.is_some_and(f64::is_finite), "{}", r.case);
        }
    }
    let nan = rows.iter().find(|r| r.case.contains("NaN")).expect("NaN case");
    assert!(nan.outcome.starts_with("error") && nan.outcome.contains("non-finite"), "{}", nan.outcome);
    // The physical extremes must drape, not just fail politely.
    for case in ["leather", "hip flexion", "crossed legs", "arms through", "inside the body"] {
        let r = rows.iter().find(|r| r.case.contains(case)).expect("case");
        assert_eq!(r.outcome, "ok", "{}", r.case);
    }
}
