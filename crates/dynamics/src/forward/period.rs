//! One stroke of the forward simulation (docs/model.md §8): the rowers' catches,
//! drives and recoveries in turn, each drive's end located exactly, the
//! energy audit integrated alongside the state.

use super::audit::{DriveEnd, DriveEndKind, PeriodResult, RowerAudit};
use super::events::drive_end_in_step;
use super::recovery::{Blend, Phase, WINDOW_STEPS};
use super::state::{share, Prep, Sim, COS, CREW, PER, SIN};
use super::step::Stepper;
use super::trajectory::Trajectory;
use super::trig::NearTrig;
use super::{ForwardCrew, ForwardSettings, Integrator, SimulationFailure};

/// More steps than any stroke takes: a simulation past it is stuck.
const MAX_STEPS: usize = 200_000;

/// Simulates one period from the first catch with boat speed `v0`, rower
/// efforts `efforts` (`λ_i`) and every blade coefficient times
/// `blade_factor`, with drive step `step_s` (see [`super::solve_periodic`],
/// which chooses it). The trajectory is kept when asked for.
///
/// # Errors
/// A [`SimulationFailure`] naming the rower: a stalled drive, a drive that
/// does not finish in time, a handle out of reach, a non-finite state.
#[allow(clippy::too_many_arguments)]
pub fn simulate_period(
    crew: &ForwardCrew,
    settings: &ForwardSettings,
    v0: f64,
    efforts: &[f64],
    blade_factor: f64,
    step_s: f64,
    keep_trajectory: bool,
) -> Result<PeriodResult, SimulationFailure> {
    let n_rowers = crew.rowers.len();
    if efforts.len() != n_rowers {
        return Err(SimulationFailure::Invalid(format!("{} efforts for {n_rowers} rowers", efforts.len())));
    }
    if !(v0.is_finite() && step_s > 0.0 && blade_factor > 0.0) {
        return Err(SimulationFailure::NonFinite { what: format!("start speed {v0} m/s, step {step_s} s, blade factor {blade_factor}") });
    }
    let mut run = Run::new(crew, settings, v0, efforts, blade_factor, keep_trajectory)?;
    while run.t < run.end - run.eps {
        run.enter_phases();
        let h = run.step_size(step_s);
        run.step(h)?;
    }
    run.finish(v0)
}

/// A stroke being simulated: the state, the clock and what the audit collects.
struct Run<'a> {
    sim: Sim<'a>,
    settings: &'a ForwardSettings,
    stepper: Stepper,
    /// The state at `t` (see the layout in `state`), and the next step's.
    y: Vec<f64>,
    next: Vec<f64>,
    /// A drive's end located inside a step: its state, and the trials' scratch.
    located: Vec<f64>,
    trial: Vec<f64>,
    t: f64,
    steps: usize,
    /// The coasting step, fixed at the first coasting step.
    coarse: Option<f64>,
    /// Per rower, the last exact sin θ, cos θ of her oar (see the state layout's doc).
    oar_trig: Vec<NearTrig>,
    ends: Vec<Option<DriveEnd>>,
    recovery_work: Vec<f64>,
    peak_power: Vec<f64>,
    trajectory: Option<Trajectory>,
    period: f64,
    end: f64,
    tail_start: f64,
    /// A drive still going after this leaves too short a recovery.
    latest_drive_end: f64,
    /// Times this close are the same instant.
    eps: f64,
}

