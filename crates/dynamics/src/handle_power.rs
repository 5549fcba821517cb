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
    let (sin, cos): (Vec<f64>, Vec<f64>) = angle.iter().map(|th| th.sin_cos()).unzip();
    handle_power_at_w(geometry, Gate { angle, sin: &sin, cos: &cos, fx, fy }, boat_accel, dt)
}

/// One gate's channels with its angle's sine and cosine.
pub(crate) struct Gate<'a> {
    pub angle: &'a [f64],
    pub sin: &'a [f64],
    pub cos: &'a [f64],
    pub fx: &'a [f64],
    pub fy: &'a [f64],
}

/// [`handle_power_w`] with the angle's sine and cosine given.
pub(crate) fn handle_power_at_w(geometry: &OarGeometry, gate: Gate, boat_accel: &[f64], dt: f64) -> Vec<f64> {
    let Gate { angle, sin, cos, fx, fy } = gate;
    let velocity = central_difference(angle, dt);
    let acceleration = central_difference(&velocity, dt);
    let n = angle.len().min(fx.len()).min(fy.len()).min(boat_accel.len()).min(sin.len()).min(cos.len());
    (0..n)
        .map(|i| {
            let state =
                OarState { gate_fx: fx[i], gate_fy: fy[i], angle_rad: angle[i], angle_accel: acceleration[i], boat_accel: boat_accel[i] };
            let f = geometry.forces_at(state, sin[i], cos[i]);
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
