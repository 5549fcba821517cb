//! [`crate::Mode::Hydrodynamic`] (docs/model.md §8): the forward simulation
//! with a slipping blade ([`HydroModel`]) as an engine. Not separable: a
//! sweep checks each rower's change in her table and solves every
//! configuration whole, warm-started from its solved grid neighbours.

use std::collections::VecDeque;

use rowdyn_calibration::BladeFit;
use rowdyn_dynamics::CrewModel;

use super::Engine;
use crate::baseline::Baseline;
use crate::change::RiggingChange;
use crate::checks::Rules;
use crate::error::{Infeasible, RiggingError};
use crate::grid::GridIndex;
use crate::hydro::{HydroModel, HydroSummary};
use crate::mode::Mode;
use crate::outcome::Outcome;
use crate::table::{Compute, Row, RowSolver, Sweeper, TableBuild, Tables};

/// The most configurations per task, where each configuration is a solve
/// warm-started from its grid neighbours in the task.
const HYDRO_TASK: u64 = 64;

/// The slipping blade: its state is the forward model of the baseline.
#[derive(Debug, Clone)]
pub(crate) struct Hydrodynamic {
    model: HydroModel,
}

impl Hydrodynamic {
    /// The engine on `model`'s calibrated baseline with the blade law `fit`.
    ///
    /// # Errors
    /// As [`HydroModel::new`].
    pub(crate) fn new(model: &CrewModel, fit: &BladeFit) -> Result<Hydrodynamic, RiggingError> {
        Ok(Hydrodynamic { model: HydroModel::new(model, fit)? })
    }

    /// Every rower's own checks, bow first, then the neighbours'.
    fn validate(&self, base: &Baseline, all: &[RiggingChange]) -> Result<(), Infeasible> {
        let rules = self.rules();
        for (i, c) in all.iter().enumerate() {
            base.validate_rower_at(&rules, i, c)?;
        }
        base.validate_neighbours_at(all)
    }
}

impl Engine for Hydrodynamic {
    fn mode(&self) -> Mode {
        Mode::Hydrodynamic
    }

    fn rules(&self) -> Rules {
        // The forward simulation moves a shifted rower's profiles in time
        // (hydro.rs); her drive must stay inside the stroke, as in the §7 modes.
        Rules { mode: self.mode(), blade_law: true, keeps_work: true, checks_catch_shift: true }
    }

    fn drag_from_speed(&self) -> bool {
        true
    }

    fn evaluate(&self, base: &Baseline, all: &[RiggingChange]) -> Result<Outcome, Infeasible> {
        self.validate(base, all)?;
        self.model.evaluate(all)
    }

    /// The forward simulation's with no change, which is the measured mean
    /// speed (docs/model.md §8).
    fn baseline_mean_speed_mps(&self, _base: &Baseline) -> f64 {
        self.model.baseline_mean_speed_mps()
    }

    fn hydro(&self) -> Option<&HydroModel> {
        Some(&self.model)
    }

    fn gain_at_half_step(&self, all: &[RiggingChange]) -> Option<f64> {
        self.model.gain_at_half_step(all).ok()
    }

    fn search_speed(&self, base: &Baseline, all: &[RiggingChange], warm: Option<&HydroSummary>) -> Option<(f64, Option<HydroSummary>)> {
        self.validate(base, all).ok()?;
        let s = self.model.summary(all, warm).ok()?;
        Some((s.mean_speed_mps, Some(s)))
    }

    fn sweeper<'a>(&'a self, base: &'a Baseline, index: &'a GridIndex<'a>, build: &TableBuild<'_>) -> Box<dyn Sweeper + 'a> {
        let rules = self.rules();
        let tables = Tables::new(index, build, 160, &|i, change| check(base, &rules, i, change));
        Box::new(HydroSweep { engine: self, base, index, tables, rules })
    }
}

/// A rower's table entry: her own checks (the solve is the crew's).
fn check(base: &Baseline, rules: &Rules, i: usize, change: &RiggingChange) -> Result<(), String> {
    base.validate_rower_at(rules, i, change).map_err(|e| e.to_string())
}

struct HydroSweep<'a> {
    engine: &'a Hydrodynamic,
    base: &'a Baseline,
    index: &'a GridIndex<'a>,
    tables: Tables<()>,
    rules: Rules,
}

impl Sweeper for HydroSweep<'_> {
    /// Long enough for warm starts along its rows, short enough that two
    /// threads get several each.
    fn task(&self) -> u64 {
        HYDRO_TASK.min(self.index.configurations() / 8).max(4)
    }

    fn rows(&self) -> Box<dyn RowSolver + '_> {
        Box::new(HydroRows { sweep: self, solved: VecDeque::new() })
    }
}

/// A task's rows: the rows solved so far, latest last (row index, its
/// solve), for the next rows' warm starts.
struct HydroRows<'s, 'a> {
    sweep: &'s HydroSweep<'a>,
    solved: VecDeque<(u64, HydroSummary)>,
}

impl RowSolver for HydroRows<'_, '_> {
    fn row(&mut self, index: u64) -> Result<Row, String> {
        let HydroSweep { engine, base, index: grid, tables, rules } = self.sweep;
        let solved = &mut self.solved;
        let compute: &Compute<'_, ()> = &|i, change| check(base, rules, i, change);
        tables.row(base, grid, index, compute, |entries, _| {
            let changes: Vec<RiggingChange> = entries.iter().map(|e| e.change).collect();
            let find = |row: u64| solved.iter().rev().find(|(k, _)| *k == row).map(|(_, s)| s);
            // Its neighbour's solve, linearly extrapolated from the one two
            // steps back, or shifted by the step's change one line over,
            // when those were solved too; the baseline's without one.
            let warm = grid.warm_start(index, find).map(|w| match w.shift {
                Some((from, to, factor)) => w.near.shifted(from, to, factor),
                None => w.near.clone(),
            });
            let summary = engine.model.summary(&changes, warm.as_ref()).map_err(|e| e.to_string())?;
            let row = Row { speed: summary.mean_speed_mps, work: summary.work_j.iter().copied().collect(), audit: summary.audit };
            // The whole task (a few dozen small solves), so that a warm start
            // finds every neighbour and parallelogram corner in it.
            let keep = self.sweep.task().clamp(1, 1024) as usize;
            if solved.len() >= keep {
                solved.pop_front();
            }
            solved.push_back((index, summary));
            Ok(row)
        })
    }
}
