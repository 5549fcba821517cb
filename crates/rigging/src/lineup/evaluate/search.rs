//! The line-ups a squad gives and the search through them: every one
//! (combinations from each pool) or, for a large squad, the bounded search
//! from the rowers' merits with its estimated optimality gap (docs/model.md
//! §8, "A crew from rowers recorded apart").

use std::collections::HashMap;

use rayon::prelude::*;

use super::{Evaluator, Solved, Variant};

/// Every combination of `k` of `pool`, lexicographically.
pub(super) fn combinations(pool: &[usize], k: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    if k > pool.len() {
        return out;
    }
    let mut idx: Vec<usize> = (0..k).collect();
    loop {
        out.push(idx.iter().map(|&i| pool[i]).collect());
        let Some(pos) = (0..k).rev().find(|&p| idx[p] < pool.len() - k + p) else {
            return out;
        };
        idx[pos] += 1;
        for q in pos + 1..k {
            idx[q] = idx[q - 1] + 1;
        }
    }
}

/// The free members of every line-up: one combination from each pool, joined.
pub(super) fn every_lineup(pools: &[(Vec<usize>, usize)]) -> Vec<Vec<usize>> {
    let mut all = vec![Vec::new()];
    for (pool, k) in pools {
        let combos = combinations(pool, *k);
        all = all.iter().flat_map(|a| combos.iter().map(move |c| [a.clone(), c.clone()].concat())).collect();
    }
    all
}

/// The bounded search for a squad with more line-ups than
/// [`LineupOptions::exhaustive_limit`]: every candidate's merit in a crew of
/// average rowers; from the line-up of the best merits, steepest ascent by
/// single swaps within a pool (every swap of the current line-up solved)
/// until none is faster or `max_solves` line-ups are solved. Its gap is
/// estimated by an additive model of the rowers fitted (least squares) to
/// every line-up solved and every merit: the best line-up by that model
/// plus its largest error, minus the best found.
pub(super) fn bounded_search(
    eval: &Evaluator<'_>,
    key: &dyn Fn(&[usize]) -> Vec<usize>,
    max_solves: usize,
    solved: &mut HashMap<Vec<usize>, Result<Solved, String>>,
) -> (bool, f64, String) {
    // Merits: each candidate with the average rowers in the other free seats.
    let mut merit: HashMap<usize, f64> = HashMap::new();
    for (p, (pool, _)) in eval.pools.iter().enumerate() {
        let others: Vec<(usize, usize)> = eval.pools.iter().enumerate().map(|(q, (_, k))| (q, *k)).collect();
        let merits: Vec<(usize, f64)> = pool
            .par_iter()
            .map(|&c| {
                let mut members = vec![c];
                for &(q, k) in &others {
                    let avg = eval.averages.get(q).copied().unwrap_or(eval.averages[0]);
                    members.extend(std::iter::repeat_n(avg, k - usize::from(q == p)));
                }
                let seated = eval.seated(&members);
                (c, eval.solve_seated(&seated, Variant::Central).map_or(f64::NEG_INFINITY, |s| s.speed))
            })
            .collect();
        merit.extend(merits);
    }
    let mut current: Vec<Vec<usize>> = eval
        .pools
        .iter()
        .map(|(pool, k)| {
            let mut by: Vec<usize> = pool.clone();
            by.sort_by(|a, b| merit[b].total_cmp(&merit[a]));
            by.truncate(*k);
            by
        })
        .collect();
    let flat = |c: &[Vec<usize>]| key(&c.concat());
    let solve_all = |sets: Vec<Vec<usize>>, solved: &mut HashMap<Vec<usize>, Result<Solved, String>>| {
        let new: Vec<Vec<usize>> = sets.into_iter().filter(|s| !solved.contains_key(s)).collect();
        let results: Vec<_> = new.par_iter().map(|m| eval.solve(m)).collect();
        solved.extend(new.into_iter().zip(results));
    };
    solve_all(vec![flat(&current)], solved);
    let speed = |m: &Vec<usize>, solved: &HashMap<Vec<usize>, Result<Solved, String>>| {
        solved.get(m).and_then(|r| r.as_ref().ok()).map_or(f64::NEG_INFINITY, |s| s.speed)
    };
    let mut steps = 0;
    let mut stopped = false;
    loop {
        let mut neighbours = Vec::new();
        for (p, (pool, _)) in eval.pools.iter().enumerate() {
            for slot in 0..current[p].len() {
                for &c in pool {
                    if current[p].contains(&c) {
                        continue;
                    }
                    let mut next = current.clone();
                    next[p][slot] = c;
                    neighbours.push(next);
                }
            }
        }
        if solved.len() + neighbours.len() > max_solves {
            stopped = true;
            break;
        }
        solve_all(neighbours.iter().map(|n| flat(n)).collect(), solved);
        let here = speed(&flat(&current), solved);
        let best = neighbours.iter().max_by(|a, b| speed(&flat(a), solved).total_cmp(&speed(&flat(b), solved)));
        match best {
            Some(b) if speed(&flat(b), solved) > here => {
                current = b.clone();
                steps += 1;
            }
            _ => break,
        }
    }
    let gap = additive_gap(eval, solved, &merit);
    let method = format!(
        "bounded: steepest ascent by single swaps from the line-up of the best merits (each rower with average rowers), \
         {steps} steps, {} line-ups solved{}; the best found is not proven best; estimated gap {gap:.4} m/s",
        solved.len(),
        if stopped { ", stopped at the solve limit" } else { ", no single swap is faster" }
    );
    (false, gap, method)
}

