//! Twins that slip (docs/model.md §8): a twin whose spec gives a blade law is
//! simulated forward — the rower who keeps her effort, the oar, the blade
//! in the water and the boat coupled — so that its gate forces obey the
//! same hydrodynamics the rigging model assumes. With `changes` the same
//! crew is simulated at a second rigging, every rower keeping the handle
//! work per stroke she does at the first: truth for a rigging change.
//!
//! Each rower's handle force ⊥ the oar over her drive position is the
//! kinematic twin's force shape, `f(s) = F_peak·sin²(πs)(1 + k·cos πs)/1.1`
//! with her `force_skew` `k` (default 0.3; 0 at the catch: docs/model.md §8
//! trap 1) and a pull back over the last 15 % that stops the oar at the
//! finish ([`force_shape`]), her centre of mass `U(s) = travel·(1 − cos πs)/2`,
//! and her recovery profiles those of the kinematic twin (angle and centre
//! of mass over the stroke phase). Her `timing_s` moves her whole stroke —
//! catch, drive, recovery and body — that much later in the crew's rhythm,
//! as in the kinematic twin ([`rowdyn_dynamics::RowerProfile::delayed`]):
//! truth for synchrony with slipping blades. A rower's `work_j` keeps her
//! handle work per stroke at that instead of her force at its peak: the
//! same rower in another boat or at another rate, as `rowdyn lineup`
//! predicts her (truth for a line-up).

use std::f64::consts::PI;
use std::path::PathBuf;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

use rowdyn_dynamics::{
    solve_periodic, Blade, BladeLaw, Effort, ForceCurve, ForwardCrew, ForwardRower, ForwardSettings, OarGeometry, PeriodicSpline,
    PeriodicState, RowerProfile, SimulationFailure, SolveOptions, UniformSpline,
};
use rowdyn_signal::{Channel, ChannelKind};

use crate::twin::Phase;
use crate::{BladeTruth, ReferenceTruth, Truth, Twin, TwinBlade, TwinError};

/// The twin's handle force over the drive as a share of its peak: the
/// kinematic twin's shape, and a pull back on the handle over the last 15 %
/// that stops the oar at the finish (where the measured force of a real
/// crew turns negative too, docs/model.md §8 trap 3): the finish is where the
/// oar turns, as it is for the analysis. `skew` is her `force_skew` (the
/// kinematic twin's: 0.3 peaks early, 0 mid-drive, negative late).
pub(crate) fn force_shape(s: f64, skew: f64) -> f64 {
    let phi = PI * s;
    let brake = if s > FORCE_BRAKE_FROM { ((s - FORCE_BRAKE_FROM) / (1.0 - FORCE_BRAKE_FROM)).powi(2) } else { 0.0 };
    phi.sin().powi(2) * (1.0 + skew * phi.cos()) / 1.1 - FORCE_BRAKE * brake
}

/// Where the twin's pull back at the finish begins (drive position).
const FORCE_BRAKE_FROM: f64 = 0.85;
/// Its size at `s = 1` as a share of the peak force.
const FORCE_BRAKE: f64 = 0.3;

/// Samples of each tabulated profile per period.
const PROFILE_SAMPLES: usize = 400;

