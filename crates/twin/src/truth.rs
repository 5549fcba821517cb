//! What `truth.json` holds (docs/formats.md): the twin's true parameters
//! and signals, what its logger got wrong and the answers to its rigging
//! questions. Plain data, written by the simulation.

use serde::{Deserialize, Serialize};

use rowdyn_dynamics::{BladeLaw, RowerCorrection, Seat, Side};

use crate::{DistanceChannel, GateForceY, SpeedChannel, WhatIf};

/// What `truth.json` holds: the twin's true parameters and one period of its true signals.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Truth {
    /// Stroke rate (strokes/min).
    pub rate_spm: f64,
    /// Period (s).
    pub period_s: f64,
    /// Mean boat speed (m/s).
    pub mean_speed_mps: f64,
    /// Newton iterations to the periodic steady state.
    pub steady_state_iterations: usize,
    /// The correction gain per rower calibration should find, bow first.
    pub foot_gain: Vec<f64>,
    /// The correction offset per rower (N).
    pub foot_offset_n: Vec<f64>,
    /// `C1` used.
    pub drag_c1: f64,
    /// Boat acceleration over one period from the catch, `grid` points (m/s²).
    pub boat_accel_mps2: Vec<f64>,
    /// Boat speed over one period (m/s).
    pub boat_speed_mps: Vec<f64>,
    /// Each rower's relative position over one period (m).
    pub rower_position_m: Vec<Vec<f64>>,
    /// With a blade law: the blades' truth (C2, work, slip, energy audit).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub blade: Option<BladeTruth>,
    /// What the logger got wrong (gate-force scales, accelerometer, speed and
    /// distance channels), for a twin that uses the sensor options.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensors: Option<SensorTruth>,
    /// The answers to the spec's `what_if` rigging questions.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub what_if: Vec<WhatIfTruth>,
}

impl Truth {
    /// The correction calibration should find, per seat (bow first).
    pub fn correction(&self) -> Vec<RowerCorrection> {
        self.foot_gain
            .iter()
            .zip(&self.foot_offset_n)
            .enumerate()
            .filter_map(|(i, (gain, offset_n))| Seat::new(i + 1).map(|seat| RowerCorrection { seat, gain: *gain, offset_n: *offset_n }))
            .collect()
    }
}

/// The blade part of `truth.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BladeTruth {
    /// The law.
    pub law: BladeLaw,
    /// Every rower's `C2` at the recorded rigging (N·s²/m²).
    pub c2_n_s2_per_m2: Vec<f64>,
    /// Every rower's handle work per stroke (J).
    pub work_j: Vec<f64>,
    /// Every rower's effort `λ` (her force profile's scale).
    pub effort: Vec<f64>,
    /// Every rower's mean blade slip over her drive (m/s).
    pub mean_slip_mps: Vec<f64>,
    /// Every rower's blade efficiency `W_prop/W_handle`.
    pub blade_efficiency: Vec<f64>,
    /// The crew's energy audit: `W_handle`, `W_slip`, `W_prop`, `W_drag`, `W_crew` (J).
    pub w_handle_j: f64,
    /// See [`BladeTruth::w_handle_j`].
    pub w_slip_j: f64,
    /// See [`BladeTruth::w_handle_j`].
    pub w_prop_j: f64,
    /// See [`BladeTruth::w_handle_j`].
    pub w_drag_j: f64,
    /// See [`BladeTruth::w_handle_j`].
    pub w_crew_j: f64,
    /// With `changes`: the first rigging's mean speed (m/s) and work per rower (J).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference: Option<ReferenceTruth>,
}

/// The first rigging of a twin simulated at a second one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReferenceTruth {
    /// Mean boat speed (m/s).
    pub mean_speed_mps: f64,
    /// Handle work per stroke per rower (J).
    pub work_j: Vec<f64>,
}

/// One gate sensor's truth (in `truth.json`: `sensors.gates`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GateTruth {
    /// Seat.
    pub seat: Seat,
    /// The gate's side (a sculler has two).
    pub side: Side,
    /// The factor on its recorded `GateForceX` and `GateForceY` (1 = calibrated).
    pub force_scale: f64,
    /// With a blade law: the blade's `C2` at the recorded rigging (N·s²/m²).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c2_n_s2_per_m2: Option<f64>,
}

/// What the twin's logger got wrong (in `truth.json`: `sensors`), written for
/// a twin that uses any of the logger options (`logger.rs`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SensorTruth {
    /// Every gate, bow first, a sculler's port gate before her starboard one.
    pub gates: Vec<GateTruth>,
    /// The crew's mean gate-force scale (the mean of `gates`' `force_scale`).
    pub mean_gate_force_scale: f64,
    /// How the PowerLine exports write `GateForceY`.
    pub gate_force_y: GateForceY,
    /// The accelerometer's (and hull's) pitch, bow up positive (deg; 0 level).
    pub accelerometer_pitch_deg: f64,
    /// The accelerometer's own offset (m/s²).
    pub accelerometer_offset_mps2: f64,
    /// The constant part of the recorded acceleration, `g·sin p + offset` (m/s²).
    pub accelerometer_bias_mps2: f64,
    /// What the `Speed` channel reads.
    pub speed_channel: SpeedChannel,
    /// The `Speed` channel's scale on the true speed (`scaled`; 1 for `true`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_channel_scale: Option<f64>,
    /// The `Speed` channel's constant reading (`constant`, m/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_channel_reads_mps: Option<f64>,
    /// The `Speed` channel's noise (m/s).
    pub speed_channel_noise_mps: f64,
    /// The `Distance` channel as the spec asks for it.
    pub distance_channel: DistanceChannel,
    /// The true distance rowed from the first to the last sample (m).
    pub distance_m: f64,
    /// The true mean speed over the recording, `distance_m` over its span (m/s).
    pub recording_mean_speed_mps: f64,
    /// Whether the manifest gives the mean speed (`v_avg` or `piece`).
    pub manifest_gives_speed: bool,
}

/// The truth of one [`WhatIf`] (in `truth.json`: `what_if`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WhatIfTruth {
    /// The question as the spec asks it.
    pub question: WhatIf,
    /// The recorded rigging's mean speed (m/s).
    pub base_mean_speed_mps: f64,
    /// The changed rigging's mean speed (m/s).
    pub mean_speed_mps: f64,
    /// `mean_speed_mps − base_mean_speed_mps` (m/s): what a rigging model should predict.
    pub mean_speed_change_mps: f64,
    /// Every rower's handle work per stroke at the changed rigging (J): her
    /// recorded work (× `power` where the question changes her seat).
    pub work_j: Vec<f64>,
    /// Every rower's effort `λ` at the changed rigging (1 = her recorded force).
    pub effort: Vec<f64>,
    /// The changed rigging's inboard per rower (m).
    pub inboard_m: Vec<f64>,
    /// Shooting iterations to the changed rigging's periodic state.
    pub iterations: usize,
}
