//! # rowdyn-calibration
//!
//! Calibration of the crew model of `rowdyn-dynamics` (docs/model.md §6):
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
//! * **Blade coefficients** `C2` of the slipping-blade model (docs/model.md §8):
//!   pointwise by bounded least squares with clarabel, then a crew-wide
//!   factor that makes the forward simulation reproduce the measured mean
//!   speed; the measured stroke's energy audit ([`fit_blades`]).
//! * **Kinematic rower model** for crews with gate sensors only: the
//!   rowers' centres of mass as a function of their handle paths, fitted to
//!   the boat by bounded least squares and cross-validated over halves of
//!   the strokes ([`fit_kinematic`], [`kinematic_model`]).
//!
//! Every solve checks clarabel's status: anything but `Solved` (for instance
//! `PrimalInfeasible`) is a [`CalibrationError::NotSolved`] naming it.
//!
//! ## Telling the rowers of a crew boat apart
//!
//! The boat acceleration depends on the foot forces only through their sum
//! over the crew, and the rowers of a crew push with nearly proportional
//! force curves. So (4.21) pins the crew's *total* correction, but each
//! rower's split comes only from her return error, one equation in her two
//! unknowns. On synthetic twins with realistic noise the thesis objective
//! recovers a single sculler to ±0.002 but misses individual gains of a
//! double by 0.05–0.12 and drives a quad's to the bounds; a joint fit over
//! paces helps only as far as the force curves differ between the paces.
//!
//! [`Objective::Balanced`] (the default) adds, beyond the thesis, every rower's
//! final relative velocity `u̇_r,i(t_final)` (a periodic stroke returns to
//! rest relative to the boat: a second equation per rower, weighting her
//! foot force uniformly where the return error weights it towards the catch)
//! to a weighted least-squares objective. It recovers every rower of every
//! twin crew to a few thousandths in gain and about a newton in offset, with
//! the boat-acceleration RMSE at the level of the true correction's.
//!
//! ## Example
//!
//! ```
//! use rowdyn_calibration::{calibrate, CalibrationSettings, Objective, SolveStatus, Variant};
//! use rowdyn_dynamics::ProcessSettings;
//! use rowdyn_session::Session;
//!
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! let session = Session::load(std::path::Path::new("../../fixtures/sessions/lw2x_32/lw2x_32.ron"))?;
//! let model = session.crew_model(&ProcessSettings::default())?;
//!
//! // The thesis objective (4.21) as a second-order-cone program.
//! let settings = CalibrationSettings { objective: Objective::Thesis, variant: Variant::Measured, ..Default::default() };
//! let thesis = calibrate(&model, &settings)?;
//! println!("RMSE {:.3} → {:.3} m/s², {} after {} iterations",
//!          thesis.rmse_mps2_before, thesis.rmse_mps2_after, thesis.solver.status, thesis.solver.iterations);
//!
//! // Per-rower gains and offsets of a crew boat: the default, balanced objective.
//! let result = calibrate(&model, &CalibrationSettings::default())?;
//! for rower in &result.rowers {
//!     println!("seat {}: gain {:.4}, offset {:.1} N", rower.seat, rower.gain, rower.offset_n);
//! }
//! assert_eq!(result.objective_kind, Objective::Balanced);
//! assert_eq!(result.solver.status, SolveStatus::Solved);
//! // The twin's sensor error is gain 0.99 / 0.947, offset −43.5 / −52.1 N.
//! assert!((result.rowers[1].gain - 0.947).abs() < 0.005);
//! // `result` serializes to the keys of `rowdyn calibrate --json` (docs/cli.md).
//! # Ok(())
//! # }
//! ```

#![deny(missing_docs)]

mod active_set;
mod affine;
mod blade;
mod blade_bounds;
mod bootstrap;
mod error;
pub mod faults;
mod foot;
mod identify;
mod kinematic;
mod params;
mod settings;
mod solve;
mod status;

pub use affine::AffineResiduals;
pub use blade::{fit_blades, BladeFit, BladeFitSettings, RowerBladeFit, SpeedMatch, SLIP_LOSS_TOLERANCE};
pub use blade_bounds::{
    blade_findings, BladeCause, BladeClassRange, BladeFinding, BladeFindingKind, BladeInput, PLAUSIBLE_FACTOR, SPEED_MATCH_RANGE,
};
pub use bootstrap::{bootstrap, bootstrap_until, bootstrap_with_progress, quantile, resampled_model, BootstrapSettings};
pub use error::CalibrationError;
pub use foot::{calibrate, calibrate_joint, check_same_rowers, BootstrapSummary, Calibration, RowerCalibration, SessionCalibration};
pub use kinematic::{
    cross_validate_kinematic, fit_kinematic, kinematic_model, score as kinematic_rmse, CrossValidation, KinematicBounds, KinematicFit,
    KinematicSettings, KinematicSharing,
};
pub use params::{fit_parameters, FittedParameter, FootForces, ParameterBounds, ParameterFit, ParameterFitSettings, PARAMETER_NAMES};
pub use rowdyn_dynamics::{FootCorrection, Variant};
pub use settings::{Bounds, CalibrationSettings, Interval, Objective, SolverSettings, Weights};
pub use solve::{bounded_least_squares, objective_value, solve, Solution};
pub use status::{SolveStatus, SolverReport};
