//! The force-constrained rigging model (MODEL.md §7, thesis chapter 5).

use rowdyn_dynamics::{CrewModel, FootCorrection, OarGeometry, Variant};
use rowdyn_signal::{periodic_cumulative_trapezoid, periodic_derivative, periodic_second_derivative};
use serde::{Deserialize, Serialize};

use crate::{Infeasible, RiggingError};

/// A rigging parameter that a change or a sweep axis can vary.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Param {
    /// Inboard `l_in`, oar length fixed (`l_out` changes by the opposite amount).
    Inboard,
    /// Foot-stretcher position, + towards the bow; moves the handle path with it.
    FootStretcher,
    /// Span (sculling) or spread (sweep); only the validity checks see it.
    Span,
    /// Oar length, inboard fixed (`l_out` and `I_gate` change).
    OarLength,
}

impl Param {
    /// All parameters.
    pub const ALL: [Param; 4] = [Param::Inboard, Param::FootStretcher, Param::Span, Param::OarLength];

    /// The name in CSV column headers: `inboard`, `foot_stretcher`, `span`, `oar_length`.
    pub fn column(self) -> &'static str {
        match self {
            Param::Inboard => "inboard",
            Param::FootStretcher => "foot_stretcher",
            Param::Span => "span",
            Param::OarLength => "oar_length",
        }
    }
}

/// One rower's rigging change from the session's rigging (all in m).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct RiggingChange {
    /// `Δl_in` with the oar length fixed.
    pub inboard_m: f64,
    /// `Δx_foot`, + towards the bow: `u_handle' = u_handle + Δx_foot`.
    pub foot_stretcher_m: f64,
    /// Change of span (sculling) or spread (sweep).
    pub span_m: f64,
    /// Change of oar length with the inboard fixed.
    pub oar_length_m: f64,
}

impl RiggingChange {
    /// No change.
    pub const NONE: RiggingChange = RiggingChange { inboard_m: 0.0, foot_stretcher_m: 0.0, span_m: 0.0, oar_length_m: 0.0 };

    /// Sets one parameter's change.
    pub fn set(&mut self, param: Param, value_m: f64) {
        match param {
            Param::Inboard => self.inboard_m = value_m,
            Param::FootStretcher => self.foot_stretcher_m = value_m,
            Param::Span => self.span_m = value_m,
            Param::OarLength => self.oar_length_m = value_m,
        }
    }

    /// One parameter's change.
    pub fn get(&self, param: Param) -> f64 {
        match param {
            Param::Inboard => self.inboard_m,
            Param::FootStretcher => self.foot_stretcher_m,
            Param::Span => self.span_m,
            Param::OarLength => self.oar_length_m,
        }
    }
}

/// Limits of the validity checks (thesis appendix C, MODEL.md §7).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Limits {
    /// Hull width at the riggers (m); `None`: the boat's `width_m`, else 0.40 m.
    pub hull_width_m: Option<f64>,
    /// Largest allowed overlap of a sculler's handles `2·l_in − span` (m).
    pub max_handle_overlap_m: f64,
    /// How far the feet sit sternward of the pin line at the session's rigging (m):
    /// a shift towards the bow larger than this puts the stretcher behind its gate.
    pub stretcher_stern_of_pin_m: f64,
    /// How much neighbouring rowers' spaces may close (`Δx_stern − Δx_bow`) (m).
    pub rower_clearance_m: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits { hull_width_m: None, max_handle_overlap_m: 0.30, stretcher_stern_of_pin_m: 0.40, rower_clearance_m: 0.15 }
    }
}

/// Options of the rigging model.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RiggingOptions {
    /// Use the thesis' literal (5.3): `F_handle,X·cos θ'` in place of
    /// `F_handle,v'` (drops the handle's y-force; even the unchanged rigging
    /// then comes out ~0.15 m/s slower than the baseline). For comparison only.
    pub thesis_5_3: bool,
    /// Limits of the validity checks.
    pub limits: Limits,
}

