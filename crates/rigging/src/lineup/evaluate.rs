//! Line-ups ranked by the speed the forward model predicts for them
//! (docs/model.md §8, "A crew from rowers recorded apart").

use std::collections::HashMap;

use rayon::prelude::*;
use rowdyn_dynamics::{
    binomial, solve_periodic, Effort, ForceCurve, ForwardCrew, ForwardRower, ForwardSettings, PeriodicSpline, RowerProfile, Seat, Side,
    SolveOptions, UniformSpline,
};
use serde::{Deserialize, Serialize};

use super::{LineupError, LineupRower, TargetBoat};

mod search;

use search::{bounded_search, every_lineup};

/// The rate every rower of a line-up rows at.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum CommonRate {
    /// The rate of the rower fixed in the stroke seat (the highest seat).
    StrokeSeat,
    /// This rate (str/min).
    Given(f64),
}

/// A rower fixed in a seat of the target boat.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FixedSeat {
    /// The seat (1 = bow).
    pub seat: Seat,
    /// The rower's name.
    pub rower: String,
}

/// How line-ups are formed and ranked.
#[derive(Debug, Clone, PartialEq)]
pub struct LineupOptions {
    /// The common rate.
    pub rate: CommonRate,
    /// Rowers whose own rate differs from the common one by more than this
    /// (str/min) are excluded by name (default 4).
    pub max_rate_difference_spm: f64,
    /// Each rower keeps her catch offset from her session's stroke seat
    /// (scaled to the common period) instead of catching with the stroke
    /// seat; the speed that costs is reported per line-up.
    pub keep_timing: bool,
    /// Rowers fixed in seats.
    pub fixed: Vec<FixedSeat>,
    /// Line-ups listed, fastest first (each with its contributions and band).
    pub top: usize,
    /// Every line-up is solved when there are at most this many; otherwise
    /// the bounded search runs (default 20 000).
    pub exhaustive_limit: u64,
    /// The most line-ups the bounded search solves (default 4 000).
    pub max_solves: usize,
    /// The forward simulation's settings.
    pub settings: ForwardSettings,
}

impl Default for LineupOptions {
    fn default() -> Self {
        LineupOptions {
            rate: CommonRate::StrokeSeat,
            max_rate_difference_spm: 4.0,
            keep_timing: false,
            fixed: Vec::new(),
            top: 10,
            exhaustive_limit: 20_000,
            max_solves: 4_000,
            settings: ForwardSettings::default(),
        }
    }
}

/// A candidate as the ranking lists her.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CandidateSummary {
    /// Her name.
    pub name: String,
    /// Her session and seat there.
    pub session: String,
    /// See [`CandidateSummary::session`].
    pub seat: Seat,
    /// Her side (sweep).
    pub side: Option<Side>,
    /// Her recorded rate (str/min).
    pub rate_spm: f64,
    /// Her body mass (kg).
    pub mass_kg: f64,
    /// Her handle work per stroke, kept (J).
    pub work_j: f64,
}

impl CandidateSummary {
    /// What the ranking and the explorer's panel say of `rower`.
    #[must_use]
    pub fn of(rower: &LineupRower) -> CandidateSummary {
        CandidateSummary {
            name: rower.name.clone(),
            session: rower.session.clone(),
            seat: rower.seat,
            side: rower.side,
            rate_spm: rower.rate_spm,
            mass_kg: rower.mass_kg,
            work_j: rower.work_j,
        }
    }
}

/// A candidate left out of the ranking, and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Excluded {
    /// Her name.
    pub name: String,
    /// Why.
    pub reason: String,
}

