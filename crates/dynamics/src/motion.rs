//! A rower's motion relative to the boat, the integrators behind it and
//! the periodic low-pass its methods smooth her centre of mass with
//! (docs/model.md §0, §5).

use rowdyn_signal::{Butterworth, FilterKind};
use serde::Serialize;

use crate::DynamicsError;

/// A rower's relative motion over one closed stroke.
///
/// `position_m` and `velocity_mps` have `M + 1` samples: sample `M` is the
/// end of the stroke (sample 0 of the next), where the return error is read
/// (docs/model.md §0). `accel_mps2` has the stroke's `M` samples.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowerMotion {
    /// `u_r`, relative to the position at the catch (m).
    pub position_m: Vec<f64>,
    /// `u̇_r` (m/s).
    pub velocity_mps: Vec<f64>,
    /// `ü_r` (m/s²).
    pub accel_mps2: Vec<f64>,
}

impl RowerMotion {
    /// The return error `u_r(t_final)` (m): a physical rower ends where she started.
    pub fn return_error_m(&self) -> f64 {
        self.position_m.last().copied().unwrap_or(0.0)
    }

    /// Integrates a relative acceleration twice from rest at the catch,
    /// trapezoidal over the closed period (docs/model.md §0).
    pub fn from_acceleration(accel_mps2: Vec<f64>, dt: f64) -> RowerMotion {
        RowerMotion::with_resistance(&accel_mps2, dt, 0.0, 0.0)
    }

    /// Integrates `ü = a(t) − k_u·u − k_v·u̇` (per unit mass) from rest, the
    /// virtual resistance of docs/model.md §5 as a spring–damper. Each step of the
    /// trapezoidal rule is solved implicitly (a 2×2 linear system), so with
    /// `k_u = k_v = 0` this is exactly the cumulative trapezoid, and the result
    /// stays linear in `a` (which calibration relies on).
    pub fn with_resistance(accel_mps2: &[f64], dt: f64, stiffness_per_kg: f64, damping_per_kg: f64) -> RowerMotion {
        let m = accel_mps2.len();
        let mut position = Vec::with_capacity(m + 1);
        let mut velocity = Vec::with_capacity(m + 1);
        let mut accel = Vec::with_capacity(m);
        let (ku, kv) = (stiffness_per_kg, damping_per_kg);
        let (mut u, mut v) = (0.0, 0.0);
        let mut a_now = accel_mps2.first().copied().unwrap_or(0.0);
        position.push(u);
        velocity.push(v);
        let h = 0.5 * dt;
        for k in 0..m {
            accel.push(a_now);
            let drive_next = accel_mps2[(k + 1) % m];
            // Unknowns v', u' with a' = drive − ku·u' − kv·v':
            //   v' = v + h(a + a'),  u' = u + h(v + v').
            // Substituting u' gives one linear equation in v'.
            let rhs = v + h * (a_now + drive_next - ku * (u + h * v));
            let v_next = rhs / (1.0 + h * kv + h * h * ku);
            let u_next = u + h * (v + v_next);
            a_now = drive_next - ku * u_next - kv * v_next;
            u = u_next;
            v = v_next;
            position.push(u);
            velocity.push(v);
        }
        RowerMotion { position_m: position, velocity_mps: velocity, accel_mps2: accel }
    }

    /// A motion given by its periodic positions (`M` samples, starting at 0):
    /// velocity and acceleration by periodic central differences (docs/model.md §2.6).
    pub fn from_periodic_position(position_m: &[f64], dt: f64) -> RowerMotion {
        let start = position_m.first().copied().unwrap_or(0.0);
        let relative: Vec<f64> = position_m.iter().map(|u| u - start).collect();
        let mut velocity = rowdyn_signal::periodic_derivative(&relative, dt);
        let accel = rowdyn_signal::periodic_second_derivative(&relative, dt);
        let mut position = relative;
        position.push(0.0);
        velocity.push(velocity.first().copied().unwrap_or(0.0));
        RowerMotion { position_m: position, velocity_mps: velocity, accel_mps2: accel }
    }
}

