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
//!
//! ## Example: a twin double, its foot-force error, and the model
//!
//! ```
//! use rowdyn_dynamics::{
//!     Analysis, AnalysisOptions, CrewModel, CrewStroke, FootCorrection, ProcessSettings, Twin, TwinSpec, Variant,
//! };
//! # let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/twins/lw2x_32.ron");
//! // A lightweight double whose foot-force sensors read wrong (see the file).
//! let twin = Twin::new(TwinSpec::load(&path)?)?;
//! let (recording, truth) = twin.record()?; // 40 s of logger channels + the truth
//!
//! let stroke = CrewStroke::from_recording(&twin.crew, &recording, &ProcessSettings::default())?;
//! let model = CrewModel::from_stroke(&twin.crew, &twin.constants, stroke)?;
//! let before = Analysis::run(&model, &AnalysisOptions::default());
//!
//! // The sensor error leaves the rowers metres from where they started…
//! assert!(before.rower_motion.forces.return_error_m.as_ref().is_some_and(|e| e[1] > 1.0));
//! // …and the true correction brings them back.
//! let correction = FootCorrection { gain: truth.foot_gain.clone(), offset_n: truth.foot_offset_n.clone() };
//! let after = model.evaluate(&correction, Variant::Measured)?;
//! assert!(after.motions.iter().all(|m| m.return_error_m().abs() < 0.05));
//! # Ok::<(), rowdyn_dynamics::DynamicsError>(())
//! ```

#![deny(missing_docs)]

mod analysis;
mod blade;
mod constants;
mod crew;
mod error;
mod forward;
mod mass;
mod model;
mod motion;
mod oar;
mod ron_file;
mod session;
mod stroke;
mod synth;
mod twin_blade;
#[cfg(test)]
mod test_support;

pub use analysis::{Analysis, AnalysisOptions, BoatAccelResult, BoatAccelResults, RowerMotionResult, RowerMotionResults, StrokeSummary};
pub use constants::{drag_coefficient_for_crew, rankine_added_mass_fraction, ModelConstants, ModelOverrides, Provenance};
pub use blade::{blade_along_velocity, blade_normal_velocity, Blade, BladeLaw};
pub use crew::{Boat, BoatClass, Crew, Oar, Rigging, Rower, Side};
pub use error::DynamicsError;
pub use forward::{
    simulate_period, solve_periodic, BaselineDrive, CrewSample, DriveEnd, DriveEndKind, Effort, ForceCurve, ForwardBaseline, ForwardCrew, ForwardRower, Integrator,
    ForwardSettings, PeriodResult, PeriodicSpline, PeriodicState, RowerAudit, RowerProfile, RowerSample, SimulationFailure, SolveOptions, Trajectory,
    TrajectoryPoint, UniformSpline,
};
pub use mass::Masses;
pub use model::{
    periodic_lowpass, CorrectionProfile, CrewModel, Evaluation, FootCorrection, HullMass, Resistance, RowerKinetics, RowerMotionMethod,
    Variant,
};
pub use motion::{rmse, RowerMotion};
pub use oar::{handle_position_m, OarForces, OarGeometry, OarState};
pub use ron_file::{parse_ron, read_ron_file, ron_options};
pub use session::{DataFormat, Manifest, Session};
pub use stroke::{CrewStroke, FilterScope, ProcessSettings, RowerStroke, Segmentation};
pub use twin_blade::{BladeTruth, ReferenceTruth, TwinBlade, TwinChange};
pub use synth::{
    write_canonical_csv, write_powerline_trace, Noise, Piece, SensorError, SteadyState, Truth, Twin, TwinRower, TwinSpec, TwinStroke,
};
