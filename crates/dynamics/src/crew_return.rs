//! The crew's return error as a check, not a printout (docs/model.md §9,
//! "Bounds that stop an answer"; the `crew` method of §5).
//!
//! A crew's centre of mass must come back to where it started every stroke:
//! the `crew` method's return error `U(T)` is not a property of the crew but
//! of the inputs it was computed from — the mean speed `v̄`, `C1`, the gate
//! forces' scale, the oar's levers and angle zero, the accelerometer's bias,
//! the instant the crew is taken at rest. Its **bound** is what those inputs'
//! own uncertainties allow: each input moved alone to the end of its range
//! at the chosen speed, the change of `U(T)` it makes, combined as
//! independent inputs (root sum of squares) with a floor of
//! [`RETURN_FLOOR_M`] (what the averaged stroke of exact data leaves):
//!
//! ```text
//! bound² = floor² + Σ_i (U(T; input i at its range end) − U(T))²
//! ```
//!
//! The mean speed's range is its band (the momentum balance's, a distance's
//! `±σ√2/Δt`), at least 1 % of `v̄`; `C1` ±10 % unless the manifest gives it;
//! the crew's gate-force scale ±3 %; `l_in*` ±1 cm; `l_out*` ±2 cm; the gate
//! angles' zero ±2° (set by hand on the boat); the accelerometer's bias ±2
//! standard errors; the crew's rest instant ±50 ms
//! ([`crate::SpeedBandRule::REST_TIME_S`]). A return error within the bound
//! is "within its bound at that speed"; beyond it, a named finding with the
//! inputs that alone would close it ranked by how far each would have to
//! move in units of its own uncertainty. The sides are no cause: each gate's
//! forces are taken in its own frame, so the crew's return is the same
//! whichever side each rower rows (the coach's table checks the sides).

use serde::Serialize;

use crate::speed_estimate::{closing_mean_speed, periodic_delay, SpeedBandRule};
use crate::{CrewModel, InputShift, Provenance, RowerMotion, SpeedInput};

/// The return error the averaged stroke of exact data leaves (m): the
/// shipped twins whose crews are at rest at the catch close within 1.8 cm
/// (docs/model.md §9).
pub const RETURN_FLOOR_M: f64 = 0.02;

/// The gate angles' zero is set by hand on the boat: its uncertainty (rad, 2°).
pub const ANGLE_ZERO_RAD: f64 = 0.035;

/// The mean speed's uncertainty is at least this share of it.
pub const MIN_SPEED_RELATIVE: f64 = 0.01;

/// An input of the crew's return (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ReturnInput {
    /// The mean boat speed `v̄`.
    MeanSpeed,
    /// The hull drag coefficient `C1`.
    DragC1,
    /// One scale on every gate force of the crew.
    GateForceScale,
    /// Every oar's `l_in*`.
    Inboard,
    /// Every oar's `l_out*`.
    Outboard,
    /// The gate angles' zero.
    AngleZero,
    /// The accelerometer's bias left after its removal.
    AccelBias,
    /// The instant the crew is taken at rest relative to the boat.
    RestTime,
}

impl ReturnInput {
    /// Every input, in the order they are reported.
    pub const ALL: [ReturnInput; 8] = [
        ReturnInput::MeanSpeed,
        ReturnInput::DragC1,
        ReturnInput::GateForceScale,
        ReturnInput::Inboard,
        ReturnInput::Outboard,
        ReturnInput::AngleZero,
        ReturnInput::AccelBias,
        ReturnInput::RestTime,
    ];

