//! The crew model: oar forces, rower motion and boat acceleration over the
//! averaged stroke (docs/model.md §3–5).

use rowdyn_signal::{periodic_cumulative_trapezoid, periodic_derivative, periodic_second_derivative, Channel, Seat};
use serde::{Deserialize, Serialize};

use crate::kinematic::{kinematic_basis, KinematicBasis};
use crate::method::{BoatAccelMethod, Method, RowerMotionMethod, Variant};
use crate::oar::{handle_position_m, OarForces, OarState};
use crate::{
    periodic_lowpass, AccelBias, CorrectionProfile, Crew, CrewStroke, DynamicsError, FootCorrection, GivenSpeed, KinematicModel,
    KinematicParameters, Masses, ModelConstants, OarGeometry, Provenance, RowerCorrection, RowerMotion, SpeedChannel, SpeedChoice,
    SpeedSource,
};

/// Air density for the rower air drag (kg/m³), docs/model.md §4.
const AIR_DENSITY: f64 = 1.225;
/// Drag area `C_D·A` of a rower (m²), docs/model.md §4.
const ROWER_DRAG_AREA: f64 = 0.2;

/// Which mass divides the `F_foots` boat equation (docs/model.md §5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum HullMass {
    /// `m_hull* = m_b* − n_oars·m_oar`: the gate force acts on the hull only.
    #[default]
    Hull,
    /// The thesis' `m_b*` (oars included), the `thesis_mass` option.
    Thesis,
}

/// The spring–damper virtual resistance `F_resis = k_u·u_r + k_v·u̇_r` (docs/model.md §5).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
pub struct Resistance {
    /// `k_u` (N/m).
    pub stiffness_n_per_m: f64,
    /// `k_v` (N s/m).
    pub damping_n_s_per_m: f64,
}

/// One rower's oar kinematics and forces over the averaged stroke.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowerKinetics {
    /// Her seat.
    pub seat: Seat,
    /// Oars this rower pulls (2 sculling, 1 sweep); totals are this × one oar.
    pub oars: usize,
    /// The oar's geometry.
    pub oar: OarGeometry,
    /// Filtered gate angle `θ` (rad).
    pub angle_rad: Vec<f64>,
    /// `θ̇` (rad/s), periodic differences.
    pub angle_velocity: Vec<f64>,
    /// `θ̈` (rad/s²), periodic differences.
    pub angle_accel: Vec<f64>,
    /// Forces on one oar at every sample.
    pub per_oar: Vec<OarForces>,
    /// Total gate force along the hull `Σ F_gate,X` of her oars (N).
    pub gate_x_n: Vec<f64>,
    /// Total handle force along the hull `F_handle,X` (N).
    pub handle_x_n: Vec<f64>,
    /// Total handle force across the hull, `F_handle,Y` of one oar times oars
    /// (N; for a sculler the two sides' Y-forces oppose, this is the per-side magnitude).
    pub handle_y_n: Vec<f64>,
    /// Total blade force along the hull `F_blade,X` (N).
    pub blade_x_n: Vec<f64>,
    /// Measured foot-stretcher force (N), if fitted.
    pub foot_n: Option<Vec<f64>>,
    /// Seat position (m), if fitted.
    pub seat_pos_m: Option<Vec<f64>>,
    /// Handle position `u_handle = l_in*·sin θ` (m).
    pub handle_position_m: Vec<f64>,
    /// Handle power `P = l_in*·F_handle,v·θ̇` of all her oars (W), (5.1).
    pub handle_power_w: Vec<f64>,
}

impl RowerKinetics {
    /// Handle work per stroke `W = ∫P dt` (J), (5.2).
    pub fn handle_work_j(&self, dt: f64) -> f64 {
        work_per_stroke_j(&self.handle_power_w, dt)
    }
}

/// The boat acceleration and rower motions of one evaluation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evaluation {
    /// Modelled boat acceleration (m/s²).
    pub boat_accel: Vec<f64>,
    /// Rower motions used, bow first.
    pub motions: Vec<RowerMotion>,
}

