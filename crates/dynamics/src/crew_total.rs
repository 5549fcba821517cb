//! The `crew` rower-motion method: the crew's total motion from the boat
//! (docs/model.md §5; beyond the thesis).
//!
//! A crew with gate sensors and a boat accelerometer only has no foot or
//! seat channel to give each rower's motion. The system equation (4.18),
//! `m_sys*·ẍ_b = ΣF_blade,X − F_drag − F_air − Σ m_r*·ü_r` (docs/model.md §5),
//! solved for the crew instead of the boat, gives the crew's **total**
//! motion from the measured boat acceleration and the blade forces:
//!
//! ```text
//! Σ m_r*·ü_r = ΣF_blade,X − F_drag − F_air − m_sys*·ẍ_b,meas
//! U(t)       = Σ m_r*·u_r / Σ m_r*      integrated twice from rest at the catch (docs/model.md §0)
//! ```
//!
//! The crew's centre of mass must come back each stroke: its **return
//! error** `U(T)` checks the data (the drag, `v_avg`, the masses, the
//! accelerometer's bias). It is affine in `C1` and quadratic in `v_avg`, so
//! the drag coefficient or the mean speed that would close it are reported
//! too ([`CrewTotal::closing_drag_c1`], [`CrewTotal::closing_v_avg_mps`]),
//! and the analysis checks it against the bound its inputs' uncertainties
//! allow ([`CrewTotal::return_check`], `crew_return.rs`).
//!
//! **Split into rowers** (so that every per-rower table has a line): each
//! rower follows her own handle path `h_r(t) = u_h,r(t) − u_h,r(catch)` at
//! the crew's share `α` (the least-squares fit of `m_r*`-weighted handle
//! paths to the crew total, `Σ_k (X_k − α·Σ_r m_r*·h_r,k)²` minimal, with
//! `X = Σ m_r*·u_r`), and what the handle paths do not explain is shared in
//! proportion to each rower's handle travel `R_r = max h_r − min h_r`:
//!
//! ```text
//! u_r = α·h_r + (X − α·Σ_j m_j*·h_j) · R_r / Σ_j m_j*·R_j
//! ```
//!
//! so that `Σ m_r*·u_r = X` exactly (a test), and with it the `m_sys` boat
//! acceleration of the split reproduces the measured one: the split is what
//! lets a rigging sweep run on a gate-only crew, with the boat equation
//! closed by the crew's measured motion.

use serde::Serialize;

use crate::{CrewModel, CrewReturnCheck, RowerMotion};

/// The crew's total motion from the boat (the `crew` method).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CrewTotal {
    /// `Σ m_r*` (kg).
    pub rowers_star_kg: f64,
    /// `Σ m_r*·ü_r = ΣF_blade,X − F_drag − F_air − m_sys*·ẍ_b` (N), `M` samples.
    #[serde(skip)]
    pub force_n: Vec<f64>,
    /// The crew's centre of mass relative to the boat, `U = Σ m_r*·u_r / Σ m_r*`.
    #[serde(skip)]
    pub motion: RowerMotion,
    /// `U(T)` (m): the crew's return error.
    pub return_error_m: f64,
    /// `U̇(T)` (m/s): the crew's speed relative to the boat at the next catch.
    pub return_velocity_mps: f64,
    /// The hull drag coefficient that would make `U(T) = 0` with the other
    /// constants kept (N·s²/m²); `None` when no positive one does.
    pub closing_drag_c1: Option<f64>,
    /// The `v_avg` that would make `U(T) = 0` with `C1` kept (m/s); `None`
    /// when no positive one does.
    pub closing_v_avg_mps: Option<f64>,
    /// The crew's share `α` of the handle paths in the split (dimensionless).
    pub handle_share: f64,
    /// The model's `C1` the motion was computed with (N·s²/m²).
    pub drag_c1: f64,
    /// The model's `v_avg` (m/s).
    pub v_avg_mps: f64,
    /// The return error against its bound (`crew_return.rs`, docs/model.md
    /// §9): set by the analysis, `None` for a total computed for a baseline.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub return_check: Option<CrewReturnCheck>,
}

impl CrewTotal {
    /// One line: the return error within its bound, or the finding with
    /// its causes ranked; without a check, the error and what would close it.
    pub fn describe(&self) -> String {
        if let Some(check) = &self.return_check {
            return check.message.clone();
        }
        let (drag_c1, v_avg) = (self.drag_c1, self.v_avg_mps);
        let c1 = self.closing_drag_c1.map_or_else(|| "no positive C1".to_owned(), |c| format!("C1 = {c:.3} N·s²/m² (model {drag_c1:.3})"));
        let v = self.closing_v_avg_mps.map_or_else(|| "no positive v_avg".to_owned(), |v| format!("v_avg = {v:.3} m/s (model {v_avg:.3})"));
        format!(
            "the crew's centre of mass ends the stroke {:+.1} cm from where it started (moving {:+.3} m/s); {c1} or {v} would close it",
            self.return_error_m * 100.0,
            self.return_velocity_mps
        )
    }
}

impl CrewModel {
    /// The `crew` method: the crew's total motion from the measured boat
    /// acceleration (see the module docs in `crew_total.rs`).
    pub fn crew_total(&self) -> CrewTotal {
        self.crew_total_with(self.measured_boat_accel())
    }

