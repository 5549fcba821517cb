//! Physical bounds on a blade fit (docs/model.md §9, "Bounds that stop an
//! answer"): checks, not printouts.
//!
//! A blade's `C2 = ½ρ·C_D·A`: with `A` ≈ 0.075–0.09 m² for a sculling blade
//! and 0.11–0.13 m² for a sweep blade (the big blades of today's oars, e.g.
//! Concept2's published blade areas) and `C_D` ≈ 1.2–2.0 (a plate across
//! the flow to a blade at high angle of attack; Caplan & Gardner 2007 measured
//! blade coefficients in that range), one blade has `C2` ≈ 45–90 (scull)
//! or 66–130 N·s²/m² (sweep). A fitted `C2` beyond half or twice that
//! range, a speed-matching factor outside [`SPEED_MATCH_RANGE`], or a
//! blade that on average moves slower than the water over the drive means
//! the data and the model disagree. Each is a [`BladeFinding`] naming the
//! rowers and the limit, with the inputs that alone would explain it ranked
//! by how far (in units of each input's own uncertainty) they would have to
//! move: the mean speed, the crew's gate-force scale, the oar's outboard,
//! the gate angle's zero.

use rowdyn_dynamics::{blade_normal_velocity, CrewModel, RowerKinetics, Seat};
use serde::Serialize;

use crate::BladeFit;

/// Water density (kg/m³).
const WATER_DENSITY_KG_M3: f64 = 1000.0;

/// A blade's area and drag coefficient ranges, and the `C2` range they give.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BladeClassRange {
    /// Blade area (m²), low and high.
    pub area_m2: (f64, f64),
    /// Drag coefficient, low and high.
    pub drag_coefficient: (f64, f64),
}

impl BladeClassRange {
    /// A sculling blade.
    pub const SCULL: BladeClassRange = BladeClassRange { area_m2: (0.075, 0.09), drag_coefficient: (1.2, 2.0) };
    /// A sweep blade.
    pub const SWEEP: BladeClassRange = BladeClassRange { area_m2: (0.11, 0.13), drag_coefficient: (1.2, 2.0) };

    /// The blade of a rower with `oars` oars (2: sculling).
    pub fn for_oars(oars: usize) -> BladeClassRange {
        if oars == 2 {
            BladeClassRange::SCULL
        } else {
            BladeClassRange::SWEEP
        }
    }

    /// `C2 = ½ρ·C_D·A` at the ranges' ends (N·s²/m²).
    pub fn c2_range(&self) -> (f64, f64) {
        let c2 = |cd: f64, a: f64| 0.5 * WATER_DENSITY_KG_M3 * cd * a;
        (c2(self.drag_coefficient.0, self.area_m2.0), c2(self.drag_coefficient.1, self.area_m2.1))
    }

    /// The `C2`s a fit may give before it is a finding: half the low end to
    /// twice the high end (N·s²/m²).
    pub fn plausible_c2(&self) -> (f64, f64) {
        let (lo, hi) = self.c2_range();
        (lo / PLAUSIBLE_FACTOR, hi * PLAUSIBLE_FACTOR)
    }
}

/// A fitted `C2` beyond the class range by more than this factor is a finding.
pub const PLAUSIBLE_FACTOR: f64 = 2.0;

/// The speed-matching factors a fit may need before it is a finding: the
/// pointwise `C2`s and the measured speed disagree by more than ×2.
pub const SPEED_MATCH_RANGE: (f64, f64) = (0.5, 2.0);

/// The gate angle's zero is set by hand on the boat: its uncertainty (rad),
/// the one the crew's return check uses too.
pub const ANGLE_ZERO_RAD: f64 = rowdyn_dynamics::ANGLE_ZERO_RAD;

/// The oar's `l_out*` uncertainty (m), as docs/model.md §9's band.
pub const OUTBOARD_M: f64 = 0.02;

/// The crew's gate-force scale uncertainty, as docs/model.md §9's band.
pub const GATE_FORCE_RELATIVE: f64 = 0.03;

