//! # rowdyn-dynamics
//!
//! The forward dynamic model of a rowing crew (MODEL.md §1, §3–5): the crew
//! and its rigging, session manifests, oar mechanics (gate force → handle and
//! blade forces), masses and drag, the four rower-motion methods and the two
//! boat-acceleration methods, their quality measures, and a synthetic "twin"
//! crew simulated to its periodic steady state.
//!
//! Data flow: [`Session::load`] → [`CrewStroke::from_recording`] (the signal
//! chain) → [`CrewModel::new`] → [`Analysis::run`].

#![deny(missing_docs)]

mod analysis;
mod constants;
mod crew;
mod error;
mod mass;
mod model;
mod motion;
mod oar;
mod ron_file;
mod session;
mod stroke;
mod synth;
#[cfg(test)]
mod test_support;

pub use analysis::{Analysis, AnalysisOptions, BoatAccelResult, BoatAccelResults, RowerMotionResult, RowerMotionResults, StrokeSummary};
pub use constants::{drag_coefficient_for_crew, rankine_added_mass_fraction, ModelConstants, ModelOverrides, Provenance};
pub use crew::{Boat, BoatClass, Crew, Oar, Rigging, Rower, Side};
pub use error::DynamicsError;
pub use mass::Masses;
pub use model::{periodic_lowpass, CrewModel, Evaluation, FootCorrection, HullMass, Resistance, RowerKinetics, RowerMotionMethod, Variant};
pub use motion::{rmse, RowerMotion};
pub use oar::{handle_position_m, OarForces, OarGeometry, OarState};
pub use ron_file::{parse_ron, read_ron_file, ron_options};
pub use session::{DataFormat, Manifest, Session};
pub use stroke::{CrewStroke, FilterScope, ProcessSettings, RowerStroke, Segmentation};
pub use synth::{write_canonical_csv, Noise, Piece, SensorError, SteadyState, Truth, Twin, TwinRower, TwinSpec, TwinStroke};
