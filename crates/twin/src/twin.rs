//! The twin's simulation: a physically consistent crew, recorded as the
//! sensor channels a logger would write (see the crate docs). A chosen
//! foot-force calibration error and noise are applied to the channels.

use std::f64::consts::PI;
use std::path::PathBuf;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use serde::Serialize;

use rowdyn_dynamics::{Boat, BoatClass, Crew, Masses, ModelConstants, ModelOverrides, OarGeometry, Rigging, Rower};
use rowdyn_signal::{Channel, ChannelKind};

use crate::{Truth, TwinError, TwinSpec};

/// A smooth periodic stroke phase: `φ(s) = 2πs + β(1 − cos 2πs)` runs from 0
/// (catch) through π (finish, at `s = drive_fraction`) to 2π; `|β| < 1`
/// keeps it monotonic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Phase {
    beta: f64,
}

impl Phase {
    pub(crate) fn new(drive_fraction: f64) -> Phase {
        let x = 2.0 * PI * drive_fraction;
        Phase { beta: (PI - x) / (1.0 - x.cos()) }
    }
    /// `(φ, dφ/ds, d²φ/ds²)` at stroke fraction `s`.
    pub(crate) fn at(&self, s: f64) -> (f64, f64, f64) {
        let w = 2.0 * PI * s;
        (w + self.beta * (1.0 - w.cos()), 2.0 * PI * (1.0 + self.beta * w.sin()), 4.0 * PI * PI * self.beta * w.cos())
    }
}

/// One rower's continuous profiles at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct RowerInstant {
    pub(crate) angle: f64,
    pub(crate) angle_accel: f64,
    pub(crate) handle_x: f64,
    pub(crate) handle_y: f64,
    com: f64,
    com_velocity: f64,
    com_accel: f64,
}

/// The twin crew, ready to simulate.
#[derive(Debug, Clone)]
pub struct Twin {
    /// The spec it came from.
    pub spec: TwinSpec,
    /// The crew.
    pub crew: Crew,
    /// Model constants the twin obeys.
    pub constants: ModelConstants,
    pub(crate) masses: Masses,
    pub(crate) oars: Vec<OarGeometry>,
    phase: Phase,
}

/// The periodic steady state of the twin.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SteadyState {
    /// Boat speed at the catch (m/s).
    pub catch_speed_mps: f64,
    /// Mean boat speed (m/s).
    pub mean_speed_mps: f64,
    /// Newton iterations of the shooting method.
    pub iterations: usize,
    /// `|v(T) − v(0)|` at the end (m/s).
    pub residual_mps: f64,
    /// Fine-grid speed over one period (`steps + 1` values).
    #[serde(skip)]
    pub speed: Vec<f64>,
    /// Fine-grid acceleration over one period (`steps + 1` values).
    #[serde(skip)]
    pub accel: Vec<f64>,
}

