//! The `kinematic` rower-motion method: the rower's centre of mass as a
//! fitted function of her handle path (docs/model.md §5; beyond
//! the thesis, whose `handle` method is one member of the family).
//!
//! With `h(t)` her handle path from the catch (`l_in*·sin θ`, docs/model.md §3),
//! `R` its travel and `s = h/R ∈ [0, 1]` the share of it covered,
//!
//! ```text
//! u_r(t) = share·h(t) + R·(early·3s(1−s)² + late·3s²(1−s)) − arms·w(t)
//! ```
//!
//! * `share`: how far her centre of mass follows the handle (legs, trunk
//!   and arms together; about 0.3–0.7 for real rowers, 1 in the `handle` method);
//! * `early`, `late`: the cubic Bernstein terms that bend the relation in
//!   the first and second half of the handle travel (the legs lead the body
//!   early in the drive, the body leads late), zero at the catch and finish;
//! * `arms`: the arm bend of the back-arms window (docs/model.md §5, thesis A.6):
//!   `w = (1 − cos 2πf)/2` across the window where `θ > 0`, widened by
//!   `window_s` at each end (`f` runs 0→1 across it), 0 elsewhere: the handle
//!   comes in to the body at the finish and goes out first in the recovery;
//! * `window_s`: that widening (the back-arms timing).
//!
//! The thesis' `handle` method is `share = 1, early = late = 0, arms = l_arms,
//! window_s = 0.15 s` (a test). Like it, the position is low-passed at 3 Hz
//! (periodically) and its derivatives are periodic differences, so the
//! return error is 0 by construction. For a fixed `window_s` the motion is
//! linear in the four amplitudes, so the boat acceleration of (4.18) is
//! affine in them: `rowdyn-calibration` fits them by bounded least squares
//! (clarabel) over a grid of windows, shared by the crew or per rower, and
//! cross-validates the fit.

use serde::{Deserialize, Serialize};

use rowdyn_signal::{Butterworth, FilterKind};

use crate::{motion::periodic_lowpass_with, DynamicsError, RowerMotion};

/// Cut-off of the low-pass applied to the kinematic centre of mass (Hz),
/// as in the thesis' `handle` method (A.6).
pub const KINEMATIC_LOWPASS_HZ: f64 = 3.0;

/// Names of the four amplitudes, in the order of [`KinematicShape::to_array`].
pub const KINEMATIC_PARAMETERS: [&str; 4] = ["share", "early", "late", "arms_m"];

/// One rower's amplitudes of the kinematic centre of mass (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct KinematicShape {
    /// How far the centre of mass follows the handle (dimensionless).
    pub share: f64,
    /// Early-travel bend, times the handle travel (dimensionless).
    pub early: f64,
    /// Late-travel bend, times the handle travel (dimensionless).
    pub late: f64,
    /// Arm bend over the back-arms window (m).
    pub arms_m: f64,
}

impl KinematicShape {
    /// The amplitudes in the order of [`KINEMATIC_PARAMETERS`].
    pub fn to_array(self) -> [f64; 4] {
        [self.share, self.early, self.late, self.arms_m]
    }

    /// From amplitudes in the order of [`KINEMATIC_PARAMETERS`].
    pub fn from_array(a: [f64; 4]) -> KinematicShape {
        KinematicShape { share: a[0], early: a[1], late: a[2], arms_m: a[3] }
    }

    /// The thesis' `handle` method (docs/model.md §5) as a member of the family.
    pub fn thesis_handle(arms_m: f64) -> KinematicShape {
        KinematicShape { share: 1.0, early: 0.0, late: 0.0, arms_m }
    }
}

/// How the kinematic fit solves its bounded least-squares programs
/// (docs/model.md §6.3). Both find the same optimum, to clarabel's tolerance.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum KinematicSolver {
    /// clarabel's interior-point method (default): what `analyze --json`
    /// reports, with its iteration count.
    #[default]
    Clarabel,
    /// An exact active-set method warm-started from the previous window,
    /// clarabel where it gives up (rank-deficient columns): the text
    /// summary, which shows the fit but not the solver's iterations.
    ActiveSet,
}

