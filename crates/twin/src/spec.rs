//! The twin crew file (`Twin(...)`, docs/formats.md): what `rowdyn synth`
//! reads. Plain data; the simulation that obeys it is in `twin.rs`, the
//! blade law's in `blade.rs`, the logger's errors in `logger.rs` and the
//! rigging questions in `what_if.rs`.

use std::path::Path;

use serde::{Deserialize, Serialize};

use rowdyn_dynamics::{BladeLaw, ModelConstants, Oar, Seat, Side};

use crate::TwinError;

/// How one twin rower rows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TwinStroke {
    /// Gate angle at the catch (deg, negative).
    pub catch_deg: f64,
    /// Gate angle at the finish (deg).
    pub finish_deg: f64,
    /// Peak handle force of one oar (N).
    pub peak_handle_force_n: f64,
    /// Handle force across the hull as a share of the along-hull force
    /// (default −0.08: a slight inward pull).
    #[serde(default = "default_handle_y_share")]
    pub handle_y_share: f64,
    /// Travel of the rower's centre of mass along the boat (m).
    pub com_travel_m: f64,
    /// Delay of this rower's motion after the reference catch (s). Non-zero
    /// breaks the model's assumption that every rower is at rest relative to
    /// the boat at the reference catch (docs/model.md §5), so the `forces` return
    /// error grows with it: use it to study synchrony, not for calibration twins.
    #[serde(default)]
    pub delay_s: f64,
    /// Synchrony: her whole stroke — oar angle, handle force and body
    /// motion — runs this much after the crew's rhythm (s; the stroke seat
    /// usually 0, a late rower > 0, an early one < 0). Unlike `delay_s`
    /// her body stays in step with her oar, so every method of the model
    /// holds; only the stroke seat's catch, which cuts the strokes, no
    /// longer finds her at rest.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub timing_s: f64,
    /// The shape of her force curve: the handle force over the drive is
    /// `peak·sin²φ·(1 + force_skew·cos φ)/1.1` in the stroke phase `φ`
    /// (0 at the catch, π at the finish), so 0.3 (the default) peaks early
    /// in the drive, 0 in its middle and a negative skew late.
    #[serde(default = "default_force_skew", skip_serializing_if = "is_default_force_skew")]
    pub force_skew: f64,
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// The front-loaded force curve every twin rowed before `force_skew` existed.
fn default_force_skew() -> f64 {
    0.3
}

fn is_default_force_skew(v: &f64) -> bool {
    v.to_bits() == default_force_skew().to_bits()
}

/// The rower pulls the handle slightly inwards along the oar (towards her
/// body, −y in the gate frame, where +y runs out along the oar at θ = 0),
/// as the negative catch `GateForceY` of PowerLine exports suggests.
fn default_handle_y_share() -> f64 {
    -0.08
}

/// The foot-force sensor's error: it reads `(F_true − offset)/gain`, so the
/// correction `gain·F_measured + offset` recovers the true force.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SensorError {
    /// The correction gain calibration must find.
    pub foot_gain: f64,
    /// The correction offset calibration must find (N).
    pub foot_offset_n: f64,
}

impl Default for SensorError {
    fn default() -> Self {
        SensorError { foot_gain: 1.0, foot_offset_n: 0.0 }
    }
}

