//! Oar mechanics: from gate force to handle and blade forces (docs/model.md §3).

use serde::Serialize;

use crate::{Crew, Rower};

/// The geometry and inertia of one rower's oar.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OarGeometry {
    /// `l_in* = l_in − l_handle_center` (3.13), pin to handle centre (m).
    pub inboard_star_m: f64,
    /// `l_out* = l_out − l_blade_center` (3.14), pin to blade centre (m).
    pub outboard_star_m: f64,
    /// `I_gate = m_oar·l_oar²/12` about the pin (3.15, `s = r = 0`) (kg m²).
    pub inertia_kgm2: f64,
    /// One oar's mass (kg).
    pub mass_kg: f64,
}

impl OarGeometry {
    /// The oar of `rower` in `crew`, with her rigging.
    pub fn of(crew: &Crew, rower: &Rower) -> OarGeometry {
        OarGeometry::new(
            crew.oar_length_m(rower),
            rower.rigging.inboard_m,
            crew.oar.handle_center_m,
            crew.oar.blade_center_m,
            crew.oar.mass_kg,
        )
    }

    /// An oar of length `length_m` with inboard `inboard_m`.
    pub fn new(length_m: f64, inboard_m: f64, handle_center_m: f64, blade_center_m: f64, mass_kg: f64) -> OarGeometry {
        OarGeometry {
            inboard_star_m: inboard_m - handle_center_m,
            outboard_star_m: length_m - inboard_m - blade_center_m,
            // (3.15) with s = r = 0: the thesis keeps the oar's CoM in the pin.
            inertia_kgm2: mass_kg * length_m * length_m / 12.0,
            mass_kg,
        }
    }

    /// `L* = l_in* + l_out*`.
    pub fn lever_m(&self) -> f64 {
        self.inboard_star_m + self.outboard_star_m
    }
}

/// Forces on one oar at one instant; all x-components positive forward.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct OarForces {
    /// Gate force perpendicular to the oar, `F_pin` (3.5).
    pub pin: f64,
    /// Gate force along the oar, `F_gate,w`.
    pub gate_along: f64,
    /// Blade force perpendicular to the oar, `F_blade` (3.11).
    pub blade: f64,
    /// Handle force perpendicular to the oar, `F_handle,v` (3.9).
    pub handle_perpendicular: f64,
    /// Handle force along the oar, `F_handle,w` (3.10).
    pub handle_along: f64,
    /// Handle force along the hull, `F_handle,X` (3.12).
    pub handle_x: f64,
    /// Blade force along the hull, `F_blade,X = F_blade·cos θ`.
    pub blade_x: f64,
}

/// The oar's inputs at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OarState {
    /// Gate force along the hull `F_gate,X` (N).
    pub gate_fx: f64,
    /// Gate force across the hull `F_gate,Y` (N).
    pub gate_fy: f64,
    /// Gate angle `θ` (rad).
    pub angle_rad: f64,
    /// Angular acceleration `θ̈` (rad/s²).
    pub angle_accel: f64,
    /// Boat acceleration `ẍ_b` (m/s²).
    pub boat_accel: f64,
}

impl OarGeometry {
    /// Handle and blade forces from the gate force, docs/model.md §3, (3.5)–(3.12).
    pub fn forces(&self, s: OarState) -> OarForces {
        let (sin, cos) = s.angle_rad.sin_cos();
        self.forces_at(s, sin, cos)
    }

