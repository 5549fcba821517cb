//! # rowdyn-dynamics
//!
//! The forward dynamic model of a rowing crew (docs/model.md §1, §3–5): the crew
//! and its rigging, oar mechanics (gate force → handle and
//! blade forces), masses and drag, the four rower-motion methods and the two
//! boat-acceleration methods, and their quality measures. Rowers are named by
//! [`Seat`]; per-rower inputs such as the [`FootCorrection`] are keyed by
//! seat and checked against the crew. The blade laws ([`Blade`],
//! [`BladeLaw`]) and the forward simulation of a stroke with a slipping blade
//! ([`ForwardCrew`], [`solve_periodic`], [`ForwardBaseline`]; docs/model.md §8)
//! are here, for the rigging model and the twin alike. The synthetic twin
//! crews live in `rowdyn-twin`, the loading of session files (manifests,
//! PowerLine exports) in `rowdyn-session`, the whole pipeline in the `rowdyn`
//! crate.
//!
//! Data flow: a crew and its recording (`rowdyn_session::Session::load`) →
//! [`CrewStroke::from_recording`] (the signal chain) →
//! [`CrewModel::from_stroke`] → [`Analysis::run`].
//!
//! ## Example: the shipped double, its foot-force error, and the model
//!
//! ```
//! use rowdyn_dynamics::{Analysis, AnalysisOptions, CrewModel, CrewStroke, FootCorrection, ProcessSettings, RowerCorrection, Seat, Variant};
//! # let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/sessions/lw2x_32/lw2x_32.ron");
//! // A lightweight double whose foot-force sensors read wrong (a twin: the truth is known).
//! let session = rowdyn_session::Session::load(&path)?;
//! let stroke = CrewStroke::from_recording(&session.crew, &session.recording, &ProcessSettings::default())?;
//! let model = CrewModel::from_stroke(&session.crew, &session.constants, stroke)?;
//! let before = Analysis::run(&model, &AnalysisOptions::default());
//!
//! // The sensor error leaves the rowers metres from where they started…
//! assert!(before.rower_motion.forces.return_error_m.as_ref().is_some_and(|e| e[1] > 1.0));
//!
//! // …and the true correction, one entry per seat, brings them back.
//! let seat = |n| Seat::new(n).expect("a seat number");
//! let correction = FootCorrection::for_crew(&session.crew, [
//!     RowerCorrection { seat: seat(1), gain: 0.99, offset_n: -43.5 },
//!     RowerCorrection { seat: seat(2), gain: 0.947, offset_n: -52.1 },
//! ])?;
//! let after = model.evaluate(&correction, Variant::Measured)?;
//! assert!(after.motions.iter().all(|m| m.return_error_m().abs() < 0.05));
//!
//! // A correction that forgets a rower is refused, naming her.
//! let half = FootCorrection::for_crew(&session.crew, [RowerCorrection { seat: seat(1), gain: 0.99, offset_n: -43.5 }]);
//! assert!(half.unwrap_err().to_string().contains("rower 2"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![deny(missing_docs)]

mod analysis;
mod bias;
mod blade;
mod choose_speed;
mod coach_table;
mod constants;
mod correction;
mod crew;
mod crew_return;
mod crew_total;
mod data_report;
mod error;
pub mod faults;
mod forward;
mod gate_frame;
mod gate_traces;
mod handle_power;
mod kinematic;
mod lineup;
mod mass;
mod method;
mod model;
mod motion;
mod oar;
mod per_stroke;
mod plausible;
mod root;
mod signatures;
mod speed;
mod speed_choice;
mod speed_estimate;
mod stroke;
mod stroke_table;
mod synchrony;
#[cfg(test)]
mod test_support;

