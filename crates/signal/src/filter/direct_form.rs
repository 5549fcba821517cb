//! The filtering itself: coefficients normalised as scipy's `lfilter`
//! normalises them, the steady state of `lfilter_zi`, and the direct form
//! II transposed loop in the operation order of scipy's C code — for one
//! signal, or for two signals side by side (docs/model.md §2.2).
//!
//! Why two at a time: one pass of an IIR filter is a chain of dependent
//! multiply–adds that no compiler can spread over vector lanes, but two
//! signals through the same filter are two independent chains. Each lane
//! performs exactly the operations of the one-signal loop, in the same
//! order, so a pair's outputs are bit-identical to filtering each alone
//! (a unit test checks it); SSE2's two-lane `f64` arithmetic then does both
//! for about the price of one.

use crate::SignalError;

use super::{invalid, Butterworth};

/// Coefficients normalised by `a[0]` and padded with zeros to a common length,
/// as scipy's `lfilter` and `lfilter_zi` do.
pub(super) struct Normalized {
    b: Vec<f64>,
    a: Vec<f64>,
}

impl Normalized {
    pub(super) fn new(filter: &Butterworth) -> Result<Normalized, SignalError> {
        let (b, a) = (&filter.b, &filter.a);
        if b.is_empty() || a.is_empty() {
            return Err(invalid("filter coefficients", format!("b = {b:?}, a = {a:?}"), "both b and a need at least one coefficient"));
        }
        if b.iter().chain(a).any(|c| !c.is_finite()) {
            return Err(invalid("filter coefficients", format!("b = {b:?}, a = {a:?}"), "the coefficients must be finite"));
        }
        let a0 = a[0];
        if a0 == 0.0 {
            return Err(invalid("filter coefficient a[0]", a0, "a[0] must not be 0"));
        }
        let n = a.len().max(b.len());
        let mut nb = vec![0.0; n];
        let mut na = vec![0.0; n];
        for (d, s) in nb.iter_mut().zip(b) {
            *d = s / a0;
        }
        for (d, s) in na.iter_mut().zip(a) {
            *d = s / a0;
        }
        Ok(Normalized { b: nb, a: na })
    }

    pub(super) fn state_len(&self) -> usize {
        self.b.len() - 1
    }

    /// `lfilter_zi`: solve `(I − Aᵀ)·zi = b[1:] − a[1:]·b[0]`.
    pub(super) fn steady_state(&self) -> Result<Vec<f64>, SignalError> {
        let m = self.state_len();
        if m == 0 {
            return Ok(Vec::new());
        }
        // (I − Aᵀ)[i][0] = δ_i0 + a[i+1], (I − Aᵀ)[i][i+1] = −1, else δ_ij.
        let mut mat = vec![0.0; m * m];
        for i in 0..m {
            mat[i * m + i] = 1.0;
            // scipy: eye(n-1) - companion(a).T, companion's first row -a[1:]/a[0].
            let eye = if i == 0 { 1.0 } else { 0.0 };
            mat[i * m] = eye - (-self.a[i + 1]);
            if i + 1 < m {
                mat[i * m + i + 1] = 0.0 - 1.0;
            }
        }
        let mut rhs: Vec<f64> = (0..m).map(|i| self.b[i + 1] - self.a[i + 1] * self.b[0]).collect();
        solve_in_place(&mut mat, &mut rhs, m).map_err(|_| {
            invalid(
                "filter coefficients",
                format!("b = {:?}, a = {:?}", self.b, self.a),
                "the filter has a pole at z = 1, so it has no steady state (I - A^T is singular)",
            )
        })?;
        Ok(rhs)
    }

    /// Runs the filter over `samples` in place, updating `state`.
    pub(super) fn run<'a>(&self, samples: impl Iterator<Item = &'a mut f64>, state: &mut [f64]) {
        macro_rules! fixed {
            ($($k:literal)*) => {
                match self.b.len() {
                    1 => samples.for_each(|s| *s *= self.b[0]),
                    $($k => run_fixed::<$k>(&self.b, &self.a, samples, state),)*
                    _ => run_general(&self.b, &self.a, samples, state),
                }
            };
        }
        // Orders 1..=12 get a loop over a fixed-size state the compiler unrolls.
        fixed!(2 3 4 5 6 7 8 9 10 11 12 13);
    }

    /// [`Normalized::run`] over two signals at once, sample `k` of both in
    /// `samples[k]`, each lane with its own state: bit-identical to running
    /// each signal alone.
    pub(super) fn run_pair<'a>(&self, samples: impl Iterator<Item = &'a mut [f64; 2]>, state: &mut [[f64; 2]]) {
        macro_rules! fixed {
            ($($k:literal)*) => {
                match self.b.len() {
                    1 => samples.for_each(|s| *s = [s[0] * self.b[0], s[1] * self.b[0]]),
                    $($k => run_fixed_pair::<$k>(&self.b, &self.a, samples, state),)*
                    _ => run_general_pair(&self.b, &self.a, samples, state),
                }
            };
        }
        // The orders the pipeline uses (1..=8) get the unrolled loop.
        fixed!(2 3 4 5 6 7 8 9);
    }
}