/// The crew model on one averaged stroke.
#[derive(Debug, Clone)]
pub struct CrewModel {
    /// The crew.
    pub crew: Crew,
    /// Model constants.
    pub constants: ModelConstants,
    /// Masses.
    pub masses: Masses,
    /// The averaged stroke.
    pub stroke: CrewStroke,
    /// Per rower, bow first.
    pub rowers: Vec<RowerKinetics>,
    /// Boat speed from the measurement, `v_b = v_meas + v_avg` (4.6) (m/s).
    pub boat_speed_mps: Vec<f64>,
    /// Hull drag `C1·v_b²` (3.28) (N).
    pub drag_n: Vec<f64>,
    /// Virtual resistance (off by default).
    pub resistance: Option<Resistance>,
    /// How the foot-force correction is spread over the stroke (constant by default).
    pub correction_profile: CorrectionProfile,
    /// The accelerometer bias found in the averaged stroke and what was
    /// removed from [`CrewModel::measured_boat_accel`] (`bias.rs`).
    pub accel_bias: AccelBias,
    /// The logger's speed channel over the kept strokes, if recorded.
    pub speed_channel: Option<SpeedChannel>,
    /// The fitted `kinematic` rower model, if one was fitted
    /// (`rowdyn_calibration::fit_kinematic`; `rowdyn::analyse` fits it).
    pub kinematic: Option<KinematicModel>,
    /// Which mean speed the model uses and why, with the physics' estimates
    /// and their band (docs/model.md §9); set by [`CrewModel::from_stroke`].
    pub speed: Option<SpeedChoice>,
}

/// The share of a rower's drive samples with a negative foot force from which
/// [`CrewModel::inverted_foot_sensors`] names her sensor.
pub const INVERTED_FOOT_SHARE: f64 = 0.6;

impl CrewModel {
    /// Builds the model: oar mechanics of every rower, masses, drag.
    ///
    /// # Errors
    /// [`DynamicsError::InvalidValue`] when the averaged stroke is not this crew's.
    pub fn new(crew: &Crew, constants: &ModelConstants, stroke: CrewStroke) -> Result<CrewModel, DynamicsError> {
        CrewModel::build(crew, constants, stroke, None)
    }

    /// The model of another averaging of this model's recording (a bootstrap
    /// resample, a half of the strokes for cross-validation): the same crew,
    /// constants, resistance and correction profile, and the same
    /// accelerometer bias removed — a property of the sensor, estimated once
    /// on every kept stroke, not re-decided on each resample.
    ///
    /// # Errors
    /// As [`CrewModel::new`].
    pub fn resampled(&self, stroke: CrewStroke) -> Result<CrewModel, DynamicsError> {
        let mut model = CrewModel::build(&self.crew, &self.constants, stroke, Some(&self.accel_bias))?;
        model.resistance = self.resistance;
        model.correction_profile = self.correction_profile;
        Ok(model)
    }

