//! The mean boat speed from the physics, when no instrument gives it
//! (docs/model.md §9), and the band its uncertain inputs allow.
//!
//! Every answer of §5–§8 rests on the mean speed `v̄` and on `C1`; a real
//! gate-only export rarely carries a usable `v̄`. Two conditions of the
//! periodic stroke give it from the gate forces alone:
//!
//! * **momentum**: over a whole stroke the momentum of boat and crew
//!   returns, so the blades' mean propulsive force equals the mean drag,
//!   `mean(ΣF_blade,X) = C1·mean((v̄ + δv)²)` (+ air drag), hence
//!   `v̄ = sqrt(mean(ΣF_blade,X)/C1 − mean(δv²))`;
//! * **the crew's return**: the crew's centre of mass comes back every
//!   stroke (the `crew` method's `U(T) = 0`, `crew_total.rs`), the same
//!   inputs weighted differently through the stroke.
//!
//! The energy balance `W_handle·η = T·mean(C1·|v_b|³)` with a blade
//! efficiency `η` from 0.65 to 0.8 is a coarse third: a range, a check.
//!
//! **Band** (docs/model.md §9): each uncertain input is moved to the ends of
//! its range — `C1` ±10 % when it is the class formula, the crew's
//! gate-force scale ±3 %, `l_in*` ±1 cm, `l_out*` ±2 cm, the accelerometer's
//! residual bias ±2 standard errors — and the estimate solved again; the
//! half-widths combine as independent inputs (root sum of squares). Two
//! estimates whose difference exceeds the band of that difference are a
//! contradiction, and each input is ranked by how far (in units of its own
//! range) it would have to move alone to reconcile them.

use serde::Serialize;

use crate::{work_per_stroke_j, CrewModel, Provenance, RowerMotion};

/// An input the speed estimates rest on (docs/model.md §9).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SpeedInput {
    /// The hull drag coefficient `C1`.
    DragC1,
    /// One scale on every gate force of the crew (sensor calibration).
    GateForceScale,
    /// Every oar's `l_in*` (pin to handle centre).
    Inboard,
    /// Every oar's `l_out*` (pin to blade centre).
    Outboard,
    /// The accelerometer's bias left after its removal.
    AccelBias,
    /// The instant the crew is at rest relative to the boat, from which
    /// its return is integrated: the reference rower's catch, give or take
    /// the spread of the crew's catches.
    RestTime,
}

impl SpeedInput {
    /// Every input, in the order they are reported.
    pub const ALL: [SpeedInput; 6] = [
        SpeedInput::DragC1,
        SpeedInput::GateForceScale,
        SpeedInput::Inboard,
        SpeedInput::Outboard,
        SpeedInput::AccelBias,
        SpeedInput::RestTime,
    ];

    /// The input's name as text and JSON give it.
    pub fn name(self) -> &'static str {
        match self {
            SpeedInput::DragC1 => "drag_c1",
            SpeedInput::GateForceScale => "gate_force_scale",
            SpeedInput::Inboard => "inboard",
            SpeedInput::Outboard => "outboard",
            SpeedInput::AccelBias => "accel_bias",
            SpeedInput::RestTime => "rest_time",
        }
    }

    /// What a move of `amount` of this input is, for a sentence.
    pub(crate) fn describe(self, amount: f64) -> String {
        match self {
            SpeedInput::DragC1 => format!("C1 {:+.0} %", amount * 100.0),
            SpeedInput::GateForceScale => format!("every gate force {:+.0} %", amount * 100.0),
            SpeedInput::Inboard => format!("every inboard {:+.1} cm", amount * 100.0),
            SpeedInput::Outboard => format!("every outboard {:+.1} cm", amount * 100.0),
            SpeedInput::AccelBias => format!("the accelerometer {:+.3} m/s²", amount),
            SpeedInput::RestTime => format!("the crew at rest {:+.0} ms from the catch", amount * 1000.0),
        }
    }
}

/// How far each input may be off (docs/model.md §9, "Band").
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpeedBandRule {
    /// `C1`'s relative uncertainty (0.10 for the class formula, 0 when the
    /// manifest gives `C1`).
    pub drag_c1_relative: f64,
    /// The crew's gate-force scale, relative (0.03).
    pub gate_force_relative: f64,
    /// `l_in*` (m, 0.01).
    pub inboard_m: f64,
    /// `l_out*` (m, 0.02).
    pub outboard_m: f64,
    /// The accelerometer's residual bias (m/s²): twice the bias estimate's
    /// standard error.
    pub accel_bias_mps2: f64,
    /// The crew's rest instant (s) about the reference rower's catch.
    pub rest_time_s: f64,
}