    /// A move of `amount` of this input (m/s, relative, m, rad, m/s², s) as a phrase.
    pub fn describe(self, amount: f64) -> String {
        match self {
            ReturnInput::MeanSpeed => format!("v_avg {amount:+.2} m/s"),
            ReturnInput::DragC1 => format!("C1 {:+.0} %", amount * 100.0),
            ReturnInput::GateForceScale => format!("every gate force {:+.0} %", amount * 100.0),
            ReturnInput::Inboard => format!("every inboard {:+.1} cm", amount * 100.0),
            ReturnInput::Outboard => format!("every outboard {:+.1} cm", amount * 100.0),
            ReturnInput::AngleZero => format!("the gate angles' zero {:+.1}°", amount.to_degrees()),
            ReturnInput::AccelBias => format!("the accelerometer {amount:+.3} m/s²"),
            ReturnInput::RestTime => format!("the crew at rest {:+.0} ms from the catch", amount * 1000.0),
        }
    }
}

/// One part of the bound: an input at the end of its range.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReturnBoundPart {
    /// The input.
    pub input: ReturnInput,
    /// Its range (its units, as [`ReturnInput::describe`]).
    pub range: f64,
    /// The largest change of the return error at either end of it (m).
    pub change_m: f64,
}

/// An input that alone would close the crew's return.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ReturnCause {
    /// The input.
    pub input: ReturnInput,
    /// How far it would have to move (its units).
    pub shift: f64,
    /// That move in units of the input's own uncertainty.
    pub uncertainties: f64,
}

/// The crew's return error against its bound (module docs).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CrewReturnCheck {
    /// `U(T)` (m).
    pub return_error_m: f64,
    /// The bound per stroke (m).
    pub bound_m: f64,
    /// Whether `|U(T)| ≤ bound`.
    pub within: bool,
    /// The mean speed it was checked at (m/s) and where that came from.
    pub v_avg_mps: f64,
    /// Where `v_avg` came from.
    pub v_avg_source: Provenance,
    /// The bound's parts, largest first.
    pub parts: Vec<ReturnBoundPart>,
    /// The inputs that alone would close the return, likeliest (smallest
    /// move in units of its uncertainty) first; empty when within.
    pub causes: Vec<ReturnCause>,
    /// The sentence: within, or the finding with its causes.
    pub message: String,
}

/// How far a closing move is searched, in units of the input's uncertainty.
const CAUSE_SEARCH_UNITS: f64 = 40.0;

impl CrewModel {
    /// `U(T)` (m) with the inputs shifted, the angles' zero moved by
    /// `angle_zero_rad` and the mean speed moved by `speed_mps`.
    pub fn crew_return_error_with(&self, shift: &InputShift, angle_zero_rad: f64, speed_mps: f64) -> f64 {
        let rotate = |v: &[f64]| periodic_delay(v, shift.rest_time_s / self.dt_s());
        let blade = rotate(&self.shifted_blade_x_angle(shift, angle_zero_rad));
        let accel = rotate(&self.shifted_accel(shift));
        let air = rotate(&self.total_air_drag());
        let speed = rotate(&self.boat_speed_mps);
        let c1 = self.constants.drag_c1 * (1.0 + shift.drag_c1);
        let rowers_star_kg: f64 = self.masses.rower_star_kg.iter().sum();
        let system = self.masses.system_star_kg;
        // (4.18) for the crew, as `crew_total.rs`, with v_b = v_b,model + speed_mps.
        let force: Vec<f64> = (0..blade.len())
            .map(|k| {
                let v = speed[k] + speed_mps;
                (blade[k] - air[k] - system * accel[k] - c1 * v * v.abs()) / rowers_star_kg
            })
            .collect();
        RowerMotion::from_acceleration(force, self.dt_s()).return_error_m()
    }

