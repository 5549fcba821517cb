//! `analyze`: every method of the thesis on one session, with its quality
//! measures (MODEL.md §5, thesis tables 6.1/6.2; JSON keys: CLI.md).

use serde::Serialize;

use crate::motion::{rmse, stroke_mean};
use crate::{CrewModel, CrewSignatures, DynamicsError, FootCorrection, HullMass, RowerMotionMethod, SeatSynchrony, Synchrony, Variant};

/// Options of an analysis.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AnalysisOptions {
    /// Measured or modelled boat acceleration in the rowers' equations.
    pub variant: Variant,
    /// Foot-force correction to apply (default: none, gain 1 offset 0).
    pub correction: Option<FootCorrection>,
}

/// The strokes found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StrokeSummary {
    /// Complete strokes detected (catches − 1).
    pub detected: usize,
    /// Strokes kept by the duration filter.
    pub kept: usize,
    /// Strokes dropped by the duration filter.
    pub dropped: usize,
    /// File-wide data-row indices of every detected catch of the reference rower.
    pub catch_indices: Vec<usize>,
    /// Stroke rate (strokes/min) of the kept strokes.
    pub rate_spm: f64,
    /// Mean kept stroke duration (s).
    pub period_s: f64,
    /// Samples per averaged stroke.
    pub samples: usize,
    /// Seat of the reference rower.
    pub reference_seat: rowdyn_signal::Seat,
}

/// A boat-acceleration method's quality.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoatAccelResult {
    /// RMSE against the measured boat acceleration (m/s²), `null` when skipped.
    pub rmse_mps2: Option<f64>,
    /// Why the method could not run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub skipped: Option<String>,
    /// For `m_sys`: which rower-motion method fed it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rower_motion: Option<&'static str>,
    /// The modelled series (not in JSON).
    #[serde(skip)]
    pub series: Option<Vec<f64>>,
}

/// A rower-motion method's quality.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowerMotionResult {
    /// Return error per rower, bow first (m), `null` when skipped.
    pub return_error_m: Option<Vec<f64>>,
    /// RMSE of the `m_sys` boat acceleration driven by this motion (m/s²).
    pub m_sys_rmse_mps2: Option<f64>,
    /// Why the method could not run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub skipped: Option<String>,
    /// Relative positions per rower, `M + 1` samples (not in JSON).
    #[serde(skip)]
    pub positions_m: Option<Vec<Vec<f64>>>,
    /// The `m_sys` boat acceleration driven by this motion (not in JSON).
    #[serde(skip)]
    pub m_sys_series: Option<Vec<f64>>,
}

/// Both boat-acceleration methods.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoatAccelResults {
    /// `F_foots` with `m_hull*` (3.20).
    pub f_foots: BoatAccelResult,
    /// `F_foots` with the thesis' `m_b*`.
    pub f_foots_thesis_mass: BoatAccelResult,
    /// `m_sys` (4.18).
    pub m_sys: BoatAccelResult,
}

/// All rower-motion methods.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowerMotionResults {
    /// Foot and handle forces.
    pub forces: RowerMotionResult,
    /// System equation.
    pub system: RowerMotionResult,
    /// Handle kinematics.
    pub handle: RowerMotionResult,
    /// Seat position.
    pub seat: RowerMotionResult,
}

/// The result of `analyze`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Analysis {
    /// Strokes.
    pub strokes: StrokeSummary,
    /// Boat-acceleration methods.
    pub boat_accel: BoatAccelResults,
    /// Rower-motion methods.
    pub rower_motion: RowerMotionResults,
    /// Mean boat speed over the stroke (m/s), from the measurement and `v_avg`.
    pub mean_speed_mps: f64,
    /// Mean speed of the `m_sys` model integrated from the catch speed (m/s).
    pub modelled_mean_speed_mps: Option<f64>,
    /// The `v_avg` used (m/s) and where it came from.
    pub v_avg_mps: f64,
    /// `manifest`, `default` or `measured`.
    pub v_avg_source: crate::Provenance,
    /// Handle work per stroke per rower, bow first (J).
    pub handle_work_j: Vec<f64>,
    /// Peak handle power per rower (W).
    pub peak_handle_power_w: Vec<f64>,
    /// The measured/modelled variant used.
    pub variant: Variant,
    /// Each seat's catch, finish and force timing relative to the stroke
    /// seat over the kept strokes, bow first (issue 14).
    pub synchrony: Vec<SeatSynchrony>,
    /// Every rower's normalised force–angle signature and how alike they are
    /// (`null` when a rower's cannot be built: see `signatures_skipped`).
    pub signatures: Option<CrewSignatures>,
    /// Why there are no signatures.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub signatures_skipped: Option<String>,
    /// What was done to the data: gaps filled, strokes dropped and why, dead channels.
    pub data: crate::DataReport,
}

fn skipped_reason(model: &CrewModel, error: &DynamicsError) -> String {
    match error {
        DynamicsError::MissingChannel { channel, .. } => match model.stroke.filtered.dead_channels.get(channel) {
            Some(reason) => format!("channel `{channel}` is dead: {reason}"),
            None => format!("the recording has no `{channel}` channel"),
        },
        other => other.to_string(),
    }
}