impl SpeedBandRule {
    /// `C1`'s uncertainty when it comes from the class formula.
    pub const CLASS_DRAG_RELATIVE: f64 = 0.10;
    /// The crew's gate-force scale unless the gates were calibrated.
    pub const GATE_FORCE_RELATIVE: f64 = 0.03;
    /// `l_in*`'s uncertainty (m).
    pub const INBOARD_M: f64 = 0.01;
    /// `l_out*`'s uncertainty (m).
    pub const OUTBOARD_M: f64 = 0.02;
    /// Standard errors of the accelerometer bias taken as its range.
    pub const ACCEL_BIAS_STANDARD_ERRORS: f64 = 2.0;
    /// The crew's rest instant (s). The crew's centre of mass turns at
    /// about the stroke seat's catch, give or take the spread of the crew's
    /// catches and the body's own timing (on the shipped twins with slipping
    /// blades it turns 35–50 ms after the catch); the return, integrated
    /// twice from rest, moves by 2–10 % of the speed per 40 ms of that
    /// instant: it is a check of the speed, not a measure of it.
    pub const REST_TIME_S: f64 = 0.05;

    /// The default rule for `model`: `C1` ±10 % unless the manifest gives it.
    pub fn for_model(model: &CrewModel) -> SpeedBandRule {
        let drag_c1_relative =
            if model.constants.drag_c1_source == Provenance::Manifest { 0.0 } else { SpeedBandRule::CLASS_DRAG_RELATIVE };
        SpeedBandRule {
            drag_c1_relative,
            gate_force_relative: SpeedBandRule::GATE_FORCE_RELATIVE,
            inboard_m: SpeedBandRule::INBOARD_M,
            outboard_m: SpeedBandRule::OUTBOARD_M,
            accel_bias_mps2: SpeedBandRule::ACCEL_BIAS_STANDARD_ERRORS * model.accel_bias.standard_error_mps2,
            rest_time_s: SpeedBandRule::REST_TIME_S,
        }
    }

    /// The input's range (relative for `C1` and the gate-force scale, m for
    /// the lengths, m/s² for the bias).
    pub fn range(&self, input: SpeedInput) -> f64 {
        match input {
            SpeedInput::DragC1 => self.drag_c1_relative,
            SpeedInput::GateForceScale => self.gate_force_relative,
            SpeedInput::Inboard => self.inboard_m,
            SpeedInput::Outboard => self.outboard_m,
            SpeedInput::AccelBias => self.accel_bias_mps2,
            SpeedInput::RestTime => self.rest_time_s,
        }
    }
}

/// The inputs moved from the model's own values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct InputShift {
    /// `C1` multiplied by `1 + drag_c1`.
    pub drag_c1: f64,
    /// Every gate force multiplied by `1 + gate_force`.
    pub gate_force: f64,
    /// Added to every `l_in*` (m).
    pub inboard_m: f64,
    /// Added to every `l_out*` (m).
    pub outboard_m: f64,
    /// Subtracted from the measured boat acceleration (m/s²).
    pub accel_bias_mps2: f64,
    /// The crew's rest instant moved by this (s, later positive).
    pub rest_time_s: f64,
}

impl InputShift {
    /// No shift: the model's own inputs.
    pub const NONE: InputShift =
        InputShift { drag_c1: 0.0, gate_force: 0.0, inboard_m: 0.0, outboard_m: 0.0, accel_bias_mps2: 0.0, rest_time_s: 0.0 };

    /// `input` alone moved by `amount` (its units as [`SpeedBandRule::range`]).
    pub fn one(input: SpeedInput, amount: f64) -> InputShift {
        let mut shift = InputShift::NONE;
        match input {
            SpeedInput::DragC1 => shift.drag_c1 = amount,
            SpeedInput::GateForceScale => shift.gate_force = amount,
            SpeedInput::Inboard => shift.inboard_m = amount,
            SpeedInput::Outboard => shift.outboard_m = amount,
            SpeedInput::AccelBias => shift.accel_bias_mps2 = amount,
            SpeedInput::RestTime => shift.rest_time_s = amount,
        }
        shift
    }
}