/// One rower's result under a rigging change.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowerOutcome {
    /// Seat.
    pub seat: usize,
    /// New angle `θ'` (rad), `M` samples.
    pub angle_rad: Vec<f64>,
    /// Her total blade force along the hull `ΣF_blade'·cos θ'` over her oars (N).
    pub blade_x_n: Vec<f64>,
    /// Her handle power `P' = l_in*'·F_handle,v'·θ̇'` over her oars (W).
    pub handle_power_w: Vec<f64>,
    /// Handle work per stroke `W' = ∫P' dt` (J).
    pub work_j: f64,
    /// Peak handle power (W).
    pub peak_power_w: f64,
    /// New catch angle `min θ'` (rad).
    pub catch_rad: f64,
    /// New finish angle `max θ'` (rad).
    pub finish_rad: f64,
}

/// The crew's result under a rigging change.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Outcome {
    /// Boat acceleration `ẍ_b'` (m/s²), `M` samples.
    pub boat_accel: Vec<f64>,
    /// Boat velocity `v' = v_init + ∫ẍ_b'` (m/s), `M + 1` samples.
    pub boat_velocity: Vec<f64>,
    /// Mean of `v'` over the stroke (`M` samples) (m/s).
    pub mean_speed_mps: f64,
    /// Per rower, bow first.
    pub rowers: Vec<RowerOutcome>,
}

/// Scalars of one rower under one change: what a sweep needs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RowerSummary {
    /// Her contribution to the mean speed, `w·ΣF_blade,X'/m_sys*` (m/s).
    pub speed_contribution_mps: f64,
    /// Handle work per stroke (J).
    pub work_j: f64,
    /// Peak handle power (W).
    pub peak_power_w: f64,
    /// Catch angle (rad).
    pub catch_rad: f64,
    /// Finish angle (rad).
    pub finish_rad: f64,
}

/// What stays fixed of one rower (MODEL.md §7).
#[derive(Debug, Clone)]
struct RowerBase {
    seat: usize,
    oars: f64,
    sweep: bool,
    length_m: f64,
    inboard_m: f64,
    span_m: f64,
    /// One oar's `F_handle,X`, `F_handle,Y` (boat frame).
    handle_x: Vec<f64>,
    handle_y: Vec<f64>,
    /// `u_handle = l_in*·sin θ` of the filtered angle (m).
    handle_position_m: Vec<f64>,
}

/// The force-constrained rigging model on one calibrated baseline.
#[derive(Debug, Clone)]
pub struct RiggingModel {
    rowers: Vec<RowerBase>,
    handle_center_m: f64,
    blade_center_m: f64,
    oar_mass_kg: f64,
    hull_width_m: f64,
    /// `−F_drag − F_air − Σ m_r*·ü_r` (N), `M` samples.
    fixed_n: Vec<f64>,
    system_star_kg: f64,
    dt: f64,
    v_init: f64,
    /// `mean_k (∫ẍ)_k = Σ_j weights_j·ẍ_j` over the `M` samples of a stroke.
    mean_weights: Vec<f64>,
    fixed_mean_speed_mps: f64,
    baseline_mean_speed_mps: f64,
    baseline_boat_accel: Vec<f64>,
    options: RiggingOptions,
}

impl RiggingModel {
    /// The model on `model`'s baseline with the foot-force `correction`
    /// (the calibrated `m_sys` model, `forces` rower motion, measured variant).
    pub fn new(model: &CrewModel, correction: &FootCorrection) -> Result<RiggingModel, RiggingError> {
        RiggingModel::with_options(model, correction, RiggingOptions::default())
    }

