//! Timed runs of virtual seat racing (docs/benchmarks.md "Measured outside
//! criterion"): the 12-rower squad for a quad (495 line-ups), and with the
//! argument `eight` the 16 sweep rowers for an eight by the bounded search
//! against every one of its 4 900 line-ups:
//! `cargo run --release -p rowdyn-benches --features timing --example lineup_timing [eight]`.

use std::time::Instant;

use rowdyn_benches::{lineup_squad, sweep_lineup_squad};
use rowdyn_rigging::lineup::{rank_lineups, CommonRate, LineupOptions, TargetBoat};

fn main() {
    if std::env::args().nth(1).as_deref() == Some("eight") {
        eight();
        return;
    }
    let squad = lineup_squad(3);
    let boat = TargetBoat::of_class("4x").expect("a quad");
    let options = LineupOptions { rate: CommonRate::Given(33.0), ..LineupOptions::default() };
    let start = Instant::now();
    let ranking = rank_lineups(&squad, &boat, &options).expect("ranking");
    let elapsed = start.elapsed();
    println!(
        "{} line-ups ({} failed) ranked in {:.2} s on {} threads; fastest {:?} at {:.4} m/s",
        ranking.search.solved,
        ranking.search.failed,
        elapsed.as_secs_f64(),
        rayon::current_num_threads(),
        ranking.lineups[0].rowers,
        ranking.lineups[0].mean_speed_mps
    );
}

fn eight() {
    let squad = sweep_lineup_squad(2);
    let boat = TargetBoat::of_class("8+").expect("an eight");
    let bounded = LineupOptions { rate: CommonRate::Given(36.0), exhaustive_limit: 0, ..LineupOptions::default() };
    for (what, options) in [("bounded search", bounded.clone()), ("every line-up", LineupOptions { exhaustive_limit: u64::MAX, ..bounded })]
    {
        let start = Instant::now();
        let r = rank_lineups(&squad, &boat, &options).expect("ranking");
        println!(
            "{what}: {} of {} line-ups solved ({} failed) in {:.2} s on {} threads; stated gap {:.3e} m/s; fastest {:.6} m/s {:?}",
            r.search.solved,
            r.search.possible,
            r.search.failed,
            start.elapsed().as_secs_f64(),
            rayon::current_num_threads(),
            r.search.gap_estimate_mps,
            r.lineups[0].mean_speed_mps,
            r.lineups[0].rowers
        );
    }
}