    fn build(
        crew: &Crew,
        constants: &ModelConstants,
        mut stroke: CrewStroke,
        bias: Option<&AccelBias>,
    ) -> Result<CrewModel, DynamicsError> {
        let same_rowers = stroke.rowers.len() == crew.rowers.len() && stroke.rowers.iter().zip(&crew.rowers).all(|(s, r)| s.seat == r.seat);
        if !same_rowers {
            return Err(DynamicsError::InvalidValue {
                context: "crew model".to_owned(),
                field: "stroke".to_owned(),
                value: format!("{} averaged rowers", stroke.rowers.len()),
                limit: format!("must be the averaged stroke of this crew's {} rowers, seat by seat", crew.rowers.len()),
            });
        }
        let dt = stroke.dt_s();
        // The accelerometer's bias goes before anything reads the measured
        // acceleration, the oar's inertia included (bias.rs).
        let accel_bias = match bias {
            Some(known) => known.clone(),
            None => AccelBias::estimate(
                &stroke.boat_accel,
                stroke.filtered.get(&Channel::BOAT_ACCEL),
                stroke.filtered.get(&Channel::BOAT_PITCH),
                &stroke.strokes.kept,
            ),
        };
        if accel_bias.removed() {
            // A sensor pitched by p reads ẍ·cos p + g·sin p: with the pitch
            // known, its surge scale is restored too (bias.rs).
            let scale = accel_bias.surge_scale();
            for a in &mut stroke.boat_accel {
                *a = (*a - accel_bias.removed_mps2) * scale;
            }
        }
        let speed_channel = stroke.filtered.get(&Channel::BOAT_SPEED).and_then(|v| SpeedChannel::over_strokes(v, &stroke.strokes.kept));
        let masses = Masses::new(crew, constants);
        let oars = crew.boat.class.oars_per_rower();
        let mut rowers = Vec::with_capacity(crew.rowers.len());
        for (rower, data) in crew.rowers.iter().zip(&stroke.rowers) {
            let oar = OarGeometry::of(crew, rower);
            let angle_velocity = periodic_derivative(&data.angle_rad, dt);
            let angle_accel = periodic_second_derivative(&data.angle_rad, dt);
            let per_oar: Vec<OarForces> = (0..data.angle_rad.len())
                .map(|k| {
                    oar.forces(OarState {
                        gate_fx: data.gate_fx[k],
                        gate_fy: data.gate_fy[k],
                        angle_rad: data.angle_rad[k],
                        angle_accel: angle_accel[k],
                        boat_accel: stroke.boat_accel[k],
                    })
                })
                .collect();
            let n = oars as f64;
            let handle_y_n = per_oar.iter().zip(&data.angle_rad).map(|(f, th)| n * f.handle_y(*th)).collect();
            rowers.push(RowerKinetics {
                seat: rower.seat,
                oars,
                oar,
                handle_position_m: data.angle_rad.iter().map(|th| handle_position_m(&oar, *th)).collect(),
                handle_power_w: per_oar
                    .iter()
                    .zip(&angle_velocity)
                    .map(|(f, w)| n * oar.inboard_star_m * f.handle_perpendicular * w)
                    .collect(),
                gate_x_n: data.gate_fx.iter().map(|f| n * f).collect(),
                handle_x_n: per_oar.iter().map(|f| n * f.handle_x).collect(),
                handle_y_n,
                blade_x_n: per_oar.iter().map(|f| n * f.blade_x).collect(),
                foot_n: data.foot_fx.clone(),
                seat_pos_m: data.seat_pos.clone(),
                angle_rad: data.angle_rad.clone(),
                angle_velocity,
                angle_accel,
                per_oar,
            });
        }
        let (boat_speed_mps, drag_n) = speed_and_drag(&stroke.boat_velocity, constants);
        Ok(CrewModel {
            crew: crew.clone(),
            constants: constants.clone(),
            masses,
            stroke,
            rowers,
            boat_speed_mps,
            drag_n,
            resistance: None,
            correction_profile: CorrectionProfile::Constant,
            accel_bias,
            speed_channel,
            kinematic: None,
            speed: None,
        })
    }

    /// The model of an averaged stroke at the mean speed
    /// [`CrewModel::choose_speed`] chooses (docs/model.md §2.9 and §9). The choice, with the physics'
    /// estimates and band, is kept in [`CrewModel::speed`].
    ///
    /// # Errors
    /// As [`CrewModel::new`].
    pub fn from_stroke(crew: &Crew, constants: &ModelConstants, stroke: CrewStroke) -> Result<CrewModel, DynamicsError> {
        let model = CrewModel::new(crew, constants, stroke)?;
        let given = match constants.v_avg_source {
            Provenance::Manifest => Some(SpeedSource::Manifest),
            Provenance::Piece => Some(SpeedSource::Piece),
            Provenance::File => Some(SpeedSource::ExportPiece),
            Provenance::Measured | Provenance::Estimated | Provenance::Formula | Provenance::Default => None,
        };
        let choice = model.choose_speed(given.map(|source| GivenSpeed { mean_mps: constants.v_avg, source }));
        let chosen = ModelConstants { v_avg: choice.mean_mps, v_avg_source: choice.source.provenance(), ..constants.clone() };
        // Bit for bit the same speed: the model built is already the one chosen.
        let mut model = if chosen.v_avg.to_bits() == constants.v_avg.to_bits() && chosen.v_avg_source == constants.v_avg_source {
            model
        } else {
            model.with_constants(&chosen)
        };
        model.speed = Some(choice);
        Ok(model)
    }