impl Twin {
    /// The twin's crew at its spec's rigging (the first one) as a forward
    /// crew, every rower at effort 1 (her spec's force).
    fn forward_reference(&self, blade: &TwinBlade) -> Result<ForwardCrew, TwinError> {
        let period = self.period_s();
        let mut rowers = Vec::with_capacity(self.spec.rowers.len());
        for (i, r) in self.spec.rowers.iter().enumerate() {
            let oar = OarGeometry::new(
                self.crew.oar.length_m,
                r.inboard_m,
                self.crew.oar.handle_center_m,
                self.crew.oar.blade_center_m,
                self.crew.oar.mass_kg,
            );
            let stroke = &r.stroke;
            let (catch, finish) = (stroke.catch_deg.to_radians(), stroke.finish_deg.to_radians());
            let force: Vec<f64> =
                (0..=200).map(|j| stroke.peak_handle_force_n * force_shape(j as f64 / 200.0, stroke.force_skew)).collect();
            let half = stroke.com_travel_m / 2.0;
            let s: Vec<f64> = (0..=200).map(|j| j as f64 / 200.0).collect();
            let u: Vec<f64> = s.iter().map(|s| half * (1.0 - (PI * s).cos())).collect();
            let mid = (catch + finish) / 2.0;
            let amp = (finish - catch) / 2.0;
            let phase = Phase::new(self.spec.drive_fraction);
            let delay = stroke.delay_s;
            let handle: Vec<f64> = (0..PROFILE_SAMPLES)
                .map(|j| {
                    let t = j as f64 * period / PROFILE_SAMPLES as f64 - delay;
                    let (phi, _, _) = phase.at((t / period).rem_euclid(1.0));
                    oar.inboard_star_m * (mid - amp * phi.cos()).sin()
                })
                .collect();
            let com: Vec<f64> = (0..PROFILE_SAMPLES)
                .map(|j| {
                    let t = j as f64 * period / PROFILE_SAMPLES as f64 - delay;
                    let (psi, _, _) = phase.at((t / period).rem_euclid(1.0));
                    half * (1.0 - psi.cos())
                })
                .collect();
            let invalid = |what: &str| TwinError::InvalidValue {
                context: format!("twin `{}`: rower {}", self.spec.name, r.seat),
                field: "stroke".to_owned(),
                value: what.to_owned(),
                limit: "must give finite, smooth profiles".to_owned(),
            };
            let catch_s = delay;
            let c2 = r.blade_c2_n_s2_per_m2.unwrap_or(blade.c2_n_s2_per_m2);
            let profile = RowerProfile {
                force: ForceCurve::from_values(force).ok_or_else(|| invalid("handle force"))?,
                com: UniformSpline::fit(&s, &u, 16, 1e-12).ok_or_else(|| invalid("centre of mass"))?,
                handle_path: PeriodicSpline::new(&handle, period).ok_or_else(|| invalid("handle path"))?,
                com_path: PeriodicSpline::new(&com, period).ok_or_else(|| invalid("centre of mass"))?.anchored_at(catch_s),
                catch_s,
                finish_s: catch_s + self.spec.drive_fraction * period,
                handle_catch_m: oar.inboard_star_m * catch.sin(),
                handle_travel_m: oar.inboard_star_m * (finish.sin() - catch.sin()),
            };
            // Synchrony: her whole stroke later in the crew's rhythm, moved
            // without resampling; a twin without `timing_s` keeps its bits.
            let profile = if stroke.timing_s != 0.0 { profile.delayed(stroke.timing_s) } else { profile };
            rowers.push(ForwardRower {
                seat: r.seat,
                oars: self.crew.boat.class.oars_per_rower(),
                oar,
                blade: Blade { law: blade.law, c2_n_s2_per_m2: c2 },
                handle_shift_m: 0.0,
                profile,
                rower_star_kg: self.masses.rower_star_kg[i],
                // A rower with her work given keeps it (her force scaled to it).
                effort: r.work_j.map_or(Effort::Force(1.0), Effort::Work),
            });
        }
        Ok(ForwardCrew {
            rowers,
            period_s: period,
            system_star_kg: self.masses.system_star_kg,
            drag_c1: self.constants.drag_c1,
            extra_force: None,
        })
    }

