//! The crew of a forward simulation: each rower's profiles, oar, blade and
//! what she keeps, and the checks a crew must pass before it is simulated.

use serde::{Deserialize, Serialize};

use super::{ForceCurve, ForwardSettings, PeriodicSpline, SimulationFailure, UniformSpline};
use crate::{Blade, OarGeometry};
use rowdyn_signal::Seat;

/// What a rower keeps in a simulation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Effort {
    /// Her handle force profile is scaled by this `λ` (1 = as profiled).
    Force(f64),
    /// Her handle work per stroke is kept at this (J): `λ` is solved.
    Work(f64),
}

/// One rower's profiles (docs/model.md §8), in the session's handle coordinates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RowerProfile {
    /// Her handle force ⊥ the oar per oar over the drive, `f(s)` (N).
    pub force: ForceCurve,
    /// Her centre of mass relative to the boat over the drive, `U(s)`, `U(0) = 0` (m).
    pub com: UniformSpline,
    /// Her handle path `u_h(t) = l_in*·sin θ` over one period (m), baseline rigging.
    pub handle_path: PeriodicSpline,
    /// Her centre of mass `u_r(t)` over one period (m), 0 and at rest at her catch.
    pub com_path: PeriodicSpline,
    /// Her catch time in the stroke (s; the handle path's minimum).
    pub catch_s: f64,
    /// Her finish time on the profiles (s, after `catch_s`; the handle path's maximum).
    pub finish_s: f64,
    /// The handle position at the catch, `u_h,catch` (m).
    pub handle_catch_m: f64,
    /// The handle travel `u_h,finish − u_h,catch` (m, > 0).
    pub handle_travel_m: f64,
}

impl RowerProfile {
    /// Her whole stroke moved later in time by `shift_s` (earlier when
    /// negative), a catch shift: her catch and finish times and
    /// her recovery paths in time move with it; her force and centre of
    /// mass over the drive position, and so her handle work for a given
    /// effort, do not. Nothing is resampled, so the moved stroke is hers.
    pub fn delayed(&self, shift_s: f64) -> RowerProfile {
        RowerProfile {
            handle_path: self.handle_path.clone().delayed(shift_s),
            com_path: self.com_path.clone().delayed(shift_s),
            catch_s: self.catch_s + shift_s,
            finish_s: self.finish_s + shift_s,
            ..self.clone()
        }
    }

    /// Her stroke at another stroke period, `factor` times her own (> 0):
    /// her recovery paths in time, her catch and her profiled finish
    /// stretched in proportion (docs/model.md §8, "A crew from rowers
    /// recorded apart"); her force and centre of mass over the drive
    /// position do not change, so her drive is simulated as before and
    /// its duration follows from her force, her blade and the boat. `None`
    /// for a factor that is not finite and > 0.
    pub fn stretched(&self, factor: f64) -> Option<RowerProfile> {
        Some(RowerProfile {
            handle_path: self.handle_path.stretched(factor)?,
            com_path: self.com_path.stretched(factor)?,
            catch_s: self.catch_s * factor,
            finish_s: self.finish_s * factor,
            ..self.clone()
        })
    }
}

/// One rower of a forward simulation: her profiles, her oar and blade under
/// the rigging simulated, and what she keeps.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ForwardRower {
    /// Seat.
    pub seat: Seat,
    /// Oars she pulls (2 sculling, 1 sweep).
    pub oars: usize,
    /// The oar under the simulated rigging.
    pub oar: OarGeometry,
    /// Her blade (each of a sculler's two).
    pub blade: Blade,
    /// Foot-stretcher shift from the profiles' rigging, + towards the bow:
    /// the whole handle path moves with it (m).
    pub handle_shift_m: f64,
    /// Her profiles.
    pub profile: RowerProfile,
    /// Her mass moving relative to the hull, `m_r* = m_r·(1 − %rb)` (kg).
    pub rower_star_kg: f64,
    /// What she keeps.
    pub effort: Effort,
}

/// A crew for a forward simulation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ForwardCrew {
    /// The rowers, bow first.
    pub rowers: Vec<ForwardRower>,
    /// Stroke period `T` (s), kept.
    pub period_s: f64,
    /// `m_sys*` (kg).
    pub system_star_kg: f64,
    /// `C1` (N·s²/m²).
    pub drag_c1: f64,
    /// A force on the hull kept as a function of time (the baseline's rower
    /// air drag, negative; `None` without), N. Its work counts in `W_drag`.
    pub extra_force: Option<PeriodicSpline>,
}

