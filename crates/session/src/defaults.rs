//! rowdyn's class table: what a PowerLine export does not say, per boat
//! class. One table for every reader: the sectioned export takes from it
//! what its sections lack, the trace export everything but the channels.
//! Its values and their sources are documented in docs/formats.md, "Class
//! defaults"; each one a session takes is listed as [`crate::Assumed`].
//!
//! | value | 1x | 2x | 2- | 2+ | 4x | 4x+ | 4- | 4+ | 8+ | 8x | source |
//! |---|---|---|---|---|---|---|---|---|---|---|---|
//! | boat mass (kg) | 14 | 27 | 27 | 32 | 52 | 53 | 50 | 51 | 96 | 96 | World Rowing minimum boat weights (Rules of Racing) |
//! | hull length (m) | 8.2 | 10.0 | 10.0 | 10.0 | 12.8 | 12.8 | 12.8 | 12.8 | 17.5 | 17.5 | typical racing hulls; only (4.1) uses it |
//!
//! Oars and rigging: sculls 2.88 m, 1.5 kg, handle centre 0.04 m, blade
//! centre 0.225 m, inboard 0.88 m, span 1.58 m (the thesis' LW2x, within
//! Concept2's common ranges: length 2.81–2.92 m, span 1.57–1.61 m); sweep
//! oars 3.74 m, 2.6 kg, handle centre 0.15 m, blade centre 0.25 m, inboard
//! 1.15 m, spread 0.84 m (Concept2: length 3.67–3.78 m, spread 0.83–0.87
//! m). Cox 55 kg (World Rowing's minimum for men's crews; 50 kg for
//! women's). Rower 80 kg ([`DEFAULT_ROWER_KG`]).

use rowdyn_dynamics::{BoatClass, Oar};

/// The defaults of one boat class.
#[derive(Debug, Clone, PartialEq)]
pub struct ClassDefaults {
    /// Hull mass (kg).
    pub boat_mass_kg: f64,
    /// Hull length (m).
    pub boat_length_m: f64,
    /// The oars.
    pub oar: Oar,
    /// Inboard (m).
    pub inboard_m: f64,
    /// Span of a sculler, spread of a sweep rower (m).
    pub span_m: f64,
}

/// Cox mass when the boat is coxed and neither file nor manifest gives it
/// (kg): World Rowing's minimum cox weight for men's crews (50 kg for
/// women's and mixed crews; a lighter cox carries deadweight up to it).
pub const DEFAULT_COX_KG: f64 = 55.0;

/// A rower's mass when nothing gives it (kg). An export says neither the
/// crew's sex nor its weight category: 80 kg lies between World Rowing's
/// lightweight crew averages (men 70 kg, women 57 kg) and open-weight
/// crews (about 90 kg men, 75 kg women), within ±15 % of either. The masses
/// set the crew's inertia (docs/model.md §4); the mean speed from the gate
/// forces' momentum balance (§9) does not depend on them.
pub(crate) const DEFAULT_ROWER_KG: f64 = 80.0;

/// Why each class default is what it is, as the `assumed` list says it.
pub(crate) mod why {
    /// Boat mass.
    pub(crate) const BOAT_MASS: &str = "class default: World Rowing minimum boat weight";
    /// Hull length.
    pub(crate) const BOAT_LENGTH: &str = "class default: a typical racing hull (only used with width_m)";
    /// Cox mass.
    pub(crate) const COX: &str = "World Rowing minimum cox weight, men's crews (50 kg for women's)";
    /// Oar mass, length and centres.
    pub(crate) const OAR: &str = "class default: typical oars (docs/formats.md, \"Class defaults\")";
    /// Inboard and span or spread.
    pub(crate) const RIGGING: &str = "class default: common rigging (Concept2's ranges)";
    /// A rower's mass.
    pub(crate) const ROWER_MASS: &str =
        "not in the export: between lightweight and open-weight crews (docs/formats.md, \"Class defaults\")";
    /// Sides of a sweep crew.
    pub(crate) const SIDES: &str = "standard rig: bow seat starboard, then alternating (the stroke seat port)";
}

/// The class table's row of `class`.
pub fn class_defaults(class: BoatClass) -> ClassDefaults {
    let boat_mass_kg = match (class.rowers, class.sculling, class.coxed) {
        (1, _, _) => 14.0,
        (2, _, false) => 27.0,
        (2, _, true) => 32.0,
        (4, false, false) => 50.0,
        (4, false, true) => 51.0,
        (4, true, false) => 52.0,
        (4, true, true) => 53.0,
        _ => 96.0,
    };
    let boat_length_m = match class.rowers {
        1 => 8.2,
        2 => 10.0,
        4 => 12.8,
        _ => 17.5,
    };
    if class.sculling {
        ClassDefaults { boat_mass_kg, boat_length_m, oar: Oar::default(), inboard_m: 0.88, span_m: 1.58 }
    } else {
        ClassDefaults {
            boat_mass_kg,
            boat_length_m,
            oar: Oar { mass_kg: 2.6, length_m: 3.74, handle_center_m: 0.15, blade_center_m: 0.25 },
            inboard_m: 1.15,
            span_m: 0.84,
        }
    }
}