    /// This model with other constants: masses, boat speed and drag
    /// recomputed, the oar mechanics (which do not depend on them) kept.
    pub fn with_constants(&self, constants: &ModelConstants) -> CrewModel {
        let (boat_speed_mps, drag_n) = speed_and_drag(&self.stroke.boat_velocity, constants);
        CrewModel { masses: Masses::new(&self.crew, constants), constants: constants.clone(), boat_speed_mps, drag_n, ..self.clone() }
    }

    /// Samples per stroke `M`.
    pub fn samples(&self) -> usize {
        self.stroke.samples()
    }

    /// Sample interval (s).
    pub fn dt_s(&self) -> f64 {
        self.stroke.dt_s()
    }

    /// Every rower whose foot force is negative over at least
    /// [`INVERTED_FOOT_SHARE`] of her averaged drive, described in words: a
    /// rower pushes on her stretcher through the drive, so such a sensor most
    /// likely reads inverted (mounted the wrong way round, or a sign in the
    /// logger's set-up).
    pub fn inverted_foot_sensors(&self) -> Vec<String> {
        let mut found = Vec::new();
        for (rower, crew_rower) in self.rowers.iter().zip(&self.crew.rowers) {
            let Some(foot) = rower.foot_n.as_deref() else { continue };
            // The drive: from the catch (sample 0) to the finish, the largest angle.
            let finish = rowdyn_signal::find_finish(&rower.angle_rad, 0, rower.angle_rad.len());
            let drive = &foot[..(finish + 1).min(foot.len())];
            if drive.is_empty() {
                continue;
            }
            let negative = drive.iter().filter(|f| **f < 0.0).count() as f64 / drive.len() as f64;
            if negative >= INVERTED_FOOT_SHARE {
                let mean = drive.iter().sum::<f64>() / drive.len() as f64;
                found.push(format!(
                    "the foot force of {} is negative over {:.0} % of her drive (mean {mean:.0} N): does its sensor read inverted?",
                    crew_rower.label(),
                    100.0 * negative
                ));
            }
        }
        found
    }

    /// The measured boat acceleration (m/s²).
    pub fn measured_boat_accel(&self) -> &[f64] {
        &self.stroke.boat_accel
    }

    /// `Σ F_blade,X` over the crew (N).
    pub fn total_blade_x(&self) -> Vec<f64> {
        self.sum_over_rowers(|r| &r.blade_x_n)
    }

    fn sum_over_rowers(&self, pick: impl Fn(&RowerKinetics) -> &Vec<f64>) -> Vec<f64> {
        let mut total = vec![0.0; self.samples()];
        for r in &self.rowers {
            for (t, v) in total.iter_mut().zip(pick(r)) {
                *t += v;
            }
        }
        total
    }

    fn foot(&self, rower: usize, method: Method) -> Result<&[f64], DynamicsError> {
        let r = &self.rowers[rower];
        r.foot_n.as_deref().ok_or(DynamicsError::MissingChannel { method, channel: Channel::foot_force(r.seat) })
    }

    /// The index (0 = bow) of `seat` in this model's crew.
    ///
    /// # Errors
    /// [`DynamicsError::UnknownSeat`] when the crew has no such seat.
    pub fn index_of(&self, seat: Seat) -> Result<usize, DynamicsError> {
        self.crew.index_of(seat)
    }

    /// The kinetics of the rower in `seat`.
    ///
    /// # Errors
    /// [`DynamicsError::UnknownSeat`] when the crew has no such seat.
    pub fn rower(&self, seat: Seat) -> Result<&RowerKinetics, DynamicsError> {
        self.index_of(seat).map(|i| &self.rowers[i])
    }

    /// Rower air drag `½ρ(C_D A)(v_b + u̇_r)²(1 − reduction)` (docs/model.md §4), zero when off.
    /// The rower's speed is taken from her seat (or handle) kinematics so that
    /// the model stays affine in the foot-force correction.
    ///
    /// # Errors
    /// [`DynamicsError::UnknownSeat`] when the crew has no such seat.
    pub fn air_drag_n(&self, seat: Seat) -> Result<Vec<f64>, DynamicsError> {
        Ok(self.air_drag_at(self.index_of(seat)?))
    }

