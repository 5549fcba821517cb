//! Virtual seat racing (docs/model.md §8, "A crew from rowers recorded
//! apart"): the 495 line-ups of a 12-rower squad for a quad, every one
//! simulated to its periodic stroke, with the top ten's contributions and
//! bands and every seat race.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rowdyn_benches::lineup_squad;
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

criterion_group!(benches, bench_lineup);
criterion_main!(benches);
