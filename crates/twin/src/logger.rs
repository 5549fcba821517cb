//! What the twin's logger gets wrong, beyond the foot-force sensor: the
//! sensor realism of a real gate-only PowerLine export (docs/model.md §9,
//! "What a real export does not carry"). Every option defaults to what the
//! twin wrote before it existed, so the shipped sessions are unchanged:
//!
//! * a scale error per gate sensor ([`crate::TwinRower::gate_force_scale`]):
//!   the recorded `GateForceX` and `GateForceY` are multiplied, the truth is not;
//! * an impeller whose calibration is off ([`crate::SpeedSensor::scale`]);
//! * a `Distance` channel ([`DistanceChannel`]): all 0 (a PowerLine logger
//!   without GPS or impeller), GPS-like fixes, or one that runs backwards;
//! * the sign of `GateForceY` in PowerLine exports ([`GateForceY`]): a real
//!   PowerLine export's is the opposite of §3's convention (docs/model.md §9,
//!   last paragraph);
//! * the accelerometer's tilt and the speed channel of a twin with a blade law
//!   (the forward simulation of docs/model.md §8), as the kinematic twin's.
//!
//! Each random part draws from its own generator seeded after every channel
//! the twin wrote before, so adding an option leaves the other channels'
//! noise unchanged. [`SensorTruth`] (in `truth.json` as `sensors`) says what
//! the logger got wrong.

use std::borrow::Cow;

use rand_chacha::ChaCha8Rng;

use rowdyn_signal::{Channel, ChannelKind, Recording};

use crate::twin::noise_source;
use crate::{DistanceChannel, GateForceY, GateTruth, SensorTruth, SpeedChannel, Twin, TwinError};

/// The noise of the twin's `Speed` channel when the spec gives none (m/s),
/// as the stuck reading of an uncalibrated channel has always had.
const DEFAULT_SPEED_NOISE_MPS: f64 = 0.01;

impl Twin {
    /// The scale of rower `i`'s `gate`-th gate (port first), 1 when the spec gives none.
    pub(crate) fn gate_scale(&self, i: usize, gate: usize) -> f64 {
        let scales = &self.spec.rowers[i].gate_force_scale;
        scales.get(gate).or(scales.first()).copied().unwrap_or(1.0)
    }

    /// Whether the spec uses any option of this module, so that `truth.json`
    /// carries [`SensorTruth`] (the shipped twins' files stay as they were).
    pub(crate) fn uses_sensor_realism(&self) -> bool {
        let s = &self.spec;
        s.rowers.iter().any(|r| !r.gate_force_scale.is_empty())
            || s.distance_channel != DistanceChannel::None
            || s.gate_force_y != GateForceY::Section3
            || s.speed_sensor.scale.is_some()
            || s.speed_sensor.noise_mps.is_some()
            || s.speed_sensor.unknown_speed
            || !s.what_if.is_empty()
    }

    /// Checks this module's options of the spec; `context` names the twin.
    pub(crate) fn check_sensor_options(spec: &crate::TwinSpec, context: &str) -> Result<(), TwinError> {
        let invalid = |field: &str, value: String, limit: &str| TwinError::InvalidValue {
            context: context.to_owned(),
            field: field.to_owned(),
            value,
            limit: limit.to_owned(),
        };
        let sculling = spec.rowers.iter().all(|r| r.side.is_none());
        for r in &spec.rowers {
            let gates = if r.side.is_some() { 1 } else { 2 };
            let n = r.gate_force_scale.len();
            if n > gates {
                return Err(invalid(
                    "gate_force_scale",
                    format!("{n} values for seat {}", r.seat),
                    if sculling {
                        "a sculler has two gates: one value for both, or two (port, starboard)"
                    } else {
                        "a sweep rower has one gate: one value"
                    },
                ));
            }
            for &k in &r.gate_force_scale {
                // A sensor that reads half or double is broken, not miscalibrated.
                if !(k.is_finite() && k > 0.5 && k < 2.0) {
                    return Err(invalid("gate_force_scale", format!("{k} for seat {}", r.seat), "must lie in (0.5, 2)"));
                }
            }
        }
        let sensor = spec.speed_sensor;
        if let Some(k) = sensor.scale {
            if !(k.is_finite() && k > 0.0 && k < 2.0) {
                return Err(invalid("speed_sensor.scale", format!("{k}"), "must lie in (0, 2)"));
            }
            if sensor.reads_mps.is_some() {
                return Err(invalid(
                    "speed_sensor.scale",
                    format!("{k}"),
                    "an impeller whose scale is off reads the speed; `reads_mps` is a channel that does not: give one",
                ));
            }
        }
        if let Some(sd) = sensor.noise_mps {
            if !(sd.is_finite() && sd >= 0.0) {
                return Err(invalid("speed_sensor.noise_mps", format!("{sd}"), "must be ≥ 0"));
            }
        }
        if sensor.unknown_speed && sensor.piece_distance {
            return Err(invalid(
                "speed_sensor.unknown_speed",
                "true".to_owned(),
                "the manifest either gives the piece's distance (`piece_distance`) or no speed at all: not both",
            ));
        }
        if let DistanceChannel::Gps { fix_interval_s, sd_m } = spec.distance_channel {
            if !(fix_interval_s.is_finite() && fix_interval_s > 0.0) {
                return Err(invalid("distance_channel.fix_interval_s", format!("{fix_interval_s}"), "must be > 0 s"));
            }
            if !(sd_m.is_finite() && sd_m >= 0.0) {
                return Err(invalid("distance_channel.sd_m", format!("{sd_m}"), "must be ≥ 0 m"));
            }
        }
        // One time axis per piece: an outing's pieces would each restart the distance.
        if spec.distance_channel != DistanceChannel::None && !spec.pieces.is_empty() {
            return Err(invalid("distance_channel", format!("{:?}", spec.distance_channel), "is written for one piece, not an outing"));
        }
        Ok(())
    }