/// The gap estimate of [`bounded_search`]: the additive model is fitted to
/// every line-up solved and to every candidate's merit (her crew of average
/// rowers, an average rower counted as the mean of her pool's rowers), so
/// that it is determined however few line-ups the solve limit allowed.
fn additive_gap(eval: &Evaluator<'_>, solved: &HashMap<Vec<usize>, Result<Solved, String>>, merit: &HashMap<usize, f64>) -> f64 {
    let free: Vec<usize> = eval.pools.iter().flat_map(|(p, _)| p.iter().copied()).collect();
    let m = free.len();
    // Each row: the model's weights of the free rowers, and the speed.
    let mut rows: Vec<(Vec<f64>, f64)> = solved
        .iter()
        .filter_map(|(k, r)| {
            let s = r.as_ref().ok()?;
            let mut w = vec![0.0; m];
            for x in k {
                if let Some(i) = free.iter().position(|f| f == x) {
                    w[i] = 1.0;
                }
            }
            Some((w, s.speed))
        })
        .collect();
    let best = rows.iter().map(|(_, v)| *v).fold(f64::NEG_INFINITY, f64::max);
    // Each pool's place among the free rowers: (start, length).
    let mut spans: Vec<(usize, usize)> = Vec::with_capacity(eval.pools.len());
    for (pool, _) in &eval.pools {
        let start = spans.last().map_or(0, |(s, n)| s + n);
        spans.push((start, pool.len()));
    }
    for (p, (pool, _)) in eval.pools.iter().enumerate() {
        for (j, c) in pool.iter().enumerate() {
            let Some(v) = merit.get(c).copied().filter(|v| v.is_finite()) else { continue };
            let mut w = vec![0.0; m];
            for (q, (start, len)) in spans.iter().enumerate() {
                let seats = eval.pools[q].1 as f64 - if q == p { 1.0 } else { 0.0 };
                for x in &mut w[*start..start + len] {
                    *x += seats / *len as f64;
                }
            }
            w[spans[p].0 + j] += 1.0;
            rows.push((w, v));
        }
    }
    if rows.is_empty() || m == 0 || !best.is_finite() {
        return f64::NAN;
    }
    // Normal equations of v ≈ w·c (a pool's count is fixed, so no
    // intercept), with a tiny ridge.
    let mut a = vec![0.0; m * m];
    let mut b = vec![0.0; m];
    for (w, v) in &rows {
        for i in 0..m {
            b[i] += w[i] * v;
            for j in 0..m {
                a[i * m + j] += w[i] * w[j];
            }
        }
    }
    for i in 0..m {
        a[i * m + i] += 1e-9 * rows.len() as f64;
    }
    let Some(c) = solve_dense(a, b, m) else { return f64::NAN };
    let worst = rows.iter().map(|(w, v)| (w.iter().zip(&c).map(|(x, y)| x * y).sum::<f64>() - v).abs()).fold(0.0, f64::max);
    let mut bound = 0.0;
    for ((start, len), (_, k)) in spans.iter().zip(&eval.pools) {
        let mut cs: Vec<f64> = c[*start..start + len].to_vec();
        cs.sort_by(|x, y| y.total_cmp(x));
        bound += cs.iter().take(*k).sum::<f64>();
    }
    (bound + worst - best).max(0.0)
}

/// Gaussian elimination with partial pivoting of a small dense system.
fn solve_dense(mut a: Vec<f64>, mut b: Vec<f64>, n: usize) -> Option<Vec<f64>> {
    for col in 0..n {
        let pivot = (col..n).max_by(|&x, &y| a[x * n + col].abs().total_cmp(&a[y * n + col].abs()))?;
        if a[pivot * n + col].abs() <= 1e-300 || a[pivot * n + col].is_nan() {
            return None;
        }
        if pivot != col {
            for j in 0..n {
                a.swap(col * n + j, pivot * n + j);
            }
            b.swap(col, pivot);
        }
        for row in col + 1..n {
            let f = a[row * n + col] / a[col * n + col];
            for j in col..n {
                a[row * n + j] -= f * a[col * n + j];
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = vec![0.0; n];
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|j| a[i * n + j] * x[j]).sum();
        x[i] = (b[i] - s) / a[i * n + i];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rowdyn_dynamics::binomial;

    #[test]
    fn combinations_and_binomials_agree() {
        let pool: Vec<usize> = (0..12).collect();
        assert_eq!(combinations(&pool, 4).len() as u64, binomial(12, 4));
        assert_eq!(binomial(12, 4), 495);
        assert_eq!(binomial(16, 8), 12_870);
        let pools = vec![((0..4).collect::<Vec<_>>(), 2), ((4..8).collect(), 2)];
        let all = every_lineup(&pools);
        assert_eq!(all.len(), 36);
        assert!(all.iter().all(|l| l.len() == 4 && l.iter().filter(|&&k| k < 4).count() == 2));
    }

    #[test]
    fn the_dense_solver_solves() {
        let x = solve_dense(vec![2.0, 1.0, 1.0, 3.0], vec![3.0, 5.0], 2).unwrap_or_default();
        assert!((x[0] - 0.8).abs() < 1e-12 && (x[1] - 1.4).abs() < 1e-12, "{x:?}");
        assert!(solve_dense(vec![1.0, 2.0, 2.0, 4.0], vec![1.0, 2.0], 2).is_none());
    }
}
