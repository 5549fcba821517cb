//! The boat a line-up is put into: its class, hull, oars, rigging and drag,
//! by default from rowdyn's class table (docs/formats.md, "Class defaults").

use rowdyn_dynamics::{drag_coefficient_for_crew, BoatClass, ModelConstants, Oar, OarGeometry, Seat, Side};
use serde::{Deserialize, Serialize};

use super::{LineupError, LineupRower};

/// The target boat of a line-up.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetBoat {
    /// The class, e.g. `4x`.
    pub class: BoatClass,
    /// Hull mass (kg).
    pub boat_mass_kg: f64,
    /// Cox (kg; 0 for a coxless boat).
    pub cox_kg: f64,
    /// The oars of every seat.
    pub oar: Oar,
    /// Inboard of every seat (m).
    pub inboard_m: f64,
    /// Span of a sculling seat, spread of a sweep one (m): the validity
    /// checks' value, not the forward model's.
    pub span_m: f64,
    /// Hull drag `C1` (N·s²/m²).
    pub drag_c1: f64,
    /// `%rb`.
    pub rower_boat_fraction: f64,
    /// `%added`.
    pub added_mass_fraction: f64,
    /// Every rower keeps the inboard and oar she was recorded with instead
    /// of the boat's.
    #[serde(default)]
    pub own_rigging: bool,
}

impl TargetBoat {
    /// The boat of `class` (`1x`, `2x`, `4x`, `8+`, …) with the class
    /// table's hull, oars and rigging, a cox of
    /// [`rowdyn_session::DEFAULT_COX_KG`] when coxed, the crew-size drag
    /// formula of docs/model.md §1 (`C1 = 11.8·(N/8)^(2/3)·1.07`) and the
    /// model's default `%rb` 0.05 and `%added` 0.0169.
    ///
    /// # Errors
    /// [`LineupError::Invalid`] for a class rowdyn does not know.
    pub fn of_class(class: &str) -> Result<TargetBoat, LineupError> {
        let parsed = BoatClass::parse(class, "line-up").map_err(|e| LineupError::Invalid {
            context: "target boat".to_owned(),
            field: "class".to_owned(),
            value: class.to_owned(),
            limit: e.to_string(),
        })?;
        let d = rowdyn_session::class_defaults(parsed);
        Ok(TargetBoat {
            class: parsed,
            boat_mass_kg: d.boat_mass_kg,
            cox_kg: if parsed.coxed { rowdyn_session::DEFAULT_COX_KG } else { 0.0 },
            oar: d.oar,
            inboard_m: d.inboard_m,
            span_m: d.span_m,
            drag_c1: drag_coefficient_for_crew(parsed.rowers, 0.07),
            rower_boat_fraction: 0.05,
            added_mass_fraction: ModelConstants::DEFAULT_ADDED_MASS_FRACTION,
            own_rigging: false,
        })
    }

    /// `m_sys* = (m_b + m_cox + n_oars·m_oar + Σ m_r)·(1 + %added)` (4.3, 4.5)
    /// with the rowers' body masses `masses_kg`.
    pub fn system_star_kg(&self, masses_kg: &[f64]) -> f64 {
        let oars = (self.class.rowers * self.class.oars_per_rower()) as f64 * self.oar.mass_kg;
        (self.boat_mass_kg + self.cox_kg + oars + masses_kg.iter().sum::<f64>()) * (1.0 + self.added_mass_fraction)
    }

    /// The oar `rower` pulls in this boat: the boat's, or her own with [`TargetBoat::own_rigging`].
    pub fn oar_of(&self, rower: &LineupRower) -> OarGeometry {
        let (oar, inboard) = if self.own_rigging { (&rower.rigging.oar, rower.rigging.inboard_m) } else { (&self.oar, self.inboard_m) };
        OarGeometry::new(oar.length_m, inboard, oar.handle_center_m, oar.blade_center_m, oar.mass_kg)
    }

    /// The side of `seat` in a sweep boat by the standard rig (docs/formats.md:
    /// seat 1, the bow, starboard, then alternating, so the stroke seat of
    /// an even crew is port); `None` in a sculling boat.
    pub fn seat_side(&self, seat: Seat) -> Option<Side> {
        (!self.class.sculling).then_some(if seat.number() % 2 == 1 { Side::Starboard } else { Side::Port })
    }

    /// Checks the boat's values.
    ///
    /// # Errors
    /// [`LineupError::Invalid`] naming the value.
    pub fn validate(&self) -> Result<(), LineupError> {
        let checks = [
            ("boat_mass_kg", self.boat_mass_kg, self.boat_mass_kg > 0.0),
            ("cox_kg", self.cox_kg, self.cox_kg >= 0.0),
            ("oar.length_m", self.oar.length_m, self.oar.length_m > self.inboard_m),
            ("oar.mass_kg", self.oar.mass_kg, self.oar.mass_kg > 0.0),
            ("inboard_m", self.inboard_m, self.inboard_m > self.oar.handle_center_m),
            ("drag_c1", self.drag_c1, self.drag_c1 > 0.0),
            ("rower_boat_fraction", self.rower_boat_fraction, (0.0..1.0).contains(&self.rower_boat_fraction)),
            ("added_mass_fraction", self.added_mass_fraction, self.added_mass_fraction >= 0.0),
        ];
        for (field, value, ok) in checks {
            if !(ok && value.is_finite()) {
                return Err(LineupError::Invalid {
                    context: format!("target {}", self.class.name()),
                    field: field.to_owned(),
                    value: value.to_string(),
                    limit: "out of its range (inboard above the handle centre and below the oar length, masses and C1 > 0)".to_owned(),
                });
            }
        }
        Ok(())
    }
}