/// The widening of the back-arms window in the thesis' `handle` method (s).
pub const THESIS_WINDOW_S: f64 = 0.15;

/// The kinematic model of a crew: one back-arms timing and every rower's amplitudes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KinematicParameters {
    /// Widening of the back-arms window at each end (s).
    pub window_s: f64,
    /// Amplitudes per rower, bow first.
    pub rowers: Vec<KinematicShape>,
}

/// One fold of the cross-validation: fitted on some strokes, scored on the others.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KinematicFold {
    /// Kept strokes the fold was fitted on.
    pub fit_strokes: usize,
    /// Kept strokes it was scored on.
    pub score_strokes: usize,
    /// `m_sys` RMSE on the scored strokes' averaged stroke (m/s²).
    pub rmse_mps2: f64,
    /// Skill there, `1 − RMSE/SD`.
    pub skill: Option<f64>,
}

/// How the kinematic model was fitted and how well it predicts (filled by
/// `rowdyn-calibration`, carried by the model into the analysis).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KinematicReport {
    /// `crew` (one set of amplitudes for every rower) or `per_rower`.
    pub sharing: String,
    /// In-sample `m_sys` skill on the strokes it was fitted on.
    pub in_sample_skill: Option<f64>,
    /// Cross-validated skill: the mean of the folds' skills, each fitted on
    /// half of the kept strokes (every other stroke) and scored on the other half.
    pub cross_validated_skill: Option<f64>,
    /// The folds.
    pub folds: Vec<KinematicFold>,
    /// Why there is no cross-validation (too few strokes), if so.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cross_validation_skipped: Option<String>,
    /// Parameters that ended on a bound, e.g. `seat 3 arms_m`.
    pub on_bounds: Vec<String>,
    /// Windows tried (s).
    pub windows_tried_s: Vec<f64>,
    /// The solver (clarabel) and its iterations over all programs.
    pub solver: String,
}

/// A fitted kinematic model: the parameters and the report of the fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KinematicModel {
    /// The parameters.
    pub parameters: KinematicParameters,
    /// How they were found.
    pub report: KinematicReport,
}

impl KinematicParameters {
    /// The amplitudes of the rower at `rower` (index) of a crew of `crew_rowers`.
    ///
    /// # Errors
    /// Parameters for another crew.
    pub(crate) fn shape_of(&self, rower: usize, crew_rowers: usize) -> Result<KinematicShape, DynamicsError> {
        self.rowers.get(rower).copied().ok_or_else(|| DynamicsError::InvalidValue {
            context: "kinematic rower model".to_owned(),
            field: "rowers".to_owned(),
            value: format!("{} rowers", self.rowers.len()),
            limit: format!("needs one shape per rower of the crew's {crew_rowers}"),
        })
    }
}

/// A rower's kinematic basis, with what does not depend on the back-arms
/// window computed once: the handle path and the two Bernstein bends,
/// low-passed (module docs). The fit tries several windows on the same
/// stroke, so only the arm bend is built again for each
/// ([`KinematicBasis::arms`]).
#[derive(Debug, Clone)]
pub struct KinematicBasis {
    /// The motions for unit `share`, `early` and `late`.
    handle: [RowerMotion; 3],
    angle_rad: Vec<f64>,
    dt: f64,
    samples: usize,
    lowpass: Butterworth,
}

