//! # rowdyn
//!
//! The rowdyn pipeline in one crate, as ripgrep's `grep` crate is to its
//! parts: **open → analyse → calibrate → prepare a sweep → evaluate**. One
//! entry point, [`Session::open`], opens any session (a manifest, a
//! PowerLine trace behind one, a whole PowerLine CSV export, a piece of it,
//! under a bad-data policy); the [`Session`] it gives offers every step as a
//! method, and each answer is plain data, its tables ([`Table`]) included.
//! The command line, the HTML report, the explorer and the Python package
//! only render these answers, so a program that uses them gets the command
//! line's numbers. Each step's own crate is re-exported ([`signal`],
//! [`dynamics`], [`calibration`], [`rigging`]) for everything beyond the
//! pipeline.
//!
//! ## Example: what-if for seat 1
//!
//! Open the shipped lightweight double, analyse it, calibrate its foot
//! forces, and ask what 2 cm more inboard for the bow rower would do:
//!
//! ```
//! use rowdyn::rigging::{CrewChange, RiggingChange, RiggingModel};
//! use rowdyn::dynamics::Seat;
//!
//! # let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
//! # let path = root.join("fixtures/sessions/lw2x_32/lw2x_32.ron");
//! let session = rowdyn::Session::open(&path, &rowdyn::OpenOptions::default())?;
//! let report = session.analyse(&Default::default())?;
//! println!("{} strokes at {:.1} str/min", report.analysis.strokes.kept, report.analysis.strokes.rate_spm);
//!
//! // Every table of the analysis is data: rows of cells with units.
//! let methods = report.boat_methods_table();
//! println!("{}: {}", methods.columns[1], methods.rows[2][1]);
//!
//! // The balanced objective, as `rowdyn calibrate` uses by default.
//! let calibration = session.calibrate(&Default::default(), None)?;
//! let rigging = RiggingModel::new(session.model()?, &calibration.correction())?;
//!
//! let bow = Seat::new(1).expect("seat 1");
//! let change = CrewChange::none().with(bow, RiggingChange { inboard_m: 0.02, ..RiggingChange::NONE });
//! let outcome = rigging.evaluate(&change)?;
//! println!("{:.4} → {:.4} m/s", rigging.baseline_mean_speed_mps(), outcome.mean_speed_mps);
//! // The default mode, Hydrodynamic (docs/model.md §8): the blade slips by the
//! // law fitted on the session and the stroke is periodic.
//! assert_eq!(rigging.mode(), rowdyn::rigging::Mode::Hydrodynamic);
//! assert!((rigging.baseline_mean_speed_mps() - 4.5279).abs() < 5e-4);
//!
//! // A seat the double does not have is an error naming it, not a silent no-op.
//! let stroke_of_a_quad = CrewChange::none().with(Seat::new(4).expect("seat 4"), RiggingChange::NONE);
//! assert!(rigging.evaluate(&stroke_of_a_quad).unwrap_err().to_string().contains("seat 4"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! A sweep file (docs/formats.md) is prepared in one call, calibrated first when it
//! says `calibrate: true`, exactly as `rowdyn sweep` prepares it:
//!
//! ```
//! # let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
//! let sweep = rowdyn::PreparedSweep::load(&root.join("fixtures/sweeps/lw2x_inboard.ron"))?;
//! let summary = sweep.run(1, &mut std::io::sink(), &|_| {})?;
//! println!("{} configurations, {} feasible", summary.configurations, summary.feasible);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![deny(missing_docs)]

mod analysis;
mod blade;
mod coach;
mod error;
mod export;
pub mod finite;
pub mod limits;
mod lineup;
mod open;
mod pipeline;
mod strokes;
mod sweep;
mod sweep_line;
pub mod table;
mod tables;
mod technique;
pub mod text;

pub use analysis::{AnalysisReport, SegmentAccel, SegmentRow, SegmentedReport, StrokeTotals};
pub use blade::{blade_section, BladeRow, BladeSection};
pub use coach::{coach_stroke_tables, coach_tables, coach_threshold_note, COACH_SEATS_PER_TABLE};
pub use error::Error;
pub use export::{export_extras, ExportExtras, ExportSummary, PieceRow};
pub use lineup::{is_squad_file, squad_of, PanelCandidate, SeatRacing};
pub use open::{OpenOptions, Session, SpeedOrigin};
pub use pipeline::{
    analyse, calibrate_jointly, calibrate_jointly_until, calibrate_session, check_calibratable, model, model_with, CalibrateOptions,
    CalibrationReport, FitReport, SessionData,
};
pub use rowdyn_session::Assumed;
pub use strokes::{SegmentStrokes, SegmentedStrokes, StrokesReport};
pub use sweep::{OptimiseReport, PreparedRigging, PreparedSweep, SweepReport, SweepSlice};
#[cfg(feature = "parquet")]
pub use sweep::{KEY_ASSUMED, KEY_NOTES};
pub use sweep_line::{ModeLine, SweepLine};
pub use table::{Cell, Column, Table};
pub use tables::{assumed_table, comparison_table, marker_name, section_status};
pub use technique::{match_sessions, squad_of_sessions, stroke_by_stroke, technique};

/// Units, readers, filtering, strokes and averaging (`rowdyn-signal`).
pub use rowdyn_signal as signal;

/// The crew model: oar mechanics, masses, rower and boat motion (`rowdyn-dynamics`).
pub use rowdyn_dynamics as dynamics;

/// Session files: manifests, PowerLine exports, their schemas and the loaded session (`rowdyn-session`).
pub use rowdyn_session as session;

/// Foot-force calibration and model-parameter fits (`rowdyn-calibration`).
pub use rowdyn_calibration as calibration;

/// Rigging what-ifs, sweep files and sweeps (`rowdyn-rigging`).
pub use rowdyn_rigging as rigging;