/// One estimate's value at one input's two range ends.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct InputEffect {
    /// The input.
    pub input: SpeedInput,
    /// The estimate with the input at the low end of its range (m/s).
    pub at_low_mps: f64,
    /// The estimate with the input at the high end (m/s).
    pub at_high_mps: f64,
}

/// An estimate of the mean speed with its band.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BandedSpeed {
    /// The estimate at the model's inputs (m/s).
    pub mean_mps: f64,
    /// The band's low end (m/s).
    pub low_mps: f64,
    /// The band's high end (m/s).
    pub high_mps: f64,
    /// Each input's effect, the band's parts.
    pub inputs: Vec<InputEffect>,
}

/// The energy balance's range of speeds (a check, not a value to use).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EnergySpeedRange {
    /// The speed at the lowest blade efficiency and the band's lowest inputs (m/s).
    pub low_mps: f64,
    /// At the highest efficiency and the band's highest inputs (m/s).
    pub high_mps: f64,
    /// The efficiencies assumed, `W_prop/W_handle`.
    pub efficiency: (f64, f64),
}

/// An input that alone would reconcile two estimates.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Reconciler {
    /// The input.
    pub input: SpeedInput,
    /// How far it would have to move (its units as [`SpeedBandRule::range`]).
    pub shift: f64,
    /// That move in units of the input's own range (> 1: outside it).
    pub ranges: f64,
}

/// Two estimates that disagree by more than their uncertainty allows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpeedContradiction {
    /// `v̄_momentum − v̄_crew return` (m/s).
    pub difference_mps: f64,
    /// The difference the inputs' uncertainty allows (m/s).
    pub allowed_mps: f64,
    /// The inputs that alone would reconcile them, the smallest move first.
    pub reconcilers: Vec<Reconciler>,
}

impl SpeedContradiction {
    /// One sentence naming the contradiction and what could explain it.
    pub fn describe(&self) -> String {
        let moves: Vec<String> =
            self.reconcilers.iter().map(|r| format!("{} ({:.1} × its uncertainty)", r.input.describe(r.shift), r.ranges)).collect();
        let causes = if moves.is_empty() { "no single input can reconcile them".to_owned() } else { moves.join(", or ") };
        format!(
            "the momentum balance and the crew's return disagree by {:+.3} m/s, more than the {:.3} m/s their inputs allow; \
             it would take {causes}",
            self.difference_mps, self.allowed_mps
        )
    }
}

/// The physics' estimates of the mean speed (docs/model.md §9).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpeedEstimates {
    /// The band rule used.
    pub rule: SpeedBandRule,
    /// From the momentum balance: the first estimate.
    pub momentum: Option<BandedSpeed>,
    /// From the crew's return.
    pub crew_return: Option<BandedSpeed>,
    /// The energy balance's range.
    pub energy: Option<EnergySpeedRange>,
    /// Set when momentum and crew return disagree beyond their band.
    pub contradiction: Option<SpeedContradiction>,
}

/// The blade efficiencies the energy check assumes (docs/model.md §9).
pub const BLADE_EFFICIENCY_RANGE: (f64, f64) = (0.65, 0.8);

/// How far an input is searched for a reconciling value, in its ranges.
const RECONCILE_SEARCH_RANGES: f64 = 20.0;

impl CrewModel {
    /// The physics' estimates of the mean speed with the default band rule.
    pub fn speed_estimates(&self) -> SpeedEstimates {
        self.speed_estimates_with(SpeedBandRule::for_model(self))
    }

    /// The physics' estimates of the mean speed, banded by `rule`.
    pub fn speed_estimates_with(&self, rule: SpeedBandRule) -> SpeedEstimates {
        let momentum = self.banded(&rule, |shift| self.momentum_speed_mps(shift));
        let crew_return = self.banded(&rule, |shift| self.crew_return_speed_mps(shift));
        let energy = self.energy_speed_range(&rule);
        let contradiction = match (&momentum, &crew_return) {
            (Some(m), Some(r)) => self.contradiction(&rule, m.mean_mps - r.mean_mps),
            _ => None,
        };
        SpeedEstimates { rule, momentum, crew_return, energy, contradiction }
    }

