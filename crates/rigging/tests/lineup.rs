#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test
#![allow(missing_docs)]
//! Virtual seat racing (docs/model.md §8, "A crew from rowers recorded
//! apart"): rowers recorded in two doubles and a single, taken out of their
//! analysed sessions and recombined into a quad, against twins of each
//! line-up simulated directly.
mod common;

use std::path::PathBuf;

use rowdyn_calibration::{calibrate, CalibrationSettings};
use rowdyn_dynamics::{BladeLaw, CrewModel, CrewStroke, ProcessSettings, Provenance, Seat, Side};
use rowdyn_rigging::lineup::{
    evaluate_lineup, rank_lineups, CommonRate, FixedSeat, LineupError, LineupOptions, LineupRower, Squad, TargetBoat,
};
use rowdyn_rigging::{Mode, RiggingModel, RiggingOptions};
use rowdyn_twin::{Truth, Twin, TwinBlade, TwinRower, TwinSpec};

/// One rower of the shipped squad: name, mass (kg), peak handle force (N),
/// force skew, catch and finish (deg), centre-of-mass travel (m).
struct Athlete {
    name: &'static str,
    mass_kg: f64,
    peak_n: f64,
    skew: f64,
    catch_deg: f64,
    finish_deg: f64,
    com_travel_m: f64,
}

const ATHLETES: [Athlete; 5] = [
    Athlete { name: "Ada", mass_kg: 62.0, peak_n: 380.0, skew: 0.3, catch_deg: -62.0, finish_deg: 41.0, com_travel_m: 0.55 },
    Athlete { name: "Bea", mass_kg: 71.0, peak_n: 430.0, skew: 0.0, catch_deg: -64.0, finish_deg: 43.0, com_travel_m: 0.58 },
    Athlete { name: "Cleo", mass_kg: 57.0, peak_n: 340.0, skew: -0.2, catch_deg: -60.0, finish_deg: 40.0, com_travel_m: 0.53 },
    Athlete { name: "Dora", mass_kg: 76.0, peak_n: 450.0, skew: 0.45, catch_deg: -65.0, finish_deg: 44.0, com_travel_m: 0.60 },
    Athlete { name: "Eve", mass_kg: 66.0, peak_n: 400.0, skew: 0.15, catch_deg: -63.0, finish_deg: 42.0, com_travel_m: 0.56 },
];

/// The sessions: two doubles and a single at three rates (str/min).
const SESSIONS: [(&str, &str, f64, &[usize]); 3] =
    [("double_a", "2x", 30.0, &[0, 1]), ("double_b", "2x", 32.0, &[2, 3]), ("single_e", "1x", 31.0, &[4])];

fn base() -> TwinSpec {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/twins/lw2x_32_blade.ron");
    TwinSpec::load(&path).unwrap()
}

/// A slip twin of `athletes` in a `class` boat at `rate_spm`, with the
/// base twin's noise and sensor errors; `work_j` (per athlete) keeps each
/// rower's work instead of her force.
fn spec(name: &str, class: &str, rate_spm: f64, athletes: &[usize], work_j: Option<&[f64]>) -> TwinSpec {
    let base = base();
    let template = base.rowers[0].clone();
    let rowers = athletes
        .iter()
        .enumerate()
        .map(|(k, &a)| {
            let at = &ATHLETES[a];
            let mut r = TwinRower {
                seat: Seat::new(k + 1).unwrap(),
                name: at.name.to_owned(),
                mass_kg: at.mass_kg,
                work_j: work_j.map(|w| w[k]),
                ..template.clone()
            };
            r.sensor = base.rowers[k % 2].sensor;
            r.stroke.peak_handle_force_n = at.peak_n;
            r.stroke.force_skew = at.skew;
            r.stroke.catch_deg = at.catch_deg;
            r.stroke.finish_deg = at.finish_deg;
            r.stroke.com_travel_m = at.com_travel_m;
            r
        })
        .collect();
    let defaults = TargetBoat::of_class(class).unwrap();
    TwinSpec {
        name: name.to_owned(),
        class: class.to_owned(),
        boat_mass_kg: defaults.boat_mass_kg,
        rowers,
        rate_spm,
        // The class formula, as the target boat's default.
        drag_c1: None,
        seed: 7 + athletes[0] as u64,
        blade: Some(TwinBlade { law: BladeLaw::Pope, c2_n_s2_per_m2: 60.0 }),
        ..base
    }
}