pub use analysis::{Analysis, AnalysisOptions, BoatAccelResult, BoatAccelResults, RowerMotionResult, RowerMotionResults, StrokeSummary};
pub use bias::{AccelBias, BIAS_SIGNIFICANCE, GRAVITY_MPS2};
pub use blade::{blade_along_velocity, blade_normal_velocity, Blade, BladeLaw};
pub use coach_table::{
    coach_table, coach_table_of, combine_gates, CoachMetric, CoachSettings, CoachStroke, CoachTable, CoachUnit, GateCoachStroke,
    SeatCoachStroke, SeatCoachSummary, SlipThreshold, COACH_FORCE, COACH_METRICS, COACH_SCULLER_GATES, SCULLING_SLIP_THRESHOLD_N,
    SWEEP_SLIP_THRESHOLD_N,
};
pub use constants::{drag_coefficient_for_crew, rankine_added_mass_fraction, ModelConstants, ModelOverrides, Provenance};
pub use correction::{CorrectionProfile, FootCorrection, RowerCorrection};
pub use crew::{Boat, BoatClass, Crew, Oar, Rigging, Rower};
pub use crew_return::{CrewReturnCheck, ReturnBoundPart, ReturnCause, ReturnInput, ANGLE_ZERO_RAD, MIN_SPEED_RELATIVE, RETURN_FLOOR_M};
pub use crew_total::CrewTotal;
pub use data_report::DataReport;
pub use error::DynamicsError;
pub use forward::{
    simulate_period, solve_periodic, BaselineDrive, CrewSample, DriveEnd, DriveEndKind, Effort, ForceCurve, ForwardBaseline, ForwardCrew,
    ForwardRower, ForwardSettings, Integrator, PeriodResult, PeriodicSpline, PeriodicState, RowerAudit, RowerProfile, RowerSample,
    SimulationFailure, SolveOptions, Trajectory, TrajectoryPoint, UniformSpline,
};
pub use gate_frame::{GateForceYConvention, GateFrameCheck, GateLean, SideCheck, DRIVE_FORCE_SHARE, MIN_CORRELATION};
pub use gate_traces::{CrewGates, GateTrace};
pub use kinematic::{
    ArmsKey, KinematicBasis, KinematicFold, KinematicModel, KinematicParameters, KinematicReport, KinematicShape, KinematicSolver,
    KINEMATIC_LOWPASS_HZ, KINEMATIC_PARAMETERS, THESIS_WINDOW_S,
};
pub use lineup::{binomial, closest_lineups, Candidate, LineUp, LineUpSearch, LineUps, EXHAUSTIVE_LIMIT};
pub use mass::Masses;
pub use method::{BoatAccelMethod, Method, RowerMotionMethod, Variant};
pub use model::{work_per_stroke_j, CrewModel, Evaluation, HullMass, Resistance, RowerKinetics, INVERTED_FOOT_SHARE};
pub use motion::{periodic_lowpass, rmse, skill, standard_deviation, stroke_mean, RowerMotion, NEGATIVE_SKILL_NOTE};
pub use oar::{handle_position_m, to_boat_frame, to_oar_frame, OarForces, OarGeometry, OarState};
pub use per_stroke::{SkippedStroke, StrokeByStroke, StrokeRow, Trend, MIN_STROKE_SAMPLES};
pub use plausible::CrewLimits;
pub use root::nearest_root;
pub use rowdyn_signal::{Seat, Side};
pub use signatures::{rower_signature, CrewSignatures, RowerSignature, SIGNATURE_MEASURE, SIGNATURE_POINTS};
pub use speed::{SpeedChannel, FLAT_SPEED_SD_MPS};
pub use speed_choice::{DistanceReading, GivenSpeed, PhysicsCheck, SpeedChoice, SpeedSource};
pub use speed_estimate::{
    BandedSpeed, EnergySpeedRange, InputEffect, InputShift, Reconciler, SpeedBandRule, SpeedContradiction, SpeedEstimates, SpeedInput,
    BLADE_EFFICIENCY_RANGE,
};
pub use stroke::{CrewStroke, FilterScope, ProcessSettings, RowerStroke, Segmentation};
pub use stroke_table::{
    compare_with_logger, stroke_metrics, GateComparison, GateStrokeMetrics, LoggerComparison, MetricDifference, RowerPowerComparison,
    RowerStrokeMetrics, StrokeComparison, StrokeGateComparison, StrokeMetrics,
};
pub use synchrony::{RowerTiming, SeatSynchrony, Spread, Synchrony};
