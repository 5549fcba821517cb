//! The handle power of one gate sample by sample (docs/model.md (5.1)),
//! which the coach's table and the stroke-by-stroke table both integrate:
//! `P = l_in*·F_handle,v·θ̇`, with `F_handle,v` from the gate force by the
//! oar mechanics of §3 (3.9) and `θ̇`, `θ̈` by central differences of the
//! filtered angle (a whole recording, not one period: one-sided at its ends).

use crate::{OarGeometry, OarState};

/// The handle power of one gate sample by sample, `l_in*·F_handle,v·θ̇`
/// (docs/model.md (5.1)), with `F_handle,v` from the gate force by (3.9)
/// and `θ̇`, `θ̈` by central differences of the (filtered) angle.
pub(crate) fn handle_power_w(geometry: &OarGeometry, angle: &[f64], fx: &[f64], fy: &[f64], boat_accel: &[f64], dt: f64) -> Vec<f64> {
    let velocity = central_difference(angle, dt);
    let acceleration = central_difference(&velocity, dt);
    let n = angle.len().min(fx.len()).min(fy.len()).min(boat_accel.len());
    (0..n)
        .map(|i| {
            let f = geometry.forces(OarState {
                gate_fx: fx[i],
                gate_fy: fy[i],
                angle_rad: angle[i],
                angle_accel: acceleration[i],
                boat_accel: boat_accel[i],
            });
            geometry.inboard_star_m * f.handle_perpendicular * velocity[i]
        })
        .collect()
}

/// Central differences (one-sided at the ends), `numpy.gradient`.
fn central_difference(x: &[f64], dt: f64) -> Vec<f64> {
    let n = x.len();
    if n < 2 {
        return vec![0.0; n];
    }
    (0..n)
        .map(|i| match i {
            0 => (x[1] - x[0]) / dt,
            _ if i == n - 1 => (x[n - 1] - x[n - 2]) / dt,
            _ => (x[i + 1] - x[i - 1]) / (2.0 * dt),
        })
        .collect()
}