    /// As [`RiggingModel::new`] with options.
    pub fn with_options(model: &CrewModel, correction: &FootCorrection, options: RiggingOptions) -> Result<RiggingModel, RiggingError> {
        let m = model.samples();
        if m < 3 || model.rowers.len() != model.crew.rowers.len() {
            return Err(RiggingError::Model(format!("the averaged stroke has {m} samples and {} rowers' kinetics", model.rowers.len())));
        }
        let baseline = model.evaluate(correction, Variant::Measured)?;
        let dt = model.dt_s();
        let masses = &model.masses;
        // The fixed part of (4.18): everything but the blade forces.
        let mut fixed_n: Vec<f64> = model.drag_n.iter().map(|d| -d).collect();
        for i in 0..model.rowers.len() {
            for (f, a) in fixed_n.iter_mut().zip(model.air_drag_n(i)) {
                *f -= a;
            }
            for (f, a) in fixed_n.iter_mut().zip(&baseline.motions[i].accel_mps2) {
                *f -= masses.rower_star_kg[i] * a;
            }
        }
        let rowers = model
            .crew
            .rowers
            .iter()
            .zip(&model.rowers)
            .map(|(r, k)| RowerBase {
                seat: r.seat,
                oars: k.oars as f64,
                sweep: r.side.is_some(),
                length_m: model.crew.oar_length_m(r),
                inboard_m: r.rigging.inboard_m,
                span_m: r.rigging.span_m,
                handle_x: k.per_oar.iter().map(|f| f.handle_x).collect(),
                handle_y: k
                    .per_oar
                    .iter()
                    .zip(&k.angle_rad)
                    .map(|(f, th)| f.handle_perpendicular * th.sin() + f.handle_along * th.cos())
                    .collect(),
                handle_position_m: k.handle_position_m.clone(),
            })
            .collect();
        let v_init = model.boat_speed_mps.first().copied().unwrap_or(model.constants.v_avg);
        let mean_weights = mean_integral_weights(m, dt);
        let system_star_kg = masses.system_star_kg;
        let fixed_mean_speed_mps = v_init + dot(&mean_weights, &fixed_n) / system_star_kg;
        let velocity = model.boat_velocity(&baseline.boat_accel);
        let baseline_mean_speed_mps = velocity[..m].iter().sum::<f64>() / m as f64;
        let hull_width_m = options.limits.hull_width_m.or(model.crew.boat.width_m).unwrap_or(0.40);
        let out = RiggingModel {
            rowers,
            handle_center_m: model.crew.oar.handle_center_m,
            blade_center_m: model.crew.oar.blade_center_m,
            oar_mass_kg: model.crew.oar.mass_kg,
            hull_width_m,
            fixed_n,
            system_star_kg,
            dt,
            v_init,
            mean_weights,
            fixed_mean_speed_mps,
            baseline_mean_speed_mps,
            baseline_boat_accel: baseline.boat_accel,
            options,
        };
        Ok(out)
    }

    /// Number of rowers.
    pub fn rowers(&self) -> usize {
        self.rowers.len()
    }

    /// Seat numbers, bow first.
    pub fn seats(&self) -> Vec<usize> {
        self.rowers.iter().map(|r| r.seat).collect()
    }

    /// Samples per stroke `M`.
    pub fn samples(&self) -> usize {
        self.fixed_n.len()
    }

    /// The options in use.
    pub fn options(&self) -> &RiggingOptions {
        &self.options
    }

    /// The calibrated baseline's `m_sys` boat acceleration (m/s²).
    pub fn baseline_boat_accel(&self) -> &[f64] {
        &self.baseline_boat_accel
    }

    /// The calibrated baseline's mean speed (m/s).
    pub fn baseline_mean_speed_mps(&self) -> f64 {
        self.baseline_mean_speed_mps
    }

    /// The part of the mean speed that no rigging change touches:
    /// `v_init + w·(−F_drag − F_air − Σm_r*·ü_r)/m_sys*` (m/s). A
    /// configuration's mean speed is this plus every rower's
    /// [`RowerSummary::speed_contribution_mps`].
    pub fn fixed_mean_speed_mps(&self) -> f64 {
        self.fixed_mean_speed_mps
    }

    /// The oar of rower index `i` under `change`.
    fn geometry(&self, i: usize, change: &RiggingChange) -> OarGeometry {
        let r = &self.rowers[i];
        OarGeometry::new(
            r.length_m + change.oar_length_m,
            r.inboard_m + change.inboard_m,
            self.handle_center_m,
            self.blade_center_m,
            self.oar_mass_kg,
        )
    }