    /// Inserts the boat's channels of a recording: the accelerometer (its
    /// tilt and offset, noise from `accel_noise`), the pitch channel, the
    /// `Speed` channel and the `Distance` channel, from the true
    /// acceleration and speed at the samples. `rng` seeds the noise of every
    /// channel after the accelerometer's, in the order the twin has always
    /// drawn them (pitch, speed), then the distance's. Returns the true
    /// distance rowed from the first to the last sample (m).
    pub(crate) fn insert_boat_channels(
        &self,
        recording: &mut Recording,
        accel: &[f64],
        speed: Vec<f64>,
        accel_noise: &mut dyn FnMut() -> f64,
        rng: &mut ChaCha8Rng,
    ) -> Result<f64, TwinError> {
        let n = accel.len();
        let noise = self.spec.noise;
        // A tilted sensor sees gravity: ẍ·cos p + g·sin p, plus its own offset.
        let mount = self.spec.accelerometer;
        let pitch = mount.pitch_deg.unwrap_or(0.0).to_radians();
        let gravity = rowdyn_dynamics::GRAVITY_MPS2 * pitch.sin() + mount.offset_mps2;
        let measured_accel: Vec<f64> = accel.iter().map(|a| a * pitch.cos() + gravity + accel_noise()).collect();
        recording.insert(Channel::BOAT_ACCEL, measured_accel)?;
        if let Some(pitch_deg) = mount.pitch_deg {
            let mut pitch_noise = noise_source(rng, noise.pitch_deg);
            recording.insert(Channel::BOAT_PITCH, (0..n).map(|_| pitch_deg + pitch_noise()).collect())?;
        }
        let distance = true_distance(&recording.time_s, &speed);
        let distance_m = distance.last().copied().unwrap_or(0.0);
        let sensor = self.spec.speed_sensor;
        let speed_noise_sd = sensor.noise_mps.unwrap_or(DEFAULT_SPEED_NOISE_MPS);
        match (sensor.reads_mps, sensor.scale) {
            (Some(reads), _) => {
                let mut speed_noise = noise_source(rng, speed_noise_sd);
                recording.insert(Channel::BOAT_SPEED, (0..n).map(|_| reads + speed_noise()).collect())?;
            }
            (None, Some(scale)) => {
                // An impeller whose calibration is off reads a fixed share of the speed.
                let mut speed_noise = noise_source(rng, speed_noise_sd);
                recording.insert(Channel::BOAT_SPEED, speed.iter().map(|v| scale * v + speed_noise()).collect())?;
            }
            (None, None) if sensor.noise_mps.is_some() => {
                let mut speed_noise = noise_source(rng, speed_noise_sd);
                recording.insert(Channel::BOAT_SPEED, speed.iter().map(|v| v + speed_noise()).collect())?;
            }
            (None, None) => recording.insert(Channel::BOAT_SPEED, speed)?,
        }
        match self.spec.distance_channel {
            DistanceChannel::None => {}
            DistanceChannel::Zeros => recording.insert(Channel::BOAT_DISTANCE, vec![0.0; n])?,
            DistanceChannel::Backwards => {
                let total = distance.last().copied().unwrap_or(0.0);
                recording.insert(Channel::BOAT_DISTANCE, distance.iter().map(|d| total - d).collect())?;
            }
            DistanceChannel::Gps { fix_interval_s, sd_m } => {
                let mut fix_noise = noise_source(rng, sd_m);
                let start = recording.time_s.first().copied().unwrap_or(0.0);
                let mut held = (None, 0.0);
                let mut values = Vec::with_capacity(n);
                for (t, d) in recording.time_s.iter().zip(&distance) {
                    // A fix arrives at the first sample of its interval and is held.
                    let fix = ((t - start) / fix_interval_s + 1e-9).floor() as i64;
                    if held.0 != Some(fix) {
                        held = (Some(fix), d + fix_noise());
                    }
                    values.push(held.1);
                }
                recording.insert(Channel::BOAT_DISTANCE, values)?;
            }
        }
        Ok(distance_m)
    }