/// One ranked line-up.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RankedLineup {
    /// Its rowers' names, bow first.
    pub rowers: Vec<String>,
    /// The predicted mean boat speed of its periodic stroke (m/s).
    pub mean_speed_mps: f64,
    /// The speed at the ends of the rowers' sessions' speed bands
    /// (docs/model.md §9: every rower's `C2` at her band's low end, then at
    /// its high end), `[least, most]` with the central value; `None` when
    /// no rower's session speed has a band.
    pub band_mps: Option<[f64; 2]>,
    /// Every rower's handle work per stroke in it (J, bow first): her own.
    pub work_j: Vec<f64>,
    /// Every rower's contribution (m/s, bow first): the speed lost when she
    /// is replaced by the squad's average rower (of her side in a sweep boat).
    pub contribution_mps: Vec<f64>,
    /// With [`LineupOptions::keep_timing`]: the speed the kept offsets cost
    /// against everyone catching with the stroke seat (m/s, + = slower).
    pub asynchrony_cost_mps: Option<f64>,
    /// The energy audit's closure `W_handle − W_slip − W_drag − W_crew`
    /// as a share of `W_handle` (≈ 0: no energy created).
    pub closure_share: f64,
}

/// The seat race of two candidates: the same crews with one, then the other.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SeatRace {
    /// The first candidate.
    pub a: String,
    /// The second candidate.
    pub b: String,
    /// Mean speed of the crews with `a` minus the same crews with `b` (m/s; + = `a` faster).
    pub mean_mps: f64,
    /// The least of those differences (m/s).
    pub min_mps: f64,
    /// The most (m/s).
    pub max_mps: f64,
    /// Crews compared.
    pub crews: usize,
}

/// How the line-ups were searched.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LineupSearch {
    /// Every line-up solved (`true`), or the bounded search (`false`).
    pub exhaustive: bool,
    /// Line-ups there are (saturating).
    pub possible: u64,
    /// Line-ups solved (the average-rower crews of the contributions not counted).
    pub solved: usize,
    /// Of those, line-ups with no periodic stroke (their reasons in [`LineupRanking::failed`]).
    pub failed: usize,
    /// The bounded search's estimated optimality gap (m/s): how much faster
    /// than the best found the best line-up could be by an additive model
    /// of the rowers fitted to every line-up solved, plus that model's
    /// largest error; 0 when exhaustive. An estimate, not a proof.
    pub gap_estimate_mps: f64,
    /// The method, in words.
    pub method: String,
}

/// The line-ups of a target boat from a squad, ranked by predicted speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LineupRanking {
    /// The target class.
    pub class: String,
    /// The common rate (str/min).
    pub rate_spm: f64,
    /// Whether every rower kept her measured timing.
    pub keep_timing: bool,
    /// Every candidate, in the order given.
    pub candidates: Vec<CandidateSummary>,
    /// Candidates left out, by name, with the reason.
    pub excluded: Vec<Excluded>,
    /// The fastest line-ups, fastest first.
    pub lineups: Vec<RankedLineup>,
    /// Seat races of every two candidates who can take each other's seat.
    pub seat_races: Vec<SeatRace>,
    /// Line-ups with no periodic stroke: their rowers and the reason (all of them).
    pub failed: Vec<(Vec<String>, String)>,
    /// How they were found.
    pub search: LineupSearch,
}

/// A rower of the evaluation: her forward rower at the common rate, and at
/// the band's ends and in time with the stroke seat when those apply.
struct Prepared {
    central: ForwardRower,
    low: ForwardRower,
    high: ForwardRower,
    in_time: Option<ForwardRower>,
    mass_kg: f64,
    /// Which pool she is in (0 sculling or port, 1 starboard); `None` fixed.
    pool: Option<usize>,
    side: Option<Side>,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Variant {
    Central,
    Low,
    High,
    InTime,
}

/// The evaluation of one squad in one boat.
struct Evaluator<'a> {
    boat: &'a TargetBoat,
    period_s: f64,
    settings: ForwardSettings,
    /// The eligible candidates, then the average rowers (one per pool).
    rowers: Vec<Prepared>,
    /// Fixed rowers: (seat index 0-based, rower index).
    fixed: Vec<(usize, usize)>,
    /// Per pool: its candidates and how many seats it fills.
    pools: Vec<(Vec<usize>, usize)>,
    /// The average rower of each pool (index into `rowers`).
    averages: Vec<usize>,
    has_band: bool,
}

