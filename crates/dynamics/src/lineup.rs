//! Which rowers fit together: the line-ups whose force-curve signatures are
//! closest (`rowdyn match`).
//!
//! "Experienced rowers produce a characteristic individually shaped force
//! pattern … to find a good fit of rowers for a crew boat is challenging"
//! (thesis ch. 1). A line-up of `N` rowers is scored by the mean RMS
//! difference of its members' normalised signatures over every pair
//! ([`rowdyn_signal::similarity`]; 0 = identical shapes); the mean pairwise
//! correlation is reported beside it. A sweep boat takes half its rowers
//! from each side.
//!
//! Every line-up is scored when there are at most [`EXHAUSTIVE_LIMIT`] of
//! them (any 8 candidates for any boat, 16 for an eight). Beyond that the
//! search is bounded and says so: a greedy line-up grown from every
//! candidate, each improved by single swaps until none helps, within
//! [`EXHAUSTIVE_LIMIT`] scored line-ups; the best found is then not proven best.

use rowdyn_signal::{similarity, NormalisedSignature, Seat, Side};
use serde::Serialize;

use crate::{BoatClass, DynamicsError};

/// Line-ups scored one by one when there are at most this many; otherwise
/// the bounded search scores at most this many.
pub const EXHAUSTIVE_LIMIT: u64 = 2_000_000;

/// A rower who could be in the boat: where she was recorded, and her signature.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Candidate {
    /// The session she was recorded in (its name).
    pub session: String,
    /// Her seat in that session.
    pub seat: Seat,
    /// Her name.
    pub name: String,
    /// Her side for a sweep rower; `None` for a sculler.
    pub side: Option<Side>,
    /// Her normalised drive signature.
    #[serde(skip)]
    pub signature: NormalisedSignature,
}

/// One line-up and how alike its rowers row.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LineUp {
    /// Its rowers, as indices into [`LineUps::candidates`], ascending.
    pub rowers: Vec<usize>,
    /// Mean RMS difference of the signatures over every pair (units of the mean force; lower is closer).
    pub mean_rms_difference: f64,
    /// Mean correlation over every pair.
    pub mean_correlation: f64,
}

/// How the line-ups were searched.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LineUpSearch {
    /// Every line-up scored (`true`), or the bounded search (`false`: the best found is not proven best).
    pub exhaustive: bool,
    /// Line-ups there are (saturating at `u64::MAX`; JSON numbers carry no more).
    pub possible: u64,
    /// Line-ups scored.
    pub scored: u64,
    /// The method, in words.
    pub method: String,
}

/// The closest line-ups of a boat class from a pool of candidates (`rowdyn match --json`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LineUps {
    /// The boat class, e.g. `4x`.
    pub class: String,
    /// Rowers per line-up.
    pub seats: usize,
    /// Every candidate, in the order given.
    pub candidates: Vec<Candidate>,
    /// RMS difference of every pair of candidates' signatures.
    pub rms_difference: Vec<Vec<f64>>,
    /// Correlation of every pair of candidates' signatures.
    pub correlation: Vec<Vec<f64>>,
    /// The closest line-ups, closest first.
    pub lineups: Vec<LineUp>,
    /// How they were found.
    pub search: LineUpSearch,
}

/// `n` choose `k`, saturating at `u64::MAX`: how many line-ups a pool of
/// `n` rowers for `k` seats gives.
pub fn binomial(n: usize, k: usize) -> u64 {
    if k > n {
        return 0;
    }
    let k = k.min(n - k);
    // acc·(n − i) is divisible by i + 1 (it is (i + 1)·C(n, i + 1)); u128 keeps it exact until it saturates.
    let exact = (0..k).try_fold(1u128, |acc, i| acc.checked_mul((n - i) as u128).map(|x| x / (i as u128 + 1)));
    exact.map_or(u64::MAX, |x| u64::try_from(x).unwrap_or(u64::MAX))
}