    /// The recording as the twin's PowerLine exports write it: with
    /// `gate_force_y: Negated`, every `GateForceY` negated (docs/model.md §9).
    pub(crate) fn as_powerline_logged<'a>(&self, recording: &'a Recording) -> Cow<'a, Recording> {
        if self.spec.gate_force_y == GateForceY::Section3 {
            return Cow::Borrowed(recording);
        }
        let mut logged = recording.clone();
        let channels: Vec<Channel> = logged.channels().map(|(c, _)| *c).filter(|c| c.kind() == ChannelKind::GateForceY).collect();
        for channel in channels {
            if let Ok(values) = logged.channel_mut(&channel) {
                values.iter_mut().for_each(|v| *v = -*v);
            }
        }
        Cow::Owned(logged)
    }

    /// The logger's truth, when the spec uses this module's options:
    /// `distance_m` rowed over `recording` (from [`Twin::insert_boat_channels`]),
    /// `c2` every rower's blade `C2` with a blade law.
    pub(crate) fn sensor_truth(&self, recording: &Recording, distance_m: f64, c2: Option<&[f64]>) -> Option<SensorTruth> {
        if !self.uses_sensor_realism() {
            return None;
        }
        let mut gates = Vec::new();
        for (i, rower) in self.crew.rowers.iter().enumerate() {
            for (g, side) in rower.gate_sides().iter().enumerate() {
                gates.push(GateTruth {
                    seat: rower.seat,
                    side: *side,
                    force_scale: self.gate_scale(i, g),
                    c2_n_s2_per_m2: c2.and_then(|c| c.get(i).copied()),
                });
            }
        }
        let mean_gate_force_scale = gates.iter().map(|g| g.force_scale).sum::<f64>() / gates.len().max(1) as f64;
        let mount = self.spec.accelerometer;
        let pitch_deg = mount.pitch_deg.unwrap_or(0.0);
        let sensor = self.spec.speed_sensor;
        let speed_channel = match (sensor.reads_mps, sensor.scale) {
            (Some(_), _) => SpeedChannel::Constant,
            (None, Some(_)) => SpeedChannel::Scaled,
            (None, None) => SpeedChannel::True,
        };
        let mean_speed = match (recording.time_s.first(), recording.time_s.last()) {
            (Some(a), Some(b)) if b > a => distance_m / (b - a),
            _ => 0.0,
        };
        Some(SensorTruth {
            gates,
            mean_gate_force_scale,
            gate_force_y: self.spec.gate_force_y,
            accelerometer_pitch_deg: pitch_deg,
            accelerometer_offset_mps2: mount.offset_mps2,
            accelerometer_bias_mps2: rowdyn_dynamics::GRAVITY_MPS2 * pitch_deg.to_radians().sin() + mount.offset_mps2,
            speed_channel,
            speed_channel_scale: match speed_channel {
                SpeedChannel::Scaled => sensor.scale,
                SpeedChannel::True => Some(1.0),
                SpeedChannel::Constant => None,
            },
            speed_channel_reads_mps: sensor.reads_mps,
            speed_channel_noise_mps: match (speed_channel, sensor.noise_mps) {
                (_, Some(sd)) => sd,
                (SpeedChannel::True, None) => 0.0,
                _ => DEFAULT_SPEED_NOISE_MPS,
            },
            distance_channel: self.spec.distance_channel,
            distance_m,
            recording_mean_speed_mps: mean_speed,
            manifest_gives_speed: !sensor.unknown_speed,
        })
    }
}

/// The true distance rowed from the first sample to each sample (m): the
/// trapezoidal integral of the true speed at the sample rate (the speed is
/// smooth and periodic, so its error is far below a millimetre over a minute).
fn true_distance(time_s: &[f64], speed: &[f64]) -> Vec<f64> {
    let mut d = Vec::with_capacity(speed.len());
    let mut sum = 0.0;
    for k in 0..speed.len() {
        if k > 0 {
            sum += 0.5 * (speed[k] + speed[k - 1]) * (time_s[k] - time_s[k - 1]);
        }
        d.push(sum);
    }
    d
}