    fn banded(&self, rule: &SpeedBandRule, estimate: impl Fn(&InputShift) -> Option<f64>) -> Option<BandedSpeed> {
        let mean_mps = estimate(&InputShift::NONE)?;
        let mut inputs = Vec::new();
        let (mut below, mut above) = (0.0_f64, 0.0_f64);
        for input in SpeedInput::ALL {
            let range = rule.range(input);
            if range == 0.0 {
                continue;
            }
            let at_low_mps = estimate(&InputShift::one(input, -range))?;
            let at_high_mps = estimate(&InputShift::one(input, range))?;
            let (lo, hi) = (at_low_mps.min(at_high_mps), at_low_mps.max(at_high_mps));
            below += (mean_mps - lo).max(0.0).powi(2);
            above += (hi - mean_mps).max(0.0).powi(2);
            inputs.push(InputEffect { input, at_low_mps, at_high_mps });
        }
        Some(BandedSpeed { mean_mps, low_mps: mean_mps - below.sqrt(), high_mps: mean_mps + above.sqrt(), inputs })
    }

    /// `ΣF_blade,X` (N) with the inputs shifted: (3.11) per oar with the
    /// scaled pin force and the moved lever arms, `a_v` from the shifted
    /// boat acceleration.
    fn shifted_blade_x(&self, shift: &InputShift) -> Vec<f64> {
        self.shifted_blade_x_angle(shift, 0.0)
    }

    /// [`CrewModel::shifted_blade_x`] with every gate angle's zero moved by
    /// `angle_zero_rad` too (the crew's return check, `crew_return.rs`).
    pub(crate) fn shifted_blade_x_angle(&self, shift: &InputShift, angle_zero_rad: f64) -> Vec<f64> {
        let accel = self.shifted_accel(shift);
        let mut total = vec![0.0; self.samples()];
        for rower in &self.rowers {
            let inboard = rower.oar.inboard_star_m + shift.inboard_m;
            let outboard = rower.oar.outboard_star_m + shift.outboard_m;
            let lever = inboard + outboard;
            let oars = rower.oars as f64;
            for (k, t) in total.iter_mut().enumerate() {
                let cos = (rower.angle_rad[k] + angle_zero_rad).cos();
                let pin = rower.per_oar[k].pin * (1.0 + shift.gate_force);
                let a_v = accel[k] * cos;
                // docs/model.md §3 (3.11).
                let blade = (pin * inboard - rower.oar.inertia_kgm2 * rower.angle_accel[k] + rower.oar.mass_kg * a_v * inboard) / lever;
                *t += oars * blade * cos;
            }
        }
        total
    }

    pub(crate) fn shifted_accel(&self, shift: &InputShift) -> Vec<f64> {
        self.measured_boat_accel().iter().map(|a| a - shift.accel_bias_mps2).collect()
    }

    /// `δv` (m/s): the speed's swing about its mean over the stroke, the
    /// model's `v_meas` centred (docs/model.md §2.8). A constant bias of the
    /// accelerometer integrates to a linear trend, which §2.8 removes: the
    /// swing does not depend on it.
    fn speed_swing(&self) -> Vec<f64> {
        let mean = self.boat_speed_mps.iter().sum::<f64>() / self.samples().max(1) as f64;
        self.boat_speed_mps.iter().map(|v| v - mean).collect()
    }

    /// `mean(F_air)/v̄²` (N·s²/m²): the air drag (when it is on) as a
    /// quadratic in the mean speed, from the model's own air drag at its `v_avg`.
    fn air_drag_per_speed_squared(&self) -> f64 {
        let air = self.total_air_drag();
        let v = self.constants.v_avg;
        if v > 0.0 {
            air.iter().sum::<f64>() / air.len().max(1) as f64 / (v * v)
        } else {
            0.0
        }
    }

    /// The momentum balance's mean speed (m/s) with the inputs shifted;
    /// `None` when the blades' mean push cannot balance any positive speed.
    pub fn momentum_speed_mps(&self, shift: &InputShift) -> Option<f64> {
        let blade = self.shifted_blade_x(shift);
        let push = blade.iter().sum::<f64>() / blade.len().max(1) as f64;
        let swing = self.speed_swing();
        let variance = swing.iter().map(|v| v * v).sum::<f64>() / swing.len().max(1) as f64;
        let c1 = self.constants.drag_c1 * (1.0 + shift.drag_c1);
        let air = self.air_drag_per_speed_squared();
        // push = C1·(v̄² + var δv) + air·v̄² (docs/model.md §9).
        let square = (push - c1 * variance) / (c1 + air);
        (square > 0.0 && square.is_finite()).then(|| square.sqrt())
    }