impl KinematicBasis {
    /// The basis of a rower with handle path `handle_position_m` and gate
    /// angle `angle_rad` (`samples` samples `dt` apart).
    ///
    /// # Errors
    /// A low-pass that cannot be designed at this sample rate.
    pub(crate) fn new(handle_position_m: &[f64], angle_rad: &[f64], dt: f64, samples: usize) -> Result<KinematicBasis, DynamicsError> {
        let h0 = handle_position_m.first().copied().unwrap_or(0.0);
        let path: Vec<f64> = handle_position_m.iter().map(|u| u - h0).collect();
        let (lo, hi) = path.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| (lo.min(*v), hi.max(*v)));
        let travel = (hi - lo).max(0.0);
        let s: Vec<f64> = path.iter().map(|h| if travel > 0.0 { ((h - lo) / travel).clamp(0.0, 1.0) } else { 0.0 }).collect();
        let early: Vec<f64> = s.iter().map(|s| travel * 3.0 * s * (1.0 - s) * (1.0 - s)).collect();
        let late: Vec<f64> = s.iter().map(|s| travel * 3.0 * s * s * (1.0 - s)).collect();
        let lowpass = Butterworth::design(4, KINEMATIC_LOWPASS_HZ, 1.0 / dt, FilterKind::LowPass)?;
        let motion = |x: &[f64]| -> Result<RowerMotion, DynamicsError> {
            Ok(RowerMotion::from_periodic_position(&periodic_lowpass_with(&lowpass, x)?, dt))
        };
        let handle = [motion(&path)?, motion(&early)?, motion(&late)?];
        Ok(KinematicBasis { handle, angle_rad: angle_rad.to_vec(), dt, samples, lowpass })
    }

    /// The motion for a unit `arms_m` with the back-arms widening `window_s`, low-passed.
    ///
    /// # Errors
    /// A signal too short to filter.
    pub fn arms(&self, window_s: f64) -> Result<RowerMotion, DynamicsError> {
        let bend: Vec<f64> = back_arms_window(&self.angle_rad, self.dt, window_s, self.samples).iter().map(|w| -w).collect();
        Ok(RowerMotion::from_periodic_position(&periodic_lowpass_with(&self.lowpass, &bend)?, self.dt))
    }

    /// Everything [`KinematicBasis::arms`] depends on for `window_s`: two
    /// bases (of one stroke or of two) with equal keys give the same arm
    /// motion, number for number, so that a fit can build it once.
    pub fn arms_key(&self, window_s: f64) -> ArmsKey {
        let (span, widen) = back_arms_span(&self.angle_rad, self.dt, window_s, self.samples);
        ArmsKey { span, widen, samples: self.samples, dt: self.dt, lowpass: self.lowpass.clone() }
    }

    /// The four basis motions in the order of [`KINEMATIC_PARAMETERS`], with
    /// `arms` from [`KinematicBasis::arms`].
    pub fn columns<'a>(&'a self, arms: &'a RowerMotion) -> [&'a RowerMotion; 4] {
        [&self.handle[0], &self.handle[1], &self.handle[2], arms]
    }

    /// The motion of `shape` on this basis with the arm bend `arms`, as
    /// [`crate::CrewModel::kinematic_motion_with`] gives it.
    pub fn motion(&self, shape: KinematicShape, arms: &RowerMotion) -> RowerMotion {
        let a = shape.to_array();
        let [b0, b1, b2, b3] = self.columns(arms);
        RowerMotion::combine(&[(a[0], b0), (a[1], b1), (a[2], b2), (a[3], b3)])
    }
}

/// The four basis motions of a rower with handle path `handle_position_m`
/// and gate angle `angle_rad` (`samples` samples `dt` apart) for the
/// back-arms widening `window_s`: the motion for a unit value of each
/// amplitude of [`KINEMATIC_PARAMETERS`] (module docs), low-passed.
///
/// # Errors
/// A low-pass that cannot be designed at this sample rate.
pub(crate) fn kinematic_basis(
    handle_position_m: &[f64],
    angle_rad: &[f64],
    dt: f64,
    samples: usize,
    window_s: f64,
) -> Result<[RowerMotion; 4], DynamicsError> {
    let basis = KinematicBasis::new(handle_position_m, angle_rad, dt, samples)?;
    let arms = basis.arms(window_s)?;
    let [path, early, late] = basis.handle;
    Ok([path, early, late, arms])
}

/// What the arm motion of [`KinematicBasis::arms`] depends on (see
/// [`KinematicBasis::arms_key`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ArmsKey {
    /// The first and last sample with `θ > 0`, if any.
    span: Option<(usize, usize)>,
    /// The window's widening in samples.
    widen: isize,
    samples: usize,
    dt: f64,
    lowpass: Butterworth,
}

