//! # rowdyn-report
//!
//! The HTML report of a session (`rowdyn report`) and the SVG figures of
//! `rowdyn analyze --plots` and `rowdyn sweep --plots`. It renders what the
//! `rowdyn` facade answers — the analysis, its tables, the calibration, the
//! strokes, the technique what-ifs, a sweep's slice — and decides nothing
//! about the numbers. Nothing here writes a file: [`Report::render`] gives
//! the page and its figures as [`ReportFile`]s, and the caller writes them
//! (the command line atomically).
//!
//! ## Example
//!
//! ```
//! # let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
//! let session = rowdyn::Session::open(&root.join("fixtures/sessions/lw2x_32/lw2x_32.ron"), &Default::default())?;
//! let report = rowdyn_report::session_report(&session, None, 0, &Default::default())?;
//! let files = report.render()?;
//! let page = files.iter().find(|f| f.name == "index.html").expect("the page");
//! assert!(page.contents.contains("<table id=\"boat-methods\">"));
//! assert!(page.contents.contains("<table id=\"coach\">"));
//! assert!(files.iter().any(|f| f.name == "boat-accel.svg"));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![deny(missing_docs)]

mod analysis;
mod build;
mod crew;
mod error;
mod export;
mod figures;
mod heat_map;
mod line_plot;
mod page;
mod rigging;
pub mod svg;

pub use build::session_report;
pub use error::{check_finite_text, ReportError};
pub use figures::{session_figures, Calibrated, Figure};
pub use heat_map::sweep_figures;
pub use line_plot::sweep_line_figure;
pub use page::{table_html, Report, ReportFile, Section};