/// Records a twin and builds its model as its session would (`v_avg` from the manifest).
fn twin_model(spec: TwinSpec) -> (CrewModel, Truth) {
    let twin = Twin::new(spec).unwrap();
    let (recording, truth) = twin.record().unwrap();
    let mut constants = twin.constants.clone();
    constants.v_avg = truth.mean_speed_mps;
    constants.v_avg_source = Provenance::Manifest;
    let stroke = CrewStroke::from_recording(&twin.crew, &recording, &ProcessSettings::default()).unwrap();
    (CrewModel::new(&twin.crew, &constants, stroke).unwrap(), truth)
}

/// The squad taken out of the three analysed sessions, and every athlete's true work per stroke (J).
fn squad() -> (Vec<LineupRower>, Vec<f64>) {
    let mut rowers = Vec::new();
    let mut work = vec![0.0; ATHLETES.len()];
    for (name, class, rate, athletes) in SESSIONS {
        let (model, truth) = twin_model(spec(name, class, rate, athletes, None));
        let correction = calibrate(&model, &CalibrationSettings::default()).unwrap().correction();
        let rigging =
            RiggingModel::with_options(&model, &correction, RiggingOptions { mode: Mode::Hydrodynamic, ..Default::default() }).unwrap();
        rowers.extend(LineupRower::from_session(&model, &rigging, name).unwrap());
        for (k, &a) in athletes.iter().enumerate() {
            work[a] = truth.blade.as_ref().unwrap().work_j[k];
        }
    }
    (rowers, work)
}

/// The mean speed of a quad twin of `names` at `rate_spm`, every rower keeping her true work.
fn direct_quad(names: &[String], rate_spm: f64, work: &[f64]) -> f64 {
    let athletes: Vec<usize> = names.iter().map(|n| ATHLETES.iter().position(|a| a.name == n).unwrap()).collect();
    let kept: Vec<f64> = athletes.iter().map(|&a| work[a]).collect();
    let twin = Twin::new(spec("quad", "4x", rate_spm, &athletes, Some(&kept))).unwrap();
    let (_, state, _) = twin.blade_steady_state().unwrap();
    state.result.mean_speed_mps
}

