use std::path::Path;

use gensim_render::{LinePlot, Marker, Series};

use crate::TrainError;

/// Plots a run's `log.jsonl`: training loss per step (thin), and per epoch the mean training
/// loss, the validation loss of ARAP + PEN and of ARAP alone (log scale), to `png`.
pub fn plot_curves(log: &Path, png: &Path) -> Result<(), TrainError> {
    let text = std::fs::read_to_string(log).map_err(|source| TrainError::Io { path: log.into(), source })?;
    let (mut steps, mut train, mut val, mut arap) = (vec![], vec![], vec![], vec![]);
    let mut steps_per_epoch = 1.0f64;
    for line in text.lines() {
        let Ok(v) = serde_json::from_str::<serde_json::Value>(line) else { continue };
        let step = v["step"].as_f64().unwrap_or(0.0);
        let total = |k: &str| v[k]["total"].as_f64();
        match v["kind"].as_str() {
            Some("step") => {
                if let Some(t) = v["terms"]["total"].as_f64() {
                    steps.push((step, t));
                }
            }
            Some("epoch") => {
                let epoch = v["epoch"].as_f64().unwrap_or(0.0) + 1.0;
                steps_per_epoch = (step / epoch).max(1.0);
                for (list, key) in [(&mut train, "train"), (&mut val, "val"), (&mut arap, "val_arap")] {
                    if let Some(t) = total(key) {
                        list.push((step, t));
                    }
                }
            }
            _ => {}
        }
    }
    let series = [
        ("train, per step", steps, Marker::None, true),
        ("train, epoch mean", train, Marker::Circle, true),
        ("held-out ARAP+PEN", val, Marker::Square, true),
        ("held-out ARAP alone", arap, Marker::Triangle, true),
    ];
    let plot = LinePlot {
        title: "PEN training (physics loss)".into(),
        x_label: format!("step ({steps_per_epoch:.0} per epoch)"),
        y_label: "loss (log)".into(),
        log_x: false,
        log_y: true,
        series: series
            .into_iter()
            .enumerate()
            .map(|(i, (name, points, marker, line))| Series { marker, ..Series::styled(i, name, points, line) })
            .map(|s| if s.marker == Marker::None { Series { rgb: [175, 185, 225], ..s } } else { s })
            .collect(),
    };
    plot.write_png(png, 900, 560).map_err(|e| TrainError::Checkpoint { path: png.into(), message: e.to_string() })
}
