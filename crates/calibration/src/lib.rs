//! # rowdyn-calibration
//!
//! Calibration of the crew model of `rowdyn-dynamics` (MODEL.md §6):
//!
//! * **Foot-force gain and offset** of every rower, `F' = g·F + o`, for the
//!   thesis' best model (`m_sys` boat acceleration with the `forces` rower
//!   motion). The residuals — boat acceleration `r_acc = ẍ_meas − ẍ_mod(p)`
//!   and each rower's return error `r_ret,i = u_r,i(t_final; p)` — are affine
//!   in `p = [g_1, o_1, …, g_N, o_N]` and are built exactly by linearity
//!   ([`AffineResiduals`]). The thesis objective (4.21)
//!   `RMSE(r_acc) + Σ_i |r_ret,i|` is solved exactly as a second-order-cone
//!   program, or a weighted bounded least-squares objective as a quadratic
//!   program, both with clarabel ([`calibrate`], [`solve`]).
//! * **Joint calibration** over several sessions or steady segments of the
//!   same crew: one `(g_i, o_i)` per rower, the sum of every session's
//!   objective ([`calibrate_joint`]).
//! * **Bootstrap intervals**: strokes resampled with replacement, re-averaged
//!   and re-solved in parallel, seeded ([`bootstrap`]).
//! * **Model-parameter fit** of `%rb, %added, C1, v_avg` by bounded
//!   Gauss–Newton with clarabel least-squares steps ([`fit_parameters`]).
//!
//! Every solve checks clarabel's status: anything but `Solved` (for instance
//! `PrimalInfeasible`) is a [`CalibrationError::NotSolved`] naming it.
//!
//! ## Example
//!
//! ```no_run
//! use rowdyn_calibration::{calibrate, CalibrationSettings, Objective};
//! use rowdyn_dynamics::{CrewModel, CrewStroke, ProcessSettings, Session, Variant};
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let session = Session::load(std::path::Path::new("fixtures/sessions/lw2x_32/lw2x_32.ron"))?;
//! let stroke = CrewStroke::from_recording(&session.crew, &session.recording, &ProcessSettings::default())?;
//! let model = CrewModel::new(&session.crew, &session.constants, stroke)?;
//! let settings = CalibrationSettings { objective: Objective::Thesis, variant: Variant::Measured, ..Default::default() };
//! let result = calibrate(&model, &settings)?;
//! for rower in &result.rowers {
//!     println!("seat {}: gain {:.4}, offset {:.1} N", rower.seat, rower.gain, rower.offset_n);
//! }
//! println!("RMSE {:.3} → {:.3} m/s², {} after {} iterations",
//!          result.rmse_mps2_before, result.rmse_mps2_after, result.solver.status, result.solver.iterations);
//! // `result` serializes to the keys of `rowdyn calibrate --json` (CLI.md).
//! # Ok(())
//! # }
//! ```

#![deny(missing_docs)]

mod affine;
mod bootstrap;
mod error;
mod foot;
mod params;
mod settings;
mod solve;

pub use affine::AffineResiduals;
pub use bootstrap::{bootstrap, quantile, resampled_model, BootstrapSettings};
pub use error::CalibrationError;
pub use foot::{calibrate, calibrate_joint, check_same_rowers, BootstrapSummary, Calibration, RowerCalibration, SessionCalibration};
pub use params::{
    fit_parameters, model_with_constants, FittedParameter, FootForces, ParameterBounds, ParameterFit, ParameterFitSettings, PARAMETER_NAMES,
};
pub use rowdyn_dynamics::{FootCorrection, Variant};
pub use settings::{Bounds, CalibrationSettings, Interval, Objective, SolverSettings, Weights};
pub use solve::{bounded_least_squares, objective_value, solve, Solution, SolverReport};