/// What a blade finding is about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BladeFindingKind {
    /// A fitted `C2` outside what a blade of the class can have.
    C2OutsideClass,
    /// A speed-matching factor outside [`SPEED_MATCH_RANGE`].
    SpeedMatchFactor,
    /// A blade that on average moves slower than the water over the drive.
    NegativeSlip,
}

/// An input of the blade fit that could explain a finding.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum BladeInput {
    /// The mean boat speed.
    MeanSpeed,
    /// One scale on every gate force.
    GateForceScale,
    /// Every oar's outboard.
    Outboard,
    /// The gate angle's zero.
    AngleZero,
}

impl BladeInput {
    const ALL: [BladeInput; 4] = [BladeInput::MeanSpeed, BladeInput::GateForceScale, BladeInput::Outboard, BladeInput::AngleZero];

    fn describe(self, shift: f64) -> String {
        match self {
            BladeInput::MeanSpeed => format!("the mean speed {shift:+.2} m/s"),
            BladeInput::GateForceScale => format!("every gate force {:+.0} %", shift * 100.0),
            BladeInput::Outboard => format!("every outboard {:+.1} cm", shift * 100.0),
            BladeInput::AngleZero => format!("the gate angles' zero {:+.1}°", shift.to_degrees()),
        }
    }
}

/// An input that alone would explain a finding.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BladeCause {
    /// The input.
    pub input: BladeInput,
    /// How far it would have to move (m/s, relative, m, rad).
    pub shift: f64,
    /// That move in units of the input's own uncertainty.
    pub uncertainties: f64,
}

/// A blade fit outside what the physics allows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BladeFinding {
    /// What it is about.
    pub kind: BladeFindingKind,
    /// The rowers it names.
    pub seats: Vec<Seat>,
    /// The sentence: value, limit, causes.
    pub message: String,
    /// The inputs that alone would explain it, likeliest first.
    pub causes: Vec<BladeCause>,
}

/// The blade fit's findings on `model` (module docs). `speed_uncertainty_mps`
/// is the half-width of the mean speed's band (an estimated speed's, or an
/// instrument's); a floor of 1 % of the speed is used below it.
pub fn blade_findings(model: &CrewModel, fit: &BladeFit, speed_uncertainty_mps: f64) -> Vec<BladeFinding> {
    let units = Units { speed_mps: speed_uncertainty_mps.max(0.01 * model.constants.v_avg) };
    let mut findings = Vec::new();
    let outside: Vec<usize> = (0..fit.rowers.len())
        .filter(|&i| {
            let (lo, hi) = BladeClassRange::for_oars(model.rowers[i].oars).plausible_c2();
            let c2 = fit.rowers[i].c2_pointwise_n_s2_per_m2;
            !(lo..=hi).contains(&c2) && fit.rowers[i].mean_slip_mps > 0.0
        })
        .collect();
    if !outside.is_empty() {
        findings.push(c2_finding(model, fit, &outside, &units));
    }
    if let Some(s) = &fit.speed_match {
        let (lo, hi) = SPEED_MATCH_RANGE;
        if !(lo..=hi).contains(&s.factor) {
            findings.push(BladeFinding {
                kind: BladeFindingKind::SpeedMatchFactor,
                seats: fit.rowers.iter().map(|r| r.seat).collect(),
                message: format!(
                    "the blades' C2 had to be multiplied by {:.2} for the forward simulation to reach the mean speed, outside [{lo}, {hi}]: \
                     the pointwise blade fit and the speed disagree (the causes of a C2 outside its class apply)",
                    s.factor
                ),
                causes: Vec::new(),
            });
        }
    }
    let slower: Vec<usize> = (0..fit.rowers.len()).filter(|&i| fit.rowers[i].mean_slip_mps <= 0.0).collect();
    if !slower.is_empty() {
        findings.push(slip_finding(model, fit, &slower, &units));
    }
    findings
}

/// The uncertainty of each input, the unit its moves are counted in.
struct Units {
    speed_mps: f64,
}

