//! The line plot of a one-axis rigging sweep ([`rowdyn::SweepLine`]): the
//! mean-speed change against the axis' value, one line per mode, the band
//! of the uncertain mean speed shaded where the model has one.

use rowdyn::rigging::{Axis, Param};
use rowdyn::SweepLine;

use crate::figures::Figure;
use crate::svg::Series;

/// The axis' values as the plot shows them, and the label: a length in cm,
/// a factor as a % change, a catch shift in ms.
fn shown(axis: &Axis) -> (Vec<f64>, String) {
    let (scale, unit) = match axis.param {
        Param::CatchShift => (1.0, "ms"),
        p if p.is_factor() => (100.0, "%"),
        _ => (100.0, "cm"),
    };
    let x = axis.values.iter().map(|v| (v - axis.param.unchanged()) * scale).collect();
    (x, format!("{} change ({unit})", axis.column()))
}

/// The figure `sweep-line`: one solid line per mode (`sweep-line-{mode}`),
/// its band (`sweep-line-{mode}-band`) under it where there is one.
/// Infeasible values leave a gap in their line's points.
pub fn sweep_line_figure(line: &SweepLine) -> Figure {
    let (x, x_label) = shown(&line.axis);
    let mut figure = Figure::new(
        "sweep-line",
        "",
        &format!("Mean boat speed change against {}", line.axis.column()),
        &x_label,
        "mean speed change (m/s)",
    );
    let mut skipped = Vec::new();
    let mut banded = false;
    for (k, m) in line.modes.iter().enumerate() {
        let name = m.mode.name();
        if let Some(why) = &m.skipped {
            skipped.push(format!("{name}: {why}"));
            continue;
        }
        let band: Vec<(f64, f64, f64)> = x.iter().zip(&m.band).filter_map(|(x, b)| b.map(|b| (*x, b.low_mps, b.high_mps))).collect();
        if band.len() >= 2 {
            banded = true;
            let id = format!("sweep-line-{name}-band");
            let label = format!("{name}: band of the mean speed");
            let (bx, lo, hi) = band.iter().fold((Vec::new(), Vec::new(), Vec::new()), |(mut a, mut b, mut c), (x, l, h)| {
                a.push(*x);
                b.push(*l);
                c.push(*h);
                (a, b, c)
            });
            figure.chart.series.push(Series::band(&id, &label, bx, lo, hi, k));
        }
        let (lx, ly): (Vec<f64>, Vec<f64>) = x.iter().zip(&m.change_mps).filter_map(|(x, c)| c.map(|c| (*x, c))).unzip();
        figure.chart.series.push(Series::line(&format!("sweep-line-{name}"), name, lx, ly, k));
    }
    let mut caption = format!(
        "Mean boat speed change from the session's rigging against the change of {}, one line per mode{}.",
        line.axis.column(),
        if banded { "; the shaded band is the change over the band of the session's mean speed (docs/model.md §9)" } else { "" }
    );
    if !skipped.is_empty() {
        caption.push_str(&format!(" Not drawn: {}.", skipped.join("; ")));
    }
    figure.caption = caption;
    figure
}