    /// [`OarGeometry::forces`] with the angle's sine and cosine given
    /// (computed once for every section that reads the same gate).
    pub fn forces_at(&self, s: OarState, sin: f64, cos: f64) -> OarForces {
        // (3.5): `to_oar_frame` with the given sine and cosine.
        let (pin, gate_along) = (s.gate_fx * cos + s.gate_fy * sin, -s.gate_fx * sin + s.gate_fy * cos);
        // The oar translates with the hull (CoM in the pin).
        let accel_perpendicular = s.boat_accel * cos;
        let accel_along = -s.boat_accel * sin;
        let lever = self.lever_m();
        let inertia_torque = self.inertia_kgm2 * s.angle_accel;
        let blade = (pin * self.inboard_star_m - inertia_torque + self.mass_kg * accel_perpendicular * self.inboard_star_m) / lever; // (3.11)
        let handle_perpendicular =
            (pin * self.outboard_star_m + inertia_torque + self.mass_kg * accel_perpendicular * self.outboard_star_m) / lever; // (3.9)
        let handle_along = gate_along + self.mass_kg * accel_along; // (3.10)
        let handle_x = handle_perpendicular * cos - handle_along * sin; // (3.12), `to_boat_frame`
        OarForces { pin, gate_along, blade, handle_perpendicular, handle_along, handle_x, blade_x: blade * cos }
    }

    /// The gate force a sensor measures when the rower pulls the handle with
    /// `handle_x`, `handle_y` (boat frame) — the inverse of [`OarGeometry::forces`],
    /// used by the synthetic twin. Returns `(F_gate,X, F_gate,Y, F_blade)`.
    pub fn gate_force_from_handle(
        &self,
        handle_x: f64,
        handle_y: f64,
        angle_rad: f64,
        angle_accel: f64,
        boat_accel: f64,
    ) -> (f64, f64, f64) {
        let (sin, cos) = angle_rad.sin_cos();
        let (handle_perpendicular, handle_along) = to_oar_frame(handle_x, handle_y, angle_rad);
        // Moment balance about the pin: I·θ̈ = F_handle,v·l_in* − F_blade·l_out*.
        let blade = (handle_perpendicular * self.inboard_star_m - self.inertia_kgm2 * angle_accel) / self.outboard_star_m;
        let accel_perpendicular = boat_accel * cos;
        let accel_along = -boat_accel * sin;
        let pin = handle_perpendicular + blade - self.mass_kg * accel_perpendicular;
        let gate_along = handle_along - self.mass_kg * accel_along;
        let (gate_x, gate_y) = to_boat_frame(pin, gate_along, angle_rad);
        (gate_x, gate_y, blade)
    }
}

impl OarForces {
    /// Handle force across the hull `F_handle,Y = F_handle,v·sin θ + F_handle,w·cos θ`
    /// (docs/model.md §7), at the gate angle `angle_rad` these forces were computed at.
    pub fn handle_y(&self, angle_rad: f64) -> f64 {
        to_boat_frame(self.handle_perpendicular, self.handle_along, angle_rad).1
    }
}

/// A force given in the boat frame (`x` along the hull, `y` across it) as
/// its components in the oar's frame at gate angle `angle_rad`:
/// `(⊥ oar, along the oar) = (x·cos θ + y·sin θ, −x·sin θ + y·cos θ)` (docs/model.md §3).
pub fn to_oar_frame(x: f64, y: f64, angle_rad: f64) -> (f64, f64) {
    let (sin, cos) = angle_rad.sin_cos();
    (x * cos + y * sin, -x * sin + y * cos)
}

/// The inverse of [`to_oar_frame`]: a force `⊥ oar`, `along the oar` as its
/// boat-frame components `(x, y) = (v·cos θ − w·sin θ, v·sin θ + w·cos θ)`.
pub fn to_boat_frame(perpendicular: f64, along: f64, angle_rad: f64) -> (f64, f64) {
    let (sin, cos) = angle_rad.sin_cos();
    (perpendicular * cos - along * sin, perpendicular * sin + along * cos)
}

