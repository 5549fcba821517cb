//! Bounded least squares solved exactly by an active-set method, for the
//! kinematic fit's small programs (docs/model.md §6.3: four amplitudes
//! shared by the crew, or four per rower).
//!
//! `min ‖J x + r‖²` subject to `lo ≤ x ≤ hi` is solved as in Stark and
//! Parker's BVLS (1995): the variables are split into free ones and ones
//! held at a bound; the free ones take the unconstrained least-squares
//! solution with the others fixed (Householder QR of the free columns, so
//! the conditioning of `J` is not squared); a solution that leaves the box
//! is stepped back to it, pinning the variables that reach a bound; a
//! variable at a bound whose gradient points into the box is freed. At the
//! end the KKT conditions hold to rounding, so the answer is the program's
//! optimum itself, not an interior-point approximation of it.
//!
//! The method is started from a guess (the previous window's solution: a
//! warm start), and gives up — `None` — on free columns that are
//! numerically rank-deficient or when it has not settled within its step
//! limit; the caller then solves the program with clarabel.

use crate::Interval;

/// The solution of [`active_set_least_squares`].
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ActiveSetSolution {
    /// The minimiser, inside the bounds.
    pub x: Vec<f64>,
    /// Least-squares solves on a free set.
    pub steps: u32,
}

/// Where a variable is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Place {
    Free,
    AtLow,
    AtHigh,
}

/// Gradients smaller than this share of `‖J_j‖·‖r‖` count as zero in the KKT test.
const GRADIENT_TOLERANCE: f64 = 1e-11;

/// A free column shorter than this share of the longest is rank-deficient.
const RANK_TOLERANCE: f64 = 1e-10;

/// Solves `min ‖J x + r‖²` subject to `bounds` (module docs), starting from
/// `start` (clipped to the bounds; `None`: 0 clipped). `columns[j]` is
/// column `j` of `J`, each as long as `r`.
pub(crate) fn active_set_least_squares(
    columns: &[Vec<f64>],
    r: &[f64],
    bounds: &[Interval],
    start: Option<&[f64]>,
) -> Option<ActiveSetSolution> {
    let n = columns.len();
    if bounds.len() != n || columns.iter().any(|c| c.len() != r.len()) {
        return None;
    }
    let mut x: Vec<f64> = (0..n).map(|j| bounds[j].clip(start.and_then(|s| s.get(j).copied()).unwrap_or(0.0))).collect();
    let mut place: Vec<Place> = (0..n).map(|j| place_of(x[j], bounds[j])).collect();
    let r_norm = norm(r);
    let tolerance: Vec<f64> = columns.iter().map(|c| GRADIENT_TOLERANCE * norm(c) * r_norm).collect();
    let limit = 4 * n as u32 + 20;
    let mut steps = 0u32;
    loop {
        steps += settle_free(columns, r, bounds, &mut x, &mut place, limit.saturating_sub(steps))?;
        if steps > limit {
            return None;
        }
        let residual = residual(columns, r, &x);
        // The bound variable whose gradient most wants it inside the box.
        let violation = |j: usize| {
            let g = dot(&columns[j], &residual);
            match place[j] {
                Place::AtLow if bounds[j].lo < bounds[j].hi && g < -tolerance[j] => -g,
                Place::AtHigh if bounds[j].lo < bounds[j].hi && g > tolerance[j] => g,
                _ => 0.0,
            }
        };
        let worst = (0..n).map(|j| (j, violation(j))).filter(|(_, v)| *v > 0.0).max_by(|a, b| a.1.total_cmp(&b.1));
        match worst {
            None => return Some(ActiveSetSolution { x, steps }),
            Some((j, _)) => place[j] = Place::Free,
        }
    }
}

fn place_of(x: f64, bound: Interval) -> Place {
    if x <= bound.lo {
        Place::AtLow
    } else if x >= bound.hi {
        Place::AtHigh
    } else {
        Place::Free
    }
}