impl Units {
    fn of(&self, input: BladeInput) -> f64 {
        match input {
            BladeInput::MeanSpeed => self.speed_mps,
            BladeInput::GateForceScale => GATE_FORCE_RELATIVE,
            BladeInput::Outboard => OUTBOARD_M,
            BladeInput::AngleZero => ANGLE_ZERO_RAD,
        }
    }
}

fn c2_finding(model: &CrewModel, fit: &BladeFit, rowers: &[usize], units: &Units) -> BladeFinding {
    let (lo, hi) = BladeClassRange::for_oars(model.rowers[rowers[0]].oars).c2_range();
    let values: Vec<f64> = rowers.iter().map(|&i| fit.rowers[i].c2_pointwise_n_s2_per_m2).collect();
    let too_high = values.iter().sum::<f64>() / values.len() as f64 > hi;
    // The bound to reach: the near end of the class range.
    let target = if too_high { hi } else { lo };
    let threshold = fit.threshold_share;
    let gap = |input: BladeInput, shift: f64| {
        let c2: Vec<f64> =
            rowers.iter().filter_map(|&i| pointwise_c2(&model.rowers[i], &model.boat_speed_mps, threshold, input, shift)).collect();
        (!c2.is_empty()).then(|| median(c2) - target)
    };
    let causes = causes(gap, units);
    let (plo, phi) = BladeClassRange::for_oars(model.rowers[rowers[0]].oars).plausible_c2();
    BladeFinding {
        kind: BladeFindingKind::C2OutsideClass,
        seats: rowers.iter().map(|&i| fit.rowers[i].seat).collect(),
        message: format!(
            "{}: fitted blade C2 {} N·s²/m², outside what a {} blade can have ({lo:.0}–{hi:.0}; a finding beyond {plo:.1}–{phi:.0}); {}",
            seats_text(rowers.iter().map(|&i| fit.rowers[i].seat)),
            range_text(values.iter().copied(), 0),
            if model.rowers[rowers[0]].oars == 2 { "sculling" } else { "sweep" },
            causes_text(&causes)
        ),
        causes,
    }
}

fn slip_finding(model: &CrewModel, fit: &BladeFit, rowers: &[usize], units: &Units) -> BladeFinding {
    let gap = |input: BladeInput, shift: f64| {
        let slips: Vec<f64> = rowers.iter().map(|&i| mean_slip(&model.rowers[i], &model.boat_speed_mps, input, shift)).collect();
        Some(median(slips))
    };
    let causes = causes(gap, units);
    BladeFinding {
        kind: BladeFindingKind::NegativeSlip,
        seats: rowers.iter().map(|&i| fit.rowers[i].seat).collect(),
        message: format!(
            "{}: the blade moves slower than the water over the drive (mean slip {} m/s), which no pushing blade can do; {}",
            seats_text(rowers.iter().map(|&i| fit.rowers[i].seat)),
            range_text(rowers.iter().map(|&i| fit.rowers[i].mean_slip_mps), 2),
            causes_text(&causes)
        ),
        causes,
    }
}

/// Every input that alone brings `gap` to 0, likeliest (smallest move) first.
fn causes(gap: impl Fn(BladeInput, f64) -> Option<f64>, units: &Units) -> Vec<BladeCause> {
    let mut found: Vec<BladeCause> = BladeInput::ALL
        .iter()
        .filter_map(|&input| {
            let unit = units.of(input);
            let shift = rowdyn_dynamics::nearest_root(|x| gap(input, x), unit * 40.0, 400)?;
            Some(BladeCause { input, shift, uncertainties: shift.abs() / unit })
        })
        .collect();
    found.sort_by(|a, b| a.uncertainties.total_cmp(&b.uncertainties));
    found
}

fn causes_text(causes: &[BladeCause]) -> String {
    if causes.is_empty() {
        return "no single input of the fit explains it".to_owned();
    }
    let list: Vec<String> =
        causes.iter().map(|c| format!("{} ({:.1} × its uncertainty)", c.input.describe(c.shift), c.uncertainties)).collect();
    format!("it would take {}", list.join(", or "))
}