    /// The mean speed (m/s) that brings the crew's centre of mass back at
    /// the end of the stroke (the `crew` method's `U(T) = 0`) with the
    /// inputs shifted; `None` when no positive speed does.
    pub fn crew_return_speed_mps(&self, shift: &InputShift) -> Option<f64> {
        let rotate = |v: &[f64]| periodic_delay(v, shift.rest_time_s / self.dt_s());
        let blade = rotate(&self.shifted_blade_x(shift));
        let accel = rotate(&self.shifted_accel(shift));
        let air = rotate(&self.total_air_drag());
        let c1 = self.constants.drag_c1 * (1.0 + shift.drag_c1);
        closing_mean_speed(self, &blade, &air, &accel, &rotate(&self.speed_swing()), c1)
    }

    /// The energy balance's speed range: `W_handle·η = T·mean(C1·|v̄ + δv|³)`
    /// over `η` in [`BLADE_EFFICIENCY_RANGE`], at the band's ends of `C1`
    /// and the gate-force scale.
    fn energy_speed_range(&self, rule: &SpeedBandRule) -> Option<EnergySpeedRange> {
        let dt = self.dt_s();
        let work: f64 = self.rowers.iter().map(|r| work_per_stroke_j(&r.handle_power_w, dt)).sum();
        let period = self.stroke.period_s();
        let swing = self.speed_swing();
        let c1 = self.constants.drag_c1;
        let speed = |efficiency: f64, c1: f64, scale: f64| {
            let target = work * scale * efficiency / period;
            solve_increasing(|v| swing.iter().map(|d| c1 * (v + d).abs().powi(3)).sum::<f64>() / swing.len() as f64 - target)
        };
        let (eta_lo, eta_hi) = BLADE_EFFICIENCY_RANGE;
        let low = speed(eta_lo, c1 * (1.0 + rule.drag_c1_relative), 1.0 - rule.gate_force_relative)?;
        let high = speed(eta_hi, c1 * (1.0 - rule.drag_c1_relative), 1.0 + rule.gate_force_relative)?;
        (work > 0.0).then_some(EnergySpeedRange { low_mps: low, high_mps: high, efficiency: BLADE_EFFICIENCY_RANGE })
    }

    /// The contradiction between momentum and crew return, if their
    /// difference `difference` exceeds what the inputs allow.
    fn contradiction(&self, rule: &SpeedBandRule, difference: f64) -> Option<SpeedContradiction> {
        let gap = |shift: &InputShift| Some(self.momentum_speed_mps(shift)? - self.crew_return_speed_mps(shift)?);
        let mut spread = 0.0;
        for input in SpeedInput::ALL {
            let range = rule.range(input);
            if range == 0.0 {
                continue;
            }
            let (lo, hi) = (gap(&InputShift::one(input, -range))?, gap(&InputShift::one(input, range))?);
            spread += ((hi - lo) / 2.0).powi(2);
        }
        let allowed_mps = spread.sqrt();
        if difference.abs() <= allowed_mps {
            return None;
        }
        let reconcilers = reconcilers(rule, gap);
        Some(SpeedContradiction { difference_mps: difference, allowed_mps, reconcilers })
    }
}

/// The inputs that alone would bring `gap` (a difference of two speeds, as
/// a function of the inputs' shift) to 0, the smallest move in units of
/// each input's range first.
pub(crate) fn reconcilers(rule: &SpeedBandRule, gap: impl Fn(&InputShift) -> Option<f64>) -> Vec<Reconciler> {
    let mut found: Vec<Reconciler> = SpeedInput::ALL
        .iter()
        .filter_map(|&input| {
            let unit = reconciling_unit(rule, input);
            let shift = find_root(|x| gap(&InputShift::one(input, x)), unit * RECONCILE_SEARCH_RANGES)?;
            Some(Reconciler { input, shift, ranges: shift.abs() / unit })
        })
        .collect();
    found.sort_by(|a, b| a.ranges.total_cmp(&b.ranges));
    found
}