/// Handle position along the hull, `u_handle = l_in*·sin θ` (docs/model.md §3).
pub fn handle_position_m(geometry: &OarGeometry, angle_rad: f64) -> f64 {
    geometry.inboard_star_m * angle_rad.sin()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::lw2x;

    fn geometry() -> OarGeometry {
        let (crew, _) = lw2x();
        OarGeometry::of(&crew, &crew.rowers[0])
    }

    #[test]
    fn lw2x_oar_geometry() {
        let g = geometry();
        assert!((g.inboard_star_m - 0.84).abs() < 1e-12);
        assert!((g.outboard_star_m - 1.775).abs() < 1e-12);
        // docs/model.md §1: I_gate = 1.0368 kg m² for the LW2x.
        assert!((g.inertia_kgm2 - 1.0368).abs() < 1e-12);
    }

    fn states() -> Vec<OarState> {
        let mut out = Vec::new();
        for k in 0..50 {
            let t = k as f64 * 0.1;
            out.push(OarState {
                gate_fx: 400.0 * (t * 1.3).sin().abs() + 3.0,
                gate_fy: -80.0 * (t * 0.7).cos(),
                angle_rad: -1.0 + 1.7 * (t * 0.9).sin().abs(),
                angle_accel: 20.0 * (t * 2.1).cos(),
                boat_accel: 3.0 * (t * 1.9).sin(),
            });
        }
        out
    }

    #[test]
    fn perpendicular_force_balance_identity() {
        // docs/model.md §3: F_handle,v + F_blade = F_pin + m_oar·a_v.
        let g = geometry();
        for s in states() {
            let f = g.forces(s);
            let lhs = f.handle_perpendicular + f.blade;
            let rhs = f.pin + g.mass_kg * s.boat_accel * s.angle_rad.cos();
            assert!((lhs - rhs).abs() < 1e-9 * (1.0 + rhs.abs()), "{lhs} vs {rhs}");
        }
    }

    #[test]
    fn along_hull_force_balance_identity() {
        // docs/model.md §3: F_handle,X + F_blade,X = F_gate,X + m_oar·ẍ_b.
        let g = geometry();
        for s in states() {
            let f = g.forces(s);
            let lhs = f.handle_x + f.blade_x;
            let rhs = s.gate_fx + g.mass_kg * s.boat_accel;
            assert!((lhs - rhs).abs() < 1e-9 * (1.0 + rhs.abs()), "{lhs} vs {rhs}");
        }
    }

    #[test]
    fn moment_balance_about_the_pin() {
        let g = geometry();
        for s in states() {
            let f = g.forces(s);
            let torque = f.handle_perpendicular * g.inboard_star_m - f.blade * g.outboard_star_m;
            assert!((torque - g.inertia_kgm2 * s.angle_accel).abs() < 1e-9 * (1.0 + torque.abs()));
        }
    }

    #[test]
    fn static_lever_splits_the_pin_force_by_the_arms() {
        // No inertia, no acceleration, θ = 0: F_blade = F_pin·l_in*/L*.
        let g = geometry();
        let f = g.forces(OarState { gate_fx: 1000.0, gate_fy: 0.0, angle_rad: 0.0, angle_accel: 0.0, boat_accel: 0.0 });
        assert!((f.blade - 1000.0 * 0.84 / 2.615).abs() < 1e-9);
        assert!((f.handle_x - 1000.0 * 1.775 / 2.615).abs() < 1e-9);
    }

    #[test]
    fn gate_force_from_handle_inverts_forces() {
        let g = geometry();
        for s in states() {
            let (hx, hy) = (350.0 * s.angle_rad.cos().abs(), 25.0 * s.angle_rad);
            let (fx, fy, blade) = g.gate_force_from_handle(hx, hy, s.angle_rad, s.angle_accel, s.boat_accel);
            let f = g.forces(OarState { gate_fx: fx, gate_fy: fy, ..s });
            assert!((f.handle_x - hx).abs() < 1e-9, "{} vs {hx}", f.handle_x);
            assert!((f.blade - blade).abs() < 1e-9);
            let handle_y = f.handle_perpendicular * s.angle_rad.sin() + f.handle_along * s.angle_rad.cos();
            assert!((handle_y - hy).abs() < 1e-9);
        }
    }
}
