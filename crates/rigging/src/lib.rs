//! # rowdyn-rigging
//!
//! Rigging what-ifs (MODEL.md §7).
#![deny(missing_docs)]

mod error;
mod model;
mod sweep;
mod sweep_file;

pub use error::{Infeasible, RiggingError};
pub use model::{Limits, Outcome, Param, RiggingChange, RiggingModel, RiggingOptions, RowerOutcome, RowerSummary};
pub use sweep::{run_sweep, run_sweep_with_progress, BestConfiguration, SweepSummary};
pub use sweep_file::{Axis, AxisSpec, Grid, Mode, SweepFile, SweepSpec, DEFAULT_MAX_CONFIGURATIONS};