/// Moves the free variables to their least-squares solution with the
/// others held, stepping back to the box (and pinning what reaches a
/// bound) until the solution lies inside it; the solves it took, or
/// `None` for rank-deficient free columns or more than `limit` solves.
fn settle_free(columns: &[Vec<f64>], r: &[f64], bounds: &[Interval], x: &mut [f64], place: &mut [Place], limit: u32) -> Option<u32> {
    let mut steps = 0;
    loop {
        let free: Vec<usize> = (0..x.len()).filter(|j| place[*j] == Place::Free).collect();
        if free.is_empty() {
            return Some(steps);
        }
        steps += 1;
        if steps > limit {
            return None;
        }
        // rhs = −(r + Σ_held J_j x_j): what the free columns must cancel.
        let mut rhs: Vec<f64> = r.iter().map(|v| -v).collect();
        for (j, column) in columns.iter().enumerate().filter(|(j, _)| place[*j] != Place::Free) {
            rhs.iter_mut().zip(column).for_each(|(b, c)| *b -= c * x[j]);
        }
        let z = qr_least_squares(free.iter().map(|j| columns[*j].clone()).collect(), rhs)?;
        // The largest step from x towards z that stays in the box, and the
        // variable that limits it.
        let mut alpha = 1.0f64;
        let mut limiting = None;
        for (&j, &zj) in free.iter().zip(&z) {
            let b = bounds[j];
            let step = if zj < b.lo {
                (b.lo - x[j]) / (zj - x[j])
            } else if zj > b.hi {
                (b.hi - x[j]) / (zj - x[j])
            } else {
                continue;
            };
            if step < alpha || limiting.is_none() {
                alpha = alpha.min(step);
                limiting = Some(j);
            }
        }
        let Some(limiting) = limiting else {
            free.iter().zip(&z).for_each(|(&j, &zj)| x[j] = zj);
            return Some(steps);
        };
        let alpha = alpha.clamp(0.0, 1.0);
        for (&j, &zj) in free.iter().zip(&z) {
            let b = bounds[j];
            x[j] = b.clip(x[j] + alpha * (zj - x[j]));
            // The limiting variable, and any that rounding took to its bound
            // on the side its solution lies beyond, are pinned there.
            if zj < b.lo && (j == limiting || x[j] <= b.lo) {
                (x[j], place[j]) = (b.lo, Place::AtLow);
            } else if zj > b.hi && (j == limiting || x[j] >= b.hi) {
                (x[j], place[j]) = (b.hi, Place::AtHigh);
            }
        }
    }
}

/// `J x + r`.
fn residual(columns: &[Vec<f64>], r: &[f64], x: &[f64]) -> Vec<f64> {
    let mut out = r.to_vec();
    for (column, xj) in columns.iter().zip(x) {
        out.iter_mut().zip(column).for_each(|(o, c)| *o += c * xj);
    }
    out
}

