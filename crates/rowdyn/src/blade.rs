//! The `blade` section of `rowdyn analyze` (docs/model.md §8): every rower's
//! blade coefficient `C2`, the fit's R², her mean blade slip and blade
//! efficiency, the crew's speed-matching factor and the measured stroke's
//! energy audit.

use rowdyn_calibration::{fit_blades, BladeFitSettings};
use rowdyn_dynamics::{BladeLaw, CrewModel, RowerMotion};
use serde::Serialize;

/// One rower's row (JSON `blade.rowers[]`).
#[derive(Debug, Clone, Serialize)]
pub struct BladeRow {
    /// The rower's seat.
    pub seat: rowdyn_dynamics::Seat,
    /// Her blade coefficient `C2` (pointwise × the speed factor, N·s²/m²).
    pub c2_n_s2_per_m2: Option<f64>,
    /// `C2` of the pointwise fit (N·s²/m²).
    pub c2_pointwise_n_s2_per_m2: Option<f64>,
    /// The pointwise fit's standard error (N·s²/m²).
    pub c2_std_error_n_s2_per_m2: Option<f64>,
    /// The fit's R².
    pub r_squared: Option<f64>,
    /// Drive samples fitted.
    pub samples: Option<usize>,
    /// Her mean blade slip (m/s).
    pub mean_slip_mps: Option<f64>,
    /// `W_prop / W_handle`.
    pub blade_efficiency: Option<f64>,
}

/// The section (JSON key `blade`).
#[derive(Debug, Clone, Serialize)]
pub struct BladeSection {
    /// The blade law fitted.
    pub law: BladeLaw,
    /// Drive samples above this share of the peak blade force are fitted.
    pub threshold_share: f64,
    /// Which relative motion of the rowers the speed matching and `W_crew` use.
    pub rower_motion: &'static str,
    /// Per rower, bow first.
    pub rowers: Vec<BladeRow>,
    /// The factor on `C2` that reproduces the measured mean speed.
    pub speed_factor: Option<f64>,
    /// Strokes simulated to find it.
    pub speed_factor_iterations: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// Why the speed matching did not run.
    pub speed_factor_skipped: Option<String>,
    /// The measured stroke's handle work (J).
    pub w_handle_j: Option<f64>,
    /// Work lost to slip, by the fitted law (J).
    pub w_slip_j: Option<f64>,
    /// Propulsive work (J).
    pub w_prop_j: Option<f64>,
    /// Work against the hull drag (J).
    pub w_drag_j: Option<f64>,
    /// The crew's kinetic-energy change (J).
    pub w_crew_j: Option<f64>,
    /// The balance's residual (J).
    pub closure_j: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    /// Why the fit did not run (every number then `null`).
    pub skipped: Option<String>,
    /// Rowers whose measured blade the law does not describe (negative
    /// mean slip, R² ≤ 0), one line each.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
}

/// The rowers' relative motion without a foot-force calibration: the seat
/// sensors where every rower has one; for a gate-only crew the `crew`
/// method's (the crew's total motion from the boat, as its sweeps use, so
/// both fit the same speed factor); else the handle kinematics.
fn kinematic_motion(model: &CrewModel) -> Result<(&'static str, Vec<RowerMotion>), String> {
    let (name, motions): (&'static str, Result<Vec<RowerMotion>, _>) = if model.stroke.has_all_seat_positions() {
        ("seat", model.rowers.iter().map(|r| model.seat_motion(r.seat)).collect())
    } else if !model.stroke.has_all_foot_forces() {
        ("crew", Ok(model.periodic_crew_split()))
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
        warnings: Vec::new(),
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
        warnings: fit.warnings.clone(),
    }
}