    /// The validity checks of one rower's change (thesis appendix C).
    pub fn validate_rower(&self, i: usize, change: &RiggingChange) -> Result<(), Infeasible> {
        let r = &self.rowers[i];
        let limits = &self.options.limits;
        let bad = |parameter: &str, value: f64, limit: String| Infeasible::Invalid {
            seat: r.seat,
            parameter: parameter.to_owned(),
            value,
            limit,
        };
        for p in Param::ALL {
            let v = change.get(p);
            if !v.is_finite() {
                return Err(bad(p.column(), v, "must be a finite change".to_owned()));
            }
        }
        let length = r.length_m + change.oar_length_m;
        let inboard = r.inboard_m + change.inboard_m;
        let span = r.span_m + change.span_m;
        let span_name = if r.sweep { "spread" } else { "span" };
        if inboard - self.handle_center_m <= 0.0 {
            return Err(bad("inboard", inboard, format!("must exceed the handle centre offset {} m", self.handle_center_m)));
        }
        if length <= inboard {
            return Err(bad("inboard", inboard, format!("must be shorter than the oar ({length} m)")));
        }
        if length - inboard - self.blade_center_m <= 0.0 {
            return Err(bad(
                "oar_length",
                length,
                format!("leaves an outboard shorter than the blade centre offset {} m", self.blade_center_m),
            ));
        }
        // Span, or twice the spread for a sweep rower.
        let width = if r.sweep { 2.0 * span } else { span };
        let width_name = if r.sweep { "2·spread" } else { "span" };
        if width < self.hull_width_m {
            return Err(bad(width_name, width, format!("must not be smaller than the hull width {} m", self.hull_width_m)));
        }
        if width < inboard {
            return Err(bad(width_name, width, format!("must not be smaller than the inboard {inboard} m")));
        }
        if !r.sweep {
            let overlap = 2.0 * inboard - span;
            if overlap > limits.max_handle_overlap_m {
                return Err(bad("handle overlap 2·inboard − span", overlap, format!("must not exceed {} m", limits.max_handle_overlap_m)));
            }
        }
        if span <= 0.0 {
            return Err(bad(span_name, span, "must be > 0".to_owned()));
        }
        if change.foot_stretcher_m > limits.stretcher_stern_of_pin_m {
            return Err(bad(
                "foot_stretcher",
                change.foot_stretcher_m,
                format!("moves the stretcher behind its own gate (it sits {} m sternward of the pin)", limits.stretcher_stern_of_pin_m),
            ));
        }
        Ok(())
    }

    /// The check between neighbouring rowers: their spaces must not overlap.
    pub fn validate_neighbours(&self, changes: &[RiggingChange]) -> Result<(), Infeasible> {
        for i in 1..self.rowers.len().min(changes.len()) {
            self.validate_pair(i - 1, changes[i - 1].foot_stretcher_m, changes[i].foot_stretcher_m)?;
        }
        Ok(())
    }

    pub(crate) fn validate_pair(&self, bow: usize, bow_shift: f64, stern_shift: f64) -> Result<(), Infeasible> {
        // Seat `bow+1` sits sternward of seat `bow`; its space closes on the
        // bow rower's when it moves towards the bow or hers moves sternward.
        let closing = stern_shift - bow_shift;
        let limit = self.options.limits.rower_clearance_m;
        if closing > limit {
            return Err(Infeasible::SpacesOverlap {
                bow_seat: self.rowers[bow].seat,
                stern_seat: self.rowers[bow + 1].seat,
                bow_shift_m: bow_shift,
                stern_shift_m: stern_shift,
                closing_m: closing,
                limit_m: limit,
            });
        }
        Ok(())
    }

