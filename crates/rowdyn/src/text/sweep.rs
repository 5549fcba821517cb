//! What `rowdyn sweep` says beside its table, and `rowdyn sweep
//! --optimise` instead of one: the baseline, the fastest configuration and
//! its checks (energy audit, band, the simulation's resolution).

use rowdyn_rigging::{Bound, ChangeBand, EnergyAudit, RefinedBest};

use super::{assumed_lines, say};
use crate::table::change_text;
use crate::{OptimiseReport, SweepReport};

/// What `rowdyn sweep --optimise` says: the assumed values, the mode, the
/// baseline and the optimum.
#[must_use]
pub fn optimise_summary(report: &OptimiseReport) -> Vec<String> {
    let mut lines = assumed_lines(&report.assumed);
    lines.push(format!(
        "mode {} · baseline mean speed {:.4} m/s · {} evaluations",
        report.mode.name(),
        report.baseline_mean_speed_mps,
        report.optimised.evaluations
    ));
    lines.extend(refined_lines("optimum", &report.optimised, report.baseline_mean_speed_mps));
    lines
}

/// What `rowdyn sweep` says after its table (on standard error): the
/// assumed values, the run, the baseline and its energy audit, the band,
/// the fastest configuration with its checks, and the refined optimum.
#[must_use]
pub fn sweep_summary(report: &SweepReport) -> Vec<String> {
    let mut lines = Vec::new();
    let out = &mut lines;
    let s = &report.summary;
    out.extend(assumed_lines(&report.assumed));
    for note in &report.notes {
        say!(out, "note: {note}");
    }
    say!(
        out,
        "{} configurations ({} feasible) in {:.2} s on {} threads ({:.0} configurations/s)",
        s.configurations,
        s.feasible,
        s.elapsed_s,
        report.threads,
        report.configurations_per_s
    );
    say!(
        out,
        "mode {} · baseline {:.4} m/s (rower motion: {}{})",
        s.mode.name(),
        s.baseline_mean_speed_mps,
        s.rower_motion,
        if report.calibrated { ", calibrated foot forces" } else { "" }
    );
    if let Some(a) = &s.baseline_audit {
        say!(out, "  baseline energy per stroke: {}", audit_line(a));
    }
    match &s.speed_band {
        Some(b) if b.skipped.is_none() => say!(
            out,
            "  every row also solved at the mean speed's band ends {:.3} and {:.3} m/s (columns mean_speed_change_low_mps, mean_speed_change_high_mps)",
            b.low_mps,
            b.high_mps
        ),
        Some(b) => say!(out, "  no band for the changes: {}", b.skipped.as_deref().unwrap_or_default()),
        None => {}
    }
    if s.energy_creating > 0 {
        say!(
            out,
            "  {} of {} feasible configurations create energy (implied blade slip < 0, or a closure beyond 1 % of W_handle: column creates_energy): \
             their speed is not paid for by an energy balance",
            s.energy_creating, s.feasible
        );
    }
    if let Some(best) = &s.best {
        let changes: Vec<String> =
            report.columns.iter().zip(&best.values).zip(&report.params).map(|((c, v), p)| format!("{c} {}", change_text(*p, *v))).collect();
        say!(
            out,
            "fastest: {} → {:.4} m/s ({:+.4} m/s)",
            changes.join(", "),
            best.mean_speed_mps,
            best.mean_speed_mps - s.baseline_mean_speed_mps
        );
        say!(out, "  handle work {} J", best.work_j.iter().map(|w| format!("{w:.0}")).collect::<Vec<_>>().join(" / "));
        if let Some(band) = &best.mean_speed_change_band {
            say!(out, "  over the mean speed's band: {}", band_text(band));
        }
        if let Some(a) = &best.audit {
            say!(out, "  its energy per stroke: {}", audit_line(a));
        }
        if let Some(half) = best.gain_at_half_step_mps {
            say!(out, "{}", resolution_line(best.mean_speed_mps - s.baseline_mean_speed_mps, half));
        }
        if let Some(r) = &report.refined {
            out.extend(refined_lines("refined optimum", r, s.baseline_mean_speed_mps));
        }
        if !report.best_on_bounds.is_empty() {
            say!(out, "  at the edge of the grid: {} — the optimum may lie beyond; widen those axes", report.best_on_bounds.join(", "));
        }
    }
    lines
}

