//! The `blade` section of `rowdyn analyze` (MODEL.md §8): every rower's
//! blade coefficient `C2`, the fit's R², her mean blade slip and blade
//! efficiency, the crew's speed-matching factor and the measured stroke's
//! energy audit.

use rowdyn::calibration::{fit_blades, BladeFitSettings};
use rowdyn::dynamics::{BladeLaw, CrewModel, RowerMotion};
use serde::Serialize;

use crate::output::{cell, say};

/// One rower's row (JSON `blade.rowers[]`).
#[derive(Debug, Serialize)]
pub struct BladeRow {
    seat: rowdyn::dynamics::Seat,
    c2_n_s2_per_m2: Option<f64>,
    c2_pointwise_n_s2_per_m2: Option<f64>,
    c2_std_error_n_s2_per_m2: Option<f64>,
    r_squared: Option<f64>,
    samples: Option<usize>,
    mean_slip_mps: Option<f64>,
    blade_efficiency: Option<f64>,
}

/// The section (JSON key `blade`).
#[derive(Debug, Serialize)]
pub struct BladeSection {
    law: BladeLaw,
    threshold_share: f64,
    /// Which relative motion of the rowers the speed matching and `W_crew` use.
    rower_motion: &'static str,
    rowers: Vec<BladeRow>,
    speed_factor: Option<f64>,
    speed_factor_iterations: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    speed_factor_skipped: Option<String>,
    w_handle_j: Option<f64>,
    w_slip_j: Option<f64>,
    w_prop_j: Option<f64>,
    w_drag_j: Option<f64>,
    w_crew_j: Option<f64>,
    closure_j: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    skipped: Option<String>,
}

/// The rowers' relative motion without a foot-force calibration: the seat
/// sensors where every rower has one, else the handle kinematics.
fn kinematic_motion(model: &CrewModel) -> Result<(&'static str, Vec<RowerMotion>), String> {
    let (name, motions): (&'static str, Result<Vec<RowerMotion>, _>) = if model.stroke.has_all_seat_positions() {
        ("seat", model.rowers.iter().map(|r| model.seat_motion(r.seat)).collect())
    } else {
        ("handle", model.rowers.iter().map(|r| model.handle_motion(r.seat)).collect())
    };
    motions.map(|m| (name, m)).map_err(|e| e.to_string())
}

/// Fits the blades of `model` for `analyze`; a fit that cannot run keeps
/// every key with `null` numbers and a `skipped` reason.
pub fn blade_section(model: &CrewModel) -> BladeSection {
    let settings = BladeFitSettings::default();
    let empty = |rower_motion: &'static str, reason: String| BladeSection {
        law: settings.law,
        threshold_share: settings.threshold_share,
        rower_motion,
        rowers: model
            .rowers
            .iter()
            .map(|r| BladeRow {
                seat: r.seat,
                c2_n_s2_per_m2: None,
                c2_pointwise_n_s2_per_m2: None,
                c2_std_error_n_s2_per_m2: None,
                r_squared: None,
                samples: None,
                mean_slip_mps: None,
                blade_efficiency: None,
            })
            .collect(),
        speed_factor: None,
        speed_factor_iterations: None,
        speed_factor_skipped: None,
        w_handle_j: None,
        w_slip_j: None,
        w_prop_j: None,
        w_drag_j: None,
        w_crew_j: None,
        closure_j: None,
        skipped: Some(reason),
    };
    let (rower_motion, motions) = match kinematic_motion(model) {
        Ok(m) => m,
        Err(e) => return empty("none", e),
    };
    let fit = match fit_blades(model, &motions, &settings) {
        Ok(f) => f,
        Err(e) => return empty(rower_motion, e.to_string()),
    };
    BladeSection {
        law: fit.law,
        threshold_share: fit.threshold_share,
        rower_motion,
        rowers: fit
            .rowers
            .iter()
            .map(|r| BladeRow {
                seat: r.seat,
                c2_n_s2_per_m2: Some(r.c2_n_s2_per_m2),
                c2_pointwise_n_s2_per_m2: Some(r.c2_pointwise_n_s2_per_m2),
                c2_std_error_n_s2_per_m2: Some(r.c2_std_error_n_s2_per_m2),
                r_squared: Some(r.r_squared),
                samples: Some(r.samples),
                mean_slip_mps: Some(r.mean_slip_mps),
                blade_efficiency: Some(r.blade_efficiency),
            })
            .collect(),
        speed_factor: fit.speed_match.as_ref().map(|s| s.factor),
        speed_factor_iterations: fit.speed_match.as_ref().map(|s| s.iterations),
        speed_factor_skipped: fit.speed_match_skipped.clone(),
        w_handle_j: Some(fit.w_handle_j),
        w_slip_j: Some(fit.w_slip_j),
        w_prop_j: Some(fit.w_prop_j),
        w_drag_j: Some(fit.w_drag_j),
        w_crew_j: Some(fit.w_crew_j),
        closure_j: Some(fit.closure_j),
        skipped: None,
    }
}

/// The section as a table.
pub fn print_blade_section(b: &BladeSection) {
    say!();
    say!(
        "blade ({}, fitted on drive samples above {:.0} % of the peak blade force; rower motion: {})",
        b.law.name(),
        100.0 * b.threshold_share,
        b.rower_motion
    );
    if let Some(reason) = &b.skipped {
        say!("  skipped: {reason}");
        return;
    }
    say!("  seat  C2 (N·s²/m²)  pointwise   ± s.e.     R²  samples  mean slip (m/s)  efficiency");
    for r in &b.rowers {
        say!(
            "  {:>4}  {:>13}  {:>9}  {:>7}  {:>5}  {:>7}  {:>15}  {:>10}",
            r.seat.to_string(),
            cell(r.c2_n_s2_per_m2, 1),
            cell(r.c2_pointwise_n_s2_per_m2, 1),
            cell(r.c2_std_error_n_s2_per_m2, 2),
            cell(r.r_squared, 3),
            r.samples.map_or("—".to_owned(), |n| n.to_string()),
            cell(r.mean_slip_mps, 3),
            cell(r.blade_efficiency, 3)
        );
    }
    match (b.speed_factor, &b.speed_factor_skipped) {
        (Some(f), _) => say!(
            "  speed-matching factor {f:.4} ({} strokes simulated): C2 = pointwise × factor reproduces the measured mean speed",
            b.speed_factor_iterations.unwrap_or(0)
        ),
        (None, Some(reason)) => say!("  speed-matching factor skipped: {reason}"),
        _ => {}
    }
    let closure_share = match (b.closure_j, b.w_handle_j) {
        (Some(c), Some(h)) if h != 0.0 => format!(" ({:+.1} %)", 100.0 * c / h),
        _ => String::new(),
    };
    say!(
        "  energy per stroke (J): W_handle {}  W_slip {}  W_prop {}  W_drag {}  W_crew {}  closure {}{closure_share}",
        cell(b.w_handle_j, 1),
        cell(b.w_slip_j, 1),
        cell(b.w_prop_j, 1),
        cell(b.w_drag_j, 1),
        cell(b.w_crew_j, 1),
        cell(b.closure_j, 1)
    );
}