    pub(crate) fn air_drag_at(&self, rower: usize) -> Vec<f64> {
        if !self.constants.air_drag {
            return vec![0.0; self.samples()];
        }
        let kinematic = self.seat_motion_at(rower).or_else(|_| self.handle_motion_at(rower));
        // The bow rower (seat 1) sits in front; every other one behind another.
        let reduction = if self.rowers[rower].seat == Seat::BOW { 0.03 } else { 0.14 };
        (0..self.samples())
            .map(|k| {
                let relative = kinematic.as_ref().map(|m| m.velocity_mps[k]).unwrap_or(0.0);
                let v = self.boat_speed_mps[k] + relative;
                0.5 * AIR_DENSITY * ROWER_DRAG_AREA * v * v.abs() * (1.0 - reduction)
            })
            .collect()
    }

    /// A rower's corrected foot force at sample `k` (docs/model.md §5, with the
    /// model's [`CorrectionProfile`]).
    pub fn corrected_foot(&self, correction: &RowerCorrection, k: usize, force: f64) -> f64 {
        correction.apply_weighted(force, self.correction_profile.weight(k, self.samples()))
    }

    /// The `forces` method (4.15, 4.20): `ü_r = (F'_foot − F_handle,X − F_resis)/m_r* − ẍ_b`.
    /// `correction` is the crew's; `boat_accel` has the stroke's `M` samples.
    ///
    /// # Errors
    /// An unknown seat, a correction of another crew, a missing foot force.
    pub fn forces_motion(&self, seat: Seat, correction: &FootCorrection, boat_accel: &[f64]) -> Result<RowerMotion, DynamicsError> {
        correction.check_crew(&self.crew)?;
        self.check_samples(boat_accel)?;
        self.forces_motion_at(self.index_of(seat)?, correction, boat_accel)
    }

    fn forces_motion_at(&self, rower: usize, correction: &FootCorrection, boat_accel: &[f64]) -> Result<RowerMotion, DynamicsError> {
        let foot = self.foot(rower, Method::RowerMotion(RowerMotionMethod::Forces))?;
        let kinetics = &self.rowers[rower];
        let mass = self.masses.rower_star_kg[rower];
        let air = self.air_drag_at(rower);
        let own = &correction.rowers()[rower];
        let drive: Vec<f64> = (0..self.samples())
            .map(|k| (self.corrected_foot(own, k, foot[k]) - kinetics.handle_x_n[k] - air[k]) / mass - boat_accel[k])
            .collect();
        let r = self.resistance.unwrap_or_default();
        Ok(RowerMotion::with_resistance(&drive, self.dt_s(), r.stiffness_n_per_m / mass, r.damping_n_s_per_m / mass))
    }

    /// The `system` method for the rower in `seat`: (4.18) solved for her, the others by `forces`.
    ///
    /// # Errors
    /// An unknown seat, a correction of another crew, another rower's missing foot force.
    pub fn system_motion(&self, seat: Seat, correction: &FootCorrection, boat_accel: &[f64]) -> Result<RowerMotion, DynamicsError> {
        correction.check_crew(&self.crew)?;
        self.check_samples(boat_accel)?;
        self.system_motion_at(self.index_of(seat)?, correction, boat_accel)
    }

    fn system_motion_at(&self, rower: usize, correction: &FootCorrection, boat_accel: &[f64]) -> Result<RowerMotion, DynamicsError> {
        let blade = self.total_blade_x();
        let mut rest = vec![0.0; self.samples()];
        for other in (0..self.rowers.len()).filter(|j| *j != rower) {
            let motion = self.forces_motion_at(other, correction, boat_accel).map_err(|_| DynamicsError::MissingChannel {
                method: Method::RowerMotion(RowerMotionMethod::System),
                channel: Channel::foot_force(self.rowers[other].seat),
            })?;
            for (r, a) in rest.iter_mut().zip(&motion.accel_mps2) {
                *r += self.masses.rower_star_kg[other] * a;
            }
        }
        let air = self.total_air_drag();
        let mass = self.masses.rower_star_kg[rower];
        let accel = (0..self.samples())
            .map(|k| (blade[k] - self.drag_n[k] - air[k] - self.masses.system_star_kg * boat_accel[k] - rest[k]) / mass)
            .collect();
        Ok(RowerMotion::from_acceleration(accel, self.dt_s()))
    }