/// The `top` closest line-ups of `class` from `candidates`.
///
/// # Errors
/// [`DynamicsError::InvalidValue`] naming what is wrong: a sculler offered to
/// a sweep boat or a sweep rower to a sculling one, too few candidates (per
/// side for a sweep boat), signatures on different grids, `top = 0`.
pub fn closest_lineups(candidates: Vec<Candidate>, class: BoatClass, class_name: &str, top: usize) -> Result<LineUps, DynamicsError> {
    let bad = |field: &str, value: String, limit: String| DynamicsError::InvalidValue {
        context: format!("line-ups of a {class_name}"),
        field: field.to_owned(),
        value,
        limit,
    };
    if top == 0 {
        return Err(bad("top", "0".to_owned(), "must list at least one line-up".to_owned()));
    }
    let n = class.rowers;
    if let Some(c) = candidates.iter().find(|c| c.side.is_some() == class.sculling) {
        return Err(bad(
            "candidate",
            format!("{} seat {} ({})", c.session, c.seat, c.name),
            format!("a {} rower cannot row in a {class_name}", if c.side.is_some() { "sweep" } else { "sculling" }),
        ));
    }
    let count = candidates.len();
    let m = count;
    let mut rms = vec![vec![0.0; m]; m];
    let mut corr = vec![vec![1.0; m]; m];
    for i in 0..m {
        for j in i + 1..m {
            let s = similarity(&candidates[i].signature, &candidates[j].signature)?;
            rms[i][j] = s.rms_difference;
            rms[j][i] = s.rms_difference;
            corr[i][j] = s.correlation;
            corr[j][i] = s.correlation;
        }
    }
    // The pools a line-up draws from: all, or port and starboard halves.
    let pools: Vec<(Vec<usize>, usize)> = if class.sculling {
        vec![((0..m).collect(), n)]
    } else {
        [Side::Port, Side::Starboard].iter().map(|side| ((0..m).filter(|&i| candidates[i].side == Some(*side)).collect(), n / 2)).collect()
    };
    for (k, (pool, need)) in pools.iter().enumerate() {
        if pool.len() < *need {
            let which = if class.sculling {
                "candidates"
            } else if k == 0 {
                "port candidates"
            } else {
                "starboard candidates"
            };
            return Err(bad(
                which,
                pool.len().to_string(),
                format!("a {class_name} needs {need}{}", if class.sculling { "" } else { " from each side" }),
            ));
        }
    }
    let possible: u64 = pools.iter().map(|(p, k)| binomial(p.len(), *k)).fold(1, u64::saturating_mul);
    let score = |members: &[usize]| {
        let (mut r, mut c, mut pairs) = (0.0, 0.0, 0usize);
        for (a, &i) in members.iter().enumerate() {
            for &j in &members[a + 1..] {
                r += rms[i][j];
                c += corr[i][j];
                pairs += 1;
            }
        }
        let p = pairs.max(1) as f64;
        (r / p, c / p)
    };
    let mut best = Best { top, lineups: Vec::new() };
    let (exhaustive, scored, method) = if possible <= EXHAUSTIVE_LIMIT {
        let mut scored = 0u64;
        for_each_lineup(&pools, &mut |members| {
            let (r, c) = score(members);
            scored += 1;
            best.offer(members, r, c);
        });
        (true, scored, format!("every one of the {possible} line-ups scored"))
    } else {
        let scored = bounded_search(&pools, m, &|members: &[usize]| score(members), &mut best);
        (
            false,
            scored,
            format!(
                "bounded: {possible} line-ups are more than {EXHAUSTIVE_LIMIT}; a greedy line-up from every candidate improved by single swaps, \
                 {scored} scored; the best found is not proven best"
            ),
        )
    };
    Ok(LineUps {
        class: class_name.to_owned(),
        seats: n,
        candidates,
        rms_difference: rms,
        correlation: corr,
        lineups: best.lineups,
        search: LineUpSearch { exhaustive, possible, scored, method },
    })
}

/// The `top` best line-ups seen, closest first, without repeats.
struct Best {
    top: usize,
    lineups: Vec<LineUp>,
}

