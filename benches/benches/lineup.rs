//! Virtual seat racing (docs/model.md §8, "A crew from rowers recorded
//! apart"): the 495 line-ups of a 12-rower squad for a quad, every one
//! simulated to its periodic stroke, with the top ten's contributions and
//! bands and every seat race; and an eight from 16 sweep rowers (8 port,
//! 8 starboard: 4 900 line-ups) by the bounded search, with its gap.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rowdyn_benches::{lineup_squad, sweep_lineup_squad};
use rowdyn_rigging::lineup::{rank_lineups, CommonRate, LineupOptions, TargetBoat};

fn bench_lineup(c: &mut Criterion) {
    let squad = lineup_squad(3);
    let boat = TargetBoat::of_class("4x").expect("a quad");
    let options = LineupOptions { rate: CommonRate::Given(33.0), ..LineupOptions::default() };
    let mut group = c.benchmark_group("lineup_quad_from_12");
    group.sample_size(10);
    group.throughput(Throughput::Elements(495));
    group.bench_function("rank_495_lineups", |b| b.iter(|| rank_lineups(&squad, &boat, &options).expect("ranking")));
    group.finish();
}

/// The eight from 16: the bounded search forced (`exhaustive_limit: 0`; by
/// default 4 900 line-ups would all be solved). What it solved and its
/// stated gap are printed once, beside the exhaustive best for the real
/// shortfall (docs/benchmarks.md).
fn bench_eight(c: &mut Criterion) {
    let squad = sweep_lineup_squad(2);
    let boat = TargetBoat::of_class("8+").expect("an eight");
    let options = LineupOptions { rate: CommonRate::Given(36.0), exhaustive_limit: 0, ..LineupOptions::default() };
    let once = rank_lineups(&squad, &boat, &options).expect("ranking");
    let all = rank_lineups(&squad, &boat, &LineupOptions { top: 1, exhaustive_limit: u64::MAX, ..options.clone() }).expect("every line-up");
    let shortfall = all.lineups[0].mean_speed_mps - once.lineups[0].mean_speed_mps;
    eprintln!(
        "lineup_eight_from_16: bounded search solved {} of {} line-ups ({} failed), stated gap {:.3e} m/s, \
         best {:.4} m/s; every line-up solved: best {:.4} m/s, actual shortfall {:.5} m/s",
        once.search.solved,
        once.search.possible,
        once.search.failed,
        once.search.gap_estimate_mps,
        once.lineups[0].mean_speed_mps,
        all.lineups[0].mean_speed_mps,
        shortfall
    );
    let mut group = c.benchmark_group("lineup_eight_from_16");
    group.sample_size(10);
    group.bench_function("bounded_search", |b| b.iter(|| rank_lineups(&squad, &boat, &options).expect("ranking")));
    group.finish();
}

criterion_group!(benches, bench_lineup, bench_eight);
criterion_main!(benches);