    /// The `seat` method: `u_r = u_seat − u_seat(t0)`.
    ///
    /// # Errors
    /// An unknown seat, or no seat-position channel.
    pub fn seat_motion(&self, seat: Seat) -> Result<RowerMotion, DynamicsError> {
        self.seat_motion_at(self.index_of(seat)?)
    }

    fn seat_motion_at(&self, rower: usize) -> Result<RowerMotion, DynamicsError> {
        let r = &self.rowers[rower];
        let seat = r.seat_pos_m.as_deref().ok_or(DynamicsError::MissingChannel {
            method: Method::RowerMotion(RowerMotionMethod::Seat),
            channel: Channel::seat_position(r.seat),
        })?;
        Ok(RowerMotion::from_periodic_position(seat, self.dt_s()))
    }

    /// The `handle` method (docs/model.md §5, thesis A.6): the handle path plus an
    /// arm model over the back-arms window, low-passed at 3 Hz.
    ///
    /// # Errors
    /// An unknown seat, or a filter that cannot be designed at this sample rate.
    pub fn handle_motion(&self, seat: Seat) -> Result<RowerMotion, DynamicsError> {
        self.handle_motion_at(self.index_of(seat)?)
    }

    fn handle_motion_at(&self, rower: usize) -> Result<RowerMotion, DynamicsError> {
        let kinetics = &self.rowers[rower];
        let arms = self.constants.arms_m;
        let dt = self.dt_s();
        let m = self.samples();
        let widen = (0.15 / dt).round() as isize;
        let positive: Vec<usize> = (0..m).filter(|k| kinetics.angle_rad[*k] > 0.0).collect();
        let mut com: Vec<f64> = kinetics.handle_position_m.clone();
        if let (Some(first), Some(last)) = (positive.first(), positive.last()) {
            let start = *first as isize - widen;
            let end = *last as isize + widen;
            let span = (end - start).max(1) as f64;
            for (k, c) in com.iter_mut().enumerate() {
                let k = k as isize;
                let delta = if k >= start && k <= end {
                    let f = (k - start) as f64 / span;
                    arms / 2.0 * (2.0 * std::f64::consts::PI * f).cos() + arms / 2.0
                } else {
                    arms
                };
                *c += delta - arms;
            }
        }
        let smoothed = periodic_lowpass(&com, 1.0 / dt, 3.0)?;
        Ok(RowerMotion::from_periodic_position(&smoothed, dt))
    }

    /// The motion of the rower in `seat` by `method`.
    ///
    /// # Errors
    /// An unknown seat, a correction of another crew, a channel the method needs.
    pub fn rower_motion(
        &self,
        seat: Seat,
        method: RowerMotionMethod,
        correction: &FootCorrection,
        boat_accel: &[f64],
    ) -> Result<RowerMotion, DynamicsError> {
        correction.check_crew(&self.crew)?;
        self.check_samples(boat_accel)?;
        self.rower_motion_at(self.index_of(seat)?, method, correction, boat_accel)
    }

    fn rower_motion_at(
        &self,
        rower: usize,
        method: RowerMotionMethod,
        correction: &FootCorrection,
        boat_accel: &[f64],
    ) -> Result<RowerMotion, DynamicsError> {
        match method {
            RowerMotionMethod::Forces => self.forces_motion_at(rower, correction, boat_accel),
            RowerMotionMethod::System => self.system_motion_at(rower, correction, boat_accel),
            RowerMotionMethod::Seat => self.seat_motion_at(rower),
            RowerMotionMethod::Handle => self.handle_motion_at(rower),
            RowerMotionMethod::Crew => Ok(self.crew_split().swap_remove(rower)),
            RowerMotionMethod::Kinematic => self.kinematic_motion_at(rower),
        }
    }

    fn kinematic_motion_at(&self, rower: usize) -> Result<RowerMotion, DynamicsError> {
        let fitted = self.kinematic.as_ref().ok_or(DynamicsError::NotFitted {
            method: Method::RowerMotion(RowerMotionMethod::Kinematic),
            how: "fit it with rowdyn_calibration::fit_kinematic (rowdyn::analyse does)",
        })?;
        self.kinematic_motion_with(rower, &fitted.parameters)
    }