impl Twin {
    /// Checks the spec and builds the crew.
    ///
    /// # Errors
    /// An impossible crew or an out-of-range spec value, named with its field.
    pub fn new(spec: TwinSpec) -> Result<Twin, TwinError> {
        let context = format!("twin `{}`", spec.name);
        let class = BoatClass::parse(&spec.class, &context)?;
        let crew = Crew {
            boat: Boat { class, mass_kg: spec.boat_mass_kg, length_m: spec.boat_length_m, width_m: None, cox_kg: spec.cox_kg },
            oar: spec.oar.clone(),
            rowers: spec
                .rowers
                .iter()
                .map(|r| Rower {
                    seat: r.seat,
                    name: if r.name.is_empty() { format!("seat {}", r.seat) } else { r.name.clone() },
                    mass_kg: r.mass_kg,
                    side: r.side,
                    rigging: {
                        // The recorded rigging: the spec's, or its second one.
                        let change = spec.changes.iter().find(|c| c.seat == r.seat);
                        Rigging {
                            inboard_m: r.inboard_m + change.map_or(0.0, |c| c.inboard_m),
                            span_m: r.span_m,
                            foot_stretcher_m: change.map_or(0.0, |c| c.foot_stretcher_m),
                            oar_length_m: None,
                        }
                    },
                })
                .collect(),
        };
        let mut crew = crew;
        crew.rowers.sort_by_key(|r| r.seat);
        crew.validate(&context)?;
        let check = |field: &str, value: f64, ok: bool, limit: &str| {
            if ok && value.is_finite() {
                Ok(())
            } else {
                Err(TwinError::InvalidValue {
                    context: context.clone(),
                    field: field.to_owned(),
                    value: format!("{value}"),
                    limit: limit.to_owned(),
                })
            }
        };
        check("rate_spm", spec.rate_spm, spec.rate_spm > 5.0 && spec.rate_spm < 60.0, "must lie in (5, 60) strokes/min")?;
        check("drive_fraction", spec.drive_fraction, spec.drive_fraction > 0.25 && spec.drive_fraction <= 0.5, "must lie in (0.25, 0.5]")?;
        check("duration_s", spec.duration_s, spec.duration_s > 0.0, "must be > 0")?;
        check("sample_rate_hz", spec.sample_rate_hz, spec.sample_rate_hz >= 10.0, "must be ≥ 10 Hz")?;
        // Bounded work: a recording must fit in memory (no allocation failure, no panic).
        check("sample_rate_hz", spec.sample_rate_hz, spec.sample_rate_hz <= 1e6, "must be ≤ 1 MHz")?;
        let samples = spec.duration_s.max(spec.pieces.iter().map(|p| p.duration_s).fold(0.0, f64::max)) * spec.sample_rate_hz;
        check("duration_s", spec.duration_s, samples <= 1e9, "gives more than 10⁹ samples at this sample rate")?;
        if let Some(blade) = &spec.blade {
            check("blade.c2_n_s2_per_m2", blade.c2_n_s2_per_m2, blade.c2_n_s2_per_m2 > 0.0, "must be > 0 (a blade needs an area)")?;
        } else if !spec.changes.is_empty() {
            return Err(TwinError::InvalidValue {
                context: context.clone(),
                field: "changes".to_owned(),
                value: format!("{} changes", spec.changes.len()),
                limit: "a second rigging needs a blade law (`blade: Some(TwinBlade(...))`)".to_owned(),
            });
        }
        for c in &spec.changes {
            if !spec.rowers.iter().any(|r| r.seat == c.seat) {
                return Err(TwinError::InvalidValue {
                    context: context.clone(),
                    field: "changes.seat".to_owned(),
                    value: c.seat.to_string(),
                    limit: "must be a seat of the crew".to_owned(),
                });
            }
            check("changes.blade_area", c.blade_area, c.blade_area > 0.0, "must be > 0")?;
            check("changes.power", c.power, c.power > 0.0, "must be > 0")?;
            check("changes.inboard_m", c.inboard_m, c.inboard_m.abs() < 0.3, "must be a change below 0.3 m")?;
            check("changes.foot_stretcher_m", c.foot_stretcher_m, c.foot_stretcher_m.abs() < 0.3, "must be a change below 0.3 m")?;
        }
        for r in &spec.rowers {
            if let Some(c2) = r.blade_c2_n_s2_per_m2 {
                check("blade_c2_n_s2_per_m2", c2, c2 > 0.0, "must be > 0")?;
            }
            if let Some(w) = r.work_j {
                check("work_j", w, w > 0.0 && spec.blade.is_some(), "must be > 0, and needs a blade law (the crew simulated forward)")?;
            }
            check("foot_gain", r.sensor.foot_gain, r.sensor.foot_gain > 0.0, "must be > 0")?;
            check("catch_deg", r.stroke.catch_deg, r.stroke.catch_deg < r.stroke.finish_deg, "must be below finish_deg")?;
            check("force_skew", r.stroke.force_skew, r.stroke.force_skew.abs() < 1.0, "must lie in (−1, 1) so the drive force stays ≥ 0")?;
            let quarter = 15.0 / spec.rate_spm;
            check(
                "timing_s",
                r.stroke.timing_s,
                r.stroke.timing_s.abs() <= quarter,
                &format!("must lie within a quarter of the stroke period (±{quarter:.3} s) of the crew's rhythm"),
            )?;
        }
        Twin::check_sensor_options(&spec, &context)?;
        Twin::check_what_if(&spec, &context)?;
        let overrides = ModelOverrides {
            rower_boat_fraction: Some(spec.rower_boat_fraction),
            added_mass_fraction: Some(spec.added_mass_fraction),
            drag_c1: spec.drag_c1,
            ..ModelOverrides::default()
        };
        let constants = ModelConstants::resolve(&overrides, &crew);
        let masses = Masses::new(&crew, &constants);
        let oars = crew.rowers.iter().map(|r| OarGeometry::of(&crew, r)).collect();
        Ok(Twin { phase: Phase::new(spec.drive_fraction), spec, crew, constants, masses, oars })
    }

    /// Stroke period (s).
    pub fn period_s(&self) -> f64 {
        60.0 / self.spec.rate_spm
    }