/// `min ‖A z − b‖` for the columns of `A` by Householder QR; `None` when
/// `A` is (numerically) rank-deficient or has more columns than rows.
fn qr_least_squares(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Option<Vec<f64>> {
    let k = a.len();
    let m = b.len();
    if k > m {
        return None;
    }
    let longest = a.iter().map(|c| norm(c)).fold(0.0, f64::max);
    if !(longest > 0.0 && longest.is_finite()) {
        return None;
    }
    let mut diagonal = vec![0.0; k];
    for j in 0..k {
        let length = norm(&a[j][j..]);
        if length <= RANK_TOLERANCE * longest {
            return None;
        }
        let alpha = if a[j][j] > 0.0 { -length } else { length };
        a[j][j] -= alpha;
        let (done, rest) = a.split_at_mut(j + 1);
        let v = &done[j][j..];
        let v_norm2 = dot(v, v);
        for column in rest.iter_mut().map(|c| &mut c[j..]).chain([&mut b[j..]]) {
            let s = 2.0 * dot(v, column) / v_norm2;
            column.iter_mut().zip(v).for_each(|(c, vi)| *c -= s * vi);
        }
        diagonal[j] = alpha;
    }
    // R z = (Qᵀb)[..k]: R's diagonal is `diagonal`, above it R[i][j] = a[j][i].
    let mut z = vec![0.0; k];
    for i in (0..k).rev() {
        let s = b[i] - (i + 1..k).map(|j| a[j][i] * z[j]).sum::<f64>();
        z[i] = s / diagonal[i];
    }
    z.iter().all(|v| v.is_finite()).then_some(z)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{bounded_least_squares, SolverSettings};

    /// A small deterministic pseudo-random sequence (no test depends on a seed library).
    fn noise(seed: u64, n: usize) -> Vec<f64> {
        let mut s = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (0..n)
            .map(|_| {
                s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
                ((s >> 11) as f64 / (1u64 << 53) as f64) - 0.5
            })
            .collect()
    }

    #[test]
    fn an_interior_optimum_is_the_least_squares_solution() {
        // r = −(2·c0 − 3·c1) exactly: x = (2, −3) leaves no residual.
        let c0 = noise(1, 40);
        let c1 = noise(2, 40);
        let r: Vec<f64> = c0.iter().zip(&c1).map(|(a, b)| -(2.0 * a - 3.0 * b)).collect();
        let bounds = [Interval::new(-10.0, 10.0), Interval::new(-10.0, 10.0)];
        let s = active_set_least_squares(&[c0, c1], &r, &bounds, None).expect("solved");
        assert!((s.x[0] - 2.0).abs() < 1e-12 && (s.x[1] + 3.0).abs() < 1e-12, "{:?}", s.x);
    }

    #[test]
    fn it_agrees_with_clarabel_on_random_boxed_programs() {
        for seed in 0..40u64 {
            let n = 1 + (seed % 6) as usize;
            let m = 30 + (seed % 5) as usize * 13;
            let columns: Vec<Vec<f64>> = (0..n).map(|j| noise(100 * seed + j as u64, m)).collect();
            let r: Vec<f64> = noise(7 + seed, m).iter().map(|v| 3.0 * v).collect();
            let bounds: Vec<Interval> =
                (0..n).map(|j| if j % 2 == 0 { Interval::new(0.0, 1.5) } else { Interval::new(-1.0, 1.0) }).collect();
            let exact = active_set_least_squares(&columns, &r, &bounds, None).expect("solved");
            let (reference, _) = bounded_least_squares(&columns, &r, &bounds, &SolverSettings::default()).expect("clarabel");
            for (a, b) in exact.x.iter().zip(&reference) {
                assert!((a - b).abs() < 1e-6, "seed {seed}: {:?} against clarabel's {:?}", exact.x, reference);
            }
            let objective = |x: &[f64]| residual(&columns, &r, x).iter().map(|v| v * v).sum::<f64>();
            assert!(objective(&exact.x) <= objective(&reference) + 1e-12, "seed {seed}: the exact optimum is not lower");
            assert!(exact.x.iter().zip(&bounds).all(|(v, b)| *v >= b.lo && *v <= b.hi));
        }
    }

    #[test]
    fn a_warm_start_reaches_the_same_optimum() {
        let columns: Vec<Vec<f64>> = (0..4).map(|j| noise(50 + j, 60)).collect();
        let r: Vec<f64> = noise(9, 60).iter().map(|v| 5.0 * v).collect();
        let bounds = [Interval::new(0.0, 1.5), Interval::new(-1.0, 1.0), Interval::new(-1.0, 1.0), Interval::new(0.0, 0.8)];
        let cold = active_set_least_squares(&columns, &r, &bounds, None).expect("cold");
        let warm = active_set_least_squares(&columns, &r, &bounds, Some(&[1.5, -1.0, 1.0, 0.8])).expect("warm");
        for (a, b) in cold.x.iter().zip(&warm.x) {
            assert!((a - b).abs() < 1e-12, "{:?} / {:?}", cold.x, warm.x);
        }
    }

    #[test]
    fn dependent_columns_are_left_to_clarabel() {
        let c0 = noise(3, 20);
        let r = noise(4, 20);
        let bounds = [Interval::new(-1.0, 1.0), Interval::new(-1.0, 1.0)];
        assert_eq!(active_set_least_squares(&[c0.clone(), c0], &r, &bounds, None), None);
    }
}
