//! # rowdyn-rigging
//!
//! Rigging what-ifs for a rowing crew (docs/model.md §7, §8, thesis chapter 5):
//! the force-constrained rigging model, the two "beyond the thesis" modes and
//! the slipping blade ([`Mode`]), the energy audit of every configuration
//! ([`EnergyAudit`]), the validity checks of thesis appendix C, `Sweep(...)`
//! files (docs/formats.md), parallel grid sweeps streamed to CSV (docs/cli.md `sweep
//! --out`, the audit appended), a best-configuration search within the
//! grid's ranges ([`refine_best`]) and a bounded optimiser for many axes
//! ([`optimise_bounded`]).
//!
//! The model keeps, from the calibrated `m_sys` baseline, every rower's
//! handle force `F_handle,X`, `F_handle,Y` (boat frame), the handle path
//! `u_handle = l_in*·sin θ`, her relative motion `ü_r` and the drag fixed, and
//! recomputes the oar angle `θ' = asin(u_handle'/l_in*')`, the blade force and
//! the boat acceleration (4.18). With no change it reproduces the baseline.
//! Span only enters the validity checks. An oar-length change keeps the
//! inboard and the oar mass (`I_gate' = m_oar·l_oar'²/12`).
//!
//! Modes (docs/model.md §7, set by [`RiggingOptions::mode`], or from a sweep file
//! by [`RiggingModel::for_sweep`]):
//!
//! * [`Mode::ForceConstrained`]: the thesis' model as above.
//! * [`Mode::PowerConstrained`]: each rower's handle force is scaled by
//!   `s_i = W_i,baseline / W_i'` so that her handle work per stroke stays at
//!   her baseline ([`RowerOutcome::force_scale`]).
//! * [`Mode::PeriodicDrag`]: drag `C1·v'|v'|` from the predicted speed and
//!   the `v_init` with `v'(T) = v'(0)` ([`RiggingModel::periodic_speed`]).
//! * [`Mode::Hydrodynamic`] (docs/model.md §8, [`Mode::default`]): the
//!   blade force follows the blade's own speed through the water by the law
//!   fitted on the session (`rowdyn_calibration::fit_blades`); each rower
//!   keeps her handle force over her drive position, her stroke rate and her
//!   handle work per stroke, and the stroke is simulated forward to its
//!   periodic state ([`HydroModel`]). Two more parameters, factors of the
//!   session's value: [`Param::BladeArea`] and [`Param::Power`].
//!
//! Every outcome carries its [`EnergyAudit`]: in `Hydrodynamic` the closure
//! `W_handle = W_slip + W_drag + W_crew` holds to the solver's tolerance;
//! in the §7 modes the implied slip and the blade-law ratio say which
//! configurations the water could not deliver.
//!
//! In the first two modes the boat acceleration is linear in the sum of the
//! rowers' blade x-forces, and the mean speed is a linear functional of it,
//! so a sweep precomputes per rower, for every combination of *her* axes, one
//! scalar speed contribution (and her work); a configuration's mean speed is
//! [`RiggingModel::fixed_mean_speed_mps`] plus the sum of those scalars. In
//! `PeriodicDrag` (nonlinear) the sweep precomputes every rower's blade
//! series per combination of her axes, sums them per configuration and
//! solves the periodic speed, still in parallel.
//!
//! Virtual seat racing ([`lineup`], docs/model.md §8 "A crew from rowers
//! recorded apart"): rowers taken out of their sessions, recombined into a
//! target boat, every line-up simulated forward and ranked by its speed.
//!
//! Rowers are named by seat: a [`CrewChange`] maps seats to their
//! [`RiggingChange`], and a seat the crew does not have is an error naming
//! it. (The `rowdyn` crate prepares a sweep file, calibration included, in
//! one call.)
//!
//! ```
//! use rowdyn_dynamics::{FootCorrection, Seat};
//! use rowdyn_rigging::{run_sweep, CrewChange, RiggingChange, RiggingModel, SweepFile};
//!
//! # let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
//! let file = SweepFile::load(&root.join("fixtures/sweeps/lw2x_grid.ron"))?;
//! let crew = file.load_crew_model()?;
//! // The twin's true foot-force correction, bow first.
//! let correction = FootCorrection::from_gains_offsets(&crew.crew, &[0.99, 0.947], &[-43.5, -52.1])?;
//! // The mode (and the `thesis_5_3` option) the file asks for.
//! let model = RiggingModel::for_sweep(&crew, &correction, &file)?;
//!
//! // One configuration: bow +2 cm inboard, stroke's stretcher 1 cm towards the bow.
//! let seat = |n| Seat::new(n).expect("a seat number");
//! let change = CrewChange::none()
//!     .with(seat(1), RiggingChange { inboard_m: 0.02, ..RiggingChange::NONE })
//!     .with(seat(2), RiggingChange { foot_stretcher_m: 0.01, ..RiggingChange::NONE });
//! let outcome = model.evaluate(&change)?;
//! println!("{:.4} m/s", outcome.mean_speed_mps);
//!
//! // The whole grid, in parallel, streamed as CSV.
//! let grid = file.grid(&model.seats())?;
//! let summary = run_sweep(&model, &grid, 0, &mut std::io::sink())?;
//! println!("{} of {} feasible", summary.feasible, summary.configurations);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![deny(missing_docs)]