/// Direct form II transposed with `K ≥ 2` coefficients, in the operation order of
/// scipy's `lfilter` C loop:
/// `y = z0 + b0·x; z_n = z_{n+1} + x·b_{n+1} − y·a_{n+1}; z_last = x·b_last − y·a_last`.
fn run_fixed<'a, const K: usize>(b: &[f64], a: &[f64], samples: impl Iterator<Item = &'a mut f64>, state: &mut [f64]) {
    let mut bb = [0.0; K];
    let mut aa = [0.0; K];
    bb.copy_from_slice(b);
    aa.copy_from_slice(a);
    // One spare slot keeps the array length a constant `K`.
    let mut z = [0.0; K];
    z[..K - 1].copy_from_slice(state);
    for s in samples {
        let x = *s;
        let y = z[0] + bb[0] * x;
        for n in 0..K - 2 {
            z[n] = z[n + 1] + x * bb[n + 1] - y * aa[n + 1];
        }
        z[K - 2] = x * bb[K - 1] - y * aa[K - 1];
        *s = y;
    }
    state.copy_from_slice(&z[..K - 1]);
}

/// [`run_fixed`] for any number `≥ 2` of coefficients.
fn run_general<'a>(b: &[f64], a: &[f64], samples: impl Iterator<Item = &'a mut f64>, z: &mut [f64]) {
    let k = b.len();
    for s in samples {
        let x = *s;
        let y = z[0] + b[0] * x;
        for n in 0..k - 2 {
            z[n] = z[n + 1] + x * b[n + 1] - y * a[n + 1];
        }
        z[k - 2] = x * b[k - 1] - y * a[k - 1];
        *s = y;
    }
}

/// [`run_fixed`] on two lanes: each lane's operations are those of
/// [`run_fixed`], in its order.
fn run_fixed_pair<'a, const K: usize>(b: &[f64], a: &[f64], samples: impl Iterator<Item = &'a mut [f64; 2]>, state: &mut [[f64; 2]]) {
    let mut bb = [0.0; K];
    let mut aa = [0.0; K];
    bb.copy_from_slice(b);
    aa.copy_from_slice(a);
    let mut z = [[0.0; 2]; K];
    z[..K - 1].copy_from_slice(state);
    for s in samples {
        let x = *s;
        let y = [z[0][0] + bb[0] * x[0], z[0][1] + bb[0] * x[1]];
        for n in 0..K - 2 {
            z[n] = [z[n + 1][0] + x[0] * bb[n + 1] - y[0] * aa[n + 1], z[n + 1][1] + x[1] * bb[n + 1] - y[1] * aa[n + 1]];
        }
        z[K - 2] = [x[0] * bb[K - 1] - y[0] * aa[K - 1], x[1] * bb[K - 1] - y[1] * aa[K - 1]];
        *s = y;
    }
    state.copy_from_slice(&z[..K - 1]);
}

/// [`run_general`] on two lanes.
fn run_general_pair<'a>(b: &[f64], a: &[f64], samples: impl Iterator<Item = &'a mut [f64; 2]>, z: &mut [[f64; 2]]) {
    let k = b.len();
    for s in samples {
        let x = *s;
        let y = [z[0][0] + b[0] * x[0], z[0][1] + b[0] * x[1]];
        for n in 0..k - 2 {
            z[n] = [z[n + 1][0] + x[0] * b[n + 1] - y[0] * a[n + 1], z[n + 1][1] + x[1] * b[n + 1] - y[1] * a[n + 1]];
        }
        z[k - 2] = [x[0] * b[k - 1] - y[0] * a[k - 1], x[1] * b[k - 1] - y[1] * a[k - 1]];
        *s = y;
    }
}

/// Solves `mat·x = rhs` (row-major `m×m`) in place by Gaussian elimination
/// with partial pivoting; the solution replaces `rhs`. `Err` if singular.
fn solve_in_place(mat: &mut [f64], rhs: &mut [f64], m: usize) -> Result<(), ()> {
    for col in 0..m {
        let pivot_row = (col..m).max_by(|&i, &j| mat[i * m + col].abs().total_cmp(&mat[j * m + col].abs())).unwrap_or(col);
        let pivot = mat[pivot_row * m + col];
        if pivot == 0.0 || !pivot.is_finite() {
            return Err(());
        }
        if pivot_row != col {
            for j in 0..m {
                mat.swap(col * m + j, pivot_row * m + j);
            }
            rhs.swap(col, pivot_row);
        }
        for row in col + 1..m {
            let factor = mat[row * m + col] / pivot;
            if factor != 0.0 {
                for j in col + 1..m {
                    mat[row * m + j] -= factor * mat[col * m + j];
                }
                rhs[row] -= factor * rhs[col];
            }
            mat[row * m + col] = 0.0;
        }
    }
    for row in (0..m).rev() {
        let mut acc = rhs[row];
        for j in row + 1..m {
            acc -= mat[row * m + j] * rhs[j];
        }
        rhs[row] = acc / mat[row * m + row];
    }
    if rhs.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(())
    }
}