impl RowerMotion {
    /// `Σ c_j·motion_j`, sample by sample (positions, velocities and
    /// accelerations alike): the motions must have the same length.
    pub fn combine(terms: &[(f64, &RowerMotion)]) -> RowerMotion {
        let len = |f: fn(&RowerMotion) -> usize| terms.iter().map(|(_, m)| f(m)).min().unwrap_or(0);
        let sum = |pick: fn(&RowerMotion) -> &Vec<f64>, n: usize| -> Vec<f64> {
            (0..n).map(|k| terms.iter().map(|(c, m)| c * pick(m)[k]).sum()).collect()
        };
        RowerMotion {
            position_m: sum(|m| &m.position_m, len(|m| m.position_m.len())),
            velocity_mps: sum(|m| &m.velocity_mps, len(|m| m.velocity_mps.len())),
            accel_mps2: sum(|m| &m.accel_mps2, len(|m| m.accel_mps2.len())),
        }
    }
}

/// Words for a negative skill: the model predicts the boat worse than its
/// own mean would.
pub const NEGATIVE_SKILL_NOTE: &str = "worse than a constant";

/// Population standard deviation of `x` (0 for fewer than one sample).
pub fn standard_deviation(x: &[f64]) -> f64 {
    if x.is_empty() {
        return 0.0;
    }
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    (x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n).sqrt()
}

/// Skill of a prediction, `1 − RMSE / SD(measured)` (docs/model.md §5, "skill"): 1 is
/// perfect, 0 is no better than predicting the measured mean at every
/// sample, below 0 worse than that constant. `None` when the measurement
/// has no spread to explain.
pub fn skill(rmse_mps2: f64, measured_sd: f64) -> Option<f64> {
    (measured_sd > 0.0 && rmse_mps2.is_finite() && measured_sd.is_finite()).then(|| 1.0 - rmse_mps2 / measured_sd)
}

/// Mean of the first `samples` values of `series` over one stroke (`M`
/// samples; a closed velocity has `M + 1`, its last being the next stroke's
/// first, docs/model.md §0), e.g. the mean boat speed (6.2). 0 for no samples.
pub fn stroke_mean(series: &[f64], samples: usize) -> f64 {
    let m = samples.min(series.len());
    if m == 0 {
        return 0.0;
    }
    series[..m].iter().sum::<f64>() / m as f64
}

/// Root mean square of `a − b` (6.1).
pub fn rmse(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    if n == 0 {
        return 0.0;
    }
    (a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>() / n as f64).sqrt()
}

/// Zero-phase low-pass of one period of a periodic signal: three periods
/// side by side are filtered and the middle one is kept, so the stroke's
/// ends see their true neighbours instead of scipy's odd-extension padding.
///
/// # Errors
/// A filter that cannot be designed (cut-off at or above Nyquist) or a signal too short to filter.
pub fn periodic_lowpass(x: &[f64], sample_rate_hz: f64, cutoff_hz: f64) -> Result<Vec<f64>, DynamicsError> {
    let filter = Butterworth::design(4, cutoff_hz, sample_rate_hz, FilterKind::LowPass)?;
    periodic_lowpass_with(&filter, x)
}