    /// The recorded rigging's periodic state (and, with `changes`, the first
    /// rigging's, whose work every rower keeps), with the forward crew.
    ///
    /// # Errors
    /// No blade law in the spec, or no periodic steady state.
    pub fn blade_steady_state(&self) -> Result<(ForwardCrew, PeriodicState, Option<PeriodicState>), TwinError> {
        let Some(blade) = self.spec.blade else {
            return Err(self.invalid("blade", "None", "a twin needs a blade law to slip"));
        };
        let settings = ForwardSettings::default();
        let fail = |e: SimulationFailure| self.invalid("blade", &e.to_string(), "the twin must reach a periodic steady state");
        let mut crew = self.forward_reference(&blade)?;
        let options = SolveOptions { keep_trajectory: self.spec.changes.is_empty(), ..SolveOptions::default() };
        let first = solve_periodic(&crew, &settings, &options).map_err(fail)?;
        if self.spec.changes.is_empty() {
            return Ok((crew, first, None));
        }
        for (i, r) in crew.rowers.iter_mut().enumerate() {
            let work = first.result.rowers[i].handle_j;
            let mut effort = Effort::Work(work);
            for c in self.spec.changes.iter().filter(|c| c.seat == r.seat) {
                let inboard = self.spec.rowers[i].inboard_m + c.inboard_m;
                r.oar = OarGeometry::new(
                    self.crew.oar.length_m,
                    inboard,
                    self.crew.oar.handle_center_m,
                    self.crew.oar.blade_center_m,
                    self.crew.oar.mass_kg,
                );
                r.handle_shift_m = c.foot_stretcher_m;
                r.blade.c2_n_s2_per_m2 *= c.blade_area;
                effort = Effort::Work(work * c.power);
            }
            r.effort = effort;
        }
        let second = solve_periodic(
            &crew,
            &settings,
            &SolveOptions {
                keep_trajectory: true,
                start_speed_mps: Some(first.start_speed_mps),
                efforts: Some(first.efforts.clone()),
                ..SolveOptions::default()
            },
        )
        .map_err(fail)?;
        Ok((crew, second, Some(first)))
    }

    fn invalid(&self, field: &str, value: &str, limit: &str) -> TwinError {
        TwinError::InvalidValue {
            context: format!("twin `{}`", self.spec.name),
            field: field.to_owned(),
            value: value.to_owned(),
            limit: limit.to_owned(),
        }
    }