/// A solved line-up.
#[derive(Debug, Clone, PartialEq)]
struct Solved {
    speed: f64,
    work: Vec<f64>,
    closure_share: f64,
}

impl Evaluator<'_> {
    /// The seat order of a line-up: the fixed rowers in their seats, the
    /// others in the remaining seats in the order given (the forward model
    /// is one-dimensional, docs/model.md §4: where in the boat a rower sits
    /// does not move its speed, only who rows).
    fn seated(&self, members: &[usize]) -> Vec<usize> {
        let n = self.boat.class.rowers;
        let mut seats: Vec<Option<usize>> = vec![None; n];
        for &(s, r) in &self.fixed {
            seats[s] = Some(r);
        }
        let mut free = members.iter().filter(|m| !self.fixed.iter().any(|(_, r)| r == *m));
        seats.into_iter().map(|s| s.or_else(|| free.next().copied()).unwrap_or(usize::MAX)).collect()
    }

    fn crew(&self, seated: &[usize], variant: Variant) -> ForwardCrew {
        let rowers: Vec<ForwardRower> = seated
            .iter()
            .enumerate()
            .map(|(k, &i)| {
                let p = &self.rowers[i];
                let mut r = match variant {
                    Variant::Central => p.central.clone(),
                    Variant::Low => p.low.clone(),
                    Variant::High => p.high.clone(),
                    Variant::InTime => p.in_time.clone().unwrap_or_else(|| p.central.clone()),
                };
                r.seat = Seat::new(k + 1).unwrap_or(r.seat);
                r
            })
            .collect();
        let masses: Vec<f64> = seated.iter().map(|&i| self.rowers[i].mass_kg).collect();
        ForwardCrew {
            rowers,
            period_s: self.period_s,
            system_star_kg: self.boat.system_star_kg(&masses),
            drag_c1: self.boat.drag_c1,
            extra_force: None,
        }
    }

    /// The periodic stroke of the rowers `seated` (bow first).
    fn solve_seated(&self, seated: &[usize], variant: Variant) -> Result<Solved, String> {
        let crew = self.crew(seated, variant);
        let state = solve_periodic(&crew, &self.settings, &SolveOptions::default()).map_err(|e| e.to_string())?;
        let r = &state.result;
        let handle = r.handle_j();
        Ok(Solved {
            speed: r.mean_speed_mps,
            work: r.rowers.iter().map(|a| a.handle_j).collect(),
            closure_share: if handle > 0.0 { r.closure_j() / handle } else { f64::NAN },
        })
    }

    fn solve(&self, members: &[usize]) -> Result<Solved, String> {
        self.solve_seated(&self.seated(members), Variant::Central)
    }
}

/// A rower's stroke at the common period `period_s`, her catch at
/// `catch_s` (docs/model.md §8 "A crew from rowers recorded apart": her
/// time profiles stretched in proportion to the period, her force and
/// centre of mass over the drive position and her work per stroke kept).
fn at_rate(rower: &LineupRower, boat: &TargetBoat, period_s: f64, catch_s: f64, c2: f64) -> Result<ForwardRower, LineupError> {
    let factor = period_s / rower.period_s();
    let profile = rower.profile.stretched(factor).ok_or_else(|| LineupError::Invalid {
        context: format!("rower {}", rower.name),
        field: "rate_spm".to_owned(),
        value: rower.rate_spm.to_string(),
        limit: "must give a finite period".to_owned(),
    })?;
    let profile = profile.delayed(catch_s - profile.catch_s);
    Ok(ForwardRower {
        seat: rower.seat,
        oars: rower.oars,
        oar: boat.oar_of(rower),
        blade: rowdyn_dynamics::Blade { c2_n_s2_per_m2: c2, ..rower.blade },
        handle_shift_m: 0.0,
        profile,
        rower_star_kg: rower.mass_kg * (1.0 - boat.rower_boat_fraction),
        effort: Effort::Work(rower.work_j),
    })
}

