//! Virtual seat racing (docs/model.md §8, "A crew from rowers recorded
//! apart"): rowers taken out of their sessions ([`LineupRower`], a
//! [`Squad`] file), put into a target boat ([`TargetBoat`]) in every
//! line-up (or a bounded search), each line-up simulated forward in mode
//! `Hydrodynamic` to its periodic stroke at a common rate, every rower
//! keeping her force over her drive position and her handle work per
//! stroke; ranked by the predicted mean speed ([`rank_lineups`]), or one
//! line-up evaluated seat by seat ([`evaluate_lineup`]).

mod boat;
mod error;
mod evaluate;
mod rower;
mod single;

pub use boat::TargetBoat;
pub use error::LineupError;
pub use evaluate::{
    rank_lineups, CandidateSummary, CommonRate, Excluded, FixedSeat, LineupOptions, LineupRanking, LineupSearch, RankedLineup, SeatRace,
};
pub use rower::{LineupRower, RecordedRigging, Squad};
pub use single::{evaluate_lineup, LineupEvaluation, SeatCheck};