    /// [`Twin::record`] for a twin with a blade law: the logger channels of
    /// the forward simulation's periodic stroke, and the truth.
    pub(crate) fn record_blade(&self) -> Result<(rowdyn_signal::Recording, Truth), TwinError> {
        let (crew, state, reference) = self.blade_steady_state()?;
        let Some(trajectory) = state.result.trajectory.as_ref() else {
            return Err(self.invalid("blade", "no trajectory", "the solve must keep it"));
        };
        let period = self.period_s();
        let fs = self.spec.sample_rate_hz;
        let n = (self.spec.duration_s * fs).round() as usize;
        let time: Vec<f64> = (0..n).map(|k| k as f64 / fs).collect();
        let samples: Vec<_> = time.iter().map(|t| trajectory.at(*t)).collect();
        let mut rng = ChaCha8Rng::seed_from_u64(self.spec.seed);
        let mut noisy = |sd: f64| crate::twin::noise_source(&mut rng, sd);
        let noise = self.spec.noise;
        let mut recording = rowdyn_signal::Recording::new(PathBuf::from(format!("{}.csv", self.spec.name)), fs, time.clone());
        let mut accel_noise = noisy(noise.boat_accel_mps2);
        let oars = self.crew.boat.class.oars_per_rower() as f64;
        for (i, rower) in self.crew.rowers.iter().enumerate() {
            let sensor = self.spec.rowers[i].sensor;
            let share = self.spec.rowers[i].stroke.handle_y_share;
            let oar = crew.rowers[i].oar;
            let mut force_noise = noisy(noise.gate_force_n);
            let mut angle_noise = noisy(noise.angle_deg.to_radians());
            let mut foot_noise = noisy(noise.foot_force_n);
            let mut seat_noise = noisy(noise.seat_mm * 1e-3);
            let mut foot = Vec::with_capacity(n);
            let mut seat = Vec::with_capacity(n);
            let mut gates: Vec<(Vec<f64>, Vec<f64>, Vec<f64>)> =
                rower.gate_sides().iter().map(|_| (Vec::new(), Vec::new(), Vec::new())).collect();
            for c in &samples {
                let s = &c.rowers[i];
                let (sin, cos) = s.angle_rad.sin_cos();
                // The rower's pull along the oar: her handle force across the
                // hull is `share` of the along-hull one (as the kinematic twin's).
                let along = s.handle_perpendicular_n * (share * cos - sin) / (cos + share * sin);
                let handle_x = s.handle_perpendicular_n * cos - along * sin;
                let handle_y = s.handle_perpendicular_n * sin + along * cos;
                let (fx, fy, _) = oar.gate_force_from_handle(handle_x, handle_y, s.angle_rad, s.angle_accel, c.accel_mps2);
                for (g, gate) in gates.iter_mut().enumerate() {
                    // A gate sensor's scale error multiplies what it reads; its noise adds after.
                    let scale = self.gate_scale(i, g);
                    gate.0.push(scale * fx + force_noise());
                    gate.1.push(scale * fy + force_noise());
                    gate.2.push(s.angle_rad + angle_noise());
                }
                // (4.15): the foot stretcher accelerates the rower against the handle.
                let true_foot = self.masses.rower_star_kg[i] * (s.com_accel_mps2 + c.accel_mps2) + oars * handle_x;
                foot.push((true_foot - sensor.foot_offset_n) / sensor.foot_gain + foot_noise());
                seat.push(0.15 + s.com_m + seat_noise());
            }
            for (side, (fx, fy, angle)) in rower.gate_sides().iter().zip(gates) {
                let gate = |kind| Channel::gate(kind, rower.seat, Some(*side));
                recording.insert(gate(ChannelKind::GateForceX), fx)?;
                recording.insert(gate(ChannelKind::GateForceY), fy)?;
                recording.insert(gate(ChannelKind::GateAngle), angle)?;
            }
            recording.insert(Channel::foot_force(rower.seat), foot)?;
            recording.insert(Channel::seat_position(rower.seat), seat)?;
        }
        let accel: Vec<f64> = samples.iter().map(|c| c.accel_mps2).collect();
        let speed: Vec<f64> = samples.iter().map(|c| c.speed_mps).collect();
        let distance_m = self.insert_boat_channels(&mut recording, &accel, speed, &mut accel_noise, &mut rng)?;
        let what_if = self.what_if_truth(&crew, &state)?;
        let c2: Vec<f64> = crew.rowers.iter().map(|r| r.blade.c2_n_s2_per_m2).collect();
        let grid = 200;
        let phase: Vec<_> = (0..grid).map(|j| trajectory.at(j as f64 * period / grid as f64)).collect();
        let r = &state.result;
        let truth = Truth {
            rate_spm: self.spec.rate_spm,
            period_s: period,
            mean_speed_mps: r.mean_speed_mps,
            steady_state_iterations: state.iterations,
            foot_gain: self.spec.rowers.iter().map(|r| r.sensor.foot_gain).collect(),
            foot_offset_n: self.spec.rowers.iter().map(|r| r.sensor.foot_offset_n).collect(),
            drag_c1: self.constants.drag_c1,
            boat_accel_mps2: phase.iter().map(|c| c.accel_mps2).collect(),
            boat_speed_mps: phase.iter().map(|c| c.speed_mps).collect(),
            rower_position_m: (0..self.crew.rowers.len()).map(|i| phase.iter().map(|c| c.rowers[i].com_m).collect()).collect(),
            blade: Some(BladeTruth {
                law: crew.rowers.first().map_or(BladeLaw::Pope, |r| r.blade.law),
                c2_n_s2_per_m2: crew.rowers.iter().map(|r| r.blade.c2_n_s2_per_m2).collect(),
                work_j: r.rowers.iter().map(|a| a.handle_j).collect(),
                effort: state.efforts.clone(),
                mean_slip_mps: r.rowers.iter().map(|a| a.mean_slip_mps).collect(),
                blade_efficiency: r.rowers.iter().map(|a| a.prop_j / a.handle_j).collect(),
                w_handle_j: r.handle_j(),
                w_slip_j: r.slip_j(),
                w_prop_j: r.prop_j(),
                w_drag_j: r.drag_j,
                w_crew_j: r.crew_j(),
                reference: reference.map(|f| ReferenceTruth {
                    mean_speed_mps: f.result.mean_speed_mps,
                    work_j: f.result.rowers.iter().map(|a| a.handle_j).collect(),
                }),
            }),
            sensors: self.sensor_truth(&recording, distance_m, Some(&c2)),
            what_if,
        };
        Ok((recording, truth))
    }
}
