//! `rowdyn match A.ron B.ron … [--class CLASS] [--top N] [--json FILE|-]`:
//! the line-ups whose force-curve signatures are closest; `rowdyn lineup
//! A.ron B.ron … --class CLASS`: the line-ups ranked by the speed the
//! forward model predicts for them (virtual seat racing).

use std::path::PathBuf;

use rowdyn::dynamics::{LineUps, Seat};
use rowdyn::rigging::lineup::{rank_lineups, CommonRate, FixedSeat, LineupOptions, LineupRanking, TargetBoat};

use crate::output::{say, write_file, write_json};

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
    crate::checks::outputs_are_not(&crate::checks::session_inputs(&args.sessions), &[("--json", args.json.as_deref())])?;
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

/// Arguments of `lineup`.
#[derive(Debug, clap::Args)]
pub struct LineupArgs {
    /// Sessions (manifests or exports, any classes); every rower of every one is a candidate.
    sessions: Vec<PathBuf>,
    /// Squad files (`Squad(rowers: [...])`, written by `--save-squad`): more candidates.
    #[arg(long, value_name = "FILE")]
    squad: Vec<PathBuf>,
    /// The boat to fill, e.g. `4x`; its hull, oars, rigging and drag from the class table.
    #[arg(long, value_name = "CLASS")]
    class: String,
    /// The common stroke rate (str/min); default: the rate of the rower fixed in the stroke seat.
    #[arg(long, value_name = "SPM")]
    rate: Option<f64>,
    /// A rower fixed in a seat, `SEAT=NAME` (1 = bow); repeat for more.
    #[arg(long = "fix", value_name = "SEAT=NAME")]
    fixed: Vec<String>,
    /// Each rower keeps her measured catch offset from her session's stroke seat (the cost is reported).
    #[arg(long)]
    keep_timing: bool,
    /// Rowers whose rate differs from the common one by more than this are excluded (str/min).
    #[arg(long, value_name = "SPM", default_value_t = 4.0)]
    max_rate_difference: f64,
    /// Every rower keeps the inboard and oar she was recorded with instead of the class table's.
    #[arg(long)]
    own_rigging: bool,
    /// How many line-ups to list.
    #[arg(long, value_name = "N", default_value_t = 5)]
    top: usize,
    /// Write every candidate taken out of her session to FILE (RON), to rank again with `--squad`.
    #[arg(long, value_name = "FILE")]
    save_squad: Option<PathBuf>,
    /// Write the ranking as JSON to FILE (`-` = stdout) instead of a summary.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
}

/// Runs `lineup`.
pub fn run_lineup(args: &LineupArgs) -> anyhow::Result<()> {
    if args.sessions.is_empty() && args.squad.is_empty() {
        anyhow::bail!("lineup: give sessions or --squad files: the candidates");
    }
    let mut inputs = crate::checks::session_inputs(&args.sessions);
    inputs.extend(args.squad.iter().cloned());
    let outputs = [("--save-squad", args.save_squad.as_deref()), ("--json", args.json.as_deref())];
    crate::checks::one_standard_output(&outputs, args.json.is_none().then_some("the ranking's text"))?;
    crate::checks::outputs_are_not(&inputs, &outputs)?;
    let (squad, notes) = rowdyn::squad_of(&args.sessions, &args.squad)?;
    if let Some(target) = &args.save_squad {
        write_file(target, squad.to_ron()?.as_bytes())?;
    }
    let mut boat = TargetBoat::of_class(&args.class)?;
    boat.own_rigging = args.own_rigging;
    let fixed = args.fixed.iter().map(|f| parse_fixed(f)).collect::<anyhow::Result<Vec<_>>>()?;
    let options = LineupOptions {
        rate: args.rate.map_or(CommonRate::StrokeSeat, CommonRate::Given),
        max_rate_difference_spm: args.max_rate_difference,
        keep_timing: args.keep_timing,
        fixed,
        top: args.top,
        ..LineupOptions::default()
    };
    let ranking = rank_lineups(&squad.rowers, &boat, &options)?;
    match &args.json {
        Some(target) => write_json(&ranking, target),
        None => {
            for note in &notes {
                say!("note: {note}");
            }
            print_ranking(&ranking);
            Ok(())
        }
    }
}

/// `SEAT=NAME`.
fn parse_fixed(text: &str) -> anyhow::Result<FixedSeat> {
    let Some((seat, name)) = text.split_once('=') else {
        anyhow::bail!("--fix {text}: write SEAT=NAME, e.g. 4=Ada");
    };
    let seat = seat.trim().parse::<usize>().ok().and_then(Seat::new);
    let Some(seat) = seat else {
        anyhow::bail!("--fix {text}: the seat must be a number from 1 (bow)");
    };
    Ok(FixedSeat { seat, rower: name.trim().to_owned() })
}

fn print_ranking(r: &LineupRanking) {
    say!(
        "{} candidates for a {} at {:.1} str/min ({}); mean speeds predicted in mode Hydrodynamic",
        r.candidates.len(),
        r.class,
        r.rate_spm,
        if r.keep_timing { "each rower keeping her measured timing" } else { "everyone in time with the stroke seat" }
    );
    for c in &r.candidates {
        let side = c.side.map(|s| format!(" {s:?}")).unwrap_or_default();
        say!(
            "  {} ({} seat {}{side}): {:.1} str/min, {:.1} kg, {:.0} J per stroke",
            c.name,
            c.session,
            c.seat,
            c.rate_spm,
            c.mass_kg,
            c.work_j
        );
    }
    for e in &r.excluded {
        say!("  excluded {}: {}", e.name, e.reason);
    }
    say!();
    say!("line-ups ({}; {} without a periodic stroke):", r.search.method, r.search.failed);
    for (rank, l) in r.lineups.iter().enumerate() {
        let band = l.band_mps.map(|[lo, hi]| format!(" (band {lo:.3}–{hi:.3})")).unwrap_or_default();
        let timing = l.asynchrony_cost_mps.map(|c| format!(", timing costs {:.4} m/s", c)).unwrap_or_default();
        say!("  {}. {:.4} m/s{band}{timing}, bow to stroke:", rank + 1, l.mean_speed_mps);
        let members: Vec<String> = l.rowers.iter().zip(&l.contribution_mps).map(|(n, c)| format!("{n} ({c:+.4})")).collect();
        say!("     {}", members.join(", "));
    }
    say!("  (each rower's contribution: the speed lost when she is replaced by the squad's average rower)");
    if !r.seat_races.is_empty() {
        say!();
        say!("seat races (the same crews with one, then the other; + = the first faster):");
        for s in &r.seat_races {
            say!("  {} vs {}: {:+.4} m/s (from {:+.4} to {:+.4} over {} crews)", s.a, s.b, s.mean_mps, s.min_mps, s.max_mps, s.crews);
        }
    }
}
