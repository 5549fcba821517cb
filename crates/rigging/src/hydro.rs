//! [`crate::Mode::Hydrodynamic`]: a rigging change predicted by the forward
//! simulation with a slipping blade (docs/model.md §8).
//!
//! The rowers keep their effort: each her handle force over her drive
//! position and her centre of mass over it (profiled from the calibrated
//! baseline), her stroke rate, her handle's catch and finish positions
//! (moved with a foot-stretcher shift, as in §7), and her handle work per
//! stroke (times her `Power` factor). The blade follows the law fitted on
//! the baseline, `C2` times the crew's speed-matching factor times her
//! `BladeArea` factor. An inboard change keeps the oar's length (its
//! outboard changes by the opposite amount); an oar-length change keeps the
//! inboard and the oar's mass (`I_gate' = m_oar·l_oar'²/12`). Span only
//! enters the validity checks. A catch shift moves her whole stroke in time
//! ([`rowdyn_dynamics::RowerProfile::delayed`]), her work per stroke kept.

use rowdyn_calibration::BladeFit;
use rowdyn_dynamics::{
    solve_periodic, CrewModel, Effort, ForwardBaseline, ForwardCrew, ForwardRower, ForwardSettings, OarGeometry, PeriodicState,
    SolveOptions,
};
use serde::Serialize;

use crate::change::RiggingChange;
use crate::error::{Infeasible, RiggingError};
use crate::outcome::{EnergyAudit, Outcome, RowerOutcome};

/// The forward model of one calibrated baseline.
#[derive(Debug, Clone)]
pub struct HydroModel {
    baseline: ForwardBaseline,
    /// Every rower's `C2` with the speed-matching factor (N·s²/m²).
    c2: Vec<f64>,
    /// Every rower's baseline handle work per stroke (J).
    work_j: Vec<f64>,
    /// Every rower's oar length and inboard at the session's rigging (m).
    oars: Vec<(f64, f64)>,
    handle_center_m: f64,
    blade_center_m: f64,
    oar_mass_kg: f64,
    settings: ForwardSettings,
    /// The periodic stroke with no change.
    state: PeriodicState,
    dt: f64,
    samples: usize,
    /// Every rower's geometric work at the session's rigging (J, see
    /// [`rowdyn_dynamics::ForwardRower::geometric_work_j`]).
    geometric_j: Vec<f64>,
}

/// What a sweep keeps of one configuration's solve: its scalars and a warm
/// start for the next configuration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HydroSummary {
    /// Mean boat speed (m/s).
    pub mean_speed_mps: f64,
    /// Handle work per rower, bow first (J).
    pub work_j: Vec<f64>,
    /// Every rower's effort `λ_i`.
    pub efforts: Vec<f64>,
    /// The energy audit.
    pub audit: EnergyAudit,
    /// Strokes simulated.
    pub iterations: usize,
    /// The boat speed at the first catch (m/s).
    pub start_speed_mps: f64,
    #[serde(skip)]
    jacobian: Vec<f64>,
}

impl HydroSummary {
    /// A warm start for the next configuration along a grid line: this
    /// configuration's unknowns plus `factor` times their change from the
    /// one before it (`further`), i.e. the linear extrapolation to a
    /// parameter `factor` steps on; this one's Jacobian. The guess is only a
    /// start: the solve's tolerances are the same from any start.
    pub fn extrapolated(&self, further: &HydroSummary, factor: f64) -> HydroSummary {
        self.shifted(further, self, factor)
    }

    /// A warm start from this configuration's unknowns plus `factor` times
    /// their change from `from` to `to` (two other solved configurations:
    /// [`HydroSummary::extrapolated`] with `to` this one, or the same step
    /// taken one grid line over); this one's Jacobian. This one itself
    /// for a factor that is not finite or configurations of another crew.
    pub fn shifted(&self, from: &HydroSummary, to: &HydroSummary, factor: f64) -> HydroSummary {
        let mut out = self.clone();
        let n = self.efforts.len();
        if !(factor.is_finite() && from.efforts.len() == n && to.efforts.len() == n) {
            return out;
        }
        out.start_speed_mps += factor * (to.start_speed_mps - from.start_speed_mps);
        for (e, (f, t)) in out.efforts.iter_mut().zip(from.efforts.iter().zip(&to.efforts)) {
            *e += factor * (t - f);
        }
        out
    }
}