/// One line of an energy audit (docs/model.md §8).
fn audit_line(a: &EnergyAudit) -> String {
    let mut line = format!(
        "W_handle {:.1} J = W_slip {:.1} + W_drag {:.1} + W_crew {:.1} (closure {:+.2e} J), W_prop {:.1} J",
        a.w_handle_j, a.w_slip_j, a.w_drag_j, a.w_crew_j, a.closure_j, a.w_prop_j
    );
    if let Some(r) = a.blade_law_ratio {
        line.push_str(&format!(", blade-law ratio {r:.3}"));
    }
    if a.creates_energy {
        line.push_str(&format!(
            " — CREATES ENERGY (implied slip {:.1} J, closure {:+.1} % of W_handle)",
            a.implied_slip_j,
            100.0 * a.closure_share()
        ));
    }
    line
}

/// Whether a gain solved at the model's steps (`gain`) and at half of
/// them (`half`) is within the simulation's resolution: the half-step gain
/// no more than twice what the steps moved it (or of the other sign).
fn within_resolution(gain: f64, half: f64) -> bool {
    half.abs() <= 2.0 * (gain - half).abs()
}

/// The gain of a `Hydrodynamic` answer checked at half the simulation's
/// steps, and whether that leaves it distinguishable from no change.
fn resolution_line(gain: f64, half: f64) -> String {
    let moved = (gain - half).abs();
    let mut line = format!("  at half the simulation's steps: {half:+.4} m/s (the steps move this gain by {moved:.1e} m/s)");
    if within_resolution(gain, half) {
        line.push_str(" — within the simulation's resolution: the model cannot tell it from the session's rigging");
    }
    line
}

/// A change's band over the mean speed's band, "not resolved" when it spans zero.
fn band_text(band: &ChangeBand) -> String {
    let verdict = if band.resolved() { "" } else { " — not resolved: the band spans zero, the data cannot tell whether it is faster" };
    format!("{:+.4} … {:+.4} m/s{verdict}", band.low_mps, band.high_mps)
}

/// A refined or optimised configuration: its axes (and which end on a
/// bound), its gain over `baseline`, its band, audit and resolution.
#[must_use]
pub fn refined_lines(label: &str, r: &RefinedBest, baseline: f64) -> Vec<String> {
    let mut lines = Vec::new();
    let out = &mut lines;
    let axes: Vec<String> = r
        .axes
        .iter()
        .map(|a| {
            let edge = match a.bound {
                Bound::Lower => " (on the lower bound)",
                Bound::Upper => " (on the upper bound)",
                _ => "",
            };
            format!("{} {}{edge}", a.name(), change_text(a.param, a.value_m))
        })
        .collect();
    say!(out, "{label}: {} → {:.4} m/s ({:+.4} m/s)", axes.join(", "), r.mean_speed_mps, r.mean_speed_mps - baseline);
    if let Some(band) = &r.mean_speed_change_band {
        say!(out, "  over the mean speed's band: {}", band_text(band));
    }
    if let Some(a) = &r.audit {
        say!(out, "  its energy per stroke: {}", audit_line(a));
    }
    if let Some(half) = r.gain_at_half_step_mps {
        say!(out, "{}", resolution_line(r.mean_speed_mps - baseline, half));
        let start = &r.grid_best;
        if let (Some(start_half), true) = (start.gain_at_half_step_mps, start.values != r.values) {
            // The search moved on from its start: by more than the steps could?
            let (ahead, ahead_half) = (r.mean_speed_mps - start.mean_speed_mps, half - start_half);
            if ahead_half <= 0.0 || within_resolution(ahead, ahead_half) {
                say!(
            out,
                    "  its gain over its start ({ahead:+.1e} m/s; {ahead_half:+.1e} at half the steps) is within the simulation's resolution: \
                     the model cannot tell the two apart"
                );
            }
        }
    }
    if r.axes.iter().any(|a| a.bound.on_bound()) {
        say!(out, "  an axis on a bound: the optimum may lie beyond the range searched");
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_gain_the_steps_could_make_is_within_the_resolution() {
        let clear = resolution_line(0.0165, 0.01652);
        assert!(clear.contains("+0.0165 m/s") && clear.contains("2.0e-5 m/s") && !clear.contains("resolution"), "{clear}");
        // The half-step gain no more than twice what the steps moved it, or of the other sign.
        assert!(resolution_line(3e-4, 1.5e-4).contains("within the simulation's resolution"));
        assert!(resolution_line(1e-4, -2e-5).contains("within the simulation's resolution"));
    }
}