/// The unit a reconciling move is measured in: the input's range, or the
/// class range where the rule gives none (a `C1` from the manifest is
/// still an input that could be wrong).
fn reconciling_unit(rule: &SpeedBandRule, input: SpeedInput) -> f64 {
    let range = rule.range(input);
    if range > 0.0 {
        return range;
    }
    match input {
        SpeedInput::DragC1 => SpeedBandRule::CLASS_DRAG_RELATIVE,
        SpeedInput::GateForceScale => SpeedBandRule::GATE_FORCE_RELATIVE,
        SpeedInput::Inboard => SpeedBandRule::INBOARD_M,
        SpeedInput::Outboard => SpeedBandRule::OUTBOARD_M,
        // A bias known to nothing: a tenth of a degree of tilt.
        SpeedInput::AccelBias => 0.017,
        SpeedInput::RestTime => SpeedBandRule::REST_TIME_S,
    }
}

/// The mean speed `v` that makes the crew return, `U(T) = 0`, for blade
/// force `blade`, air drag `air`, boat acceleration `accel` and speed swing
/// `swing` (`v_b = v + swing`): `U(T)` is quadratic in `v` (`crew_total.rs`);
/// the larger root.
pub(crate) fn closing_mean_speed(model: &CrewModel, blade: &[f64], air: &[f64], accel: &[f64], swing: &[f64], c1: f64) -> Option<f64> {
    let dt = model.dt_s();
    let rowers_star_kg: f64 = model.masses.rower_star_kg.iter().sum();
    let system = model.masses.system_star_kg;
    let end = |f: &[f64]| RowerMotion::from_acceleration(f.iter().map(|v| v / rowers_star_kg).collect(), dt).return_error_m();
    let propulsive: Vec<f64> = (0..blade.len()).map(|k| blade[k] - air[k] - system * accel[k]).collect();
    let p = end(&propulsive);
    let q0 = end(&swing.iter().map(|v| v * v).collect::<Vec<_>>());
    let q1 = end(swing);
    let q2 = end(&vec![1.0; blade.len()]);
    // c1·q2·v² + 2·c1·q1·v + (c1·q0 − p) = 0.
    let (a, b, c) = (c1 * q2, 2.0 * c1 * q1, c1 * q0 - p);
    let discriminant = b * b - 4.0 * a * c;
    (a > 0.0 && discriminant >= 0.0).then(|| (-b + discriminant.sqrt()) / (2.0 * a)).filter(|v| v.is_finite() && *v > 0.0)
}

/// One period of the periodic `values` started `delay` samples later
/// (fractional: linear interpolation between neighbours).
pub(crate) fn periodic_delay(values: &[f64], delay: f64) -> Vec<f64> {
    let m = values.len();
    if delay == 0.0 || m == 0 {
        return values.to_vec();
    }
    let whole = delay.floor();
    let fraction = delay - whole;
    let start = (whole as i64).rem_euclid(m as i64) as usize;
    (0..m).map(|k| (1.0 - fraction) * values[(start + k) % m] + fraction * values[(start + k + 1) % m]).collect()
}

/// The root of an increasing `f` on `(0, 20)` m/s by bisection.
fn solve_increasing(f: impl Fn(f64) -> f64) -> Option<f64> {
    let (mut lo, mut hi) = (0.0, 20.0);
    if !(f(lo) < 0.0 && f(hi) > 0.0) {
        return None;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// The root of `f` nearest 0 within `±limit`: the smaller move first.
fn find_root(f: impl Fn(f64) -> Option<f64>, limit: f64) -> Option<f64> {
    let f0 = f(0.0)?;
    let steps = 200;
    let mut best: Option<f64> = None;
    for sign in [-1.0, 1.0] {
        let mut previous = (0.0, f0);
        for i in 1..=steps {
            let x = sign * limit * i as f64 / steps as f64;
            let Some(fx) = f(x) else { break };
            if fx.signum() != previous.1.signum() {
                let (mut a, mut b, mut fa) = (previous.0, x, previous.1);
                for _ in 0..60 {
                    let mid = 0.5 * (a + b);
                    let Some(fm) = f(mid) else { break };
                    if fm.signum() == fa.signum() {
                        a = mid;
                        fa = fm;
                    } else {
                        b = mid;
                    }
                }
                let root = 0.5 * (a + b);
                if best.is_none_or(|r: f64| root.abs() < r.abs()) {
                    best = Some(root);
                }
                break;
            }
            previous = (x, fx);
        }
    }
    best
}
