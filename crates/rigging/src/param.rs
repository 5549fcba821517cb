//! The rigging parameters a change or a sweep axis can vary.

use serde::{Deserialize, Serialize};

/// A rigging parameter that a change or a sweep axis can vary.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Param {
    /// Inboard `l_in`, oar length fixed (`l_out` changes by the opposite amount).
    Inboard,
    /// Foot-stretcher position, + towards the bow; moves the handle path with it.
    FootStretcher,
    /// Span (sculling) or spread (sweep); only the validity checks see it.
    /// Also read as `Spread` in sweep files.
    #[serde(alias = "Spread")]
    Span,
    /// Oar length, inboard fixed (`l_out` and `I_gate` change).
    OarLength,
    /// Blade area as a factor of the session's (1.0 = as recorded): scales
    /// the blade coefficient `C2` ([`crate::Mode::Hydrodynamic`] only).
    BladeArea,
    /// Her handle work per stroke as a factor of the session's (1.0 = as
    /// recorded) ([`crate::Mode::Hydrodynamic`] and [`crate::Mode::PowerConstrained`]).
    Power,
    /// Her whole stroke moved in time, in **ms** (+ later, − earlier; her
    /// work kept): technique, not rigging ([`crate::RiggingModel::catch_shift_limits_ms`]).
    CatchShift,
}

impl Param {
    /// All parameters.
    pub const ALL: [Param; 7] =
        [Param::Inboard, Param::FootStretcher, Param::Span, Param::OarLength, Param::BladeArea, Param::Power, Param::CatchShift];

    /// The name in CSV column headers: `inboard`, `foot_stretcher`, `span`,
    /// `oar_length`, `blade_area`, `power`, `catch_shift_ms`.
    pub fn column(self) -> &'static str {
        match self {
            Param::Inboard => "inboard",
            Param::FootStretcher => "foot_stretcher",
            Param::Span => "span",
            Param::OarLength => "oar_length",
            Param::BladeArea => "blade_area",
            Param::Power => "power",
            Param::CatchShift => "catch_shift_ms",
        }
    }

    /// Whether the parameter is a factor (1.0 = as recorded) rather than a change in m.
    pub fn is_factor(self) -> bool {
        matches!(self, Param::BladeArea | Param::Power)
    }

    /// The value that means "as recorded": 0 m for a change, 1 for a factor.
    pub fn unchanged(self) -> f64 {
        if self.is_factor() {
            1.0
        } else {
            0.0
        }
    }
}