    pub(crate) fn rower_at(&self, rower: usize, t: f64) -> RowerInstant {
        let r = &self.spec.rowers[rower];
        let period = self.period_s();
        // t − 0.0 is t exactly, so a twin without `timing_s` is unchanged bit for bit.
        let own = t - r.stroke.timing_s;
        let angle_phase = self.phase.at((own / period).rem_euclid(1.0));
        let mid = (r.stroke.catch_deg + r.stroke.finish_deg).to_radians() / 2.0;
        let amp = (r.stroke.finish_deg - r.stroke.catch_deg).to_radians() / 2.0;
        let (phi, d1, d2) = angle_phase;
        let angle = mid - amp * phi.cos();
        let angle_accel = amp * (phi.cos() * d1 * d1 + phi.sin() * d2) / (period * period);
        // Handle force: positive through the drive (0 ≤ φ ≤ π), peaking early.
        let force =
            if phi <= PI { r.stroke.peak_handle_force_n * phi.sin().powi(2) * (1.0 + r.stroke.force_skew * phi.cos()) / 1.1 } else { 0.0 };
        let (psi, e1, e2) = self.phase.at(((own - r.stroke.delay_s) / period).rem_euclid(1.0));
        let half = r.stroke.com_travel_m / 2.0;
        RowerInstant {
            angle,
            angle_accel,
            handle_x: force,
            handle_y: r.stroke.handle_y_share * force,
            com: half * (1.0 - psi.cos()),
            com_velocity: half * psi.sin() * e1 / period,
            com_accel: half * (psi.cos() * e1 * e1 + psi.sin() * e2) / (period * period),
        }
    }

    /// The speed-independent part of the surge force: `ΣF_blade,X − Σ m_r*·ü_r` (N).
    fn propulsion_n(&self, t: f64) -> f64 {
        let oars = self.crew.boat.class.oars_per_rower() as f64;
        (0..self.spec.rowers.len())
            .map(|i| {
                let s = self.rower_at(i, t);
                // Blade force does not depend on the boat's acceleration (docs/model.md §3).
                let (_, _, blade) = self.oars[i].gate_force_from_handle(s.handle_x, s.handle_y, s.angle, s.angle_accel, 0.0);
                oars * blade * s.angle.cos() - self.masses.rower_star_kg[i] * s.com_accel
            })
            .sum()
    }

    fn accel(&self, t: f64, v: f64) -> f64 {
        (self.propulsion_n(t) - self.constants.drag_c1 * v * v.abs()) / self.masses.system_star_kg
    }

    /// Integrates the surge equation to its periodic steady state: Newton on
    /// the catch speed with the variational equation for `∂v(T)/∂v(0)`, RK4
    /// with `steps` steps per period, until `|v(T) − v(0)| < 1e-10 m/s`.
    ///
    /// # Errors
    /// [`TwinError::NotPeriodic`] after 50 Newton iterations.
    pub fn steady_state(&self, steps: usize) -> Result<SteadyState, TwinError> {
        let period = self.period_s();
        let h = period / steps as f64;
        let c = self.constants.drag_c1 / self.masses.system_star_kg;
        // The propulsion at the RK4 nodes does not depend on v: tabulate it once.
        let force: Vec<f64> = (0..=2 * steps).map(|k| self.propulsion_n(k as f64 * h / 2.0) / self.masses.system_star_kg).collect();
        let run = |v0: f64, keep: bool| {
            let (mut v, mut sens) = (v0, 1.0);
            let mut speed = Vec::with_capacity(if keep { steps + 1 } else { 0 });
            let f = |k2: usize, v: f64| force[k2] - c * v * v.abs();
            let g = |v: f64, s: f64| -2.0 * c * v.abs() * s;
            for k in 0..steps {
                if keep {
                    speed.push(v);
                }
                let (a, b, e) = (2 * k, 2 * k + 1, 2 * k + 2);
                let k1 = f(a, v);
                let s1 = g(v, sens);
                let k2 = f(b, v + h / 2.0 * k1);
                let s2 = g(v + h / 2.0 * k1, sens + h / 2.0 * s1);
                let k3 = f(b, v + h / 2.0 * k2);
                let s3 = g(v + h / 2.0 * k2, sens + h / 2.0 * s2);
                let k4 = f(e, v + h * k3);
                let s4 = g(v + h * k3, sens + h * s3);
                v += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
                sens += h / 6.0 * (s1 + 2.0 * s2 + 2.0 * s3 + s4);
            }
            if keep {
                speed.push(v);
            }
            (v, sens, speed)
        };
        // Start from the speed at which drag balances the mean propulsion.
        let mean_force = force.iter().sum::<f64>() / force.len() as f64;
        let mut v0 = (mean_force / c).max(0.0).sqrt().max(0.5);
        let mut residual = f64::INFINITY;
        for iteration in 1..=50 {
            let (v_end, sens, _) = run(v0, false);
            residual = v_end - v0;
            if residual.abs() < 1e-10 {
                let (_, _, speed) = run(v0, true);
                let accel: Vec<f64> = speed.iter().enumerate().map(|(k, v)| force[(2 * k).min(2 * steps)] - c * v * v.abs()).collect();
                let mean = speed[..steps].iter().sum::<f64>() / steps as f64;
                return Ok(SteadyState {
                    catch_speed_mps: v0,
                    mean_speed_mps: mean,
                    iterations: iteration,
                    residual_mps: residual.abs(),
                    speed,
                    accel,
                });
            }
            v0 -= residual / (sens - 1.0);
        }
        Err(TwinError::NotPeriodic { iterations: 50, residual_mps: residual.abs() })
    }

