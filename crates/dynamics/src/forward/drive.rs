//! The drive (docs/model.md §8): the oar, the slipping blade, the rower and
//! the boat coupled at every instant — the right-hand side of the state's
//! equations and the stiff columns of their Jacobian.

use super::recovery::Phase;
use super::state::{Prep, Sim, COS, CREW, PER, SIN};
use super::step::StiffColumns;
use super::ForwardRower;

/// What the drive equations give for one rower at one instant.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct DriveRates {
    pub(super) angle_accel: f64,
    pub(super) handle_n: f64,
    pub(super) blade_n: f64,
    pub(super) slip_mps: f64,
    pub(super) com_accel: f64,
}

impl Sim<'_> {
    /// The drive equations of a rower (her constants `p`, her profiles in
    /// `r`) at `(sin θ, cos θ, θ̇)` with boat speed `v`.
    // Always inlined: in `rhs` the rowers' chains of dependent operations
    // then overlap. Her constants and profiles are passed, not her index:
    // `rhs` walks them in step, and the lookups' bounds checks went.
    #[inline(always)]
    pub(super) fn drive(p: &Prep, r: &ForwardRower, (sin, cos): (f64, f64), omega: f64, v: f64) -> DriveRates {
        let (s, handle) = p.pull(&r.profile.force, sin);
        let s_rate = p.inboard * cos * omega * p.inv_travel;
        let slip = p.outboard * omega - v * cos; // (3.17)
        let blade = p.c2 * p.law.shape(slip, -v * sin);
        let angle_accel = (handle * p.inboard - blade * p.outboard) * p.inv_inertia;
        let s_accel = p.inboard * (cos * angle_accel - sin * omega * omega) * p.inv_travel;
        let (u1, u2) = r.profile.com.rates(s);
        DriveRates { angle_accel, handle_n: handle, blade_n: blade, slip_mps: slip, com_accel: u2 * s_rate * s_rate + u1 * s_accel }
    }

    /// `dy/dt` at `(t, y)`. It reads only the boat speed and each rower's
    /// `θ̇`, `sin θ`, `cos θ` of `y` (see [`Stepper::step`]'s stages).
    pub(super) fn rhs(&self, t: f64, y: &[f64], dy: &mut [f64]) {
        // Each rower's rows as a chunk of PER: constant indices in it need no
        // bounds checks (they were a tenth of this function).
        let (boat, rowers) = y.split_at(CREW);
        let (boat_rates, rower_rates) = dy.split_at_mut(CREW);
        let v = boat[0];
        let mut force = -self.crew.drag_c1 * v * v.abs();
        let extra = self.extra_force(t);
        force += extra;
        boat_rates[1] = v;
        boat_rates[2] = self.crew.drag_c1 * v * v * v.abs() - extra * v;
        let constants = self.prep.iter().zip(&self.crew.rowers).zip(&self.phases);
        let each = constants.zip(rowers.chunks_exact(PER).zip(rower_rates.chunks_exact_mut(PER)));
        for (i, (((p, r), phase), (state, rates))) in each.enumerate() {
            let com_accel = if *phase == Phase::Drive {
                let omega = state[1];
                let (sin, cos) = (state[SIN], state[COS]);
                let d = Sim::drive(p, r, (sin, cos), omega, v);
                force += p.oars * d.blade_n * cos;
                rates[0] = omega;
                rates[SIN] = omega * cos;
                rates[COS] = -omega * sin;
                rates[1] = d.angle_accel;
                rates[2] = p.oars * d.handle_n * p.inboard * omega;
                rates[3] = p.oars * d.blade_n * d.slip_mps;
                rates[4] = p.oars * d.blade_n * cos * v;
                rates[6] = d.slip_mps;
                d.com_accel
            } else {
                for k in [0, 1, 2, 3, 4, 6, SIN, COS] {
                    rates[k] = 0.0;
                }
                self.com_rates_outside(i, t).1
            };
            force -= p.mass * com_accel;
            rates[5] = p.mass * com_accel * v;
        }
        boat_rates[0] = force * self.inv_system_kg;
    }

    /// The largest damping rate of an oar by the water now,
    /// `C2·shape'(v_n)·l_out*²/I` (1/s), over the rowers in their drive.
    pub(super) fn stiffness_rate(&self, y: &[f64]) -> f64 {
        let v = y[0];
        let mut rate: f64 = 0.0;
        for (i, p) in self.prep.iter().enumerate() {
            if self.phases[i] == Phase::Drive {
                let o = CREW + PER * i;
                let (sin, cos) = (y[o + SIN], y[o + COS]);
                let slip = p.outboard * y[o + 1] - v * cos;
                rate = rate.max(p.c2 * p.law.shape_slope(slip, -v * sin) * p.outboard * p.outboard / p.inertia);
            }
        }
        rate
    }

    /// The stiff columns of `∂f/∂y` at `(t, y)`: those of every drive
    /// rower's `θ̇` and of the boat speed `v` (the water's damping of the
    /// oar, and its coupling to the boat through the blade and the rower),
    /// exact; the Rosenbrock step's `W` (the other columns are not stiff).
    pub(super) fn stiff_columns(&self, t: f64, y: &[f64], w: &mut StiffColumns) {
        let n = y.len();
        w.omega.clear();
        w.v.clear();
        w.v.resize(n, 0.0);
        let v = y[0];
        let mut dforce_dv = -2.0 * self.crew.drag_c1 * v.abs();
        let extra = self.crew.extra_force.as_ref().map_or(0.0, |f| f.eval(t).0);
        w.v[1] = 1.0;
        w.v[2] = 3.0 * self.crew.drag_c1 * v * v.abs() - extra;
        let mass = self.crew.system_star_kg;
        for i in 0..self.prep.len() {
            let o = CREW + PER * i;
            let p = &self.prep[i];
            if self.phases[i] != Phase::Drive {
                // W_crew = m·ü·v with ü a function of time only.
                w.v[o + 5] = p.mass * self.com_outside(i, t).2;
                continue;
            }
            let r = self.rower(i);
            let omega = y[o + 1];
            let (sin, cos) = (y[o + SIN], y[o + COS]);
            let (s, handle) = p.pull(&r.profile.force, sin);
            let s_rate = p.inboard * cos * omega * p.inv_travel;
            let slip = p.outboard * omega - v * cos;
            let along = -v * sin;
            let blade = p.c2 * p.law.shape(slip, along);
            let (sn, sw) = (p.law.shape_slope(slip, along), p.law.shape_along_slope(slip, along));
            let db_dw = p.c2 * sn * p.outboard;
            let db_dv = -p.c2 * (sn * cos + sw * sin);
            let accel = (handle * p.inboard - blade * p.outboard) * p.inv_inertia;
            let da_dw = -db_dw * p.outboard / p.inertia;
            let da_dv = -db_dv * p.outboard / p.inertia;
            let ds_dw = p.inboard * cos * p.inv_travel;
            let s_accel = p.inboard * (cos * accel - sin * omega * omega) * p.inv_travel;
            let dss_dw = p.inboard * (cos * da_dw - 2.0 * sin * omega) * p.inv_travel;
            let dss_dv = p.inboard * cos * da_dv * p.inv_travel;
            let (u1, u2) = r.profile.com.rates(s);
            let com_accel = u2 * s_rate * s_rate + u1 * s_accel;
            let du_dw = 2.0 * u2 * s_rate * ds_dw + u1 * dss_dw;
            let du_dv = u1 * dss_dv;
            let k = p.oars;
            // ∂/∂θ̇ of the rower's rows [θ, θ̇, W_handle, W_slip, W_prop, W_crew, ∫v_n, sin θ, cos θ].
            let col = [
                1.0,
                da_dw,
                k * handle * p.inboard,
                k * (db_dw * slip + blade * p.outboard),
                k * db_dw * cos * v,
                p.mass * du_dw * v,
                p.outboard,
                cos,
                -sin,
            ];
            let dv_dw = (k * db_dw * cos - p.mass * du_dw) / mass;
            w.omega.push((i, col, dv_dw));
            // ∂/∂v of the same rows.
            w.v[o + 1] = da_dv;
            w.v[o + 3] = k * (db_dv * slip - blade * cos);
            w.v[o + 4] = k * cos * (db_dv * v + blade);
            w.v[o + 5] = p.mass * (du_dv * v + com_accel);
            w.v[o + 6] = -cos;
            dforce_dv += k * db_dv * cos - p.mass * du_dv;
        }
        w.v[0] = dforce_dv / mass;
    }
}
