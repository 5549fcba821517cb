//! The commands of the `rowdyn` binary, as a library so that benchmarks and
//! tests can call them without a process (the binary in `main.rs` only
//! parses the command line).
//!
//! Each module is one command (`output`, `checks`, `limits` and `progress`
//! are what every command shares); the work is the `rowdyn` facade's, the
//! page and figures `rowdyn-report`'s, the explorer `rowdyn-explorer`'s.

// Commands report their errors to the user (anyhow, one line each); the
// library crates document theirs.
#![allow(clippy::missing_errors_doc)]

pub mod analyze;
pub mod calibrate;
pub mod checks;
pub mod finite;
pub mod init;
pub mod limits;
pub mod lineup;
pub mod output;
pub mod progress;
pub mod report;
pub mod serve;
pub mod strokes;
pub mod sweep;
pub mod synth;