/// Samples of each averaged profile.
const AVERAGE_SAMPLES: usize = 400;
/// Intervals of the averaged force and centre-of-mass tables over `s`.
const AVERAGE_INTERVALS: usize = 100;

/// The average rower of `members` (already at the common period, in time):
/// her force and centre of mass over the drive position, her recovery
/// paths, her catch and finish, mass, work and blade the means of theirs.
fn average_rower(members: &[&Prepared], period_s: f64) -> Option<Prepared> {
    let n = members.len() as f64;
    let rs: Vec<&ForwardRower> = members.iter().map(|p| p.in_time.as_ref().unwrap_or(&p.central)).collect();
    let mean = |f: &dyn Fn(&ForwardRower) -> f64| rs.iter().map(|r| f(r)).sum::<f64>() / n;
    let grid: Vec<f64> = (0..=AVERAGE_INTERVALS).map(|j| j as f64 / AVERAGE_INTERVALS as f64).collect();
    let force = ForceCurve::from_values(grid.iter().map(|s| mean(&|r| r.profile.force.at(*s))).collect())?;
    let com = UniformSpline::fit(&grid, &grid.iter().map(|s| mean(&|r| r.profile.com.eval(*s).0)).collect::<Vec<_>>(), 8, 1e-6)?;
    let times: Vec<f64> = (0..AVERAGE_SAMPLES).map(|j| j as f64 * period_s / AVERAGE_SAMPLES as f64).collect();
    let handle_path = PeriodicSpline::new(&times.iter().map(|t| mean(&|r| r.profile.handle_path.value(*t))).collect::<Vec<_>>(), period_s)?;
    let com_path =
        PeriodicSpline::new(&times.iter().map(|t| mean(&|r| r.profile.com_path.value(*t))).collect::<Vec<_>>(), period_s)?.anchored_at(0.0);
    let (_, handle_catch) = handle_path.extremum(false);
    let (_, handle_finish) = handle_path.extremum(true);
    let profile = RowerProfile {
        force,
        com,
        handle_path,
        com_path,
        catch_s: 0.0,
        finish_s: mean(&|r| r.profile.finish_s - r.profile.catch_s),
        handle_catch_m: handle_catch,
        handle_travel_m: handle_finish - handle_catch,
    };
    let work = mean(&|r| match r.effort {
        Effort::Work(w) => w,
        Effort::Force(_) => 0.0,
    });
    let first = rs.first()?;
    let central = ForwardRower {
        profile,
        rower_star_kg: mean(&|r| r.rower_star_kg),
        blade: rowdyn_dynamics::Blade { c2_n_s2_per_m2: mean(&|r| r.blade.c2_n_s2_per_m2), ..first.blade },
        effort: Effort::Work(work),
        ..(*first).clone()
    };
    Some(Prepared {
        low: central.clone(),
        high: central.clone(),
        in_time: None,
        central,
        mass_kg: members.iter().map(|p| p.mass_kg).sum::<f64>() / n,
        pool: None,
        side: members.first()?.side,
    })
}

/// Ranks the line-ups of `boat` from `squad` by the mean speed the
/// forward model predicts for each (docs/model.md §8, "A crew from rowers
/// recorded apart").
///
/// # Errors
/// A [`LineupError`] naming the problem: a rower with no kept strokes or an
/// invalid value, two rowers of one name, a sculler for a sweep boat (or the
/// reverse), too few candidates or too few of one side, a fixed seat that
/// cannot be honoured, no stroke seat for its rate, no line-up with a
/// periodic stroke. Rowers whose rate is too far from the common one are
/// excluded by name ([`LineupRanking::excluded`]).
pub fn rank_lineups(squad: &[LineupRower], boat: &TargetBoat, options: &LineupOptions) -> Result<LineupRanking, LineupError> {
    check_squad(squad, boat, options)?;
    let fixed = fixed_seats(squad, boat, options)?;
    let rate_spm = common_rate(squad, boat, options, &fixed)?;
    let period_s = 60.0 / rate_spm;
    let (eligible, excluded) = eligible_rowers(squad, boat, options, &fixed, rate_spm)?;
    let eval = evaluator(squad, boat, options, &fixed, &eligible, period_s)?;
    let (solved, search) = solve_lineups(&eval, options);
    rank(squad, &eligible, &eval, solved, search, options, rate_spm, excluded)
}