impl Best {
    fn offer(&mut self, members: &[usize], rms: f64, corr: f64) {
        if self.lineups.len() == self.top && self.lineups.last().is_some_and(|w| rms >= w.mean_rms_difference) {
            return;
        }
        let mut rowers = members.to_vec();
        rowers.sort_unstable();
        if self.lineups.iter().any(|l| l.rowers == rowers) {
            return;
        }
        let at = self.lineups.partition_point(|l| l.mean_rms_difference <= rms);
        self.lineups.insert(at, LineUp { rowers, mean_rms_difference: rms, mean_correlation: corr });
        self.lineups.truncate(self.top);
    }
}

/// Calls `visit` with every line-up: one combination from each pool.
fn for_each_lineup(pools: &[(Vec<usize>, usize)], visit: &mut dyn FnMut(&[usize])) {
    fn rec(pools: &[(Vec<usize>, usize)], chosen: &mut Vec<usize>, visit: &mut dyn FnMut(&[usize])) {
        let Some(((pool, k), rest)) = pools.split_first() else {
            visit(chosen);
            return;
        };
        let mut idx: Vec<usize> = (0..*k).collect();
        loop {
            let before = chosen.len();
            chosen.extend(idx.iter().map(|&i| pool[i]));
            rec(rest, chosen, visit);
            chosen.truncate(before);
            // Next combination of k out of pool.len(), lexicographically.
            let Some(pos) = (0..*k).rev().find(|&p| idx[p] < pool.len() - k + p) else {
                return;
            };
            idx[pos] += 1;
            for q in pos + 1..*k {
                idx[q] = idx[q - 1] + 1;
            }
        }
    }
    rec(pools, &mut Vec::new(), visit);
}