    /// [`CrewModel::crew_total`] from another boat acceleration `ẍ_b` (`M`
    /// samples; e.g. the measured one without its mean, for a periodic
    /// rigging baseline). A series of another length is taken as the measured one.
    pub fn crew_total_with(&self, boat_accel: &[f64]) -> CrewTotal {
        let dt = self.dt_s();
        let m = self.samples();
        let blade = self.total_blade_x();
        let air = self.total_air_drag();
        let measured = if boat_accel.len() == m { boat_accel } else { self.measured_boat_accel() };
        let rowers_star_kg: f64 = self.masses.rower_star_kg.iter().sum();
        let system = self.masses.system_star_kg;
        // Σ m_r*·ü_r without the hull drag, and the hull drag alone (4.18).
        let propulsive: Vec<f64> = (0..m).map(|k| blade[k] - air[k] - system * measured[k]).collect();
        let force_n: Vec<f64> = (0..m).map(|k| propulsive[k] - self.drag_n[k]).collect();
        let per_kg = |f: &[f64]| RowerMotion::from_acceleration(f.iter().map(|v| v / rowers_star_kg).collect(), dt);
        let motion = per_kg(&force_n);
        // U(T) = P − C1·Q: P from the drag-free forces, Q from v|v|.
        let end = |f: &[f64]| per_kg(f).return_error_m();
        let p = end(&propulsive);
        let speed = &self.boat_speed_mps;
        let q = end(&speed.iter().map(|v| v * v.abs()).collect::<Vec<_>>());
        let closing_drag_c1 = (q > 0.0).then(|| p / q).filter(|c| c.is_finite() && *c > 0.0);
        // With C1 kept and v_b = v_meas + v: U(T) = P − C1·(Q0 + 2v·Q1 + v²·Q2).
        let v_avg = self.constants.v_avg;
        let v_meas: Vec<f64> = speed.iter().map(|v| v - v_avg).collect();
        let c1 = self.constants.drag_c1;
        let closing_v_avg_mps = crate::speed_estimate::closing_mean_speed(self, &blade, &air, measured, &v_meas, c1);
        let handle_share = self.crew_handle_share(&motion, rowers_star_kg);
        CrewTotal {
            rowers_star_kg,
            return_error_m: motion.return_error_m(),
            return_velocity_mps: motion.velocity_mps.last().copied().unwrap_or(0.0),
            force_n,
            motion,
            closing_drag_c1,
            closing_v_avg_mps,
            handle_share,
            drag_c1: c1,
            v_avg_mps: v_avg,
            return_check: None,
        }
    }

    /// `α` of the split: `X ≈ α·Σ m_r*·h_r` in least squares over the stroke.
    fn crew_handle_share(&self, crew: &RowerMotion, rowers_star_kg: f64) -> f64 {
        let paths = self.handle_paths();
        let (mut xy, mut yy) = (0.0, 0.0);
        for k in 0..self.samples() {
            let weighted: f64 = paths.iter().zip(&self.masses.rower_star_kg).map(|(h, m)| m * h.position_m[k]).sum();
            xy += rowers_star_kg * crew.position_m[k] * weighted;
            yy += weighted * weighted;
        }
        if yy > 0.0 && (xy / yy).is_finite() {
            xy / yy
        } else {
            0.0
        }
    }

    /// Every rower's handle path from her catch, `h_r = u_h,r − u_h,r(0)`,
    /// as a periodic motion (velocities and accelerations by periodic differences).
    pub(crate) fn handle_paths(&self) -> Vec<RowerMotion> {
        self.rowers.iter().map(|r| RowerMotion::from_periodic_position(&r.handle_position_m, self.dt_s())).collect()
    }

    /// The `crew` method split into rowers (module docs): bow first, with
    /// `Σ m_r*·u_r` equal to the crew total at every sample.
    pub fn crew_split(&self) -> Vec<RowerMotion> {
        let total = self.crew_total();
        self.split_crew_total(&total)
    }

    /// [`CrewModel::crew_split`] from the measured boat acceleration less
    /// whatever mean it keeps over the averaged stroke (a bias too small to
    /// remove, the averaging), so that the crew returns and the speed
    /// closes: the periodic baseline a forward simulation needs (the
    /// rigging sweeps' and the blade fit's of a gate-only crew).
    pub fn periodic_crew_split(&self) -> Vec<RowerMotion> {
        let measured = self.measured_boat_accel();
        let mean = measured.iter().sum::<f64>() / measured.len().max(1) as f64;
        let periodic: Vec<f64> = measured.iter().map(|a| a - mean).collect();
        self.split_crew_total(&self.crew_total_with(&periodic))
    }

    /// [`CrewModel::crew_split`] of an already computed total.
    pub fn split_crew_total(&self, total: &CrewTotal) -> Vec<RowerMotion> {
        let paths = self.handle_paths();
        let masses = &self.masses.rower_star_kg;
        let travel: Vec<f64> = self
            .rowers
            .iter()
            .map(|r| {
                let (lo, hi) = r.handle_position_m.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(*v), hi.max(*v)));
                (hi - lo).max(0.0)
            })
            .collect();
        let weighted_travel: f64 = travel.iter().zip(masses).map(|(r, m)| r * m).sum();
        // Without any handle travel, share by mass alone (every R_r the same).
        let shares: Vec<f64> = if weighted_travel > 0.0 {
            travel.iter().map(|r| r / weighted_travel).collect()
        } else {
            vec![1.0 / total.rowers_star_kg; masses.len()]
        };
        let alpha = total.handle_share;
        // The residual X − α·Σ m_j*·h_j as a motion per unit mass of the crew.
        let mut terms: Vec<(f64, &RowerMotion)> = vec![(total.rowers_star_kg, &total.motion)];
        for (h, m) in paths.iter().zip(masses) {
            terms.push((-alpha * m, h));
        }
        let residual = RowerMotion::combine(&terms);
        paths.iter().zip(&shares).map(|(h, share)| RowerMotion::combine(&[(alpha, h), (*share, &residual)])).collect()
    }
}