/// Every candidate valid, named once and of the boat's kind; enough of them.
fn check_squad(squad: &[LineupRower], boat: &TargetBoat, options: &LineupOptions) -> Result<(), LineupError> {
    boat.validate()?;
    let class = boat.class.name();
    let n = boat.class.rowers;
    for (i, r) in squad.iter().enumerate() {
        r.validate()?;
        if squad[..i].iter().any(|q| q.name == r.name) {
            return Err(LineupError::DuplicateRower(r.name.clone()));
        }
        if (r.oars == 2) != boat.class.sculling {
            let kind = if r.oars == 2 { "sculling" } else { "sweep" };
            return Err(LineupError::WrongKind { rower: r.name.clone(), kind, class: class.clone() });
        }
    }
    if squad.len() < n {
        return Err(LineupError::TooFewCandidates { class, seats: n, candidates: squad.len() });
    }
    if options.top == 0 {
        return Err(LineupError::Invalid {
            context: "line-ups".to_owned(),
            field: "top".to_owned(),
            value: "0".to_owned(),
            limit: "must list at least one".to_owned(),
        });
    }
    Ok(())
}

/// The fixed seats as (seat index, squad index), each seat and rower once.
fn fixed_seats(squad: &[LineupRower], boat: &TargetBoat, options: &LineupOptions) -> Result<Vec<(usize, usize)>, LineupError> {
    let class = boat.class.name();
    let n = boat.class.rowers;
    let mut fixed: Vec<(usize, usize)> = Vec::new();
    for f in &options.fixed {
        let problem = |p: String| LineupError::FixedSeat { seat: f.seat, rower: f.rower.clone(), problem: p };
        if f.seat.number() > n {
            return Err(problem(format!("a {class} has seats 1 to {n}")));
        }
        let Some(i) = squad.iter().position(|r| r.name == f.rower) else {
            return Err(problem("no candidate of that name".to_owned()));
        };
        if fixed.iter().any(|(s, r)| *s == f.seat.number() - 1 || *r == i) {
            return Err(problem("the seat or the rower is fixed twice".to_owned()));
        }
        fixed.push((f.seat.number() - 1, i));
    }
    Ok(fixed)
}

/// The common rate (str/min): given, or the fixed stroke seat's.
fn common_rate(squad: &[LineupRower], boat: &TargetBoat, options: &LineupOptions, fixed: &[(usize, usize)]) -> Result<f64, LineupError> {
    let class = boat.class.name();
    let n = boat.class.rowers;
    Ok(match options.rate {
        CommonRate::Given(r) if r > 0.0 && r.is_finite() => r,
        CommonRate::Given(r) => {
            return Err(LineupError::Invalid {
                context: "line-ups".to_owned(),
                field: "rate".to_owned(),
                value: r.to_string(),
                limit: "must be > 0 str/min".to_owned(),
            })
        }
        CommonRate::StrokeSeat => match fixed.iter().find(|(s, _)| *s == n - 1) {
            Some((_, i)) => squad[*i].rate_spm,
            None => return Err(LineupError::StrokeSeatNotFixed { class, seat: Seat::new(n).unwrap_or(Seat::BOW) }),
        },
    })
}

