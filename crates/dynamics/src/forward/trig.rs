//! `sin` and `cos` near an angle whose `sin` and `cos` are known.
//!
//! Why by hand: the forward simulation asks for the sine of each rower's
//! recovery phase (her centre of mass path's anchor, see
//! [`super::PeriodicSpline`]) at every step, a few hundredths of a radian on
//! from the last one, and libm's `sin` was a twentieth of a stroke's cost.
//! No crate offers the angle-addition step alone.

/// The largest `|δ|` for which [`sin_cos_near`] is used: its series'
/// first omitted terms, `δ¹³/13!` and `δ¹⁴/14!`, are below 1e-18 there.
const NEAR_ANGLE_RAD: f64 = 0.2;

/// Below this `|δ|` the shorter series of [`sin_cos_near`] is enough: its
/// first omitted terms, `δ⁹/9!` and `δ¹⁰/10!`, are below 1e-18 there.
const SHORT_ANGLE_RAD: f64 = 0.04;

/// `(sin(a + δ), cos(a + δ))` from `(sin a, cos a)` for `|δ| ≤`
/// [`NEAR_ANGLE_RAD`]: the angle-addition formula with the Taylor series of
/// `sin δ` and `cos δ − 1` (to `δ⁷`/`δ⁸` below [`SHORT_ANGLE_RAD`], to
/// `δ¹¹`/`δ¹²` above), each within a few ulps of `sin_cos(a + δ)`.
#[inline]
fn sin_cos_near(sin_a: f64, cos_a: f64, d: f64) -> (f64, f64) {
    let d2 = d * d;
    let (sin_d, cos_d_minus_1) = if d.abs() <= SHORT_ANGLE_RAD {
        (
            d * (1.0 - d2 * (1.0 / 6.0) * (1.0 - d2 * (1.0 / 20.0) * (1.0 - d2 * (1.0 / 42.0)))),
            -0.5 * d2 * (1.0 - d2 * (1.0 / 12.0) * (1.0 - d2 * (1.0 / 30.0) * (1.0 - d2 * (1.0 / 56.0)))),
        )
    } else {
        (
            d * (1.0
                - d2 * (1.0 / 6.0)
                    * (1.0 - d2 * (1.0 / 20.0) * (1.0 - d2 * (1.0 / 42.0) * (1.0 - d2 * (1.0 / 72.0) * (1.0 - d2 * (1.0 / 110.0)))))),
            -0.5 * d2
                * (1.0
                    - d2 * (1.0 / 12.0)
                        * (1.0 - d2 * (1.0 / 30.0) * (1.0 - d2 * (1.0 / 56.0) * (1.0 - d2 * (1.0 / 90.0) * (1.0 - d2 * (1.0 / 132.0)))))),
        )
    };
    // cos δ − 1 is kept apart so that the small part is not rounded into 1.
    (sin_a + (sin_a * cos_d_minus_1 + cos_a * sin_d), cos_a + (cos_a * cos_d_minus_1 - sin_a * sin_d))
}

/// The sine and cosine of a phase near the last exact one: `(φ₀, sin φ₀,
/// cos φ₀)`, refreshed by `sin_cos` when a phase is more than
/// [`NEAR_ANGLE_RAD`] from it (never chained, so every value is within a few
/// ulps of `sin_cos`).
#[derive(Debug, Clone, Copy)]
pub(crate) struct NearTrig(f64, f64, f64);

impl Default for NearTrig {
    fn default() -> Self {
        NearTrig(f64::NAN, f64::NAN, f64::NAN)
    }
}

impl NearTrig {
    /// `(sin φ, cos φ)`.
    #[inline]
    pub(crate) fn sin_cos(&mut self, phase: f64) -> (f64, f64) {
        let d = phase - self.0;
        if d.abs() <= NEAR_ANGLE_RAD {
            return sin_cos_near(self.1, self.2, d);
        }
        let (s, c) = phase.sin_cos();
        *self = NearTrig(phase, s, c);
        (s, c)
    }

    /// `(sin φ, cos φ)` for an angle that moves by small steps (an oar in
    /// its drive, one integration step at a time), and `φ` becomes the next
    /// call's start: *chained*, unlike [`NearTrig::sin_cos`], so `sin_cos`
    /// is called only for a step longer than [`NEAR_ANGLE_RAD`]. The
    /// rounding of a few ulps per call adds up to about 1e-14 over a drive's
    /// 200 steps, far below what the integrated sin θ and cos θ drift from
    /// the angle in one step.
    #[inline]
    pub(crate) fn advance(&mut self, phase: f64) -> (f64, f64) {
        let (s, c) = self.sin_cos(phase);
        *self = NearTrig(phase, s, c);
        (s, c)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sin_cos_near_a_known_angle_is_sin_cos_to_a_few_ulps() {
        let mut worst: f64 = 0.0;
        for j in 0..2000 {
            let a = -4.0 + 8.0 * j as f64 / 1999.0;
            let (sa, ca) = a.sin_cos();
            for k in 0..=40 {
                let d = NEAR_ANGLE_RAD * (k as f64 / 20.0 - 1.0);
                let (s, c) = sin_cos_near(sa, ca, d);
                let (se, ce) = (a + d).sin_cos();
                worst = worst.max((s - se).abs()).max((c - ce).abs());
            }
        }
        assert!(worst < 1e-15, "worst difference {worst:e}");
        // δ = 0 is the angle itself.
        assert_eq!(sin_cos_near(0.3, 0.9, 0.0), (0.3, 0.9));
    }

    #[test]
    fn a_near_trig_refreshes_far_phases_and_never_chains() {
        let mut near = NearTrig::default();
        // The first phase is exact.
        assert_eq!(near.sin_cos(1.0), 1.0f64.sin_cos());
        // Walking on in small steps: each from the exact phase 1.0 until it is too far.
        for k in 1..200 {
            let phase = 1.0 + 0.01 * k as f64;
            let (s, c) = near.sin_cos(phase);
            let (se, ce) = phase.sin_cos();
            assert!((s - se).abs() < 1e-15 && (c - ce).abs() < 1e-15, "{phase}");
            assert!((phase - near.0).abs() <= NEAR_ANGLE_RAD);
        }
    }

    #[test]
    fn chained_small_steps_stay_within_1e_13_of_sin_cos() {
        let mut trig = NearTrig::default();
        let mut worst: f64 = 0.0;
        for j in 0..2000 {
            // An oar's drive: −1.0 to +0.7 rad in uneven steps of a few mrad.
            let a = -1.0 + 1.7 * (j as f64 / 1999.0) + 1e-4 * (j as f64 * 0.37).sin();
            let (s, c) = trig.advance(a);
            let (se, ce) = a.sin_cos();
            worst = worst.max((s - se).abs()).max((c - ce).abs());
        }
        assert!(worst < 1e-13, "{worst:e}");
        // A jump longer than the series' range goes through sin_cos.
        let (s, c) = trig.advance(2.5);
        assert_eq!((s, c), 2.5f64.sin_cos());
    }
}