/// A rower of the twin.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TwinRower {
    /// Seat, 1 = bow.
    pub seat: Seat,
    /// Name.
    #[serde(default)]
    pub name: String,
    /// Body mass (kg).
    pub mass_kg: f64,
    /// Side for sweep boats.
    #[serde(default)]
    pub side: Option<Side>,
    /// Inboard (m).
    pub inboard_m: f64,
    /// Span (sculling) or spread (sweep) (m).
    pub span_m: f64,
    /// How she rows.
    pub stroke: TwinStroke,
    /// Her foot-force sensor's error.
    #[serde(default)]
    pub sensor: SensorError,
    /// Her blades' `C2` (N·s²/m²), in place of the spec's `blade` one.
    #[serde(default)]
    pub blade_c2_n_s2_per_m2: Option<f64>,
    /// With a blade law: her handle work per stroke (J), kept by scaling her
    /// force profile (`peak_handle_force_n` then only shapes it and starts
    /// the solve). The same rower taken into another boat, as a line-up
    /// keeps her (docs/model.md §8, "A crew from rowers recorded apart").
    /// `None`: her force is `peak_handle_force_n` and her work follows.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub work_j: Option<f64>,
    /// Her gate sensors' scale errors: the recorded `GateForceX` and
    /// `GateForceY` are these times the true ones (docs/model.md §9: the crew's
    /// gate-force scale). Empty: calibrated; one value: every gate of hers;
    /// a sculler's two: port, starboard.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub gate_force_scale: Vec<f64>,
}

/// Noise standard deviations of the written channels (in SI units).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Noise {
    /// Gate forces (N).
    #[serde(default)]
    pub gate_force_n: f64,
    /// Gate angles (deg).
    #[serde(default)]
    pub angle_deg: f64,
    /// Boat acceleration (m/s²).
    #[serde(default)]
    pub boat_accel_mps2: f64,
    /// Foot forces (N).
    #[serde(default)]
    pub foot_force_n: f64,
    /// Seat position (mm).
    #[serde(default)]
    pub seat_mm: f64,
    /// Pitch channel (deg), when the twin writes one.
    #[serde(default)]
    pub pitch_deg: f64,
}

/// How the twin's boat accelerometer is mounted: a tilt and an offset of
/// its own, so that the recording carries the bias a real logger's has
/// (docs/model.md §5, "accelerometer bias").
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct Accelerometer {
    /// The hull's (and sensor's) pitch, bow up positive (deg): the sensor
    /// reads `ẍ_b·cos p + g·sin p`, and the recording gets a `boat_pitch`
    /// channel reading `p` (plus `noise.pitch_deg`). `None`: level, no channel.
    #[serde(default)]
    pub pitch_deg: Option<f64>,
    /// A constant offset of the sensor itself (m/s²), on top of the tilt.
    #[serde(default)]
    pub offset_mps2: f64,
}

/// The twin's speed sensor and how its manifest gives the mean speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct SpeedSensor {
    /// What the logger's `Speed` channel reads: `None` the true speed (an
    /// impeller), `Some(v)` about `v` m/s whatever the boat does (an
    /// uncalibrated channel without an impeller, e.g. −0.42), with noise of
    /// 0.01 m/s.
    #[serde(default)]
    pub reads_mps: Option<f64>,
    /// Give the mean speed in the written manifest as the distance rowed
    /// over the recording, `piece: (distance_m: …)`, instead of `model.v_avg`.
    #[serde(default)]
    pub piece_distance: bool,
    /// An impeller whose calibration is off: the `Speed` channel reads
    /// `scale ×` the true speed (0.92 reads 8 % low), with noise. `None`: the
    /// true speed, or `reads_mps`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale: Option<f64>,
    /// The `Speed` channel's noise SD (m/s); default 0.01 for `reads_mps` and
    /// `scale`, none for the true speed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub noise_mps: Option<f64>,
    /// The written manifest gives no mean speed at all (neither `v_avg` nor
    /// `piece`), as a user of a gate-only export without an impeller writes
    /// it: finding the speed is the model's task (docs/model.md §9).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub unknown_speed: bool,
}