    /// Every rower's motion by `method`, bow first.
    ///
    /// # Errors
    /// A correction of another crew, a boat acceleration of the wrong length,
    /// a channel the method needs.
    pub fn crew_motion(
        &self,
        method: RowerMotionMethod,
        correction: &FootCorrection,
        boat_accel: &[f64],
    ) -> Result<Vec<RowerMotion>, DynamicsError> {
        correction.check_crew(&self.crew)?;
        self.check_samples(boat_accel)?;
        if method == RowerMotionMethod::Crew {
            return Ok(self.crew_split());
        }
        (0..self.rowers.len()).map(|i| self.rower_motion_at(i, method, correction, boat_accel)).collect()
    }

    /// A per-sample input must have the stroke's `M` samples.
    fn check_samples(&self, series: &[f64]) -> Result<(), DynamicsError> {
        if series.len() == self.samples() {
            return Ok(());
        }
        Err(DynamicsError::InvalidValue {
            context: "crew model".to_owned(),
            field: "boat_accel".to_owned(),
            value: format!("{} samples", series.len()),
            limit: format!("must have the averaged stroke's {} samples", self.samples()),
        })
    }

    pub(crate) fn total_air_drag(&self) -> Vec<f64> {
        let mut total = vec![0.0; self.samples()];
        if self.constants.air_drag {
            for i in 0..self.rowers.len() {
                for (t, a) in total.iter_mut().zip(self.air_drag_at(i)) {
                    *t += a;
                }
            }
        }
        total
    }

    /// The `F_foots` boat acceleration (3.20): `(ΣF_gate,X − ΣF'_foot − F_drag)/m_hull*`.
    ///
    /// # Errors
    /// A correction of another crew, a missing foot force.
    pub fn boat_accel_f_foots(&self, correction: &FootCorrection, mass: HullMass) -> Result<Vec<f64>, DynamicsError> {
        correction.check_crew(&self.crew)?;
        let gate = self.sum_over_rowers(|r| &r.gate_x_n);
        let mut feet = vec![0.0; self.samples()];
        for (i, own) in correction.rowers().iter().enumerate() {
            let foot = self.foot(i, Method::BoatAccel(BoatAccelMethod::FFoots))?;
            for (k, (f, v)) in feet.iter_mut().zip(foot).enumerate() {
                *f += self.corrected_foot(own, k, *v);
            }
        }
        let divisor = match mass {
            HullMass::Hull => self.masses.hull_star_kg,
            HullMass::Thesis => self.masses.boat_star_kg,
        };
        Ok((0..self.samples()).map(|k| (gate[k] - feet[k] - self.drag_n[k]) / divisor).collect())
    }

    /// The `m_sys` boat acceleration (4.18): `(ΣF_blade,X − F_drag − Σ m_r*·ü_r)/m_sys*`.
    pub fn boat_accel_m_sys(&self, motions: &[RowerMotion]) -> Vec<f64> {
        let blade = self.total_blade_x();
        let air = self.total_air_drag();
        (0..self.samples())
            .map(|k| {
                let rowers: f64 = motions.iter().zip(&self.masses.rower_star_kg).map(|(m, mass)| mass * m.accel_mps2[k]).sum();
                (blade[k] - self.drag_n[k] - air[k] - rowers) / self.masses.system_star_kg
            })
            .collect()
    }

    /// The thesis' best model: `m_sys` with the rowers' motion by `forces`
    /// under a foot-force correction, in the measured or modelled variant.
    ///
    /// # Errors
    /// A correction of another crew, a missing foot force.
    pub fn evaluate(&self, correction: &FootCorrection, variant: Variant) -> Result<Evaluation, DynamicsError> {
        let measured = self.measured_boat_accel();
        let motions = self.crew_motion(RowerMotionMethod::Forces, correction, measured)?;
        let boat_accel = self.boat_accel_m_sys(&motions);
        match variant {
            Variant::Measured => Ok(Evaluation { boat_accel, motions }),
            Variant::Modelled => {
                let motions = self.crew_motion(RowerMotionMethod::Forces, correction, &boat_accel)?;
                Ok(Evaluation { boat_accel: self.boat_accel_m_sys(&motions), motions })
            }
        }
    }