/// [`periodic_lowpass`] with a filter designed once by the caller.
///
/// # Errors
/// A signal too short to filter.
pub(crate) fn periodic_lowpass_with(filter: &Butterworth, x: &[f64]) -> Result<Vec<f64>, DynamicsError> {
    let m = x.len();
    let tiled: Vec<f64> = x.iter().chain(x).chain(x).copied().collect();
    let smoothed = filter.filtfilt(&tiled)?;
    Ok(smoothed[m..2 * m].to_vec())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_acceleration_integrates_to_half_a_t_squared() {
        let motion = RowerMotion::from_acceleration(vec![2.0; 10], 0.1);
        // Trapezoid is exact for polynomials of degree ≤ 1 in velocity.
        assert!((motion.velocity_mps[10] - 2.0).abs() < 1e-12);
        assert!((motion.return_error_m() - 1.0).abs() < 1e-12);
    }

    #[test]
    fn zero_mean_periodic_acceleration_returns_to_rest_velocity() {
        let m = 100;
        let dt = 0.02;
        let w = 2.0 * std::f64::consts::PI / (m as f64 * dt);
        // u = 1 − cos(wt) has ü = w² cos(wt), u̇(0) = 0, u(T) = 0.
        let accel: Vec<f64> = (0..m).map(|k| w * w * (w * k as f64 * dt).cos()).collect();
        let motion = RowerMotion::from_acceleration(accel, dt);
        assert!(motion.velocity_mps[m].abs() < 1e-9);
        assert!(motion.return_error_m().abs() < 1e-3, "{}", motion.return_error_m());
        let peak = motion.position_m.iter().cloned().fold(f64::MIN, f64::max);
        assert!((peak - 2.0).abs() < 2e-3, "{peak}");
    }

    #[test]
    fn resistance_pulls_the_rower_back() {
        let free = RowerMotion::from_acceleration(vec![1.0; 50], 0.02);
        let held = RowerMotion::with_resistance(&[1.0; 50], 0.02, 50.0, 5.0);
        assert!(held.return_error_m() < free.return_error_m());
        assert!(held.return_error_m() > 0.0);
        // Each implicit step satisfies the equation of motion exactly.
        for k in 1..50 {
            let residual = held.accel_mps2[k] - (1.0 - 50.0 * held.position_m[k] - 5.0 * held.velocity_mps[k]);
            assert!(residual.abs() < 1e-12);
        }
    }

    #[test]
    fn skill_of_perfect_mean_and_bad_models() {
        let measured = [1.0, -1.0, 1.0, -1.0];
        let sd = standard_deviation(&measured);
        assert!((sd - 1.0).abs() < 1e-15);
        let of = |model: &[f64]| skill(rmse(&measured, model), sd);
        assert!(of(&measured).is_some_and(|s| (s - 1.0).abs() < 1e-15));
        // The measurement's own mean: RMSE = SD, skill 0.
        assert!(of(&[0.0; 4]).is_some_and(|s| s.abs() < 1e-15));
        // Twice the RMSE of the mean: skill −1.
        assert!(of(&[-1.0, 1.0, -1.0, 1.0]).is_some_and(|s| (s + 1.0).abs() < 1e-15));
        assert!(standard_deviation(&[2.0; 4]).abs() < 1e-300);
        assert_eq!(skill(0.0, 0.0), None);
        assert_eq!(skill(f64::NAN, 1.0), None);
        assert!(standard_deviation(&[]).abs() < 1e-300);
    }

    #[test]
    fn skill_is_zero_for_the_mean_and_one_for_the_truth() {
        let measured = [1.0, -1.0, 2.0, -2.0];
        let sd = standard_deviation(&measured);
        assert!((sd - 2.5f64.sqrt()).abs() < 1e-15);
        // Predicting the mean (0) at every sample: RMSE = SD, skill 0.
        let constant = rmse(&measured, &[0.0; 4]);
        assert!(skill(constant, sd).is_some_and(|s| s.abs() < 1e-15));
        assert!(skill(rmse(&measured, &measured), sd).is_some_and(|s| (s - 1.0).abs() < 1e-15));
        // Predicting the opposite: RMSE = 2·SD, skill −1.
        let opposite: Vec<f64> = measured.iter().map(|v| -v).collect();
        assert!(skill(rmse(&measured, &opposite), sd).is_some_and(|s| (s + 1.0).abs() < 1e-15));
        assert!(skill(1.0, 0.0).is_none());
    }

    #[test]
    fn motions_combine_linearly() {
        let a = RowerMotion::from_acceleration(vec![1.0; 5], 0.1);
        let b = RowerMotion::from_acceleration(vec![-2.0, 0.0, 1.0, 3.0, 0.5], 0.1);
        let c = RowerMotion::combine(&[(2.0, &a), (0.5, &b)]);
        let direct = RowerMotion::from_acceleration(vec![1.0, 2.0, 2.5, 3.5, 2.25], 0.1);
        for (x, y) in c.position_m.iter().zip(&direct.position_m) {
            assert!((x - y).abs() < 1e-12);
        }
        assert_eq!(c.accel_mps2.len(), 5);
    }

    #[test]
    fn rmse_of_known_vectors() {
        assert!((rmse(&[1.0, 2.0, 3.0], &[1.0, 2.0, 5.0]) - (4.0f64 / 3.0).sqrt()).abs() < 1e-15);
    }
}