/// A twin crew file (`rowdyn synth CREW.ron`), written `Twin(...)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Twin")]
pub struct TwinSpec {
    /// Session name.
    pub name: String,
    /// Boat class, e.g. `2x`.
    pub class: String,
    /// Hull mass (kg).
    pub boat_mass_kg: f64,
    /// Hull length (m).
    #[serde(default = "default_length")]
    pub boat_length_m: f64,
    /// Cox (kg).
    #[serde(default)]
    pub cox_kg: f64,
    /// Oars.
    #[serde(default)]
    pub oar: Oar,
    /// Rowers.
    pub rowers: Vec<TwinRower>,
    /// `%rb`.
    #[serde(default = "default_rb")]
    pub rower_boat_fraction: f64,
    /// `%added`.
    #[serde(default = "default_added")]
    pub added_mass_fraction: f64,
    /// `C1` (N/(m/s)²); default: the crew-size formula.
    #[serde(default)]
    pub drag_c1: Option<f64>,
    /// Stroke rate (strokes/min).
    pub rate_spm: f64,
    /// Share of the stroke spent in the drive.
    #[serde(default = "default_drive_fraction")]
    pub drive_fraction: f64,
    /// Recording length (s).
    #[serde(default = "default_duration")]
    pub duration_s: f64,
    /// Logger sample rate (Hz).
    #[serde(default = "default_rate")]
    pub sample_rate_hz: f64,
    /// Noise on the written channels.
    #[serde(default)]
    pub noise: Noise,
    /// The boat accelerometer's tilt and offset (default: level, none).
    #[serde(default)]
    pub accelerometer: Accelerometer,
    /// The speed channel and the manifest's mean speed (default: an impeller, `model.v_avg`).
    #[serde(default)]
    pub speed_sensor: SpeedSensor,
    /// Random seed.
    #[serde(default)]
    pub seed: u64,
    /// A whole outing: pieces at different rates one after the other (each
    /// in its own periodic steady state). Empty: one piece at `rate_spm` for
    /// `duration_s`.
    #[serde(default)]
    pub pieces: Vec<Piece>,
    /// A blade law (docs/model.md §8): the twin is then simulated forward, its
    /// blades slipping by this law (see `twin_blade`). `None`: the kinematic
    /// twin of prescribed angle profiles.
    #[serde(default)]
    pub blade: Option<TwinBlade>,
    /// With a blade law: a second rigging, as changes from the rigging above.
    /// The crew is simulated at the first, then at this one with every rower
    /// keeping her handle work per stroke; the recording and the manifest
    /// are of the second.
    #[serde(default)]
    pub changes: Vec<TwinChange>,
    /// The logger's `Distance` channel (default none).
    #[serde(default, skip_serializing_if = "is_no_distance")]
    pub distance_channel: DistanceChannel,
    /// How the PowerLine exports write `GateForceY` (default docs/model.md §3's sign).
    #[serde(default, skip_serializing_if = "is_section3")]
    pub gate_force_y: GateForceY,
    /// With a blade law: rigging questions asked of the recorded crew, each
    /// answered by simulating it with every rower keeping her work (truth
    /// in `truth.json`: `what_if`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub what_if: Vec<WhatIf>,
}

fn is_no_distance(d: &DistanceChannel) -> bool {
    *d == DistanceChannel::None
}

fn is_section3(y: &GateForceY) -> bool {
    *y == GateForceY::Section3
}

/// One piece of a synthetic outing.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Piece {
    /// Stroke rate (strokes/min).
    pub rate_spm: f64,
    /// Length (s).
    pub duration_s: f64,
}

fn default_length() -> f64 {
    8.0
}
fn default_rb() -> f64 {
    0.05
}
fn default_added() -> f64 {
    ModelConstants::DEFAULT_ADDED_MASS_FRACTION
}
fn default_drive_fraction() -> f64 {
    0.42
}
fn default_duration() -> f64 {
    40.0
}
fn default_rate() -> f64 {
    50.0
}

impl TwinSpec {
    /// Reads a twin crew file.
    ///
    /// # Errors
    /// The file cannot be read, or is not a `Twin(...)` (with line and column).
    pub fn load(path: &Path) -> Result<TwinSpec, TwinError> {
        Ok(rowdyn_session::read_ron_file(path)?)
    }
}