    /// `recording` without the foot-stretcher and seat channels: what a boat
    /// with gate sensors only records (`rowdyn synth --gates-only`).
    pub fn gates_only(&self, recording: &mut rowdyn_signal::Recording) {
        for rower in &self.crew.rowers {
            for kind in ChannelKind::ROWER {
                recording.remove(&Channel::rower(kind, rower.seat));
            }
        }
    }

    /// The whole recording: one piece, or the spec's `pieces` one after the
    /// other on one time axis (the truth is the first piece's).
    ///
    /// # Errors
    /// As [`Twin::record`], for any piece.
    pub fn record_outing(&self) -> Result<(rowdyn_signal::Recording, Truth), TwinError> {
        if self.spec.pieces.is_empty() {
            return self.record();
        }
        let mut whole: Option<(rowdyn_signal::Recording, Truth)> = None;
        for (k, piece) in self.spec.pieces.iter().enumerate() {
            let spec = TwinSpec {
                rate_spm: piece.rate_spm,
                duration_s: piece.duration_s,
                seed: self.spec.seed + k as u64,
                pieces: Vec::new(),
                ..self.spec.clone()
            };
            let (part, truth) = Twin::new(spec)?.record()?;
            whole = Some(match whole {
                None => (part, truth),
                Some((mut recording, first)) => {
                    let offset = recording.time_s.last().map_or(0.0, |t| t + recording.dt_s());
                    let mut time = std::mem::take(&mut recording.time_s);
                    time.extend(part.time_s.iter().map(|t| t + offset));
                    let mut joined = rowdyn_signal::Recording::new(recording.source.clone(), recording.sample_rate_hz, time);
                    for (channel, values) in recording.channels() {
                        let mut all = values.to_vec();
                        all.extend_from_slice(part.channel(channel)?);
                        joined.insert(*channel, all)?;
                    }
                    (joined, first)
                }
            });
        }
        whole.ok_or_else(|| TwinError::InvalidValue {
            context: format!("twin `{}`", self.spec.name),
            field: "pieces".to_owned(),
            value: "[]".to_owned(),
            limit: "an outing needs at least one piece".to_owned(),
        })
    }