    /// The uncertainty of each input (its units): the speed's from the
    /// chosen band (the side toward `toward`, the sign of the speed move
    /// that would close the return), the others from the band rule.
    fn return_uncertainty(&self, rule: &SpeedBandRule, input: ReturnInput, toward: f64) -> f64 {
        match input {
            ReturnInput::MeanSpeed => {
                // The band about the chosen speed (a model at a band's end
                // keeps the choice: its check has the same band).
                let band =
                    self.speed.as_ref().map_or(0.0, |s| if toward >= 0.0 { s.high_mps - s.mean_mps } else { s.mean_mps - s.low_mps });
                band.max(MIN_SPEED_RELATIVE * self.constants.v_avg)
            }
            ReturnInput::DragC1 => rule.drag_c1_relative,
            ReturnInput::GateForceScale => rule.gate_force_relative,
            ReturnInput::Inboard => rule.inboard_m,
            ReturnInput::Outboard => rule.outboard_m,
            ReturnInput::AngleZero => ANGLE_ZERO_RAD,
            ReturnInput::AccelBias => rule.accel_bias_mps2,
            ReturnInput::RestTime => rule.rest_time_s,
        }
    }

    /// The return error with one input moved by `amount`; with `tied`, the
    /// mean speed follows it as the momentum balance re-solved (an
    /// estimated speed is a function of these inputs, its band their effect).
    fn return_error_moved(&self, input: ReturnInput, amount: f64, tied: bool) -> f64 {
        let speed_input = match input {
            ReturnInput::MeanSpeed => return self.crew_return_error_with(&InputShift::NONE, 0.0, amount),
            ReturnInput::AngleZero => return self.crew_return_error_with(&InputShift::NONE, amount, 0.0),
            ReturnInput::DragC1 => SpeedInput::DragC1,
            ReturnInput::GateForceScale => SpeedInput::GateForceScale,
            ReturnInput::Inboard => SpeedInput::Inboard,
            ReturnInput::Outboard => SpeedInput::Outboard,
            ReturnInput::AccelBias => SpeedInput::AccelBias,
            ReturnInput::RestTime => SpeedInput::RestTime,
        };
        let shift = InputShift::one(speed_input, amount);
        let follow = if tied {
            match (self.momentum_speed_mps(&shift), self.momentum_speed_mps(&InputShift::NONE)) {
                (Some(moved), Some(base)) => moved - base,
                _ => 0.0,
            }
        } else {
            0.0
        };
        self.crew_return_error_with(&shift, 0.0, follow)
    }

    /// The crew's return error against its bound at the model's mean speed
    /// (module docs).
    pub fn crew_return_check(&self) -> CrewReturnCheck {
        let rule = SpeedBandRule::for_model(self);
        let error = self.crew_return_error_with(&InputShift::NONE, 0.0, 0.0);
        // A faster boat drags the crew back: the speed that closes a
        // positive error is higher.
        let toward = error.signum();
        // An estimated speed moves with the inputs it was estimated from:
        // each is moved with the speed re-solved, so that what it does
        // through the speed is counted once, in the speed's band.
        let tied = self.constants.v_avg_source == Provenance::Estimated;
        let mut parts: Vec<ReturnBoundPart> = ReturnInput::ALL
            .iter()
            .filter_map(|&input| {
                let range = self.return_uncertainty(&rule, input, toward);
                (range > 0.0).then(|| {
                    let change_m = [-range, range]
                        .iter()
                        .map(|&a| (self.return_error_moved(input, a, tied) - error).abs())
                        .filter(|c| c.is_finite())
                        .fold(0.0, f64::max);
                    ReturnBoundPart { input, range, change_m }
                })
            })
            .collect();
        parts.sort_by(|a, b| b.change_m.total_cmp(&a.change_m));
        let bound_m = (RETURN_FLOOR_M.powi(2) + parts.iter().map(|p| p.change_m.powi(2)).sum::<f64>()).sqrt();
        let within = error.abs() <= bound_m;
        let causes = if within { Vec::new() } else { self.return_causes(&rule, toward) };
        let mut check = CrewReturnCheck {
            return_error_m: error,
            bound_m,
            within,
            v_avg_mps: self.constants.v_avg,
            v_avg_source: self.constants.v_avg_source,
            parts,
            causes,
            message: String::new(),
        };
        check.message = check.describe();
        check
    }