    /// Rower index `i` under `change`: her new angle, blade x-force, power, work.
    pub fn rower_outcome(&self, i: usize, change: &RiggingChange) -> Result<RowerOutcome, Infeasible> {
        self.validate_rower(i, change)?;
        let r = &self.rowers[i];
        let g = self.geometry(i, change);
        let m = self.samples();
        let mut angle = Vec::with_capacity(m);
        for (k, u) in r.handle_position_m.iter().enumerate() {
            let ratio = (u + change.foot_stretcher_m) / g.inboard_star_m;
            if !(ratio.abs() <= 1.0) {
                return Err(Infeasible::HandleOutOfReach { seat: r.seat, sample: k, time_s: k as f64 * self.dt, ratio: ratio.abs() });
            }
            angle.push(ratio.asin()); // (5.4)
        }
        // The same periodic differences as the baseline used.
        let velocity = periodic_derivative(&angle, self.dt);
        let accel = periodic_second_derivative(&angle, self.dt);
        let mut blade_x_n = Vec::with_capacity(m);
        let mut power = Vec::with_capacity(m);
        for k in 0..m {
            let (sin, cos) = angle[k].sin_cos();
            let perpendicular = if self.options.thesis_5_3 { r.handle_x[k] * cos } else { r.handle_x[k] * cos + r.handle_y[k] * sin };
            let blade = (perpendicular * g.inboard_star_m - g.inertia_kgm2 * accel[k]) / g.outboard_star_m;
            blade_x_n.push(r.oars * blade * cos);
            power.push(r.oars * g.inboard_star_m * perpendicular * velocity[k]);
            // (5.1)
        }
        let work_j = periodic_cumulative_trapezoid(&power, self.dt).last().copied().unwrap_or(0.0); // (5.2)
        let peak_power_w = power.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let catch_rad = angle.iter().copied().fold(f64::INFINITY, f64::min);
        let finish_rad = angle.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Ok(RowerOutcome { seat: r.seat, angle_rad: angle, blade_x_n, handle_power_w: power, work_j, peak_power_w, catch_rad, finish_rad })
    }

    /// The scalars of rower index `i` under `change` (what a sweep combines).
    pub fn rower_summary(&self, i: usize, change: &RiggingChange) -> Result<RowerSummary, Infeasible> {
        let o = self.rower_outcome(i, change)?;
        Ok(RowerSummary {
            speed_contribution_mps: dot(&self.mean_weights, &o.blade_x_n) / self.system_star_kg,
            work_j: o.work_j,
            peak_power_w: o.peak_power_w,
            catch_rad: o.catch_rad,
            finish_rad: o.finish_rad,
        })
    }

    /// The whole crew under `changes` (one per rower, bow first; missing = no change).
    pub fn evaluate(&self, changes: &[RiggingChange]) -> Result<Outcome, Infeasible> {
        let change = |i: usize| changes.get(i).copied().unwrap_or_default();
        let mut all = Vec::with_capacity(self.rowers.len());
        for i in 0..self.rowers.len() {
            all.push(change(i));
        }
        let rowers = (0..self.rowers.len()).map(|i| self.rower_outcome(i, &all[i])).collect::<Result<Vec<_>, _>>()?;
        self.validate_neighbours(&all)?;
        let boat_accel: Vec<f64> = (0..self.samples())
            .map(|k| {
                let blade: f64 = rowers.iter().map(|r| r.blade_x_n[k]).sum();
                (blade + self.fixed_n[k]) / self.system_star_kg // (4.18)
            })
            .collect();
        let boat_velocity: Vec<f64> = periodic_cumulative_trapezoid(&boat_accel, self.dt).into_iter().map(|v| v + self.v_init).collect();
        let m = self.samples();
        let mean_speed_mps = boat_velocity[..m].iter().sum::<f64>() / m as f64;
        Ok(Outcome { boat_accel, boat_velocity, mean_speed_mps, rowers })
    }
}

/// Weights `w` with `mean_{k<M} C_k = w·x` where `C` is the periodic
/// cumulative trapezoid of `x` (its first `M` samples).
fn mean_integral_weights(m: usize, dt: f64) -> Vec<f64> {
    // C_k = dt·Σ_{j<k} (x_j + x_{j+1})/2, k = 0..M−1.
    let mut w = vec![0.0; m];
    let scale = dt / 2.0 / m as f64;
    for j in 0..m.saturating_sub(1) {
        // Pair (j, j+1) enters C_k for every k in j+1..M: (M − 1 − j) times.
        let times = (m - 1 - j) as f64;
        w[j] += scale * times;
        w[j + 1] += scale * times;
    }
    w
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
