//! Coasting: the part of the stroke where every rower is out of the water,
//! integrated in the momentum form of the boat's equation (4.18).

use super::state::{Sim, CREW, PER};
use super::step::Stepper;

impl Sim<'_> {
    /// The rates that move while every rower is out of the water (all in
    /// her recovery or its tail), in the momentum form of the boat's
    /// equation: with `P = m_sys*·v_b + Σ m_r*·u̇_r`, (4.18) is
    /// `Ṗ = −C1·v_b|v_b| + F_extra`. Returns `[Ṗ, v, Ẇ_drag]` at time `t`,
    /// momentum `momentum` and the rowers' `crew_momentum = Σ m_r*·u̇_r`
    /// there, and in `crew` each rower's `m_r*·ü_r·(v_b − v_ref)` (her
    /// accelerations `accel` at `t`): her `Ẇ_crew` less the part that
    /// [`Stepper::coast`] integrates exactly.
    #[inline]
    fn coast_rates(&self, t: f64, (momentum, crew_momentum): (f64, f64), accel: &[f64], v_ref: f64, crew: &mut [f64]) -> [f64; CREW] {
        let v = (momentum - crew_momentum) * self.inv_system_kg;
        let extra = self.extra_force(t);
        let force = -self.crew.drag_c1 * v * v.abs() + extra;
        let drag = self.crew.drag_c1 * v * v * v.abs() - extra * v;
        for ((p, w), a) in self.prep.iter().zip(crew.iter_mut()).zip(accel) {
            *w = p.mass * a * (v - v_ref);
        }
        [force, v, drag]
    }
}

impl Stepper {
    /// One RK4 step from `(t, y)` while every rower is out of the water
    /// (no drive): only the boat's speed, its integrals and the rowers'
    /// `W_crew` move, and the rest of the state is carried over. The boat's
    /// equation is taken in its momentum form ([`Sim::coast_rates`]). Why:
    /// in (4.18) the rowers' accelerations drive the hull directly, and a
    /// recovery's `ü_r` is only continuous (its profile's spline is C²),
    /// which held RK4 to short steps; the momentum `P` sees the rowers
    /// through `u̇_r` alone and is smooth, so the coasting steps can be
    /// several times longer for the same accuracy. For the same reason each
    /// rower's `W_crew = ∫m_r*·ü_r·v_b dt` is split as
    /// `m_r*·v_b(t)·[u̇_r]` (exact) `+ ∫m_r*·ü_r·(v_b − v_b(t)) dt`: the
    /// quadrature sees the corners of `ü_r` only through the second part,
    /// which is a hundred times smaller within a step.
    pub(super) fn coast(&mut self, sim: &Sim, t: f64, y: &[f64], h: f64, out: &mut [f64]) {
        out.copy_from_slice(y);
        let n = sim.prep.len();
        // Each rower's (u̇_r, ü_r) at the step's start, middle and end, each
        // taken once, in time order (the anchor's sine is taken near its last
        // phase): u̇ in k2[k·n + i], ü in k3[k·n + i] (both 3 + 9n long), and
        // stage k's W_crew rates in k1[k·n..(k + 1)·n]. Why: the stages asked
        // the cache for every rower three times each (a fifth of a coast).
        let times = [t, t + 0.5 * h, t + h];
        for i in 0..n {
            for (k, &at) in times.iter().enumerate() {
                (self.k2[k * n + i], self.k3[k * n + i]) = sim.com_rates_outside(i, at);
            }
        }
        let (velocity, accel) = (&self.k2, &self.k3);
        let crew_momentum = |k: usize| sim.prep.iter().zip(&velocity[k * n..(k + 1) * n]).map(|(p, u)| p.mass * u).sum::<f64>();
        let momenta = [crew_momentum(0), crew_momentum(1), crew_momentum(2)];
        let p0 = sim.crew.system_star_kg * y[0] + momenta[0];
        let mut boat = [[0.0; CREW]; 4];
        for stage in 0..4 {
            let (k, p) = match stage {
                0 => (0, p0),
                1 | 2 => (1, p0 + 0.5 * h * boat[stage - 1][0]),
                _ => (2, p0 + h * boat[2][0]),
            };
            let crew = &mut self.k1[stage * n..(stage + 1) * n];
            boat[stage] = sim.coast_rates(times[k], (p, momenta[k]), &accel[k * n..(k + 1) * n], y[0], crew);
        }
        let sixth = h / 6.0;
        let combine = |y: f64, k: [f64; 4]| y + sixth * (k[0] + 2.0 * (k[1] + k[2]) + k[3]);
        let p1 = combine(p0, [boat[0][0], boat[1][0], boat[2][0], boat[3][0]]);
        out[0] = (p1 - momenta[2]) * sim.inv_system_kg;
        for m in 1..CREW {
            out[m] = combine(y[m], [boat[0][m], boat[1][m], boat[2][m], boat[3][m]]);
        }
        for (i, p) in sim.prep.iter().enumerate() {
            let o = CREW + PER * i + 5;
            let exact = p.mass * y[0] * (velocity[2 * n + i] - velocity[i]);
            out[o] = combine(y[o] + exact, [self.k1[i], self.k1[n + i], self.k1[2 * n + i], self.k1[3 * n + i]]);
        }
    }
}
