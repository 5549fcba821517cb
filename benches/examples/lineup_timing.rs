//! One timed run of the virtual seat race of a 12-rower squad for a quad
//! (495 line-ups; docs/benchmarks.md "Measured outside criterion"):
//! `cargo run --release -p rowdyn-benches --features timing --example lineup_timing`.

use std::time::Instant;

use rowdyn_benches::lineup_squad;
use rowdyn_rigging::lineup::{rank_lineups, CommonRate, LineupOptions, TargetBoat};

fn main() {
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