/// Greedy line-ups from every candidate, improved by single swaps within a
/// pool; returns how many line-ups were scored (at most [`EXHAUSTIVE_LIMIT`]).
fn bounded_search(pools: &[(Vec<usize>, usize)], m: usize, score: &dyn Fn(&[usize]) -> (f64, f64), best: &mut Best) -> u64 {
    let mut scored = 0u64;
    let pool_of: Vec<Option<usize>> = (0..m).map(|i| pools.iter().position(|(p, _)| p.contains(&i))).collect();
    for seed in 0..m {
        let Some(seed_pool) = pool_of[seed] else { continue };
        // Grow: add the candidate that keeps the line-up closest, pool by pool.
        let mut members = vec![seed];
        let mut filled: Vec<usize> = pools.iter().map(|_| 0).collect();
        filled[seed_pool] = 1;
        while filled.iter().zip(pools).any(|(f, (_, k))| f < k) {
            let mut pick: Option<(usize, f64)> = None;
            for (p, (pool, k)) in pools.iter().enumerate() {
                if filled[p] >= *k {
                    continue;
                }
                for &c in pool {
                    if members.contains(&c) {
                        continue;
                    }
                    members.push(c);
                    let (r, _) = score(&members);
                    scored += 1;
                    members.pop();
                    if pick.is_none_or(|(_, b)| r < b) {
                        pick = Some((c, r));
                    }
                }
            }
            let Some((c, _)) = pick else { break };
            members.push(c);
            if let Some(p) = pool_of[c] {
                filled[p] += 1;
            }
        }
        // Improve by single swaps within a pool until none helps.
        let (mut current, _) = score(&members);
        loop {
            let mut improved = false;
            for slot in 0..members.len() {
                let Some(p) = pool_of[members[slot]] else { continue };
                for &c in &pools[p].0 {
                    if members.contains(&c) || scored >= EXHAUSTIVE_LIMIT {
                        continue;
                    }
                    let old = members[slot];
                    members[slot] = c;
                    let (r, _) = score(&members);
                    scored += 1;
                    if r < current - 1e-15 {
                        current = r;
                        improved = true;
                    } else {
                        members[slot] = old;
                    }
                }
            }
            if !improved || scored >= EXHAUSTIVE_LIMIT {
                break;
            }
        }
        let (r, c) = score(&members);
        best.offer(&members, r, c);
        if scored >= EXHAUSTIVE_LIMIT {
            break;
        }
    }
    scored
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn shape(skew: f64) -> NormalisedSignature {
        let force: Vec<f64> = (0..50).map(|j| (PI * j as f64 / 49.0).sin().powi(2) * (1.0 + skew * (PI * j as f64 / 49.0).cos())).collect();
        NormalisedSignature::from_force(&force).expect("a pull")
    }

    fn candidate(k: usize, skew: f64, side: Option<Side>) -> Candidate {
        Candidate { session: "s".to_owned(), seat: Seat::new(k + 1).expect("seat"), name: format!("r{k}"), side, signature: shape(skew) }
    }

    fn class(name: &str) -> BoatClass {
        BoatClass::parse(name, "test").expect("class")
    }

    #[test]
    fn binomials() {
        assert_eq!(binomial(8, 4), 70);
        assert_eq!(binomial(16, 8), 12_870);
        assert_eq!(binomial(3, 5), 0);
        assert_eq!(binomial(64, 8), 4_426_165_368);
        assert_eq!(binomial(200, 100), u64::MAX, "saturates");
    }

    #[test]
    fn exhaustive_search_finds_the_closest_four() -> Result<(), DynamicsError> {
        let skews = [0.3, 0.0, 0.31, 0.6, 0.29, -0.3, 0.32, 0.1];
        let pool: Vec<Candidate> = skews.iter().enumerate().map(|(k, s)| candidate(k, *s, None)).collect();
        let out = closest_lineups(pool, class("4x"), "4x", 3)?;
        assert!(out.search.exhaustive && out.search.possible == 70 && out.search.scored == 70);
        assert_eq!(out.lineups[0].rowers, vec![0, 2, 4, 6]);
        assert!(out.lineups.windows(2).all(|w| w[0].mean_rms_difference <= w[1].mean_rms_difference));
        assert_eq!(out.lineups.len(), 3);
        Ok(())
    }

    #[test]
    fn sweep_boats_take_half_from_each_side() -> Result<(), DynamicsError> {
        let sides = [Side::Port, Side::Port, Side::Port, Side::Starboard, Side::Starboard, Side::Starboard];
        let skews = [0.3, 0.3, 0.31, -0.3, 0.6, 0.0];
        let pool: Vec<Candidate> = skews.iter().zip(sides).enumerate().map(|(k, (s, side))| candidate(k, *s, Some(side))).collect();
        let out = closest_lineups(pool.clone(), class("2-"), "2-", 1)?;
        // The three alike rowers are all port: a pair needs one starboard.
        let best = &out.lineups[0].rowers;
        assert_eq!(best.iter().filter(|&&i| pool[i].side == Some(Side::Starboard)).count(), 1);
        assert_eq!(out.search.possible, 9);
        assert!(closest_lineups(pool.clone(), class("8+"), "8+", 1).unwrap_err().to_string().contains("from each side"));
        assert!(closest_lineups(pool, class("2x"), "2x", 1).unwrap_err().to_string().contains("sweep rower cannot row"));
        Ok(())
    }

    #[test]
    fn a_large_pool_is_searched_within_bounds_and_says_so() -> Result<(), DynamicsError> {
        // 40 scullers for an eight: 76 904 685 line-ups.
        let pool: Vec<Candidate> =
            (0..40).map(|k| candidate(k, -0.5 + k as f64 * 0.025 + if k % 7 == 0 { 0.4 } else { 0.0 }, None)).collect();
        let out = closest_lineups(pool, class("8x"), "8x", 2)?;
        assert!(!out.search.exhaustive && out.search.scored <= EXHAUSTIVE_LIMIT);
        assert!(out.search.method.contains("not proven best"));
        assert_eq!(out.lineups[0].rowers.len(), 8);
        // The closest eight are eight consecutive skews (none of the k ≡ 0 mod 7 bumped ones inside).
        let best = &out.lineups[0].rowers;
        assert!(best.windows(2).all(|w| w[1] > w[0]));
        Ok(())
    }

    #[test]
    fn too_few_candidates_and_no_top_are_errors() {
        let pool: Vec<Candidate> = (0..3).map(|k| candidate(k, 0.3, None)).collect();
        assert!(closest_lineups(pool.clone(), class("4x"), "4x", 1).unwrap_err().to_string().contains("needs 4"));
        assert!(closest_lineups(pool, class("2x"), "2x", 0).is_err());
    }
}