impl HydroModel {
    /// The forward model of `model`'s calibrated baseline with the blade law `fit`.
    ///
    /// # Errors
    /// [`RiggingError::Hydro`] when the fit has no speed-matching factor or
    /// the baseline has no periodic state.
    pub fn new(model: &CrewModel, fit: &BladeFit) -> Result<HydroModel, RiggingError> {
        let Some(matched) = &fit.speed_match else {
            return Err(RiggingError::Hydro(format!(
                "the blade law has no speed-matching factor: {}",
                fit.speed_match_skipped.clone().unwrap_or_default()
            )));
        };
        let baseline = matched.baseline.clone();
        let c2: Vec<f64> = fit.rowers.iter().map(|r| r.c2_n_s2_per_m2).collect();
        let work_j: Vec<f64> = model.rowers.iter().map(|k| k.handle_work_j(model.dt_s())).collect();
        let oars = model.crew.rowers.iter().map(|r| (model.crew.oar_length_m(r), r.rigging.inboard_m)).collect();
        // Its solves locate the drives' finishes by Newton's trials: a sweep
        // takes thousands (ForwardSettings::finish_by_newton).
        let settings = ForwardSettings { finish_by_newton: true, ..ForwardSettings::default() };
        let mut out = HydroModel {
            baseline,
            c2,
            work_j,
            oars,
            handle_center_m: model.crew.oar.handle_center_m,
            blade_center_m: model.crew.oar.blade_center_m,
            oar_mass_kg: model.crew.oar.mass_kg,
            settings,
            state: matched.state.clone(),
            dt: model.dt_s(),
            samples: model.samples(),
            geometric_j: Vec::new(),
        };
        // The matched factor folded into every C2: the unchanged crew,
        // solved again by the same route as every configuration.
        let crew = out.crew(&vec![RiggingChange::NONE; out.c2.len()]);
        out.geometric_j = crew.rowers.iter().map(|r| r.geometric_work_j()).collect();
        let options = SolveOptions {
            start_speed_mps: Some(matched.state.start_speed_mps),
            efforts: Some(matched.state.efforts.clone()),
            step_s: Some(matched.state.step_s),
            ..SolveOptions::default()
        };
        out.state = solve_periodic(&crew, &out.settings, &options)
            .map_err(|e| RiggingError::Hydro(format!("the session's own rigging has no periodic stroke: {e}")))?;
        Ok(out)
    }

    /// The forward crew under `changes` (one per rower).
    pub fn crew(&self, changes: &[RiggingChange]) -> ForwardCrew {
        let mut crew = self.baseline.crew.clone();
        for (i, r) in crew.rowers.iter_mut().enumerate() {
            let c = changes.get(i).copied().unwrap_or_default();
            let (length, inboard) = self.oars[i];
            r.oar = OarGeometry::new(
                length + c.oar_length_m,
                inboard + c.inboard_m,
                self.handle_center_m,
                self.blade_center_m,
                self.oar_mass_kg,
            );
            r.handle_shift_m = c.foot_stretcher_m;
            r.blade.c2_n_s2_per_m2 = self.c2[i] * c.blade_area;
            r.effort = Effort::Work(self.work_j[i] * c.power);
            // Technique: her stroke moved in time, her work kept by the
            // effort solved for it; the baseline's bits when 0.
            if c.catch_shift_ms != 0.0 {
                r.profile = r.profile.delayed(c.catch_shift_ms / 1000.0);
            }
        }
        crew
    }

    /// The profiles and how they were found.
    pub fn baseline(&self) -> &ForwardBaseline {
        &self.baseline
    }

    /// The periodic stroke with no change.
    pub fn baseline_state(&self) -> &PeriodicState {
        &self.state
    }

    /// The forward simulation's mean speed with no change (m/s): the
    /// measured mean speed, by the speed matching.
    pub fn baseline_mean_speed_mps(&self) -> f64 {
        self.state.result.mean_speed_mps
    }

    /// Every rower's `C2` with the speed-matching factor (N·s²/m²).
    pub fn c2_n_s2_per_m2(&self) -> &[f64] {
        &self.c2
    }

    /// The audit of the unchanged crew.
    pub fn baseline_audit(&self) -> EnergyAudit {
        audit_of(&self.state)
    }

