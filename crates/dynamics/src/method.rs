//! The model's methods, as named in files, messages and JSON: which boat
//! acceleration feeds the rowers' relative acceleration ([`Variant`]), the
//! ways of getting a rower's relative motion ([`RowerMotionMethod`]) and
//! the two boat-acceleration methods ([`BoatAccelMethod`]) of docs/model.md §5.

use serde::{Deserialize, Serialize};

/// Which boat acceleration feeds the rowers' relative acceleration (docs/model.md §5–6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Variant {
    /// The measured boat acceleration (default).
    #[default]
    Measured,
    /// The modelled one: `ü_r` recomputed once with `ẍ_b,mod` of the measured variant.
    Modelled,
}

/// The ways of getting a rower's relative motion: the thesis' four
/// (docs/model.md §5) and, for crews with gate sensors only, `crew` (the crew's
/// total motion from the boat, split by handle path; `crew_total.rs`) and
/// `kinematic` (a fitted function of the handle path; `kinematic.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum RowerMotionMethod {
    /// Kinematics of the handle path and an arm model.
    Handle,
    /// Foot and handle forces on the rower (4.15, 4.20).
    Forces,
    /// The seat position.
    Seat,
    /// The system equation (4.18) solved for one rower, the others by `Forces`.
    System,
    /// The system equation (4.18) solved for the whole crew from the measured
    /// boat acceleration, split into rowers by their handle paths.
    Crew,
    /// The centre of mass as a fitted function of the handle path
    /// ([`crate::KinematicParameters`]; needs a fit, see [`crate::CrewModel::kinematic`]).
    Kinematic,
}

impl RowerMotionMethod {
    /// All methods in report order.
    pub const ALL: [RowerMotionMethod; 6] = [
        RowerMotionMethod::Forces,
        RowerMotionMethod::System,
        RowerMotionMethod::Handle,
        RowerMotionMethod::Seat,
        RowerMotionMethod::Crew,
        RowerMotionMethod::Kinematic,
    ];

    /// The method's name in files and JSON.
    pub fn name(self) -> &'static str {
        match self {
            RowerMotionMethod::Handle => "handle",
            RowerMotionMethod::Forces => "forces",
            RowerMotionMethod::Seat => "seat",
            RowerMotionMethod::System => "system",
            RowerMotionMethod::Crew => "crew",
            RowerMotionMethod::Kinematic => "kinematic",
        }
    }
}

impl std::fmt::Display for RowerMotionMethod {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The two boat-acceleration methods (docs/model.md §5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum BoatAccelMethod {
    /// `F_foots` (3.20): gate and foot forces on the hull.
    FFoots,
    /// `m_sys` (4.18): blade forces and the rowers' motion on the whole system.
    MSys,
}

impl BoatAccelMethod {
    /// The method's name in files and JSON: `f_foots` or `m_sys`.
    pub fn name(self) -> &'static str {
        match self {
            BoatAccelMethod::FFoots => "f_foots",
            BoatAccelMethod::MSys => "m_sys",
        }
    }
}

/// A method of the model, as named in messages and JSON.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Method {
    /// A rower-motion method.
    RowerMotion(RowerMotionMethod),
    /// A boat-acceleration method.
    BoatAccel(BoatAccelMethod),
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Method::RowerMotion(m) => m.name(),
            Method::BoatAccel(m) => m.name(),
        })
    }
}