/// The first and last of the `m` samples with `θ > 0` (`None`: none is),
/// and the widening `window_s` in samples: all [`back_arms_window`] reads.
fn back_arms_span(angle_rad: &[f64], dt: f64, window_s: f64, m: usize) -> (Option<(usize, usize)>, isize) {
    let widen = (window_s / dt).round() as isize;
    let mut positive = (0..m).filter(|k| angle_rad[*k] > 0.0);
    let first = positive.next();
    let span = first.map(|first| (first, positive.next_back().unwrap_or(first)));
    (span, widen)
}

/// `w(t)` of the module docs: `(1 − cos 2πf)/2` across the samples where
/// `θ > 0`, widened by `window_s` at each end, 0 elsewhere; all 0 when the
/// oar never passes the perpendicular.
fn back_arms_window(angle_rad: &[f64], dt: f64, window_s: f64, m: usize) -> Vec<f64> {
    let (span, widen) = back_arms_span(angle_rad, dt, window_s, m);
    let mut w = vec![0.0; m];
    if let Some((first, last)) = &span {
        let start = *first as isize - widen;
        let end = *last as isize + widen;
        let span = (end - start).max(1) as f64;
        for (k, v) in w.iter_mut().enumerate() {
            let k = k as isize;
            if k >= start && k <= end {
                let f = (k - start) as f64 / span;
                *v = (1.0 - (2.0 * std::f64::consts::PI * f).cos()) / 2.0;
            }
        }
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Bases whose angles cross the perpendicular at the same samples have
    /// one arm motion per window (what a fit builds once, `ArmsKey`); a
    /// crossing one sample later, or another window, is another key.
    #[test]
    fn equal_arms_keys_give_the_same_arm_motion() {
        let (m, dt) = (88, 0.02);
        let handle: Vec<f64> = (0..m).map(|k| (2.0 * std::f64::consts::PI * k as f64 / m as f64).sin()).collect();
        let angle_at = |scale: f64, from: usize| -> Vec<f64> {
            (0..m).map(|k| if (from..60).contains(&k) { scale * (1.0 + k as f64 / 100.0) } else { -0.4 }).collect()
        };
        let basis = |angle: &[f64]| KinematicBasis::new(&handle, angle, dt, m).expect("basis");
        let (one, other, later) = (basis(&angle_at(0.3, 40)), basis(&angle_at(0.7, 40)), basis(&angle_at(0.3, 41)));
        for window in [0.0, 0.05, 0.1] {
            assert_eq!(one.arms_key(window), other.arms_key(window));
            assert_eq!(one.arms(window).expect("arms"), other.arms(window).expect("arms"));
            assert_ne!(one.arms_key(window), later.arms_key(window));
            assert_ne!(one.arms(window).expect("arms"), later.arms(window).expect("arms"));
        }
        assert_ne!(one.arms_key(0.0), one.arms_key(0.05));
        let still = basis(&vec![-0.4; m]);
        assert_eq!(still.arms_key(0.1), basis(&vec![-0.2; m]).arms_key(0.1));
    }

    #[test]
    fn the_window_rises_to_one_and_falls_back() {
        let m = 100;
        let angle: Vec<f64> = (0..m).map(|k| if (40..60).contains(&k) { 0.3 } else { -0.3 }).collect();
        let w = back_arms_window(&angle, 0.02, 0.1, m);
        // Widened by 5 samples: 35..=64, peak at its middle.
        assert!(w[34].abs() < 1e-15 && w[35].abs() < 1e-15 && w[65].abs() < 1e-15);
        assert!((w[50] - 0.5 * (1.0 - (2.0 * std::f64::consts::PI * 15.0 / 29.0).cos())).abs() < 1e-12);
        assert!(w.iter().all(|v| (0.0..=1.0).contains(v)));
        assert!(back_arms_window(&[-0.1; 10], 0.02, 0.1, 10).iter().all(|v| v.abs() < 1e-300));
    }
}