impl ForwardRower {
    /// Her handle work per stroke at effort `λ = 1` by the geometry alone,
    /// `n·∫ f(s)·l_in*·dθ` over the whole handle travel (J): the work scales
    /// with it between riggings, so `λ·G/G'` is a first guess of her effort
    /// `λ'` at another rigging. As `n·D·∫ f(s)/cos θ(s) ds` from `s = 0`
    /// to `1`, by the trapezoid rule on 200 intervals.
    pub fn geometric_work_j(&self) -> f64 {
        let p = &self.profile;
        let lin = self.oar.inboard_star_m;
        let k = 200;
        let mut sum = 0.0;
        for j in 0..=k {
            let s = j as f64 / k as f64;
            let ratio = ((p.handle_catch_m + self.handle_shift_m + s * p.handle_travel_m) / lin).clamp(-0.999_999, 0.999_999);
            let w = if j == 0 || j == k { 0.5 } else { 1.0 };
            sum += w * p.force.at(s) / (1.0 - ratio * ratio).sqrt();
        }
        self.oars as f64 * p.handle_travel_m * sum / k as f64
    }
}

impl ForwardCrew {
    /// The earliest catch: the simulated period runs from it.
    pub fn window_start_s(&self) -> f64 {
        self.rowers.iter().map(|r| r.profile.catch_s).fold(f64::INFINITY, f64::min)
    }

    /// Checks the crew before a simulation.
    ///
    /// # Errors
    /// [`SimulationFailure::Invalid`] naming the rower and the value, or
    /// [`SimulationFailure::HandleOutOfReach`].
    pub fn validate(&self, settings: &ForwardSettings) -> Result<(), SimulationFailure> {
        let bad = |what: String| Err(SimulationFailure::Invalid(what));
        if self.rowers.is_empty() {
            return bad("the crew has no rowers".to_owned());
        }
        if !(self.period_s > 0.0 && self.period_s.is_finite()) {
            return bad(format!("stroke period {} s must be > 0", self.period_s));
        }
        if !(self.system_star_kg > 0.0 && self.system_star_kg.is_finite()) {
            return bad(format!("m_sys* = {} kg must be > 0", self.system_star_kg));
        }
        if !(self.drag_c1 > 0.0 && self.drag_c1.is_finite()) {
            return bad(format!("hull drag C1 = {} must be > 0: without drag there is no steady speed", self.drag_c1));
        }
        let start = self.window_start_s();
        let tail_start = start + (1.0 - settings.tail_share) * self.period_s;
        for r in &self.rowers {
            let p = &r.profile;
            let seat = r.seat;
            if !(r.blade.c2_n_s2_per_m2 > 0.0 && r.blade.c2_n_s2_per_m2.is_finite()) {
                return bad(format!(
                    "rower {seat}: blade coefficient C2 = {} must be > 0 (a blade with no area cannot push)",
                    r.blade.c2_n_s2_per_m2
                ));
            }
            if !(p.handle_travel_m > 0.0) {
                return bad(format!("rower {seat}: handle travel {} m must be > 0", p.handle_travel_m));
            }
            if !(r.oar.inertia_kgm2 > 0.0 && r.oar.inboard_star_m > 0.0 && r.oar.outboard_star_m > 0.0) {
                return bad(format!(
                    "rower {seat}: oar l_in* = {} m, l_out* = {} m, I = {} kg m² must be > 0",
                    r.oar.inboard_star_m, r.oar.outboard_star_m, r.oar.inertia_kgm2
                ));
            }
            if !(p.force.peak() > 0.0) {
                return bad(format!("rower {seat}: her handle force never pulls (peak {} N)", p.force.peak()));
            }
            match r.effort {
                Effort::Force(l) if !(l > 0.0 && l.is_finite()) => return bad(format!("rower {seat}: effort λ = {l} must be > 0")),
                Effort::Work(w) if !(w > 0.0 && w.is_finite()) => {
                    return bad(format!("rower {seat}: target handle work {w} J must be > 0"))
                }
                _ => {}
            }
            if p.catch_s - start >= settings.tail_share * self.period_s {
                return bad(format!(
                    "rower {seat}: her catch {:.3} s after the crew's first lies beyond the recovery's fixed tail",
                    p.catch_s - start
                ));
            }
            let finish = p.catch_s + (p.finish_s - p.catch_s);
            if finish >= tail_start - 0.02 * self.period_s {
                return bad(format!(
                    "rower {seat}: her profiled finish ({:.3} s after the catch) leaves no recovery before the approach to the next catch",
                    p.finish_s - p.catch_s
                ));
            }
            for (at, u) in [("catch", p.handle_catch_m), ("finish", p.handle_catch_m + p.handle_travel_m)] {
                let ratio = (u + r.handle_shift_m) / r.oar.inboard_star_m;
                if !(ratio.abs() < 1.0) {
                    return Err(SimulationFailure::HandleOutOfReach { seat, at, ratio: ratio.abs() });
                }
            }
        }
        Ok(())
    }
}
