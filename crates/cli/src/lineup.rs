//! `rowdyn match A.ron B.ron … [--class CLASS] [--top N] [--json FILE|-]`:
//! the line-ups whose force-curve signatures are closest.

use std::path::PathBuf;

use rowdyn::dynamics::LineUps;

use crate::output::{say, write_json};

/// Arguments of `match`.
#[derive(Debug, clap::Args)]
pub struct MatchArgs {
    /// Session manifests of one boat class and seat count; every rower of every one is a candidate.
    #[arg(required = true)]
    sessions: Vec<PathBuf>,
    /// The boat to fill (default: the sessions' own class; e.g. `2x` from quads' scullers).
    #[arg(long, value_name = "CLASS")]
    class: Option<String>,
    /// How many line-ups to list.
    #[arg(long, value_name = "N", default_value_t = 5)]
    top: usize,
    /// Write the result as JSON to FILE (`-` = stdout) instead of a summary.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
}

/// Runs `match`.
pub fn run(args: &MatchArgs) -> anyhow::Result<()> {
    let lineups = rowdyn::match_sessions(&args.sessions, args.class.as_deref(), args.top)?;
    match &args.json {
        Some(target) => write_json(&lineups, target),
        None => {
            print(&lineups);
            Ok(())
        }
    }
}

fn print(l: &LineUps) {
    say!(
        "{} candidates for a {} ({} seats); signatures compared by their RMS difference (units of the mean force)",
        l.candidates.len(),
        l.class,
        l.seats
    );
    for (k, c) in l.candidates.iter().enumerate() {
        let side = c.side.map(|s| format!(" {s:?}")).unwrap_or_default();
        say!("  [{k}] {} seat {} ({}){side}", c.session, c.seat, c.name);
    }
    say!();
    say!("closest line-ups ({}):", l.search.method);
    for (rank, lineup) in l.lineups.iter().enumerate() {
        let names: Vec<String> = lineup
            .rowers
            .iter()
            .map(|&i| {
                let c = &l.candidates[i];
                format!("{} {} ({})", c.session, c.seat, c.name)
            })
            .collect();
        say!(
            "  {}. RMS difference {:.4}, correlation {:.4}: {}",
            rank + 1,
            lineup.mean_rms_difference,
            lineup.mean_correlation,
            names.join(", ")
        );
    }
}
