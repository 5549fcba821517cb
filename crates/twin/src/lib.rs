//! # rowdyn-twin
//!
//! Synthetic "twin" crews: a physically consistent crew simulated to its
//! periodic steady state and written out as the channels a logger records,
//! with a known foot-force sensor error and noise. A twin is the truth an
//! experiment is checked against: analyse and calibrate its recording, then
//! compare with [`Truth`].
//!
//! Each rower follows smooth periodic profiles of oar angle, handle force and
//! relative motion. The boat's surge equation (docs/model.md (4.18)) with drag
//! `C1·v²` is integrated to its periodic steady state by shooting on the
//! catch speed; gate forces come from the inverse oar mechanics of docs/model.md
//! §3 and foot forces from the rower's own equation of motion (4.15), so every
//! method of the model is exact on the twin up to filtering and averaging.
//!
//! A twin whose spec gives a blade law ([`TwinBlade`]) is instead simulated
//! forward — oar, slipping blade, rowers and boat coupled (docs/model.md §8) —
//! and can be simulated at a second rigging ([`TwinChange`]) with every
//! rower keeping her work: truth for a rigging change.
//!
//! A twin's logger can be as wrong as a real gate-only PowerLine logger
//! (docs/model.md §9): a scale error per gate sensor, an impeller whose
//! scale is off or a stuck `Speed` channel, a `Distance` channel of zeros,
//! GPS fixes or one that runs backwards, a tilted accelerometer, and
//! `GateForceY` written with PowerLine's sign ([`DistanceChannel`],
//! [`GateForceY`]); `truth.json` then says what it got wrong
//! ([`SensorTruth`]) and answers the spec's rigging questions by simulation
//! ([`WhatIf`], [`WhatIfTruth`]). `fixtures/twins/real/` has such crews.
//!
//! This crate is separate from `rowdyn-dynamics` so that users of the model
//! do not compile a random-number generator.
//!
//! ## Example: a twin double, its sensor error and the model
//!
//! ```
//! use rowdyn_dynamics::{Analysis, AnalysisOptions, CrewModel, CrewStroke, FootCorrection, ProcessSettings, Variant};
//! use rowdyn_twin::{Twin, TwinSpec};
//! # let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/twins/lw2x_32.ron");
//! // A lightweight double whose foot-force sensors read wrong (see the file).
//! let twin = Twin::new(TwinSpec::load(&path)?)?;
//! let (recording, truth) = twin.record()?; // 40 s of logger channels + the truth
//!
//! let stroke = CrewStroke::from_recording(&twin.crew, &recording, &ProcessSettings::default())?;
//! let model = CrewModel::from_stroke(&twin.crew, &twin.constants, stroke)?;
//! let before = Analysis::run(&model, &AnalysisOptions::default());
//! // The sensor error leaves the rowers metres from where they started…
//! assert!(before.rower_motion.forces.return_error_m.as_ref().is_some_and(|e| e[1] > 1.0));
//!
//! // …and the true correction brings them back.
//! let correction = FootCorrection::for_crew(&twin.crew, truth.correction())?;
//! let after = model.evaluate(&correction, Variant::Measured)?;
//! assert!(after.motions.iter().all(|m| m.return_error_m().abs() < 0.05));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![deny(missing_docs)]

mod blade;
mod coach;
mod error;
mod export;
mod logger;
mod spec;
mod truth;
mod twin;
mod what_if;
mod write;

pub use error::TwinError;
pub use export::{TwinGateMetrics, TwinPiece, TwinStrokeRow, TWIN_SLIP_THRESHOLD};
pub use spec::{
    Accelerometer, DistanceChannel, GateForceY, Noise, Piece, SensorError, SpeedChannel, SpeedSensor, TwinBlade, TwinChange, TwinRower,
    TwinSpec, TwinStroke, WhatIf,
};
pub use truth::{BladeTruth, GateTruth, ReferenceTruth, SensorTruth, Truth, WhatIfTruth};
pub use twin::{SteadyState, Twin};
pub use write::{write_canonical_csv, write_powerline_trace, ExportStyle, SessionFiles, SessionLayout};
