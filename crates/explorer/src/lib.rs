//! # rowdyn-explorer
//!
//! The live rigging explorer the thesis' appendix C sketched (`rowdyn
//! serve`): a session opened, analysed and calibrated once through the
//! `rowdyn` facade, then rigging what-ifs answered from one local web page
//! and a JSON API (axum on tokio).
//!
//! * [`Explorer`] holds the session and answers requests through the rigging
//!   library ([`rowdyn::rigging::RiggingModel::evaluate`]); the page, the
//!   command line and the tests share that one code path.
//! * [`api`] is the JSON API (docs/cli.md, `rowdyn serve`): bounded
//!   requests, unknown fields refused, errors that name the field.
//! * [`lineup`] is the line-up panel's API (`rowdyn serve --candidates`):
//!   one line-up of the candidates evaluated by the facade's
//!   [`rowdyn::SeatRacing`], the engine of `rowdyn lineup`.
//! * [`router`] and [`serve`] are the HTTP side; nothing here writes a file.
//!   Only requests for this machine's loopback names are answered, and a
//!   request body must arrive in time ([`AllowedHosts`], [`ServeOptions`]).
//!
//! ## Example
//!
//! ```
//! use rowdyn::dynamics::Seat;
//! use rowdyn_explorer::api::{EvaluateRequest, SeatChange};
//! use rowdyn_explorer::Explorer;
//!
//! # let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
//! let explorer = Explorer::open(&root.join("fixtures/sessions/lw2x_32/lw2x_32.ron"))?;
//! let answer = explorer.evaluate(&EvaluateRequest {
//!     mode: None,
//!     changes: vec![SeatChange { inboard_m: 0.02, ..SeatChange::none(Seat::BOW) }],
//! })?;
//! assert!(answer.feasible && answer.mean_speed_change_mps.is_some());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![deny(missing_docs)]

pub mod api;
mod error;
mod explorer;
mod guard;
pub mod lineup;
mod response;
mod router;

pub use error::ExplorerError;
pub use explorer::{Explorer, BASELINE_MODE, MODES};
pub use guard::{AllowedHosts, ServeOptions};
pub use router::{router, serve};