impl<'a> Run<'a> {
    /// Every rower at her catch angle, the boat at `v0`, the clock at the crew's first catch.
    fn new(
        crew: &'a ForwardCrew,
        settings: &'a ForwardSettings,
        v0: f64,
        efforts: &[f64],
        blade_factor: f64,
        keep_trajectory: bool,
    ) -> Result<Run<'a>, SimulationFailure> {
        let n_rowers = crew.rowers.len();
        let period = crew.period_s;
        let start = crew.window_start_s();
        let end = start + period;
        let tail_start = start + (1.0 - settings.tail_share) * period;
        let latest_drive_end = tail_start - settings.min_recovery_share * period;
        let mut prep = Vec::with_capacity(n_rowers);
        for (r, &effort) in crew.rowers.iter().zip(efforts) {
            prep.push(Prep::new(r, settings, effort, blade_factor)?);
        }
        let mut sim = Sim::new(crew, prep, tail_start);
        sim.finish_by_newton = settings.finish_by_newton;
        let size = CREW + PER * n_rowers;
        let mut y = vec![0.0; size];
        y[0] = v0;
        for (i, p) in sim.prep.iter().enumerate() {
            let o = CREW + PER * i;
            y[o] = p.angle_catch;
            (y[o + SIN], y[o + COS]) = p.angle_catch.sin_cos();
        }
        let trajectory = keep_trajectory.then(|| Trajectory::new(crew, &sim, start));
        Ok(Run {
            stepper: Stepper::new(size, settings.integrator),
            sim,
            settings,
            y,
            next: vec![0.0; size],
            located: vec![0.0; size],
            trial: vec![0.0; size],
            t: start,
            steps: 0,
            coarse: None,
            oar_trig: vec![NearTrig::default(); n_rowers],
            ends: vec![None; n_rowers],
            recovery_work: vec![0.0; n_rowers],
            peak_power: vec![0.0f64; n_rowers],
            trajectory,
            period,
            end,
            tail_start,
            latest_drive_end,
            eps: 1e-12 * period,
        })
    }

    /// The catches due now begin their drives, the recoveries reaching the
    /// tail hand over to the profile, and each drive's oar starts the step
    /// from its angle's own sine and cosine.
    fn enter_phases(&mut self) {
        let (sim, y, t, eps) = (&mut self.sim, &mut self.y, self.t, self.eps);
        for i in 0..sim.prep.len() {
            if sim.phases[i] == Phase::Waiting && sim.prep[i].catch_s <= t + eps {
                sim.phases[i] = Phase::Drive;
                sim.forget();
                let o = CREW + PER * i;
                y[o] = sim.prep[i].angle_catch;
                y[o + 1] = 0.0;
                (y[o + SIN], y[o + COS]) = sim.prep[i].angle_catch.sin_cos();
            }
        }
        if t >= self.tail_start - eps {
            for p in &mut sim.phases {
                if matches!(p, Phase::Recovery(_)) {
                    *p = Phase::Tail;
                }
            }
            sim.forget();
        }
        // Each step starts from the angle's own sin θ and cos θ, so that
        // the integrated ones carry one step's error at most.
        for (i, (phase, trig)) in sim.phases.iter().zip(self.oar_trig.iter_mut()).enumerate() {
            if *phase == Phase::Drive {
                let o = CREW + PER * i;
                (y[o + SIN], y[o + COS]) = trig.advance(y[o]);
            }
        }
    }

    /// Whether some rower is before her catch or in her drive (else the crew coasts).
    fn active(&self) -> bool {
        self.sim.phases.iter().any(|p| matches!(p, Phase::Waiting | Phase::Drive))
    }

    /// The next step: the drive's (`step_s`, or RK4's bound at the oars'
    /// damping now) or the coast's, cut at the next catch, the end of a
    /// recovery's first curvature window, the tail's start and the period's end.
    fn step_size(&mut self, step_s: f64) -> f64 {
        let (settings, t, eps, end) = (self.settings, self.t, self.eps, self.end);
        let active = self.active();
        let mut h = if active {
            if settings.integrator == Integrator::Rk4 {
                // RK4's stability bound at the oars' actual damping, never
                // below the conservative step, at most four times it.
                let rate = self.sim.stiffness_rate(&self.y);
                let own = if rate > 0.0 { settings.stiffness_step / rate } else { f64::INFINITY };
                own.clamp(step_s, 4.0 * step_s).min(settings.max_step_s)
            } else {
                step_s
            }
        } else {
            *self.coarse.get_or_insert_with(|| ((end - t) / settings.recovery_steps.max(1) as f64).min(settings.coast_max_step_s))
        };
        let mut breakpoint = end;
        for (i, p) in self.sim.prep.iter().enumerate() {
            if self.sim.phases[i] == Phase::Waiting && p.catch_s > t + eps {
                breakpoint = breakpoint.min(p.catch_s);
            }
            // Within a recovery's first curvature window (its acceleration
            // turns from the drive's end to the profile's, sharply after a
            // hard stop at the finish) the coast takes at least
            // `WINDOW_STEPS` steps, and the window's end is a breakpoint.
            if let (false, Phase::Recovery(b)) = (active, self.sim.phases[i]) {
                let window_s = b.window / b.inv_duration;
                let first_ends = b.start_s + window_s;
                if t < first_ends - eps {
                    h = h.min(window_s / WINDOW_STEPS);
                    breakpoint = breakpoint.min(first_ends);
                }
            }
        }
        if t < self.tail_start - eps {
            breakpoint = breakpoint.min(self.tail_start);
        }
        h.min(breakpoint - t)
    }

    /// One step of size `h`, cut short at the earliest drive's end inside it.
    fn step(&mut self, h: f64) -> Result<(), SimulationFailure> {
        let (sim, t) = (&self.sim, self.t);
        if self.active() {
            self.stepper.start(sim, t, &self.y);
            // Her handle power at the step's start is the rate of her W_handle
            // row, `n·F_handle,v·l_in*·θ̇` (k1 holds it).
            for i in 0..sim.prep.len() {
                if sim.phases[i] == Phase::Drive {
                    self.peak_power[i] = self.peak_power[i].max(self.stepper.k1[CREW + PER * i + 2]);
                }
            }
            if let Some(tr) = self.trajectory.as_mut() {
                tr.push(sim, t, &self.y, &self.stepper.k1);
            }
            self.stepper.step(sim, t, &self.y, h, &mut self.next);
        } else {
            if let Some(tr) = self.trajectory.as_mut() {
                sim.rhs(t, &self.y, &mut self.stepper.k1);
                tr.push(sim, t, &self.y, &self.stepper.k1);
            }
            self.stepper.coast(sim, t, &self.y, h, &mut self.next);
        }
        self.steps += 1;
        if self.steps > MAX_STEPS {
            return Err(SimulationFailure::NonFinite { what: format!("more than {MAX_STEPS} steps (step {h:e} s)") });
        }
        let buffers = (&mut self.located, &mut self.trial);
        if let Some(end) = drive_end_in_step(&mut self.stepper, sim, (t, h), &self.y, &self.next, buffers) {
            let hs = end.sigma * h;
            // The located state is the partial step of that size itself.
            if end.state_located {
                std::mem::swap(&mut self.next, &mut self.located);
            } else {
                self.stepper.step(sim, t, &self.y, hs, &mut self.next);
            }
            self.t += hs;
            std::mem::swap(&mut self.y, &mut self.next);
            self.end_drive(end.rower, end.kind)?;
        } else {
            self.t += h;
            std::mem::swap(&mut self.y, &mut self.next);
        }
        let (sim, y, t) = (&self.sim, &self.y, self.t);
        for i in 0..sim.prep.len() {
            if sim.phases[i] == Phase::Drive && t > self.latest_drive_end {
                let p = &sim.prep[i];
                return Err(SimulationFailure::DriveTooLong { seat: p.seat, share: share(p, y[CREW + PER * i]), time_s: t - p.catch_s });
            }
        }
        if !y[0].is_finite() {
            return Err(SimulationFailure::NonFinite { what: format!("boat speed at t = {t:.4} s") });
        }
        Ok(())
    }

    /// Rower `i`'s drive ends now (`kind`): her recovery starts from her
    /// handle's and centre of mass's state here, blended into the profile
    /// by the tail's start.
    fn end_drive(&mut self, i: usize, kind: DriveEndKind) -> Result<(), SimulationFailure> {
        let (settings, t, tail_start, y) = (self.settings, self.t, self.tail_start, &self.y);
        let sim = &mut self.sim;
        let o = CREW + PER * i;
        let p = &sim.prep[i];
        let (angle, omega) = (y[o], y[o + 1]);
        let s = share(p, angle).min(1.0);
        let after_catch = t - p.catch_s;
        if kind == DriveEndKind::OarTurned && s < settings.min_drive_share {
            return Err(SimulationFailure::DriveStalled { seat: p.seat, share: s, time_s: after_catch });
        }
        if t > self.latest_drive_end {
            return Err(SimulationFailure::DriveTooLong { seat: p.seat, share: s, time_s: after_catch });
        }
        let d = Sim::drive(&sim.prep[i], sim.rower(i), (y[o + SIN], y[o + COS]), omega, y[0]);
        let r = sim.rower(i);
        let (sin, cos) = angle.sin_cos();
        // The integrated sin θ and cos θ stay with the angle (the state
        // layout's doc); every test that rows a stroke with RK4 checks it
        // (a Rosenbrock step of 10 ms is further off, in θ as much).
        debug_assert!(
            settings.integrator != Integrator::Rk4 || ((y[o + SIN] - sin).abs() < 1e-7 && (y[o + COS] - cos).abs() < 1e-7),
            "rower {}: sin θ, cos θ drifted from the angle's: {:e}, {:e}",
            p.seat,
            y[o + SIN] - sin,
            y[o + COS] - cos
        );
        // Handle path (profile coordinates) and centre of mass at the drive's end.
        let handle = (p.inboard * sin - p.shift, p.inboard * cos * omega, p.inboard * (cos * d.angle_accel - sin * omega * omega));
        let (_, u1, u2) = r.profile.com.eval(s);
        let (u, _, _) = r.profile.com.eval(s);
        let s_rate = handle.1 * p.inv_travel;
        let com = (u, u1 * s_rate, u2 * s_rate * s_rate + u1 * handle.2 * p.inv_travel);
        let duration = tail_start - t;
        let blend = Blend::new(
            t,
            duration,
            tail_start - p.finish_profile_s,
            Blend::correction(&r.profile.com_path, p.finish_profile_s, tail_start, duration, com),
            Blend::correction(&r.profile.handle_path, p.finish_profile_s, tail_start, duration, handle),
        );
        // The oar's energy at the finish returns in the recovery (ω_catch = 0).
        self.recovery_work[i] = -0.5 * p.oars * p.inertia * omega * omega;
        self.ends[i] = Some(DriveEnd { time_s: after_catch, share: s, angle_velocity: omega, angle_rad: angle, kind });
        sim.phases[i] = Phase::Recovery(blend);
        sim.forget();
        if let Some(tr) = self.trajectory.as_mut() {
            tr.note_blend(i, blend);
        }
        Ok(())
    }

    /// The stroke's audit, per rower and for the crew.
    fn finish(mut self, v0: f64) -> Result<PeriodResult, SimulationFailure> {
        let (sim, y, t) = (&self.sim, &self.y, self.t);
        if let Some(tr) = self.trajectory.as_mut() {
            sim.rhs(t, y, &mut self.stepper.k1);
            tr.push(sim, t, y, &self.stepper.k1);
        }
        let mut rowers = Vec::with_capacity(sim.prep.len());
        for (i, p) in sim.prep.iter().enumerate() {
            let o = CREW + PER * i;
            let Some(end_i) = self.ends[i] else {
                return Err(SimulationFailure::DriveTooLong { seat: p.seat, share: share(p, y[o]), time_s: t - p.catch_s });
            };
            let drive_duration = end_i.time_s.max(1e-12);
            rowers.push(RowerAudit {
                seat: p.seat,
                handle_j: y[o + 2] + self.recovery_work[i],
                recovery_handle_j: self.recovery_work[i],
                slip_j: y[o + 3],
                prop_j: y[o + 4],
                crew_j: y[o + 5],
                mean_slip_mps: y[o + 6] / drive_duration,
                effort: p.effort,
                drive_end: end_i,
                catch_rad: p.angle_catch,
                peak_power_w: self.peak_power[i],
            });
        }
        let result = PeriodResult {
            start_speed_mps: v0,
            end_speed_mps: y[0],
            mean_speed_mps: y[1] / self.period,
            drag_j: y[2],
            rowers,
            steps: self.steps,
            trajectory: self.trajectory,
        };
        if !(result.mean_speed_mps.is_finite() && result.handle_j().is_finite()) {
            return Err(SimulationFailure::NonFinite { what: "the stroke's integrals".to_owned() });
        }
        Ok(result)
    }
}
