//! The simulation's state: its layout, each rower's constants for one
//! stroke, and the integrator's view of the crew with the caches of the
//! forces that are functions of time alone.

use std::cell::Cell;

use super::recovery::{blend_eval, blend_rates, Phase};
use super::trig::NearTrig;
use super::{ForceCurve, ForwardCrew, ForwardRower, ForwardSettings, SimulationFailure};
use crate::BladeLaw;
use rowdyn_signal::Seat;

/// A rower's constants for one simulation.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Prep {
    pub(super) seat: Seat,
    pub(super) oars: f64,
    pub(super) inboard: f64,
    pub(super) outboard: f64,
    pub(super) inertia: f64,
    /// `1/I_gate`: the drive's equations multiply (a division is three
    /// times a product's latency, and each stage waits for the last).
    pub(super) inv_inertia: f64,
    pub(super) mass: f64,
    pub(super) c2: f64,
    pub(super) law: BladeLaw,
    pub(super) effort: f64,
    pub(super) floor: f64,
    pub(super) floor_until: f64,
    pub(super) shift: f64,
    pub(super) handle_catch: f64,
    pub(super) inv_travel: f64,
    pub(super) catch_s: f64,
    pub(super) finish_profile_s: f64,
    pub(super) angle_catch: f64,
    pub(super) angle_finish: f64,
}

impl Prep {
    /// Rower `r`'s constants at effort `effort` and her blade's coefficient
    /// times `blade_factor`.
    ///
    /// # Errors
    /// An effort that is not a positive number; a handle path her oar cannot reach.
    pub(super) fn new(r: &ForwardRower, settings: &ForwardSettings, effort: f64, blade_factor: f64) -> Result<Prep, SimulationFailure> {
        if !(effort > 0.0 && effort.is_finite()) {
            return Err(SimulationFailure::NoWork { seat: r.seat, work_j: f64::NAN, target_j: f64::NAN, effort });
        }
        let p = &r.profile;
        let inboard = r.oar.inboard_star_m;
        let catch_ratio = (p.handle_catch_m + r.handle_shift_m) / inboard;
        let finish_ratio = (p.handle_catch_m + p.handle_travel_m + r.handle_shift_m) / inboard;
        for (at, ratio) in [("catch", catch_ratio), ("finish", finish_ratio)] {
            if !(ratio.abs() < 1.0) {
                return Err(SimulationFailure::HandleOutOfReach { seat: r.seat, at, ratio: ratio.abs() });
            }
        }
        Ok(Prep {
            seat: r.seat,
            oars: r.oars as f64,
            inboard,
            outboard: r.oar.outboard_star_m,
            inertia: r.oar.inertia_kgm2,
            inv_inertia: 1.0 / r.oar.inertia_kgm2,
            mass: r.rower_star_kg,
            c2: r.blade.c2_n_s2_per_m2 * blade_factor,
            law: r.blade.law,
            effort,
            floor: settings.catch_floor_share * p.force.peak(),
            floor_until: settings.catch_floor_until.max(1e-9),
            shift: r.handle_shift_m,
            handle_catch: p.handle_catch_m + r.handle_shift_m,
            inv_travel: 1.0 / p.handle_travel_m,
            catch_s: p.catch_s,
            finish_profile_s: p.finish_s,
            angle_catch: catch_ratio.asin(),
            angle_finish: finish_ratio.asin(),
        })
    }

    /// Her drive position `s` at `sin θ`, and her handle force ⊥ the oar
    /// there (N): her force curve times her effort, with the floor under it
    /// near the catch (trap 1 of docs/model.md §8).
    #[inline(always)]
    pub(super) fn pull(&self, force: &ForceCurve, sin: f64) -> (f64, f64) {
        let s = (self.inboard * sin - self.handle_catch) * self.inv_travel;
        let mut f = force.at(s);
        if s < self.floor_until {
            f = f.max(self.floor * (1.0 - s / self.floor_until));
        }
        (s, self.effort * f)
    }
}

/// State layout: `[v, ∫v, W_drag]`, then per rower `[θ, θ̇, W_handle,
/// W_slip, W_prop, W_crew, ∫v_n, sin θ, cos θ]`. `sin θ` and `cos θ` are
/// integrated with the angle within each step (`(sin θ)' = θ̇·cos θ`,
/// `(cos θ)' = −θ̇·sin θ`) and set from the angle at each step's start:
/// every RK4 stage then has them by the stage's own sums, which took a
/// sixth of a stroke when each stage's angle went through `sin_cos`, and
/// they differ from the angle's by one step's error (about 1e-8 with RK4).
/// The values at a step's start come from the last step's by the
/// angle-addition series ([`NearTrig::advance`]): `sin_cos` at every step took 4 %
/// of a stroke, and integrated through the whole drive without a reset
/// they drifted from the angle by up to 6e-6 in a speed matching's stiff
/// trials. The angle itself places the finish and the geometry at the
/// drive's end.
pub(super) const CREW: usize = 3;
pub(super) const PER: usize = 9;
/// Where `sin θ` and `cos θ` sit in a rower's rows.
pub(super) const SIN: usize = 7;
pub(super) const COS: usize = 8;