/// A rower's pointwise least-squares `C2` (Pope, `F = C2·v_n²` for `v_n > 0`)
/// over her drive samples above `threshold` of her peak blade force, with
/// one input moved.
fn pointwise_c2(rower: &RowerKinetics, speed: &[f64], threshold: f64, input: BladeInput, shift: f64) -> Option<f64> {
    let peak = rower.per_oar.iter().map(|f| f.blade).fold(f64::NEG_INFINITY, f64::max);
    let (mut fx, mut xx) = (0.0, 0.0);
    for (k, forces) in rower.per_oar.iter().enumerate() {
        if forces.blade <= threshold * peak {
            continue;
        }
        let (force, slip) = shifted(rower, speed, k, input, shift);
        let x = if slip > 0.0 { slip * slip } else { 0.0 };
        fx += force * x;
        xx += x * x;
    }
    (xx > 0.0).then(|| fx / xx)
}

/// A rower's mean slip over her drive (handle from its minimum to its
/// maximum), with one input moved.
fn mean_slip(rower: &RowerKinetics, speed: &[f64], input: BladeInput, shift: f64) -> f64 {
    let m = rower.handle_position_m.len();
    let catch = (0..m).min_by(|a, b| rower.handle_position_m[*a].total_cmp(&rower.handle_position_m[*b])).unwrap_or(0);
    let finish = (0..m).max_by(|a, b| rower.handle_position_m[*a].total_cmp(&rower.handle_position_m[*b])).unwrap_or(0);
    let (mut sum, mut count, mut k) = (0.0, 0usize, catch);
    loop {
        sum += shifted(rower, speed, k, input, shift).1;
        count += 1;
        if k == finish {
            break;
        }
        k = (k + 1) % m;
    }
    sum / count as f64
}

/// The blade force (one oar) and its slip `v_n` at sample `k` with one input moved.
fn shifted(rower: &RowerKinetics, speed: &[f64], k: usize, input: BladeInput, shift: f64) -> (f64, f64) {
    let oar = &rower.oar;
    let (mut scale, mut outboard, mut angle, mut v) = (1.0, oar.outboard_star_m, rower.angle_rad[k], speed[k]);
    match input {
        BladeInput::MeanSpeed => v += shift,
        BladeInput::GateForceScale => scale += shift,
        BladeInput::Outboard => outboard += shift,
        BladeInput::AngleZero => angle += shift,
    }
    let forces = &rower.per_oar[k];
    // docs/model.md §3 (3.11) with the pin force scaled and the lever moved;
    // the oar's own mass terms as the model had them.
    let inertia = forces.blade * (oar.inboard_star_m + oar.outboard_star_m) - forces.pin * oar.inboard_star_m;
    let force = (scale * forces.pin * oar.inboard_star_m + inertia) / (oar.inboard_star_m + outboard);
    (force, blade_normal_velocity(outboard, angle, rower.angle_velocity[k], v))
}

fn median(mut values: Vec<f64>) -> f64 {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    if n % 2 == 1 {
        values[n / 2]
    } else {
        0.5 * (values[n / 2 - 1] + values[n / 2])
    }
}

fn seats_text(seats: impl Iterator<Item = Seat>) -> String {
    let list: Vec<String> = seats.map(|s| s.to_string()).collect();
    if list.len() == 1 {
        format!("rower {}", list[0])
    } else {
        format!("rowers {}", list.join(", "))
    }
}

/// `values` as "412" or "341…527" at `decimals`.
fn range_text(values: impl Iterator<Item = f64> + Clone, decimals: usize) -> String {
    let lo = values.clone().fold(f64::INFINITY, f64::min);
    let hi = values.fold(f64::NEG_INFINITY, f64::max);
    let (a, b) = (format!("{lo:.decimals$}"), format!("{hi:.decimals$}"));
    if a == b {
        a
    } else {
        format!("{a}…{b}")
    }
}