impl Analysis {
    /// Runs every method on `model`. Methods that need a channel the recording
    /// lacks are reported as skipped with the reason, not failed.
    pub fn run(model: &CrewModel, options: &AnalysisOptions) -> Analysis {
        let correction = options.correction.clone().unwrap_or_else(|| FootCorrection::identity(&model.crew));
        let measured = model.measured_boat_accel();
        let feed = match options.variant {
            Variant::Measured => measured.to_vec(),
            Variant::Modelled => model.evaluate(&correction, Variant::Measured).map(|e| e.boat_accel).unwrap_or_else(|_| measured.to_vec()),
        };
        let motion_result = |method: RowerMotionMethod| match model.crew_motion(method, &correction, &feed) {
            Ok(motions) => {
                let m_sys = model.boat_accel_m_sys(&motions);
                RowerMotionResult {
                    return_error_m: Some(motions.iter().map(|m| m.return_error_m()).collect()),
                    m_sys_rmse_mps2: Some(rmse(measured, &m_sys)),
                    skipped: None,
                    positions_m: Some(motions.into_iter().map(|m| m.position_m).collect()),
                    m_sys_series: Some(m_sys),
                }
            }
            Err(e) => RowerMotionResult {
                return_error_m: None,
                m_sys_rmse_mps2: None,
                skipped: Some(skipped_reason(model, &e)),
                positions_m: None,
                m_sys_series: None,
            },
        };
        let mut rower_motion = RowerMotionResults {
            forces: motion_result(RowerMotionMethod::Forces),
            system: motion_result(RowerMotionMethod::System),
            handle: motion_result(RowerMotionMethod::Handle),
            seat: motion_result(RowerMotionMethod::Seat),
        };
        // A dead accelerometer: nothing can be compared with the boat, and the
        // rower equations that take the boat's acceleration are fed zeros.
        let dead_accel = model
            .stroke
            .filtered
            .dead_channels
            .get(&rowdyn_signal::Channel::BOAT_ACCEL)
            .map(|r| format!("channel `boat_accel` is dead: {r}"));
        if let Some(reason) = &dead_accel {
            for result in [&mut rower_motion.forces, &mut rower_motion.system] {
                *result = RowerMotionResult {
                    return_error_m: None,
                    m_sys_rmse_mps2: None,
                    skipped: Some(reason.clone()),
                    positions_m: None,
                    m_sys_series: None,
                };
            }
            for result in [&mut rower_motion.handle, &mut rower_motion.seat] {
                result.m_sys_rmse_mps2 = None;
                result.m_sys_series = None;
            }
        }
        let f_foots = |mass| match (&dead_accel, model.boat_accel_f_foots(&correction, mass)) {
            (Some(reason), _) => BoatAccelResult { rmse_mps2: None, skipped: Some(reason.clone()), rower_motion: None, series: None },
            (None, Ok(series)) => {
                BoatAccelResult { rmse_mps2: Some(rmse(measured, &series)), skipped: None, rower_motion: None, series: Some(series) }
            }
            (None, Err(e)) => {
                BoatAccelResult { rmse_mps2: None, skipped: Some(skipped_reason(model, &e)), rower_motion: None, series: None }
            }
        };
        let m_sys = match &dead_accel {
            Some(reason) => BoatAccelResult { rmse_mps2: None, skipped: Some(reason.clone()), rower_motion: None, series: None },
            None => Self::m_sys(&rower_motion),
        };
        let dt = model.dt_s();
        let signatures = CrewSignatures::of(&model.stroke, &model.crew);
        let modelled_mean_speed_mps = m_sys.series.as_ref().map(|accel| {
            let velocity = model.boat_velocity(accel);
            stroke_mean(&velocity, model.samples())
        });
        Analysis {
            strokes: StrokeSummary {
                detected: model.stroke.strokes.detected(),
                kept: model.stroke.strokes.kept.len(),
                dropped: model.stroke.strokes.dropped.len(),
                catch_indices: model.stroke.strokes.catches.iter().map(|c| c + model.stroke.filtered.first_row).collect(),
                rate_spm: 60.0 / model.stroke.period_s(),
                period_s: model.stroke.period_s(),
                samples: model.samples(),
                reference_seat: model.stroke.reference_seat,
            },
            boat_accel: BoatAccelResults { f_foots: f_foots(HullMass::Hull), f_foots_thesis_mass: f_foots(HullMass::Thesis), m_sys },
            rower_motion,
            mean_speed_mps: stroke_mean(&model.boat_speed_mps, model.samples()),
            modelled_mean_speed_mps,
            v_avg_mps: model.constants.v_avg,
            v_avg_source: model.constants.v_avg_source,
            handle_work_j: model.rowers.iter().map(|r| r.handle_work_j(dt)).collect(),
            peak_handle_power_w: model.rowers.iter().map(|r| r.handle_power_w.iter().cloned().fold(f64::MIN, f64::max)).collect(),
            variant: options.variant,
            synchrony: Synchrony::of(&model.stroke, &model.crew).seats,
            signatures: signatures.as_ref().ok().cloned(),
            signatures_skipped: signatures.err().map(|e| e.to_string()),
            data: crate::DataReport::of(&model.stroke),
        }
    }

    /// `m_sys` with the rowers' motion from `forces` when every rower has a
    /// foot force, else `seat`, else `handle` (CLI.md), taken from the
    /// rower-motion results that already computed it.
    fn m_sys(motion: &RowerMotionResults) -> BoatAccelResult {
        let mut reasons = Vec::new();
        for (method, result) in [
            (RowerMotionMethod::Forces, &motion.forces),
            (RowerMotionMethod::Seat, &motion.seat),
            (RowerMotionMethod::Handle, &motion.handle),
        ] {
            match (&result.m_sys_series, result.m_sys_rmse_mps2) {
                (Some(series), Some(rmse_mps2)) => {
                    return BoatAccelResult {
                        rmse_mps2: Some(rmse_mps2),
                        skipped: None,
                        rower_motion: Some(method.name()),
                        series: Some(series.clone()),
                    };
                }
                _ => reasons.push(format!("{}: {}", method.name(), result.skipped.as_deref().unwrap_or("not computed"))),
            }
        }
        BoatAccelResult { rmse_mps2: None, skipped: Some(reasons.join("; ")), rower_motion: None, series: None }
    }
}
