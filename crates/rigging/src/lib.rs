//! # rowdyn-rigging
//!
//! Rigging what-ifs (MODEL.md §7).
#![deny(missing_docs)]

mod error;
mod model;

pub use error::{Infeasible, RiggingError};
pub use model::{Limits, Outcome, Param, RiggingChange, RiggingModel, RiggingOptions, RowerOutcome, RowerSummary};