/// Who can row at the common rate (squad indices), and who cannot, with why.
fn eligible_rowers(
    squad: &[LineupRower],
    boat: &TargetBoat,
    options: &LineupOptions,
    fixed: &[(usize, usize)],
    rate_spm: f64,
) -> Result<(Vec<usize>, Vec<Excluded>), LineupError> {
    let class = boat.class.name();
    let n = boat.class.rowers;
    let mut excluded = Vec::new();
    let mut eligible = Vec::new();
    for (i, r) in squad.iter().enumerate() {
        if (r.rate_spm - rate_spm).abs() > options.max_rate_difference_spm {
            let e = LineupError::RateTooFar {
                rower: r.name.clone(),
                rate_spm: r.rate_spm,
                common_spm: rate_spm,
                limit_spm: options.max_rate_difference_spm,
            };
            if let Some((s, _)) = fixed.iter().find(|(_, k)| *k == i) {
                return Err(LineupError::FixedSeat {
                    seat: Seat::new(s + 1).unwrap_or(Seat::BOW),
                    rower: r.name.clone(),
                    problem: e.to_string(),
                });
            }
            excluded.push(Excluded { name: r.name.clone(), reason: e.to_string() });
        } else {
            eligible.push(i);
        }
    }
    if eligible.len() < n {
        return Err(LineupError::TooFewCandidates { class, seats: n, candidates: eligible.len() });
    }
    Ok((eligible, excluded))
}

/// Every eligible rower prepared at the common period (index k ↔
/// `squad[eligible[k]]`), the pools to choose from and each pool's average rower.
fn evaluator<'a>(
    squad: &[LineupRower],
    boat: &'a TargetBoat,
    options: &LineupOptions,
    fixed: &[(usize, usize)],
    eligible: &[usize],
    period_s: f64,
) -> Result<Evaluator<'a>, LineupError> {
    let class = boat.class.name();
    let n = boat.class.rowers;
    // The pools: everyone (sculling), or port and starboard (sweep).
    let sides: Vec<Option<Side>> = if boat.class.sculling { vec![None] } else { vec![Some(Side::Port), Some(Side::Starboard)] };
    let per_pool = if boat.class.sculling { n } else { n / 2 };
    for side in sides.iter().flatten() {
        let have = eligible.iter().filter(|&&i| squad[i].side == Some(*side)).count();
        if have < per_pool {
            let side = if *side == Side::Port { "port" } else { "starboard" };
            return Err(LineupError::SideShort { class, side, have, need: per_pool });
        }
    }
    // Prepare every eligible rower (index k in `rowers` ↔ squad[eligible[k]]).
    let mut rowers = Vec::with_capacity(eligible.len() + 2);
    let has_band = eligible.iter().any(|&i| squad[i].c2_band.is_some());
    for &i in eligible {
        let r = &squad[i];
        let factor = period_s / r.period_s();
        let catch = if options.keep_timing { r.catch_offset_s * factor } else { 0.0 };
        let c2 = r.blade.c2_n_s2_per_m2;
        let [low, high] = r.c2_band.unwrap_or([c2, c2]);
        let pool = sides.iter().position(|s| s.is_none() || *s == r.side);
        rowers.push(Prepared {
            central: at_rate(r, boat, period_s, catch, c2)?,
            low: at_rate(r, boat, period_s, catch, low)?,
            high: at_rate(r, boat, period_s, catch, high)?,
            in_time: if options.keep_timing { Some(at_rate(r, boat, period_s, 0.0, c2)?) } else { None },
            mass_kg: r.mass_kg,
            pool,
            side: r.side,
        });
    }
    let index_of = |squad_index: usize| eligible.iter().position(|&e| e == squad_index);
    let fixed: Vec<(usize, usize)> = fixed.iter().filter_map(|&(s, i)| index_of(i).map(|k| (s, k))).collect();
    for &(_, k) in &fixed {
        rowers[k].pool = None;
    }
    let mut pools: Vec<(Vec<usize>, usize)> = Vec::new();
    for (p, side) in sides.iter().enumerate() {
        let members: Vec<usize> = (0..rowers.len()).filter(|&k| rowers[k].pool == Some(p)).collect();
        let fixed_here = fixed.iter().filter(|(_, k)| side.is_none() || rowers[*k].side == *side).count();
        let need = per_pool.checked_sub(fixed_here).ok_or_else(|| LineupError::FixedSeat {
            seat: Seat::BOW,
            rower: String::new(),
            problem: format!("more than {per_pool} fixed rowers of one side"),
        })?;
        pools.push((members, need));
    }
    // The squad's average rower of each pool (all eligible of that side, fixed or not).
    let mut averages = Vec::new();
    for side in &sides {
        let members: Vec<&Prepared> = rowers.iter().filter(|p| side.is_none() || p.side == *side).collect();
        let avg = average_rower(&members, period_s).ok_or_else(|| LineupError::Invalid {
            context: "the squad's average rower".to_owned(),
            field: "profiles".to_owned(),
            value: "not averageable".to_owned(),
            limit: "every rower's profiles must be finite".to_owned(),
        })?;
        averages.push(rowers.len());
        rowers.push(avg);
    }
    Ok(Evaluator { boat, period_s, settings: options.settings, rowers, fixed, pools, averages, has_band })
}