    /// Boat velocity `ẋ_b = v_init + ∫ẍ_b dt` over the closed stroke (`M + 1`
    /// samples), with `v_init = v_meas(t0) + v_avg` (4.7).
    pub fn boat_velocity(&self, boat_accel: &[f64]) -> Vec<f64> {
        let v_init = self.boat_speed_mps.first().copied().unwrap_or(self.constants.v_avg);
        periodic_cumulative_trapezoid(boat_accel, self.dt_s()).into_iter().map(|v| v + v_init).collect()
    }

    /// Boat position `x_b = ∫ẋ_b dt` from the catch (`M + 1` samples).
    pub fn boat_position(&self, boat_velocity: &[f64]) -> Vec<f64> {
        rowdyn_signal::cumulative_trapezoid(boat_velocity, self.dt_s())
    }

    /// System centre of mass (4.8): `(x_b·m_b* + Σ(x_b + u_r,i)·m_r,i*)/m_sys*`.
    pub fn system_position(&self, boat_position: &[f64], motions: &[RowerMotion]) -> Vec<f64> {
        boat_position
            .iter()
            .enumerate()
            .map(|(k, xb)| {
                let rowers: f64 = motions.iter().zip(&self.masses.rower_star_kg).map(|(m, mass)| mass * (xb + m.position_m[k])).sum();
                (xb * self.masses.boat_star_kg + rowers) / self.masses.system_star_kg
            })
            .collect()
    }
}

/// Work per stroke `W = ∫P dt` (J) of a power over one averaged stroke (`M`
/// samples, the period closed by the trapezoidal rule; docs/model.md §0, (5.2)).
pub fn work_per_stroke_j(power_w: &[f64], dt: f64) -> f64 {
    periodic_cumulative_trapezoid(power_w, dt).last().copied().unwrap_or(0.0)
}

/// Boat speed `v_b = v_meas + v_avg` (4.6) and hull drag `C1·v_b|v_b|` (3.28).
///
/// The linear detrend of §2.8 over a window that is not a whole number of
/// strokes leaves `v_meas` with a small mean (~1 cm/s), which biases the drag;
/// `v_avg` is by definition the mean speed (§1), so `v_meas` is centred over
/// the averaged stroke first.
fn speed_and_drag(boat_velocity: &[f64], constants: &ModelConstants) -> (Vec<f64>, Vec<f64>) {
    let centre = boat_velocity.iter().sum::<f64>() / boat_velocity.len().max(1) as f64;
    let speed: Vec<f64> = boat_velocity.iter().map(|v| v - centre + constants.v_avg).collect();
    let drag = speed.iter().map(|v| constants.drag_c1 * v * v.abs()).collect();
    (speed, drag)
}

impl CrewModel {
    /// The four basis motions of the rower at `rower` (index, 0 = bow) for
    /// the back-arms widening `window_s`: the motion for a unit value of each
    /// amplitude of [`crate::KINEMATIC_PARAMETERS`] (`kinematic.rs`), low-passed.
    ///
    /// # Errors
    /// A low-pass that cannot be designed at this sample rate.
    pub fn kinematic_basis(&self, rower: usize, window_s: f64) -> Result<[RowerMotion; 4], DynamicsError> {
        let kinetics = &self.rowers[rower];
        kinematic_basis(&kinetics.handle_position_m, &kinetics.angle_rad, self.dt_s(), self.samples(), window_s)
    }

    /// The kinematic motion of the rower at `rower` (index) with `params`.
    ///
    /// # Errors
    /// Parameters for another crew, or a low-pass that cannot be designed.
    pub fn kinematic_motion_with(&self, rower: usize, params: &KinematicParameters) -> Result<RowerMotion, DynamicsError> {
        let shape = params.shape_of(rower, self.rowers.len())?;
        let basis = self.kinematic_basis_of(rower)?;
        Ok(basis.motion(shape, &basis.arms(params.window_s)?))
    }

    /// The kinematic basis of the rower at `rower` (index), built once for
    /// every back-arms window the caller tries ([`KinematicBasis::arms`]).
    ///
    /// # Errors
    /// A low-pass that cannot be designed at this sample rate.
    pub fn kinematic_basis_of(&self, rower: usize) -> Result<KinematicBasis, DynamicsError> {
        let kinetics = &self.rowers[rower];
        KinematicBasis::new(&kinetics.handle_position_m, &kinetics.angle_rad, self.dt_s(), self.samples())
    }
}
