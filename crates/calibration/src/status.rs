//! How a clarabel solve ended ([`SolveStatus`]) and what the solver
//! reported ([`SolverReport`]), for results and for errors alike.

use clarabel::solver::SolverStatus;
use serde::Serialize;

/// How a clarabel solve ended (clarabel's own statuses, plus a solution
/// that came back `Solved` with non-finite numbers).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[non_exhaustive]
pub enum SolveStatus {
    /// Solved to the requested tolerance.
    Solved,
    /// Solved only to a reduced tolerance.
    AlmostSolved,
    /// The constraints cannot all hold (e.g. a return-error limit inside the bounds).
    PrimalInfeasible,
    /// The objective is unbounded below.
    DualInfeasible,
    /// Nearly primal infeasible.
    AlmostPrimalInfeasible,
    /// Nearly dual infeasible.
    AlmostDualInfeasible,
    /// The iteration limit was reached.
    MaxIterations,
    /// The time limit was reached.
    MaxTime,
    /// A numerical error stopped the solver.
    NumericalError,
    /// The solver stopped making progress.
    InsufficientProgress,
    /// `Solved`, but the solution holds a non-finite number.
    NonFiniteSolution,
    /// Any other status clarabel may add.
    Other,
}

impl SolveStatus {
    /// clarabel's own status, as rowdyn names it.
    pub(crate) fn of(status: SolverStatus) -> SolveStatus {
        match status {
            SolverStatus::Solved => SolveStatus::Solved,
            SolverStatus::AlmostSolved => SolveStatus::AlmostSolved,
            SolverStatus::PrimalInfeasible => SolveStatus::PrimalInfeasible,
            SolverStatus::DualInfeasible => SolveStatus::DualInfeasible,
            SolverStatus::AlmostPrimalInfeasible => SolveStatus::AlmostPrimalInfeasible,
            SolverStatus::AlmostDualInfeasible => SolveStatus::AlmostDualInfeasible,
            SolverStatus::MaxIterations => SolveStatus::MaxIterations,
            SolverStatus::MaxTime => SolveStatus::MaxTime,
            SolverStatus::NumericalError => SolveStatus::NumericalError,
            SolverStatus::InsufficientProgress => SolveStatus::InsufficientProgress,
            _ => SolveStatus::Other,
        }
    }
}

impl std::fmt::Display for SolveStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Debug::fmt(self, f)
    }
}

/// What the solver reported.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SolverReport {
    /// Always `clarabel`.
    pub name: String,
    /// clarabel's final status (always [`SolveStatus::Solved`] in a returned result).
    pub status: SolveStatus,
    /// Interior-point iterations (of all attempts).
    pub iterations: u32,
    /// The tolerance the solution meets: the requested one, or clarabel's
    /// default 1e-8 when the requested one stalled (see [`crate::solve`]).
    pub tolerance: f64,
}