/// Every line-up solved, or the bounded search, and what the search did.
fn solve_lineups(eval: &Evaluator<'_>, options: &LineupOptions) -> (HashMap<Vec<usize>, Result<Solved, String>>, LineupSearch) {
    let possible: u64 = eval.pools.iter().map(|(p, k)| binomial(p.len(), *k)).fold(1, u64::saturating_mul);
    let fixed_members: Vec<usize> = eval.fixed.iter().map(|&(_, k)| k).collect();
    let key = |free: &[usize]| {
        let mut all = [fixed_members.as_slice(), free].concat();
        all.sort_unstable();
        all
    };
    let mut solved: HashMap<Vec<usize>, Result<Solved, String>> = HashMap::new();
    let (exhaustive, gap_estimate_mps, method) = if possible <= options.exhaustive_limit {
        let all: Vec<Vec<usize>> = every_lineup(&eval.pools).iter().map(|f| key(f)).collect();
        let results: Vec<_> = all.par_iter().map(|m| eval.solve(m)).collect();
        solved.extend(all.into_iter().zip(results));
        (true, 0.0, format!("every one of the {possible} line-ups solved"))
    } else {
        bounded_search(eval, &key, options.max_solves, &mut solved)
    };
    let search = LineupSearch { exhaustive, possible, solved: solved.len(), failed: 0, gap_estimate_mps, method };
    (solved, search)
}

/// The ranking: the fastest line-ups with their contributions, the seat
/// races, the line-ups that could not be rowed.
#[allow(clippy::too_many_arguments)]
fn rank(
    squad: &[LineupRower],
    eligible: &[usize],
    eval: &Evaluator<'_>,
    solved: HashMap<Vec<usize>, Result<Solved, String>>,
    mut search: LineupSearch,
    options: &LineupOptions,
    rate_spm: f64,
    excluded: Vec<Excluded>,
) -> Result<LineupRanking, LineupError> {
    let names = |m: &[usize]| eval.seated(m).iter().map(|&k| name_of(squad, eligible, eval, k)).collect::<Vec<String>>();
    let mut failed: Vec<(Vec<String>, String)> =
        solved.iter().filter_map(|(m, r)| r.as_ref().err().map(|e| (names(m), e.clone()))).collect();
    failed.sort();
    let mut ok: Vec<(&Vec<usize>, &Solved)> = solved.iter().filter_map(|(m, r)| r.as_ref().ok().map(|s| (m, s))).collect();
    ok.sort_by(|a, b| b.1.speed.total_cmp(&a.1.speed).then_with(|| a.0.cmp(b.0)));
    if ok.is_empty() {
        return Err(LineupError::NoneRowable { tried: solved.len(), first: failed.first().map(|f| f.1.clone()).unwrap_or_default() });
    }
    let top: Vec<(Vec<usize>, Solved)> = ok.iter().take(options.top).map(|(m, s)| ((*m).clone(), (*s).clone())).collect();
    let lineups: Vec<RankedLineup> = top.par_iter().map(|(m, s)| ranked(eval, m, s, names(m), options.keep_timing)).collect();
    let seat_races = seat_races(eval, &solved, &|k| name_of(squad, eligible, eval, k));
    let candidates = squad.iter().map(CandidateSummary::of).collect();
    search.failed = failed.len();
    Ok(LineupRanking {
        class: eval.boat.class.name(),
        rate_spm,
        keep_timing: options.keep_timing,
        candidates,
        excluded,
        lineups,
        seat_races,
        failed,
        search,
    })
}