    /// The channels a logger would record, in SI units (angles in rad), by
    /// canonical name, plus the truth.
    ///
    /// # Errors
    /// When the steady state is not reached or the recording cannot be built.
    pub fn record(&self) -> Result<(rowdyn_signal::Recording, Truth), TwinError> {
        if self.spec.blade.is_some() {
            return self.record_blade();
        }
        let steps = 1000;
        let steady = self.steady_state(steps)?;
        let period = self.period_s();
        let fs = self.spec.sample_rate_hz;
        let n = (self.spec.duration_s * fs).round() as usize;
        let time: Vec<f64> = (0..n).map(|k| k as f64 / fs).collect();
        // Cubic Hermite interpolation of the fine-grid speed (with its exact
        // derivative) gives the speed between nodes to ~1e-12.
        let h = period / steps as f64;
        let speed_at = |t: f64| {
            let x = (t / period).rem_euclid(1.0) * steps as f64;
            let k = (x.floor() as usize).min(steps - 1);
            let u = x - k as f64;
            let (p0, p1) = (steady.speed[k], steady.speed[k + 1]);
            let (m0, m1) = (steady.accel[k] * h, steady.accel[k + 1] * h);
            let (u2, u3) = (u * u, u * u * u);
            (2.0 * u3 - 3.0 * u2 + 1.0) * p0 + (u3 - 2.0 * u2 + u) * m0 + (-2.0 * u3 + 3.0 * u2) * p1 + (u3 - u2) * m1
        };
        let mut rng = ChaCha8Rng::seed_from_u64(self.spec.seed);
        let mut noisy = |sd: f64| noise_source(&mut rng, sd);
        let noise = self.spec.noise;
        let mut recording = rowdyn_signal::Recording::new(PathBuf::from(format!("{}.csv", self.spec.name)), fs, time.clone());
        let mut boat_accel = Vec::with_capacity(n);
        let mut boat_speed = Vec::with_capacity(n);
        let mut accel_noise = noisy(noise.boat_accel_mps2);
        for &t in &time {
            let v = speed_at(t);
            boat_speed.push(v);
            boat_accel.push(self.accel(t, v));
        }
        let oars = self.crew.boat.class.oars_per_rower() as f64;
        for (i, rower) in self.crew.rowers.iter().enumerate() {
            let sensor = self.spec.rowers[i].sensor;
            let mut force_noise = noisy(noise.gate_force_n);
            let mut angle_noise = noisy(noise.angle_deg.to_radians());
            let mut foot_noise = noisy(noise.foot_force_n);
            let mut seat_noise = noisy(noise.seat_mm * 1e-3);
            let mut foot = Vec::with_capacity(n);
            let mut seat = Vec::with_capacity(n);
            let mut gates: Vec<(Vec<f64>, Vec<f64>, Vec<f64>)> =
                rower.gate_sides().iter().map(|_| (Vec::new(), Vec::new(), Vec::new())).collect();
            for (k, &t) in time.iter().enumerate() {
                let s = self.rower_at(i, t);
                let (fx, fy, _) = self.oars[i].gate_force_from_handle(s.handle_x, s.handle_y, s.angle, s.angle_accel, boat_accel[k]);
                for (g, gate) in gates.iter_mut().enumerate() {
                    // A gate sensor's scale error multiplies what it reads; its noise adds after.
                    let scale = self.gate_scale(i, g);
                    gate.0.push(scale * fx + force_noise());
                    gate.1.push(scale * fy + force_noise());
                    gate.2.push(s.angle + angle_noise());
                }
                // (4.15): the foot stretcher accelerates the rower against the handle.
                let true_foot = self.masses.rower_star_kg[i] * (s.com_accel + boat_accel[k]) + oars * s.handle_x;
                foot.push((true_foot - sensor.foot_offset_n) / sensor.foot_gain + foot_noise());
                seat.push(0.15 + s.com + seat_noise());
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
        let distance_m = self.insert_boat_channels(&mut recording, &boat_accel, boat_speed, &mut accel_noise, &mut rng)?;
        let grid = 200;
        let phase_times: Vec<f64> = (0..grid).map(|j| j as f64 * period / grid as f64).collect();
        let truth = Truth {
            rate_spm: self.spec.rate_spm,
            period_s: period,
            mean_speed_mps: steady.mean_speed_mps,
            steady_state_iterations: steady.iterations,
            foot_gain: self.spec.rowers.iter().map(|r| r.sensor.foot_gain).collect(),
            foot_offset_n: self.spec.rowers.iter().map(|r| r.sensor.foot_offset_n).collect(),
            drag_c1: self.constants.drag_c1,
            boat_accel_mps2: phase_times.iter().map(|t| self.accel(*t, speed_at(*t))).collect(),
            boat_speed_mps: phase_times.iter().map(|t| speed_at(*t)).collect(),
            rower_position_m: (0..self.crew.rowers.len()).map(|i| phase_times.iter().map(|t| self.rower_at(i, *t).com).collect()).collect(),
            blade: None,
            sensors: self.sensor_truth(&recording, distance_m, None),
            what_if: Vec::new(),
        };
        Ok((recording, truth))
    }
}

/// A source of Gaussian sensor noise of SD `sd` (0 or less: none), with its
/// own generator seeded from `rng`, so each channel's noise does not depend
/// on how many samples another channel drew.
pub(crate) fn noise_source(rng: &mut ChaCha8Rng, sd: f64) -> Box<dyn FnMut() -> f64> {
    match Normal::new(0.0, sd.max(0.0)) {
        Ok(d) if sd > 0.0 => {
            let mut local = ChaCha8Rng::seed_from_u64(rand::Rng::random::<u64>(rng));
            Box::new(move || d.sample(&mut local))
        }
        _ => Box::new(|| 0.0),
    }
}