#[test]
fn rowers_from_two_doubles_and_a_single_recombined_into_a_quad_match_twins_of_each_line_up() {
    let (squad, work) = squad();
    assert_eq!(squad.len(), 5);
    // The file carries them: saved and read back, the same rowers.
    let dir = std::env::temp_dir().join(format!("rowdyn-lineup-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("squad.ron");
    Squad { rowers: squad.clone() }.save(&path).unwrap();
    let back = Squad::load(&path).unwrap();
    assert_eq!(back.rowers, squad);
    let rate = 31.0;
    let options = LineupOptions { rate: CommonRate::Given(rate), top: 5, ..LineupOptions::default() };
    let ranking = rank_lineups(&back.rowers, &TargetBoat::of_class("4x").unwrap(), &options).unwrap();
    assert!(ranking.search.exhaustive && ranking.search.possible == 5 && ranking.search.failed == 0, "{:?}", ranking.search);
    assert_eq!(ranking.lineups.len(), 5);
    assert!(ranking.excluded.is_empty());
    let mut truth: Vec<(Vec<String>, f64)> = Vec::new();
    for l in &ranking.lineups {
        let v = direct_quad(&l.rowers, rate, &work);
        eprintln!(
            "{:?}: predicted {:.4} m/s, twin {v:.4} ({:+.3} %), contributions {:?}, closure {:.1e}",
            l.rowers,
            l.mean_speed_mps,
            100.0 * (l.mean_speed_mps / v - 1.0),
            l.contribution_mps.iter().map(|c| format!("{c:+.4}")).collect::<Vec<_>>(),
            l.closure_share
        );
        assert!((l.mean_speed_mps / v - 1.0).abs() < 0.003, "{:?}: {} vs the twin's {v}", l.rowers, l.mean_speed_mps);
        assert!(l.closure_share.abs() < 1e-3, "{l:?}");
        truth.push((l.rowers.clone(), v));
    }
    truth.sort_by(|a, b| b.1.total_cmp(&a.1));
    for (k, (lineup, (twin, _))) in ranking.lineups.iter().zip(&truth).take(3).enumerate() {
        let mut predicted = lineup.rowers.clone();
        let mut twin = twin.clone();
        predicted.sort();
        twin.sort();
        assert_eq!(predicted, twin, "place {}", k + 1);
    }
    // Contributions: Dora (the strongest) gives speed wherever she rows,
    // Cleo (the weakest) costs it, against the squad's average rower.
    for l in &ranking.lineups {
        assert!(l.contribution_mps.iter().all(|c| c.is_finite()));
        for (name, c) in l.rowers.iter().zip(&l.contribution_mps) {
            match name.as_str() {
                "Dora" => assert!(*c > 0.03, "{l:?}"),
                "Cleo" => assert!(*c < -0.03, "{l:?}"),
                _ => {}
            }
        }
    }
    // The seat race of any two: the crews with one minus the same crews with the other.
    assert_eq!(ranking.seat_races.len(), 10);
    let speed_without = |name: &str| ranking.lineups.iter().find(|l| !l.rowers.iter().any(|r| r == name)).unwrap().mean_speed_mps;
    for race in &ranking.seat_races {
        assert_eq!(race.crews, 1, "{race:?}");
        assert!(race.min_mps <= race.mean_mps && race.mean_mps <= race.max_mps);
        // With `a` instead of `b`: the crew without `b` minus the crew without `a`.
        let expected = speed_without(&race.b) - speed_without(&race.a);
        assert!((race.mean_mps - expected).abs() < 1e-12, "{race:?} vs {expected}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

fn rower(name: &str, rate_spm: f64, side: Option<Side>) -> LineupRower {
    let mut r = template().clone();
    r.name = name.to_owned();
    if (rate_spm - r.rate_spm).abs() > 0.0 {
        let factor = r.rate_spm / rate_spm;
        r.profile = r.profile.stretched(factor).unwrap();
        r.rate_spm = rate_spm;
    }
    if side.is_some() {
        r.side = side;
        r.oars = 1;
    }
    r
}

fn template() -> &'static LineupRower {
    static TEMPLATE: std::sync::OnceLock<LineupRower> = std::sync::OnceLock::new();
    TEMPLATE.get_or_init(|| {
        let (model, _) = twin_model(spec("single_e", "1x", 31.0, &[4], None));
        let correction = calibrate(&model, &CalibrationSettings::default()).unwrap().correction();
        let rigging = RiggingModel::with_options(&model, &correction, RiggingOptions::default()).unwrap();
        LineupRower::from_session(&model, &rigging, "single_e").unwrap().remove(0)
    })
}

#[test]
fn bad_squads_are_named_errors() {
    let quad = TargetBoat::of_class("4x").unwrap();
    let given = LineupOptions { rate: CommonRate::Given(31.0), ..LineupOptions::default() };
    let three: Vec<LineupRower> = (0..3).map(|k| rower(&format!("r{k}"), 31.0, None)).collect();
    assert!(matches!(rank_lineups(&three, &quad, &given), Err(LineupError::TooFewCandidates { seats: 4, candidates: 3, .. })));
    // A rower with no kept strokes.
    let mut none = three.clone();
    none.push(rower("r3", 31.0, None));
    none[1].kept_strokes = 0;
    let e = rank_lineups(&none, &quad, &given).unwrap_err();
    assert!(matches!(&e, LineupError::NoKeptStrokes { rower, .. } if rower == "r1"), "{e}");
    // Rates too far from the common one are excluded by name; then too few remain.
    let mut far = three.clone();
    far.push(rower("fast", 38.0, None));
    far.push(rower("r4", 31.0, None));
    let ok = rank_lineups(&far, &quad, &given).unwrap();
    assert_eq!(ok.excluded.len(), 1);
    assert!(ok.excluded[0].name == "fast" && ok.excluded[0].reason.contains("38.0"), "{:?}", ok.excluded);
    assert_eq!(ok.search.possible, 1);
    far.pop();
    assert!(matches!(rank_lineups(&far, &quad, &given), Err(LineupError::TooFewCandidates { candidates: 3, .. })));
    // The stroke seat's rate needs a stroke seat.
    let four: Vec<LineupRower> = (0..4).map(|k| rower(&format!("r{k}"), 30.0 + k as f64, None)).collect();
    let stroke = LineupOptions::default();
    assert!(matches!(rank_lineups(&four, &quad, &stroke), Err(LineupError::StrokeSeatNotFixed { .. })));
    let fixed =
        LineupOptions { fixed: vec![FixedSeat { seat: Seat::new(4).unwrap(), rower: "r3".to_owned() }], ..LineupOptions::default() };
    let ranked = rank_lineups(&four, &quad, &fixed).unwrap();
    assert!((ranked.rate_spm - 33.0).abs() < 1e-12);
    assert_eq!(ranked.lineups[0].rowers.last().map(String::as_str), Some("r3"));
    // Scullers in a sweep boat; a sweep boat from one side only.
    let four_minus = TargetBoat::of_class("4-").unwrap();
    assert!(matches!(rank_lineups(&four, &four_minus, &given), Err(LineupError::WrongKind { .. })));
    let port: Vec<LineupRower> = (0..5).map(|k| rower(&format!("p{k}"), 31.0, Some(Side::Port))).collect();
    let e = rank_lineups(&port, &four_minus, &given).unwrap_err();
    assert!(matches!(e, LineupError::SideShort { side: "starboard", have: 0, need: 2, .. }), "{e}");
    // Seat labels of two sessions are qualified by the session; one name twice is refused.
    let mut labels = Squad { rowers: four.clone() };
    labels.rowers[1].name = "r0".to_owned();
    labels.rowers[1].session = "other".to_owned();
    let unique = labels.with_unique_names();
    assert_eq!(unique.rowers[0].name, "single_e:r0");
    assert_eq!(unique.rowers[1].name, "other:r0");
    assert_eq!(unique.rowers[2].name, "r2");
    let mut twice = four.clone();
    twice[1].name = "r0".to_owned();
    assert!(matches!(rank_lineups(&twice, &quad, &given), Err(LineupError::DuplicateRower(n)) if n == "r0"));
}

#[test]
fn the_band_of_the_sessions_speed_and_the_cost_of_kept_timing_are_reported() {
    let quad = TargetBoat::of_class("4x").unwrap();
    let mut four: Vec<LineupRower> = (0..4).map(|k| rower(&format!("r{k}"), 31.0, None)).collect();
    let plain = rank_lineups(&four, &quad, &LineupOptions { rate: CommonRate::Given(31.0), ..LineupOptions::default() }).unwrap();
    assert!(plain.lineups[0].band_mps.is_none() && plain.lineups[0].asynchrony_cost_mps.is_none());
    // Every rower's C2 ±10 % at her session's band ends: a band around the central speed.
    for r in &mut four {
        let c2 = r.blade.c2_n_s2_per_m2;
        r.c2_band = Some([0.9 * c2, 1.1 * c2]);
    }
    // One rower 30 ms late in her session.
    four[0].catch_offset_s = 0.03;
    let options = LineupOptions { rate: CommonRate::Given(31.0), keep_timing: true, ..LineupOptions::default() };
    let ranked = rank_lineups(&four, &quad, &options).unwrap();
    let l = &ranked.lineups[0];
    let [low, high] = l.band_mps.unwrap();
    assert!(low < l.mean_speed_mps - 1e-3 && high > l.mean_speed_mps + 1e-3, "{l:?}");
    // Out of time costs speed (docs/model.md §7: a 30 ms late sculler), and
    // in time it is the plain crew's speed.
    let cost = l.asynchrony_cost_mps.unwrap();
    assert!(cost > 1e-4 && cost < 0.01, "{cost}");
    assert!((l.mean_speed_mps + cost - plain.lineups[0].mean_speed_mps).abs() < 2e-5, "{l:?}");
}

#[test]
fn the_bounded_search_finds_the_best_of_nine_and_states_its_gap() {
    // Nine scullers differing in work: 126 line-ups for a quad.
    let nine: Vec<LineupRower> = (0..9)
        .map(|k| {
            let mut r = rower(&format!("r{k}"), 31.0, None);
            r.work_j *= 0.85 + 0.04 * ((k * 5) % 9) as f64;
            r.mass_kg += 2.0 * k as f64;
            r
        })
        .collect();
    let quad = TargetBoat::of_class("4x").unwrap();
    let all = rank_lineups(&nine, &quad, &LineupOptions { rate: CommonRate::Given(31.0), top: 1, ..LineupOptions::default() }).unwrap();
    assert!(all.search.exhaustive && all.search.solved == 126 && all.search.gap_estimate_mps == 0.0);
    let options = LineupOptions { rate: CommonRate::Given(31.0), top: 1, exhaustive_limit: 100, ..LineupOptions::default() };
    let bounded = rank_lineups(&nine, &quad, &options).unwrap();
    eprintln!("{:?}", bounded.search);
    assert!(!bounded.search.exhaustive && bounded.search.solved < 126, "{:?}", bounded.search);
    assert!(bounded.search.method.contains("not proven best"));
    let mut a = all.lineups[0].rowers.clone();
    let mut b = bounded.lineups[0].rowers.clone();
    a.sort();
    b.sort();
    assert_eq!(a, b);
    // The gap is an estimate that covers the truth (0 here) and is small.
    assert!(bounded.search.gap_estimate_mps >= 0.0 && bounded.search.gap_estimate_mps < 0.01, "{:?}", bounded.search);
}

/// Six scullers differing in work, mass and rate.
fn six_scullers() -> Vec<LineupRower> {
    (0..6)
        .map(|k| {
            let mut r = rower(&format!("r{k}"), 30.0 + 0.5 * (k % 3) as f64, None);
            r.work_j *= 0.86 + 0.05 * ((k * 5) % 6) as f64;
            r.mass_kg += 2.5 * k as f64;
            r
        })
        .collect()
}

#[test]
fn one_line_up_is_the_ranked_one_with_every_seat_fixed_and_a_seat_that_cannot_be_rowed_is_named() {
    let squad = six_scullers();
    let quad = TargetBoat::of_class("4x").unwrap();
    let options = LineupOptions { rate: CommonRate::Given(31.0), top: 15, ..LineupOptions::default() };
    let ranking = rank_lineups(&squad, &quad, &options).unwrap();
    for ranked in [&ranking.lineups[0], &ranking.lineups[7]] {
        let one = evaluate_lineup(&squad, &quad, &ranked.rowers, &options).unwrap();
        assert!(one.problem.is_none() && one.seats.iter().all(|s| s.problem.is_none()), "{one:?}");
        let l = one.lineup.as_ref().unwrap();
        assert_eq!(l.rowers, ranked.rowers);
        assert!((l.mean_speed_mps - ranked.mean_speed_mps).abs() < 1e-12, "{} vs {}", l.mean_speed_mps, ranked.mean_speed_mps);
        for (a, b) in l.contribution_mps.iter().zip(&ranked.contribution_mps) {
            assert!((a - b).abs() < 1e-12, "{:?} vs {:?}", l.contribution_mps, ranked.contribution_mps);
        }
        // Where a rower sits does not move the speed of the one-dimensional model (docs/model.md §4).
        let reversed: Vec<String> = ranked.rowers.iter().rev().cloned().collect();
        let back = evaluate_lineup(&squad, &quad, &reversed, &options).unwrap().lineup.unwrap();
        assert!((back.mean_speed_mps - ranked.mean_speed_mps).abs() < 1e-6);
    }
    // By default the rate is the stroke seat's.
    let seats: Vec<String> = ["r0", "r1", "r3", "r2"].map(str::to_owned).to_vec();
    let stroke = evaluate_lineup(&squad, &quad, &seats, &LineupOptions::default()).unwrap();
    assert!((stroke.rate_spm - squad[2].rate_spm).abs() < 1e-12 && stroke.lineup.is_some(), "{stroke:?}");
    // Requests that name no line-up.
    let names = |n: &[&str]| n.iter().map(|s| (*s).to_owned()).collect::<Vec<String>>();
    for (asked, field, says) in [
        (names(&["r0", "r1", "r2"]), "seats", "one rower for each of its 4 seats"),
        (names(&["r0", "r1", "r2", "nobody"]), "seats[3]", "no candidate's name"),
        (names(&["r0", "r1", "r0", "r2"]), "seats[2]", "already in seat 1"),
    ] {
        let e = evaluate_lineup(&squad, &quad, &asked, &options).unwrap_err();
        assert!(matches!(&e, LineupError::Invalid { field: f, .. } if f == field), "{e}");
        assert!(e.to_string().contains(says), "{e}");
    }
    assert!(evaluate_lineup(&squad, &quad, &seats, &LineupOptions { rate: CommonRate::Given(-3.0), ..options.clone() }).is_err());
    // A rower too far from the common rate: named at her seat, no speed.
    let mut far = squad.clone();
    far.push(rower("fast", 38.0, None));
    let e = evaluate_lineup(&far, &quad, &names(&["r0", "fast", "r1", "r2"]), &options).unwrap();
    assert!(e.lineup.is_none() && e.problem.as_deref().is_some_and(|p| p.contains("1 of the 4 seats")), "{e:?}");
    assert!(e.seats[1].problem.as_deref().is_some_and(|p| p.contains("fast") && p.contains("38.0")), "{:?}", e.seats[1]);
    assert!(e.seats.iter().enumerate().all(|(k, s)| k == 1 || s.problem.is_none()));
    // Out of the line-up she is only left out of the average rower.
    let ok = evaluate_lineup(&far, &quad, &seats, &options).unwrap();
    assert!(ok.lineup.is_some() && ok.excluded.iter().any(|x| x.name == "fast"), "{ok:?}");
    // A sweep boat: the seat's side by the standard rig, and a sculler named.
    let four_minus = TargetBoat::of_class("4-").unwrap();
    let mut sweep: Vec<LineupRower> =
        (0..4).map(|k| rower(&format!("s{k}"), 31.0, Some(if k % 2 == 0 { Side::Starboard } else { Side::Port }))).collect();
    sweep.push(squad[0].clone());
    let right = evaluate_lineup(&sweep, &four_minus, &names(&["s0", "s1", "s2", "s3"]), &options).unwrap();
    assert!(right.lineup.is_some(), "{right:?}");
    assert_eq!(
        right.seats.iter().map(|s| s.side).collect::<Vec<_>>(),
        [Side::Starboard, Side::Port, Side::Starboard, Side::Port].map(Some)
    );
    assert!(right.excluded.iter().any(|x| x.name == "r0" && x.reason.contains("sculling")), "{:?}", right.excluded);
    let wrong = evaluate_lineup(&sweep, &four_minus, &names(&["s1", "s0", "s2", "r0"]), &options).unwrap();
    assert!(wrong.lineup.is_none());
    let problems: Vec<&str> = wrong.seats.iter().map(|s| s.problem.as_deref().unwrap_or("")).collect();
    assert!(problems[0].contains("seat 1 of the 4- is a starboard seat") && problems[0].contains("she rows port"), "{problems:?}");
    assert!(problems[1].contains("is a port seat") && problems[2].is_empty(), "{problems:?}");
    assert!(problems[3].contains("sculling rower cannot row in a 4-"), "{problems:?}");
}

#[test]
fn the_bounded_search_finds_the_exhaustive_best_or_states_a_gap_that_covers_the_shortfall() {
    // Sweep squads of 6 port and 6 starboard rowers for a 4- (225 line-ups,
    // every one solvable): the bounded search, also cut short by a small
    // solve limit, against every line-up solved.
    let four_minus = TargetBoat::of_class("4-").unwrap();
    for (variant, max_solves) in [(0usize, 4_000usize), (1, 4_000), (2, 8)] {
        let squad: Vec<LineupRower> = (0..12)
            .map(|k| {
                let side = if k % 2 == 0 { Side::Starboard } else { Side::Port };
                let mut r = rower(&format!("v{variant}r{k}"), 30.0 + 0.4 * ((k + variant) % 4) as f64, Some(side));
                r.work_j *= 0.84 + 0.03 * ((k * (3 + variant)) % 11) as f64;
                r.mass_kg += 1.7 * ((k * 7 + variant) % 9) as f64;
                r
            })
            .collect();
        let exhaustive = LineupOptions { rate: CommonRate::Given(31.0), top: 1, ..LineupOptions::default() };
        let all = rank_lineups(&squad, &four_minus, &exhaustive).unwrap();
        assert!(all.search.exhaustive && all.search.possible == 225 && all.search.failed == 0, "{:?}", all.search);
        let bounded =
            rank_lineups(&squad, &four_minus, &LineupOptions { exhaustive_limit: 100, max_solves, ..exhaustive.clone() }).unwrap();
        assert!(!bounded.search.exhaustive && bounded.search.solved < 225, "{:?}", bounded.search);
        let shortfall = all.lineups[0].mean_speed_mps - bounded.lineups[0].mean_speed_mps;
        let gap = bounded.search.gap_estimate_mps;
        eprintln!(
            "variant {variant}, max_solves {max_solves}: shortfall {shortfall:.6} m/s, stated gap {gap:.6} m/s, {:?}",
            bounded.search
        );
        assert!(shortfall >= -1e-12, "the bounded search cannot beat every line-up: {shortfall}");
        assert!(gap.is_finite() && gap >= 0.0);
        assert!(shortfall <= 1e-12 || gap >= shortfall, "variant {variant}: shortfall {shortfall} m/s beyond the stated gap {gap} m/s");
    }
}