/// The integrator's view of one simulation.
pub(super) struct Sim<'a> {
    pub(super) crew: &'a ForwardCrew,
    pub(super) prep: Vec<Prep>,
    pub(super) phases: Vec<Phase>,
    pub(super) tail_start: f64,
    /// Per rower outside her drive, `(t, u̇_r(t), ü_r(t))` last evaluated:
    /// her motion there is a function of time alone, and an RK4 step asks
    /// for it twice at each of `t + h/2` and `t + h` (the next step's
    /// start). Emptied at every change of phase ([`Sim::forget`]).
    pub(super) com_rates_at: Vec<Cell<(f64, f64, f64)>>,
    /// The same for the kept extra force.
    pub(super) extra_at: Cell<(f64, f64)>,
    /// Per rower outside her drive, the sine and cosine of her centre-of-mass
    /// path's anchor near its last phase ([`PeriodicSpline::rates_near`]).
    pub(super) anchor_trig: Vec<Cell<NearTrig>>,
    /// `1/m_sys*` (see `Prep::inv_inertia`).
    pub(super) inv_system_kg: f64,
    /// [`super::ForwardSettings::finish_by_newton`].
    pub(super) finish_by_newton: bool,
}

impl<'a> Sim<'a> {
    /// Every rower waiting for her catch, the caches empty.
    pub(super) fn new(crew: &'a ForwardCrew, prep: Vec<Prep>, tail_start: f64) -> Sim<'a> {
        let n_rowers = prep.len();
        Sim {
            crew,
            prep,
            phases: vec![Phase::Waiting; n_rowers],
            tail_start,
            com_rates_at: vec![Cell::new((f64::NAN, 0.0, 0.0)); n_rowers],
            extra_at: Cell::new((f64::NAN, 0.0)),
            anchor_trig: vec![Cell::new(NearTrig::default()); n_rowers],
            inv_system_kg: 1.0 / crew.system_star_kg,
            finish_by_newton: false,
        }
    }

    #[inline]
    pub(super) fn rower(&self, i: usize) -> &ForwardRower {
        &self.crew.rowers[i]
    }

    /// Empties the caches of the forces that are functions of time alone.
    pub(super) fn forget(&self) {
        for c in &self.com_rates_at {
            c.set((f64::NAN, 0.0, 0.0));
        }
        self.extra_at.set((f64::NAN, 0.0));
    }

    /// The kept extra force on the hull at time `t` (N), cached.
    #[inline]
    pub(super) fn extra_force(&self, t: f64) -> f64 {
        let Some(f) = self.crew.extra_force.as_ref() else { return 0.0 };
        let (at, force) = self.extra_at.get();
        if at.to_bits() == t.to_bits() {
            return force;
        }
        let force = f.value(t);
        self.extra_at.set((t, force));
        force
    }

    /// `(u_r, u̇_r, ü_r)` of a rower outside her drive at time `t`.
    #[inline]
    pub(super) fn com_outside(&self, i: usize, t: f64) -> (f64, f64, f64) {
        let r = self.rower(i);
        match self.phases[i] {
            Phase::Recovery(b) => blend_eval(&r.profile.com_path, self.prep[i].finish_profile_s, &b, &b.com, t),
            _ => r.profile.com_path.eval(t),
        }
    }

    /// `(u̇_r, ü_r)` of rower `i` outside her drive at time `t`, cached.
    #[inline]
    pub(super) fn com_rates_outside(&self, i: usize, t: f64) -> (f64, f64) {
        let cell = &self.com_rates_at[i];
        let (at, velocity, accel) = cell.get();
        // The very same instant (bit for bit), not a nearby one.
        if at.to_bits() == t.to_bits() {
            return (velocity, accel);
        }
        let r = self.rower(i);
        let near = &self.anchor_trig[i];
        let (velocity, accel) = match self.phases[i] {
            Phase::Recovery(b) => blend_rates(&r.profile.com_path, self.prep[i].finish_profile_s, &b, &b.com, t, near),
            _ => r.profile.com_path.rates_near(t, near),
        };
        cell.set((t, velocity, accel));
        (velocity, accel)
    }
}

/// The drive position `s` of rower `i` at angle `θ`.
pub(super) fn share(p: &Prep, angle: f64) -> f64 {
    (p.inboard * angle.sin() - p.handle_catch) * p.inv_travel
}