/// The blade law of a twin (`blade: Some(TwinBlade(...))` in the spec).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TwinBlade {
    /// The law (default Pope).
    #[serde(default)]
    pub law: BladeLaw,
    /// `C2` of one blade (N·s²/m²); a rower's `blade_c2` overrides it.
    pub c2_n_s2_per_m2: f64,
}

/// A rigging change of one twin rower for the second rigging.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TwinChange {
    /// Seat.
    pub seat: Seat,
    /// Inboard change, oar length fixed (m).
    #[serde(default)]
    pub inboard_m: f64,
    /// Foot-stretcher shift, + towards the bow (m): the handle path moves with it.
    #[serde(default)]
    pub foot_stretcher_m: f64,
    /// Blade area factor (scales `C2`).
    #[serde(default = "one")]
    pub blade_area: f64,
    /// Handle work factor (her work per stroke at the first rigging × this).
    #[serde(default = "one")]
    pub power: f64,
}

fn one() -> f64 {
    1.0
}

/// The twin's `Distance` channel (`distance_channel:` in the spec).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub enum DistanceChannel {
    /// No `Distance` channel (the default, and what every twin wrote before).
    #[default]
    None,
    /// A `Distance` channel of zeros: what a PowerLine logger writes without
    /// GPS or a calibrated impeller (docs/model.md §9).
    Zeros,
    /// A GPS-like distance: a fix every `fix_interval_s` (default 1 s, from
    /// the first sample), each the true distance rowed since the first sample
    /// plus Gaussian noise of SD `sd_m`, held until the next fix.
    Gps {
        /// Time between fixes (s).
        #[serde(default = "one_second")]
        fix_interval_s: f64,
        /// Noise of each fix (m).
        sd_m: f64,
    },
    /// The true distance run backwards (the distance still to row, from the
    /// recording's length down to 0): a bad input a reader must not take as a speed.
    Backwards,
}

fn one_second() -> f64 {
    1.0
}

/// How the twin's PowerLine exports (trace data and the whole CSV export)
/// write `GateForceY` (`gate_force_y:` in the spec). The recording, the
/// canonical CSV and the truth keep docs/model.md §3's convention.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum GateForceY {
    /// As docs/model.md §3 takes it: `F_pin = F_X·cos θ + F_Y·sin θ` (the default).
    #[default]
    Section3,
    /// Negated, as a real PowerLine logger writes it (docs/model.md §9: a
    /// public PowerLine analysis computes `F_X·cos θ − F_Y·sin θ`).
    Negated,
}

/// What a twin's `Speed` channel reads (in `truth.json`: `sensors.speed_channel`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SpeedChannel {
    /// The true speed: a calibrated impeller (`"true"`).
    True,
    /// A fixed share of the true speed: an impeller whose scale is off (`"scaled"`).
    Scaled,
    /// About a constant whatever the boat does: an uncalibrated channel without an impeller (`"constant"`).
    Constant,
}

/// A rigging question asked of the recorded crew (`what_if: [WhatIf(...), …]`
/// in the spec): lengths default 0, factors 1, every seat unless `seats` names some.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WhatIf {
    /// What it is called in `truth.json` (e.g. `"inboard +2 cm, all seats"`).
    pub name: String,
    /// The seats it changes; empty: every seat.
    #[serde(default)]
    pub seats: Vec<Seat>,
    /// Inboard change, oar length fixed (m).
    #[serde(default)]
    pub inboard_m: f64,
    /// Foot-stretcher shift, + towards the bow (m).
    #[serde(default)]
    pub foot_stretcher_m: f64,
    /// Blade area factor (scales `C2`).
    #[serde(default = "one")]
    pub blade_area: f64,
    /// Handle work factor of the changed seats.
    #[serde(default = "one")]
    pub power: f64,
}