    fn solve(&self, changes: &[RiggingChange], warm: Option<&HydroSummary>, keep: bool) -> Result<PeriodicState, Infeasible> {
        let crew = self.crew(changes);
        let geometric: Vec<f64> = crew.rowers.iter().map(ForwardRower::geometric_work_j).collect();
        let (start, efforts, jacobian) = match warm {
            Some(w) => (w.start_speed_mps, w.efforts.clone(), w.jacobian.clone()),
            None => {
                // From the baseline: each rower's effort and the Jacobian's
                // column of it moved by her geometric work's ratio (her work
                // ∝ λ·G), which leaves Newton a smaller and straighter step.
                let mut efforts = self.state.efforts.clone();
                let mut jacobian = self.state.jacobian.clone();
                let n = efforts.len() + 1;
                for (i, (e, g)) in efforts.iter_mut().zip(&geometric).enumerate() {
                    let ratio = self.geometric_j.get(i).map_or(1.0, |base| base / g);
                    if ratio.is_finite() && ratio > 0.0 {
                        *e *= ratio;
                        if jacobian.len() == n * n {
                            for row in 0..n {
                                jacobian[row * n + 1 + i] /= ratio;
                            }
                        }
                    }
                }
                (self.state.start_speed_mps, efforts, jacobian)
            }
        };
        let options = SolveOptions {
            start_speed_mps: Some(start),
            efforts: Some(efforts.iter().zip(changes).map(|(e, c)| e * c.power).collect()),
            jacobian: Some(jacobian),
            geometric_work_j: Some(geometric),
            keep_trajectory: keep,
            step_s: Some(self.state.step_s),
            ..SolveOptions::default()
        };
        solve_periodic(&crew, &self.settings, &options).map_err(Infeasible::Simulation)
    }

    /// The mean-speed gain of `changes` over the unchanged crew (m/s) with
    /// the forward simulation's steps halved (drive, coast and the drive's
    /// stability bound), both crews on the same halved drive step. Why: the
    /// fixed steps leave a ripple of a few 1e-5 m/s between neighbouring
    /// configurations (test `the_mean_speed_is_smooth_in_the_inboard`);
    /// the difference between this gain and the one at the model's own
    /// steps measures how far the discretisation moves an answer.
    ///
    /// # Errors
    /// [`Infeasible::Simulation`] when either crew has no periodic stroke at
    /// the finer steps.
    pub fn gain_at_half_step(&self, changes: &[RiggingChange]) -> Result<f64, Infeasible> {
        let s = &self.settings;
        let settings = ForwardSettings {
            stiffness_step: 0.5 * s.stiffness_step,
            max_step_s: 0.5 * s.max_step_s,
            recovery_steps: 2 * s.recovery_steps,
            coast_max_step_s: 0.5 * s.coast_max_step_s,
            ..*s
        };
        // Each fine solve starts from the crew's solve at the model's steps
        // (the unchanged crew's is the model's own).
        let fine = |changes: &[RiggingChange], coarse: &PeriodicState| -> Result<f64, Infeasible> {
            let crew = self.crew(changes);
            let options = SolveOptions {
                start_speed_mps: Some(coarse.start_speed_mps),
                efforts: Some(coarse.efforts.clone()),
                jacobian: Some(coarse.jacobian.clone()),
                step_s: Some(0.5 * self.state.step_s),
                ..SolveOptions::default()
            };
            let state = solve_periodic(&crew, &settings, &options).map_err(Infeasible::Simulation)?;
            Ok(state.result.mean_speed_mps)
        };
        let coarse = self.solve(changes, None, false)?;
        Ok(fine(changes, &coarse)? - fine(&vec![RiggingChange::NONE; changes.len()], &self.state)?)
    }

    /// The scalars of one configuration (validity checks are the caller's),
    /// warm-started from `warm` (a neighbouring configuration) or the baseline.
    ///
    /// # Errors
    /// [`Infeasible::Simulation`] naming the rower and the reason.
    pub fn summary(&self, changes: &[RiggingChange], warm: Option<&HydroSummary>) -> Result<HydroSummary, Infeasible> {
        let state = self.solve(changes, warm, false)?;
        Ok(HydroSummary {
            mean_speed_mps: state.result.mean_speed_mps,
            work_j: state.result.rowers.iter().map(|a| a.handle_j).collect(),
            efforts: state.efforts.iter().zip(changes).map(|(e, c)| e / c.power).collect(),
            audit: audit_of(&state),
            iterations: state.iterations,
            start_speed_mps: state.start_speed_mps,
            jacobian: state.jacobian,
        })
    }

