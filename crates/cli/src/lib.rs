//! The commands of the `rowdyn` binary, as a library so that benchmarks and
//! tests can call them without a process (the binary in `main.rs` only
//! parses the command line).
//!
//! Each module is one command (`output`, `checks`, `limits` and `progress`
//! are what every command shares); the work is the `rowdyn` facade's, the
//! page and figures `rowdyn-report`'s, the explorer `rowdyn-explorer`'s.
//!
//! A command runs as the binary runs it, from its parsed arguments:
//!
//! ```
//! use clap::Parser;
//!
//! #[derive(Parser)]
//! enum Command {
//!     Analyze(rowdyn_cli::analyze::AnalyzeArgs),
//! }
//!
//! # let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
//! let session = root.join("fixtures/sessions/lw2x_32/lw2x_32.ron");
//! let json = std::env::temp_dir().join(format!("rowdyn-cli-doc-{}.json", std::process::id()));
//! let args = ["rowdyn", "analyze", session.to_str().expect("a path"), "--json", json.to_str().expect("a path")];
//! let Command::Analyze(analyze) = Command::try_parse_from(args)?;
//! rowdyn_cli::analyze::run(&analyze)?;
//! assert!(std::fs::read_to_string(&json)?.contains("\"rate_spm\""));
//! # std::fs::remove_file(&json)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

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