    /// Every input that alone brings `U(T)` to 0, the smallest move in units
    /// of its uncertainty first. `C1` and `v̄` in closed form (affine and
    /// quadratic, `crew_total.rs`), the others by a search.
    fn return_causes(&self, rule: &SpeedBandRule, toward: f64) -> Vec<ReturnCause> {
        let mut found: Vec<ReturnCause> = ReturnInput::ALL
            .iter()
            .filter_map(|&input| {
                let unit = match self.return_uncertainty(rule, input, toward) {
                    // A C1 from the manifest can still be wrong: count its move in the class formula's range.
                    u if u == 0.0 && input == ReturnInput::DragC1 => SpeedBandRule::CLASS_DRAG_RELATIVE,
                    u if u == 0.0 && input == ReturnInput::AccelBias => 0.017,
                    u => u,
                };
                let shift = match input {
                    ReturnInput::MeanSpeed => self.closing_speed_shift()?,
                    _ => crate::nearest_root(|x| Some(self.return_error_moved(input, x, false)), unit * CAUSE_SEARCH_UNITS, 200)?,
                };
                Some(ReturnCause { input, shift, uncertainties: shift.abs() / unit })
            })
            .collect();
        found.sort_by(|a, b| a.uncertainties.total_cmp(&b.uncertainties));
        found
    }

    /// The move of `v̄` that closes the return (m/s), from the closed form.
    fn closing_speed_shift(&self) -> Option<f64> {
        let blade = self.total_blade_x();
        let air = self.total_air_drag();
        let swing: Vec<f64> = self.boat_speed_mps.iter().map(|v| v - self.constants.v_avg).collect();
        let v = closing_mean_speed(self, &blade, &air, self.measured_boat_accel(), &swing, self.constants.drag_c1)?;
        Some(v - self.constants.v_avg)
    }
}

impl CrewReturnCheck {
    /// One sentence: within its bound at that speed, or the finding.
    pub fn describe(&self) -> String {
        let at = format!("at v_avg {:.3} m/s ({})", self.v_avg_mps, provenance_word(self.v_avg_source));
        let parts: Vec<String> = self.parts.iter().take(3).map(|p| format!("{} {:.1}", input_word(p.input), p.change_m * 100.0)).collect();
        let bound = format!("±{:.1} cm per stroke {at} (largest parts, cm: {})", self.bound_m * 100.0, parts.join(", "));
        if self.within {
            return format!(
                "the crew's centre of mass ends the stroke {:+.1} cm from where it started: within its bound {bound}",
                self.return_error_m * 100.0
            );
        }
        let causes: Vec<String> = self
            .causes
            .iter()
            .take(4)
            .map(|c| format!("{} ({:.1} × its uncertainty)", c.input.describe(c.shift), c.uncertainties))
            .collect();
        let causes =
            if causes.is_empty() { "no single input closes it".to_owned() } else { format!("it would take {}", causes.join(", or ")) };
        format!(
            "finding: the crew's centre of mass ends the stroke {:+.1} cm from where it started, beyond its bound {bound}: \
             the data and the model disagree; {causes} (the sides are no cause: the crew's return does not depend on them)",
            self.return_error_m * 100.0
        )
    }
}

fn provenance_word(p: Provenance) -> &'static str {
    match p {
        Provenance::Estimated => "estimated",
        Provenance::Measured => "measured",
        Provenance::Manifest => "from the manifest",
        Provenance::Piece => "from the piece",
        Provenance::File => "from the export",
        Provenance::Formula => "from a formula",
        Provenance::Default => "a default",
    }
}

fn input_word(input: ReturnInput) -> &'static str {
    match input {
        ReturnInput::MeanSpeed => "speed band",
        ReturnInput::DragC1 => "C1",
        ReturnInput::GateForceScale => "gate-force scale",
        ReturnInput::Inboard => "inboard",
        ReturnInput::Outboard => "outboard",
        ReturnInput::AngleZero => "angle zero",
        ReturnInput::AccelBias => "accelerometer bias",
        ReturnInput::RestTime => "rest instant",
    }
}