    /// The whole stroke of one configuration on the baseline's `M` samples.
    pub(crate) fn evaluate(&self, changes: &[RiggingChange]) -> Result<Outcome, Infeasible> {
        let state = self.solve(changes, None, true)?;
        let Some(trajectory) = state.result.trajectory.as_ref() else {
            return Err(Infeasible::Simulation(rowdyn_dynamics::SimulationFailure::Invalid("no trajectory kept".to_owned())));
        };
        let m = self.samples;
        let samples: Vec<_> = (0..=m).map(|k| trajectory.at(k as f64 * self.dt)).collect();
        let crew = self.crew(changes);
        let rowers = crew
            .rowers
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let n = r.oars as f64;
                let lin = r.oar.inboard_star_m;
                let lout = r.oar.outboard_star_m;
                let angle: Vec<f64> = samples[..m].iter().map(|c| c.rowers[i].angle_rad).collect();
                let power: Vec<f64> =
                    samples[..m].iter().map(|c| n * c.rowers[i].handle_perpendicular_n * lin * c.rowers[i].angle_velocity).collect();
                let audit = &state.result.rowers[i];
                RowerOutcome {
                    seat: r.seat,
                    blade_x_n: samples[..m].iter().map(|c| n * c.rowers[i].blade_n * c.rowers[i].angle_rad.cos()).collect(),
                    peak_power_w: audit.peak_power_w,
                    catch_rad: angle.iter().copied().fold(f64::INFINITY, f64::min),
                    finish_rad: angle.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                    work_j: audit.handle_j,
                    force_scale: state.efforts[i],
                    blade_n: samples[..m].iter().map(|c| c.rowers[i].blade_n).collect(),
                    blade_speed_mps: samples[..m].iter().map(|c| lout * c.rowers[i].angle_velocity).collect(),
                    oars: r.oars,
                    handle_force_n: samples[..m].iter().map(|c| c.rowers[i].handle_perpendicular_n).collect(),
                    handle_power_w: power,
                    angle_rad: angle,
                    body_shift_x_n: Vec::new(),
                }
            })
            .collect();
        let boat_velocity: Vec<f64> = samples.iter().map(|c| c.speed_mps).collect();
        Ok(Outcome {
            boat_accel: samples[..m].iter().map(|c| c.accel_mps2).collect(),
            v_init_mps: boat_velocity[0],
            boat_velocity,
            mean_speed_mps: state.result.mean_speed_mps,
            periodic_residual_mps: state.residual_mps,
            rowers,
            audit: audit_of(&state),
            iterations: state.iterations,
        })
    }
}

/// The audit of a periodic forward stroke. Its blade force is the law, so
/// its blade-law ratio is 1 by construction.
fn audit_of(state: &PeriodicState) -> EnergyAudit {
    let r = &state.result;
    EnergyAudit::from_works(r.handle_j(), r.slip_j(), r.prop_j(), r.drag_j, r.crew_j(), Some(1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn summary(start: f64, efforts: Vec<f64>, jacobian: Vec<f64>) -> HydroSummary {
        HydroSummary {
            mean_speed_mps: 4.0,
            work_j: vec![500.0; efforts.len()],
            efforts,
            audit: EnergyAudit::from_works(500.0, 200.0, 300.0, 350.0, -50.0, Some(1.0)),
            iterations: 4,
            start_speed_mps: start,
            jacobian,
        }
    }

    #[test]
    fn extrapolation_is_linear_in_the_unknowns_and_keeps_the_near_jacobian() {
        let near = summary(4.0, vec![1.0, 1.1], vec![1.0, 2.0, 3.0, 4.0]);
        let far = summary(4.2, vec![0.9, 1.2], vec![9.0; 4]);
        // Half a step on: x + ½·(x − x_far).
        let e = near.extrapolated(&far, 0.5);
        assert!((e.start_speed_mps - 3.9).abs() < 1e-12);
        assert!((e.efforts[0] - 1.05).abs() < 1e-12 && (e.efforts[1] - 1.05).abs() < 1e-12);
        assert_eq!(e.jacobian, near.jacobian);
        // No step, a non-finite step or a different crew: the near solve itself.
        assert_eq!(near.extrapolated(&far, 0.0), near);
        assert_eq!(near.extrapolated(&far, f64::NAN), near);
        assert_eq!(near.extrapolated(&summary(4.2, vec![0.9], Vec::new()), 1.0), near);
    }

    #[test]
    fn a_shift_adds_another_steps_change_and_keeps_the_near_jacobian() {
        let near = summary(4.0, vec![1.0, 1.1], vec![1.0, 2.0, 3.0, 4.0]);
        let corner = summary(4.2, vec![0.9, 1.2], vec![9.0; 4]);
        let side = summary(4.1, vec![0.95, 1.3], vec![8.0; 4]);
        // x(p − a) + x(p − b) − x(p − a − b).
        let e = near.shifted(&corner, &side, 1.0);
        assert!((e.start_speed_mps - 3.9).abs() < 1e-12);
        assert!((e.efforts[0] - 1.05).abs() < 1e-12 && (e.efforts[1] - 1.2).abs() < 1e-12);
        assert_eq!(e.jacobian, near.jacobian);
        // The extrapolation is the shift from the further one to this one, bit for bit.
        assert_eq!(near.extrapolated(&corner, 0.5), near.shifted(&corner, &near, 0.5));
        assert_eq!(near.shifted(&corner, &summary(4.1, vec![0.9], Vec::new()), 1.0), near);
        assert_eq!(near.shifted(&corner, &side, f64::INFINITY), near);
    }
}