/// The name of evaluation rower `k` (an average rower is "average" or "average port").
fn name_of(squad: &[LineupRower], eligible: &[usize], eval: &Evaluator<'_>, k: usize) -> String {
    match eligible.get(k) {
        Some(&i) => squad[i].name.clone(),
        None => match eval.rowers.get(k).and_then(|p| p.side) {
            Some(Side::Port) => "average port rower".to_owned(),
            Some(Side::Starboard) => "average starboard rower".to_owned(),
            None => "average rower".to_owned(),
        },
    }
}

/// A solved line-up with its contributions, band and asynchrony cost.
fn ranked(eval: &Evaluator<'_>, members: &[usize], s: &Solved, rowers: Vec<String>, keep_timing: bool) -> RankedLineup {
    let seated = eval.seated(members);
    let contribution_mps = (0..seated.len())
        .map(|seat| {
            let k = seated[seat];
            let avg = match eval.rowers[k].side {
                Some(Side::Starboard) => eval.averages.get(1),
                _ => eval.averages.first(),
            };
            let Some(&avg) = avg else { return f64::NAN };
            let mut with_avg = seated.clone();
            with_avg[seat] = avg;
            eval.solve_seated(&with_avg, Variant::Central).map_or(f64::NAN, |a| s.speed - a.speed)
        })
        .collect();
    let band_mps = if eval.has_band {
        let ends: Vec<f64> =
            [Variant::Low, Variant::High].iter().filter_map(|v| eval.solve_seated(&seated, *v).ok()).map(|x| x.speed).collect();
        (ends.len() == 2).then(|| {
            let lo = ends.iter().fold(s.speed, |a, b| a.min(*b));
            let hi = ends.iter().fold(s.speed, |a, b| a.max(*b));
            [lo, hi]
        })
    } else {
        None
    };
    let asynchrony_cost_mps = keep_timing.then(|| eval.solve_seated(&seated, Variant::InTime).map_or(f64::NAN, |t| t.speed - s.speed));
    RankedLineup {
        rowers,
        mean_speed_mps: s.speed,
        band_mps,
        work_j: s.work.clone(),
        contribution_mps,
        asynchrony_cost_mps,
        closure_share: s.closure_share,
    }
}

/// Every two candidates of one pool compared over the crews solved with
/// each of them and the same others.
fn seat_races(eval: &Evaluator<'_>, solved: &HashMap<Vec<usize>, Result<Solved, String>>, name: &dyn Fn(usize) -> String) -> Vec<SeatRace> {
    let mut out = Vec::new();
    for (pool, _) in &eval.pools {
        for (x, &a) in pool.iter().enumerate() {
            for &b in &pool[x + 1..] {
                let mut diffs = Vec::new();
                for (m, r) in solved {
                    let Ok(with_a) = r else { continue };
                    if !m.contains(&a) || m.contains(&b) {
                        continue;
                    }
                    let mut other: Vec<usize> = m.iter().map(|&k| if k == a { b } else { k }).collect();
                    other.sort_unstable();
                    if let Some(Ok(with_b)) = solved.get(&other) {
                        diffs.push(with_a.speed - with_b.speed);
                    }
                }
                if diffs.is_empty() {
                    continue;
                }
                let crews = diffs.len();
                out.push(SeatRace {
                    a: name(a),
                    b: name(b),
                    mean_mps: diffs.iter().sum::<f64>() / crews as f64,
                    min_mps: diffs.iter().copied().fold(f64::INFINITY, f64::min),
                    max_mps: diffs.iter().copied().fold(f64::NEG_INFINITY, f64::max),
                    crews,
                });
            }
        }
    }
    out
}