mod audit;
mod band;
mod baseline;
mod change;
mod checks;
mod columns;
mod csv_columns;
mod engine;
mod error;
mod grid;
mod hydro;
mod lever;
pub mod lineup;
mod mode;
mod model;
mod optimise;
mod options;
mod outcome;
mod param;
pub mod precision;
mod refine;
mod rowers;
mod search;
mod shift;
mod sweep;
mod sweep_file;
#[cfg(feature = "parquet")]
mod sweep_parquet;
mod table;
mod technique;

pub use band::{at_band_end, ChangeBand};
pub use change::{CrewChange, RiggingChange};
pub use columns::{run_sweep_table, run_sweep_table_until, AuditColumns, SweepTable};
pub use csv_columns::{CsvColumn, CsvColumns, AUDIT_COLUMNS, BAND_COLUMNS, COLUMN_GROUPS};
pub use error::{AxisName, BladeFitError, GridError, Infeasible, RiggingError};
pub use grid::{Axis, AxisEnd, AxisGroup, Grid, GridSlice};
pub use hydro::{HydroModel, HydroSummary};
pub use mode::Mode;
pub use model::{RiggingModel, SpeedBand};
pub use optimise::{optimise_bounded, OptimiseOptions};
pub use options::{EquipmentRanges, Limits, RiggingOptions};
pub use outcome::{EnergyAudit, Outcome, PeriodicSolution, RowerOutcome, RowerSummary, CLOSURE_TOLERANCE_SHARE};
pub use param::Param;
pub use refine::{refine_best, RefineOptions, FULL_STENCIL_AXES};
pub use rowers::{AxisRowers, RowerGroup};
pub use search::{Bound, RefinedAxis, RefinedBest};
pub use shift::DriveWindow;
pub use sweep::{
    csv_header, run_sweep, run_sweep_columns, run_sweep_observed, run_sweep_with_progress, sweep_columns, sweep_with_budget,
    BestConfiguration, SpeedBandSummary, SweepProgress, SweepSummary,
};
pub use sweep_file::{AxisSpec, SweepFile, SweepSpec, DEFAULT_MAX_CONFIGURATIONS};
#[cfg(feature = "parquet")]
pub use sweep_parquet::{run_sweep_parquet, KEY_MODE, KEY_ROWER_MOTION, KEY_SUMMARY, KEY_VERSION};
pub use technique::{technique_what_ifs, TechniqueWhatIfs, WhatIf, ENERGY_TOLERANCE_SHARE};
