//! The rower's profiles of docs/model.md §8 as smooth functions: a handle-force
//! table over the drive position `s`, a fitted C² spline for the centre of
//! mass over `s`, and periodic C² splines through the baseline's samples
//! for the recovery.

use serde::{Deserialize, Serialize};

use super::trig::NearTrig;

/// A function on `s ∈ [0, 1]` tabulated at `n + 1` evenly spaced points and
/// interpolated linearly: the handle force `f(s)` (N). Outside `[0, 1]` the
/// end values hold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "ForceCurveFile")]
pub struct ForceCurve {
    values: Vec<f64>,
    peak: f64,
    /// Per interval `j` the line `f = a + b·x` through its ends, in the
    /// table's own coordinate `x = n·s`: one product and one sum after the
    /// index, which sits on the forward simulation's critical path.
    #[serde(skip)]
    lines: Vec<(f64, f64)>,
}

/// A [`ForceCurve`] as a file writes it: the table (its `peak` is read
/// past and recomputed, so an edited file cannot contradict itself).
#[derive(Deserialize)]
struct ForceCurveFile {
    values: Vec<f64>,
}

impl TryFrom<ForceCurveFile> for ForceCurve {
    type Error = String;
    fn try_from(file: ForceCurveFile) -> Result<ForceCurve, String> {
        let n = file.values.len();
        ForceCurve::from_values(file.values).ok_or_else(|| format!("a force curve needs ≥ 2 finite values, has {n}"))
    }
}

impl ForceCurve {
    /// From values at `s_j = j/n`, `j = 0..=n` (`n ≥ 1`).
    pub fn from_values(values: Vec<f64>) -> Option<ForceCurve> {
        if values.len() < 2 || values.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let peak = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let lines = values
            .windows(2)
            .enumerate()
            .map(|(j, w)| {
                let slope = w[1] - w[0];
                (w[0] - j as f64 * slope, slope)
            })
            .collect();
        Some(ForceCurve { values, peak, lines })
    }

    /// From pairs `(s_k, f_k)` with strictly increasing `s_k` covering
    /// `[0, 1]`, resampled by linear interpolation onto `intervals + 1` points.
    pub fn from_samples(s: &[f64], f: &[f64], intervals: usize) -> Option<ForceCurve> {
        if s.len() < 2 || s.len() != f.len() || intervals == 0 {
            return None;
        }
        let mut values = Vec::with_capacity(intervals + 1);
        let mut k = 0;
        for j in 0..=intervals {
            let x = j as f64 / intervals as f64;
            while k + 2 < s.len() && s[k + 1] < x {
                k += 1;
            }
            let (x0, x1) = (s[k], s[k + 1]);
            let w = if x1 > x0 { ((x - x0) / (x1 - x0)).clamp(0.0, 1.0) } else { 0.0 };
            values.push(f[k] + w * (f[k + 1] - f[k]));
        }
        ForceCurve::from_values(values)
    }

    /// `f(s)`.
    #[inline]
    pub fn at(&self, s: f64) -> f64 {
        // Indices through u32: the conversions from and to f64 are single
        // instructions there (a table is far shorter than 2³²).
        let n = self.lines.len() as u32;
        let x = s.clamp(0.0, 1.0) * f64::from(n);
        let (a, b) = self.lines[(x as u32).min(n - 1) as usize];
        a + b * x
    }

    /// The largest tabulated value (N).
    pub fn peak(&self) -> f64 {
        self.peak
    }

    /// The tabulated values.
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// `∫_0^1 f(s) ds` by the trapezoid rule on the table (exact for the interpolant).
    pub fn integral(&self) -> f64 {
        let n = self.values.len() - 1;
        let inner: f64 = self.values[1..n].iter().sum();
        (inner + 0.5 * (self.values[0] + self.values[n])) / n as f64
    }
}

/// A C² cubic B-spline on `[0, 1]` with `n` uniform intervals, fitted to
/// scattered data by penalised least squares: the centre of mass `U(s)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "UniformSplineFile")]
pub struct UniformSpline {
    /// B-spline coefficients `c_0 … c_{n+2}`.
    coefficients: Vec<f64>,
    /// Value subtracted so that the spline is 0 at `s = 0`.
    offset: f64,
}

/// A [`UniformSpline`] as a file writes it.
#[derive(Deserialize)]
struct UniformSplineFile {
    coefficients: Vec<f64>,
    offset: f64,
}

impl TryFrom<UniformSplineFile> for UniformSpline {
    type Error = String;
    fn try_from(file: UniformSplineFile) -> Result<UniformSpline, String> {
        // `eval` indexes four coefficients from an interval: at least one interval.
        if file.coefficients.len() < 4 || !file.coefficients.iter().chain([&file.offset]).all(|c| c.is_finite()) {
            return Err(format!("a spline needs ≥ 4 finite coefficients, has {}", file.coefficients.len()));
        }
        Ok(UniformSpline { coefficients: file.coefficients, offset: file.offset })
    }
}

impl UniformSpline {
    /// Fits `(x_k, y_k)` (`x ∈ [0, 1]`) with `intervals` uniform intervals,
    /// minimising `Σ (S(x_k) − y_k)² + α·Σ (Δ²c)²` (the second differences of
    /// the coefficients; `α` relative to the number of points), then shifts
    /// the result so that `S(0) = 0`. `None` if the system is singular.
    pub fn fit(x: &[f64], y: &[f64], intervals: usize, smoothing: f64) -> Option<UniformSpline> {
        let n = intervals.max(1);
        let size = n + 3;
        if x.len() != y.len() || x.is_empty() {
            return None;
        }
        let mut normal = vec![0.0; size * size];
        let mut rhs = vec![0.0; size];
        for (&xk, &yk) in x.iter().zip(y) {
            let (j, b) = basis(xk, n);
            for a in 0..4 {
                rhs[j + a] += b[a] * yk;
                for c in 0..4 {
                    normal[(j + a) * size + j + c] += b[a] * b[c];
                }
            }
        }
        let alpha = smoothing * x.len() as f64;
        for j in 0..size - 2 {
            let d = [1.0, -2.0, 1.0];
            for a in 0..3 {
                for c in 0..3 {
                    normal[(j + a) * size + j + c] += alpha * d[a] * d[c];
                }
            }
        }
        let coefficients = solve_spd(&mut normal, rhs, size)?;
        let mut spline = UniformSpline { coefficients, offset: 0.0 };
        spline.offset = spline.eval(0.0).0;
        if spline.coefficients.iter().all(|c| c.is_finite()) {
            Some(spline)
        } else {
            None
        }
    }

    /// `(S(s), S'(s), S''(s))`; `s` is clamped to `[0, 1]`.
    #[inline]
    pub fn eval(&self, s: f64) -> (f64, f64, f64) {
        let (c, t, _) = self.interval(s);
        let u = 1.0 - t;
        let t2 = t * t;
        let value =
            (c[0] * u * u * u + c[1] * (3.0 * t2 * t - 6.0 * t2 + 4.0) + c[2] * (-3.0 * t2 * t + 3.0 * t2 + 3.0 * t + 1.0) + c[3] * t2 * t)
                / 6.0;
        let (d1, d2) = self.rates(s);
        (value - self.offset, d1, d2)
    }

    /// `(S'(s), S''(s))`: [`UniformSpline::eval`]'s last two values, the
    /// same arithmetic. Why apart: the forward simulation's drive asks for
    /// the derivatives alone at every evaluation, and the value's terms
    /// were computed there although unused (a tenth of the right-hand side).
    #[inline(always)]
    pub fn rates(&self, s: f64) -> (f64, f64) {
        let (c, t, nf) = self.interval(s);
        let u = 1.0 - t;
        let t2 = t * t;
        let d1 = (-c[0] * u * u + c[1] * (3.0 * t2 - 4.0 * t) + c[2] * (-3.0 * t2 + 2.0 * t + 1.0) + c[3] * t2) * 0.5 * nf;
        // n² exactly (n < 2²⁶).
        let d2 = (c[0] * u + c[1] * (3.0 * t - 2.0) + c[2] * (1.0 - 3.0 * t) + c[3] * t) * (nf * nf);
        (d1, d2)
    }

    /// The four coefficients of the interval of `s` (clamped to `[0, 1]`),
    /// the position `t ∈ [0, 1]` in it and the number of intervals.
    #[inline(always)]
    fn interval(&self, s: f64) -> (&[f64], f64, f64) {
        // Indices through u32, as in `ForceCurve::at`.
        let n = (self.coefficients.len() - 3) as u32;
        let x = s.clamp(0.0, 1.0) * f64::from(n);
        let j = (x as u32).min(n - 1);
        let t = x - f64::from(j);
        (&self.coefficients[j as usize..j as usize + 4], t, f64::from(n))
    }
}

/// The interval and the four non-zero uniform cubic B-spline basis values at `x`.
fn basis(x: f64, n: usize) -> (usize, [f64; 4]) {
    let u = x.clamp(0.0, 1.0) * n as f64;
    let j = (u as usize).min(n - 1);
    let t = u - j as f64;
    let v = 1.0 - t;
    let t2 = t * t;
    (j, [v * v * v / 6.0, (3.0 * t2 * t - 6.0 * t2 + 4.0) / 6.0, (-3.0 * t2 * t + 3.0 * t2 + 3.0 * t + 1.0) / 6.0, t2 * t / 6.0])
}

/// Solves `A x = b` for a small symmetric positive definite `A` (row-major,
/// overwritten) by Cholesky; `None` if `A` is not positive definite.
fn solve_spd(a: &mut [f64], mut b: Vec<f64>, n: usize) -> Option<Vec<f64>> {
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        if d <= 0.0 || !d.is_finite() {
            return None;
        }
        let d = d.sqrt();
        a[j * n + j] = d;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s / d;
        }
    }
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i * n + k] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= a[k * n + i] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
    Some(b)
}

/// The periodic C² cubic spline through `M` evenly spaced samples of one
/// period `P` (sample `k` at `t = k·P/M`), optionally with an analytic
/// correction `−y₀ − w·(P/2π)·sin(2π(t − t₀)/P)` that puts the value and the
/// slope at `t₀` to zero (a rower at rest relative to the boat at her catch).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "PeriodicSplineFile")]
pub struct PeriodicSpline {
    values: Vec<f64>,
    second: Vec<f64>,
    period: f64,
    step: f64,
    /// `(t₀, y₀, w)` of the correction.
    anchor: Option<(f64, f64, f64)>,
    /// The whole spline moved later in time by this (s): `S(t) = S₀(t − delay)`
    /// ([`PeriodicSpline::delayed`]).
    #[serde(skip_serializing_if = "is_zero")]
    delay: f64,
    /// `2π/period`, kept for the correction.
    #[serde(skip)]
    omega: f64,
    /// `1/step`: a recovery's forces are asked for at every step.
    #[serde(skip)]
    inv_step: f64,
}

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}

/// A [`PeriodicSpline`] as a file writes it: the samples, the period, the
/// anchor and the delay; its curvatures (`second`, `step`) are read past and
/// solved again from the samples (the same arithmetic, so the same bits as
/// the spline written).
#[derive(Deserialize)]
struct PeriodicSplineFile {
    values: Vec<f64>,
    period: f64,
    #[serde(default)]
    anchor: Option<(f64, f64, f64)>,
    #[serde(default)]
    delay: f64,
}

impl TryFrom<PeriodicSplineFile> for PeriodicSpline {
    type Error = String;
    fn try_from(file: PeriodicSplineFile) -> Result<PeriodicSpline, String> {
        let n = file.values.len();
        let mut spline = PeriodicSpline::new(&file.values, file.period)
            .ok_or_else(|| format!("a periodic spline needs ≥ 3 finite samples and a period > 0, has {n} over {} s", file.period))?;
        if !(file.delay.is_finite() && file.anchor.is_none_or(|(a, b, c)| a.is_finite() && b.is_finite() && c.is_finite())) {
            return Err("a periodic spline's anchor and delay must be finite".to_owned());
        }
        spline.anchor = file.anchor;
        spline.delay = file.delay;
        Ok(spline)
    }
}

impl PeriodicSpline {
    /// Interpolates `values` (one period, `M ≥ 3` samples) over `period_s`.
    pub fn new(values: &[f64], period_s: f64) -> Option<PeriodicSpline> {
        let m = values.len();
        if m < 3 || !(period_s > 0.0) || values.iter().any(|v| !v.is_finite()) {
            return None;
        }
        let h = period_s / m as f64;
        // m_{k−1} + 4m_k + m_{k+1} = 6(y_{k+1} − 2y_k + y_{k−1})/h², cyclic.
        let rhs: Vec<f64> = (0..m).map(|k| 6.0 * (values[(k + 1) % m] - 2.0 * values[k] + values[(k + m - 1) % m]) / (h * h)).collect();
        let second = solve_cyclic(&rhs);
        let omega = 2.0 * std::f64::consts::PI / period_s;
        Some(PeriodicSpline {
            values: values.to_vec(),
            second,
            period: period_s,
            step: h,
            anchor: None,
            delay: 0.0,
            omega,
            inv_step: 1.0 / h,
        })
    }

    /// The period (s).
    pub fn period(&self) -> f64 {
        self.period
    }

    /// This spline with value and slope at `t0` moved to zero by the
    /// analytic correction (see the type's doc).
    pub fn anchored_at(mut self, t0: f64) -> PeriodicSpline {
        self.anchor = None;
        let (y0, w, _) = self.eval(t0);
        self.anchor = Some((t0 - self.delay, y0, w));
        self
    }

    /// This spline moved later in time by `delay_s` (earlier when negative):
    /// `S'(t) = S(t − delay_s)`, exactly (the samples are not resampled). A
    /// rower's stroke moved by a catch shift.
    pub fn delayed(mut self, delay_s: f64) -> PeriodicSpline {
        self.delay += delay_s;
        self
    }

    /// This spline on a period `factor` times as long (`factor > 0`):
    /// `S'(t) = S(t/factor)`, its samples kept and its time axis, anchor
    /// and delay scaled (a rower's stroke profiles taken to another stroke
    /// rate, docs/model.md §8 "A crew from rowers recorded apart"). The
    /// anchor's correction is a sine in the phase, so it scales exactly:
    /// its slope `w` divides by `factor`. `None` for a factor that is not
    /// finite and > 0.
    pub fn stretched(&self, factor: f64) -> Option<PeriodicSpline> {
        if !(factor > 0.0 && factor.is_finite()) {
            return None;
        }
        let mut out = PeriodicSpline::new(&self.values, self.period * factor)?;
        out.anchor = self.anchor.map(|(t0, y, w)| (t0 * factor, y, w / factor));
        out.delay = self.delay * factor;
        Some(out)
    }

    /// How much later than its samples the spline runs (s).
    pub fn delay_s(&self) -> f64 {
        self.delay
    }

    /// `(S(t), S'(t), S''(t))` at any `t` (periodic).
    #[inline]
    pub fn eval(&self, t: f64) -> (f64, f64, f64) {
        self.eval_own(t - self.delay)
    }

    /// `S(t)` alone: [`PeriodicSpline::eval`]'s first value, the same
    /// arithmetic bit for bit (the forward simulation's hull force).
    #[inline]
    pub fn value(&self, t: f64) -> f64 {
        let t = t - self.delay;
        let (k, k1, u) = self.interval(t);
        let (y0, y1, m0, m1) = (self.values[k], self.values[k1], self.second[k], self.second[k1]);
        let h = self.step;
        let v = 1.0 - u;
        let value = v * y0 + u * y1 + h * h / 6.0 * ((v * v * v - v) * m0 + (u * u * u - u) * m1);
        match self.anchor {
            None => value,
            Some((t0, y, w)) => {
                let omega = self.omega;
                value - y - w / omega * (omega * (t - t0)).sin()
            }
        }
    }

    /// `S''(t)` alone: [`PeriodicSpline::eval`]'s third value, the same
    /// arithmetic bit for bit (a rower's acceleration outside her drive,
    /// asked for at every step of the forward simulation).
    #[inline]
    pub fn second_derivative(&self, t: f64) -> f64 {
        let t = t - self.delay;
        let (k, k1, u) = self.interval(t);
        let v = 1.0 - u;
        let d2 = v * self.second[k] + u * self.second[k1];
        match self.anchor {
            None => d2,
            Some((t0, _, w)) => {
                let omega = self.omega;
                d2 + w * omega * (omega * (t - t0)).sin()
            }
        }
    }

    /// `(S'(t), S''(t))`: [`PeriodicSpline::eval`]'s last two values, the
    /// same arithmetic but for the anchor's sine and cosine, taken near
    /// their last phase (`near`, see [`NearTrig`]): a rower's velocity and
    /// acceleration while the crew coasts.
    #[inline]
    pub(crate) fn rates_near(&self, t: f64, near: &std::cell::Cell<NearTrig>) -> (f64, f64) {
        let t = t - self.delay;
        let (k, k1, u) = self.interval(t);
        let (y0, y1, m0, m1) = (self.values[k], self.values[k1], self.second[k], self.second[k1]);
        let h = self.step;
        let v = 1.0 - u;
        let d1 = (y1 - y0) / h + h / 6.0 * (-(3.0 * v * v - 1.0) * m0 + (3.0 * u * u - 1.0) * m1);
        let d2 = v * m0 + u * m1;
        match self.anchor {
            None => (d1, d2),
            Some((t0, _, w)) => {
                let omega = self.omega;
                let mut trig = near.get();
                let (sin, cos) = trig.sin_cos(omega * (t - t0));
                near.set(trig);
                (d1 - w * cos, d2 + w * omega * sin)
            }
        }
    }

    /// The interval `k`, its right node `k1` (periodic) and the position
    /// `u ∈ [0, 1)` in it of time `t` on the samples' own axis.
    #[inline]
    fn interval(&self, t: f64) -> (usize, usize, f64) {
        // Indices through u32, as in `ForceCurve::at`.
        let m = self.values.len() as u32;
        let mf = f64::from(m);
        let x = t * self.inv_step;
        // `rem_euclid` is the identity on [0, m): skip its `fmod` there.
        let x = if (0.0..mf).contains(&x) { x } else { x.rem_euclid(mf) };
        let k = (x as u32).min(m - 1);
        let u = x - f64::from(k);
        let k1 = if k + 1 == m { 0 } else { k + 1 };
        (k as usize, k1 as usize, u)
    }

    /// [`PeriodicSpline::eval`] on the samples' own time axis (no delay).
    #[inline]
    fn eval_own(&self, t: f64) -> (f64, f64, f64) {
        let (k, k1, u) = self.interval(t);
        let (y0, y1, m0, m1) = (self.values[k], self.values[k1], self.second[k], self.second[k1]);
        let h = self.step;
        let v = 1.0 - u;
        let value = v * y0 + u * y1 + h * h / 6.0 * ((v * v * v - v) * m0 + (u * u * u - u) * m1);
        let d1 = (y1 - y0) / h + h / 6.0 * (-(3.0 * v * v - 1.0) * m0 + (3.0 * u * u - 1.0) * m1);
        let d2 = v * m0 + u * m1;
        match self.anchor {
            None => (value, d1, d2),
            Some((t0, y, w)) => {
                let omega = self.omega;
                let (sin, cos) = (omega * (t - t0)).sin_cos();
                (value - y - w / omega * sin, d1 - w * cos, d2 + w * omega * sin)
            }
        }
    }

    /// The time and value of the spline's global minimum (`max = false`) or
    /// maximum (`max = true`) over one period: the critical points of every
    /// interval's cubic (roots of its quadratic slope) and the nodes.
    pub fn extremum(&self, max: bool) -> (f64, f64) {
        let sign = if max { -1.0 } else { 1.0 };
        let m = self.values.len();
        let h = self.step;
        let mut best = (0.0, sign * f64::INFINITY);
        let mut consider = |t: f64| {
            let (v, _, _) = self.eval_own(t);
            if sign * v < sign * best.1 {
                best = (t + self.delay, v);
            }
        };
        for k in 0..m {
            consider(k as f64 * h);
            let k1 = (k + 1) % m;
            let (y0, y1, m0, m1) = (self.values[k], self.values[k1], self.second[k], self.second[k1]);
            // S'(u) = a u² + b u + c on u ∈ [0, 1].
            let c = (y1 - y0) / h + h / 6.0 * (-2.0 * m0 - m1);
            let b = h * m0;
            let a = h / 2.0 * (m1 - m0);
            for u in quadratic_roots(a, b, c) {
                if (0.0..=1.0).contains(&u) {
                    consider((k as f64 + u) * h);
                }
            }
        }
        best
    }
}

/// Real roots of `a u² + b u + c` (one root if `a ≈ 0`).
fn quadratic_roots(a: f64, b: f64, c: f64) -> Vec<f64> {
    if a.abs() <= 1e-14 * (b.abs() + c.abs()) {
        return if b != 0.0 { vec![-c / b] } else { Vec::new() };
    }
    let d = b * b - 4.0 * a * c;
    if d < 0.0 {
        return Vec::new();
    }
    let q = -0.5 * (b + b.signum() * d.sqrt());
    let mut roots = vec![q / a];
    if q != 0.0 {
        roots.push(c / q);
    }
    roots
}

/// Solves the cyclic system `x_{k−1} + 4x_k + x_{k+1} = r_k` (Sherman–Morrison
/// on the tridiagonal part, Thomas algorithm).
fn solve_cyclic(r: &[f64]) -> Vec<f64> {
    let m = r.len();
    // A = T + u vᵀ with u = (γ, 0, …, 0, 1), v = (1, 0, …, 0, 1/γ), γ = −4.
    let gamma = -4.0;
    let mut diag = vec![4.0; m];
    diag[0] -= gamma;
    diag[m - 1] -= 1.0 / gamma;
    let thomas = |rhs: &[f64]| {
        let mut c = vec![0.0; m];
        let mut d = vec![0.0; m];
        c[0] = 1.0 / diag[0];
        d[0] = rhs[0] / diag[0];
        for k in 1..m {
            let den = diag[k] - c[k - 1];
            c[k] = 1.0 / den;
            d[k] = (rhs[k] - d[k - 1]) / den;
        }
        let mut x = vec![0.0; m];
        x[m - 1] = d[m - 1];
        for k in (0..m - 1).rev() {
            x[k] = d[k] - c[k] * x[k + 1];
        }
        x
    };
    let y = thomas(r);
    let mut u = vec![0.0; m];
    u[0] = gamma;
    u[m - 1] = 1.0;
    let z = thomas(&u);
    let factor = (y[0] + y[m - 1] / gamma) / (1.0 + z[0] + z[m - 1] / gamma);
    y.iter().zip(&z).map(|(a, b)| a - factor * b).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn force_curve_interpolates_and_integrates() {
        let s = [0.0, 0.3, 0.5, 1.0];
        let f = [0.0, 300.0, 400.0, -20.0];
        let c = ForceCurve::from_samples(&s, &f, 100).unwrap();
        assert!((c.at(0.3) - 300.0).abs() < 1e-9);
        assert!((c.at(0.4) - 350.0).abs() < 1e-9);
        assert!((c.at(1.0) + 20.0).abs() < 1e-9);
        assert!((c.peak() - 400.0).abs() < 1e-9);
        // ∫ of the piecewise-linear samples: 0.3·150 + 0.2·350 + 0.5·190.
        assert!((c.integral() - (45.0 + 70.0 + 95.0)).abs() < 1e-9, "{}", c.integral());
    }

    #[test]
    fn uniform_spline_fits_a_smooth_function_with_its_derivatives() {
        let x: Vec<f64> = (0..60).map(|k| (k as f64 / 59.0).powi(2)).collect();
        let y: Vec<f64> = x.iter().map(|s| 0.3 * (1.0 - (PI * s).cos())).collect();
        let spline = UniformSpline::fit(&x, &y, 12, 1e-9).unwrap();
        for k in 1..20 {
            let s = k as f64 / 20.0;
            let (v, d1, d2) = spline.eval(s);
            assert!((v - 0.3 * (1.0 - (PI * s).cos())).abs() < 2e-4, "{s}: {v}");
            assert!((d1 - 0.3 * PI * (PI * s).sin()).abs() < 5e-3, "{s}: {d1}");
            assert!((d2 - 0.3 * PI * PI * (PI * s).cos()).abs() < 0.1, "{s}: {d2}");
        }
        assert!(spline.eval(0.0).0.abs() < 1e-15);
        // Derivatives are consistent with the values.
        let h = 1e-6;
        let (a, _, _) = spline.eval(0.4 - h);
        let (b, d1, _) = spline.eval(0.4 + h);
        assert!(((b - a) / (2.0 * h) - d1).abs() < 1e-6);
    }

    /// 40 samples of two harmonics over a 2 s period: `(m, period, samples)`.
    fn two_harmonics() -> (usize, f64, Vec<f64>) {
        let m = 40;
        let y = (0..m).map(|k| (2.0 * PI * k as f64 / m as f64).sin() + 0.3 * (4.0 * PI * k as f64 / m as f64).cos()).collect();
        (m, 2.0, y)
    }

    #[test]
    fn periodic_spline_interpolates_and_is_c2() {
        let (m, period, y) = two_harmonics();
        let s = PeriodicSpline::new(&y, period).unwrap();
        for (k, v) in y.iter().enumerate() {
            assert!((s.eval(k as f64 * period / m as f64).0 - v).abs() < 1e-12);
        }
        // Periodic continuity of value, slope and curvature across the wrap.
        let a = s.eval(period - 1e-9);
        let b = s.eval(1e-9);
        assert!((a.0 - b.0).abs() < 1e-7 && (a.1 - b.1).abs() < 1e-6 && (a.2 - b.2).abs() < 1e-5);
        // Close to the function it samples.
        let t = 0.37;
        let w = 2.0 * PI / period;
        assert!((s.eval(t).1 - (w * (w * t).cos() - 0.6 * w * (2.0 * w * t).sin())).abs() < 2e-2);
        let (tmin, vmin) = s.extremum(false);
        let (tmax, vmax) = s.extremum(true);
        assert!(s.eval(tmin).1.abs() < 1e-9 && s.eval(tmax).1.abs() < 1e-9);
        assert!(vmin < y.iter().copied().fold(f64::INFINITY, f64::min) + 1e-12);
        assert!(vmax > y.iter().copied().fold(f64::NEG_INFINITY, f64::max) - 1e-12);
        let anchored = s.clone().anchored_at(0.81);
        let (v, d1, _) = anchored.eval(0.81);
        assert!(v.abs() < 1e-14 && d1.abs() < 1e-12);
        let h = 1e-5;
        let fd = (anchored.eval(1.3 + h).0 - anchored.eval(1.3 - h).0) / (2.0 * h);
        assert!((fd - anchored.eval(1.3).1).abs() < 1e-7);
        // Inside an interval (the curvature has kinks at the nodes).
        let fd2 = (anchored.eval(1.31 + h).1 - anchored.eval(1.31 - h).1) / (2.0 * h);
        assert!((fd2 - anchored.eval(1.31).2).abs() < 1e-5);
    }

    #[test]
    fn the_value_and_curvature_alone_are_evals_bit_for_bit() {
        let (m, period, y) = two_harmonics();
        let plain = PeriodicSpline::new(&y, period).unwrap();
        let anchored = plain.clone().anchored_at(0.81);
        let late = anchored.clone().delayed(0.137);
        for s in [&plain, &anchored, &late] {
            // Inside the period, before it, after it, on the nodes.
            for k in -130..130 {
                let t = k as f64 * 0.0371;
                let (v, d1, d2) = s.eval(t);
                assert_eq!(s.value(t).to_bits(), v.to_bits(), "{t}");
                assert_eq!(s.second_derivative(t).to_bits(), d2.to_bits(), "{t}");
                // The coast's rates: a fresh anchor phase is sin_cos's own.
                let near = std::cell::Cell::new(NearTrig::default());
                assert_eq!(s.rates_near(t, &near), (d1, d2), "{t}");
            }
            for k in 0..m {
                let t = k as f64 * period / m as f64;
                assert_eq!(s.value(t).to_bits(), s.eval(t).0.to_bits());
            }
        }
    }

    #[test]
    fn a_delayed_periodic_spline_is_the_same_curve_later() {
        let (_, period, y) = two_harmonics();
        let s = PeriodicSpline::new(&y, period).unwrap().anchored_at(0.81);
        // No delay is the spline bit for bit.
        assert_eq!(s.clone().delayed(0.0), s);
        for d in [0.03, -0.117, 2.5] {
            let late = s.clone().delayed(d);
            assert!((late.delay_s() - d).abs() < 1e-15);
            for k in 0..50 {
                let t = k as f64 * 0.091 - 1.0;
                let (a, b) = (late.eval(t), s.eval(t - d));
                assert!((a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-10 && (a.2 - b.2).abs() < 1e-8, "{d} {t}");
            }
            // Still at rest at the (moved) anchor.
            let (v, d1, _) = late.eval(0.81 + d);
            assert!(v.abs() < 1e-12 && d1.abs() < 1e-10, "{v} {d1}");
            // Its extrema move with it.
            for max in [false, true] {
                let ((t0, v0), (t1, v1)) = (s.extremum(max), late.extremum(max));
                assert!(((t1 - t0 - d) / period - ((t1 - t0 - d) / period).round()).abs() < 1e-12 && (v1 - v0).abs() < 1e-12);
            }
        }
        // Anchoring a delayed spline anchors it where asked.
        let anchored_late = PeriodicSpline::new(&y, period).unwrap().delayed(0.2).anchored_at(1.1);
        let (v, d1, _) = anchored_late.eval(1.1);
        assert!(v.abs() < 1e-12 && d1.abs() < 1e-10);
    }

    #[test]
    fn a_stretched_spline_is_the_same_curve_on_a_longer_period() {
        let (_, period, y) = two_harmonics();
        let s = PeriodicSpline::new(&y, period).unwrap().anchored_at(0.81).delayed(0.05);
        for factor in [0.9, 1.0, 1.25] {
            let long = s.stretched(factor).unwrap();
            assert!((long.period() - period * factor).abs() < 1e-15);
            for k in 0..60 {
                let t = k as f64 * 0.071 - 0.5;
                let (a, b) = (long.eval(t * factor), s.eval(t));
                // S'(t·k) = S(t): the value kept, the slope over k, the curvature over k².
                assert!((a.0 - b.0).abs() < 1e-12, "{factor} {t}");
                assert!((a.1 * factor - b.1).abs() < 1e-10, "{factor} {t}");
                assert!((a.2 * factor * factor - b.2).abs() < 1e-8, "{factor} {t}");
            }
            // Still at rest at its (moved) anchor.
            let (v, d1, _) = long.eval((0.81 + 0.05) * factor);
            assert!(v.abs() < 1e-12 && d1.abs() < 1e-10, "{v} {d1}");
        }
        assert!(s.stretched(0.0).is_none() && s.stretched(f64::NAN).is_none());
    }

    #[test]
    fn profiles_read_back_from_ron_are_the_written_ones_bit_for_bit() {
        let (_, period, y) = two_harmonics();
        let spline = PeriodicSpline::new(&y, period).unwrap().anchored_at(0.81).delayed(-0.02);
        let back: PeriodicSpline = ron::from_str(&ron::to_string(&spline).unwrap()).unwrap();
        assert_eq!(back, spline);
        let curve = ForceCurve::from_samples(&[0.0, 0.3, 1.0], &[0.0, 300.0, -20.0], 50).unwrap();
        let back: ForceCurve = ron::from_str(&ron::to_string(&curve).unwrap()).unwrap();
        assert_eq!(back.values(), curve.values());
        assert_eq!(back.at(0.37).to_bits(), curve.at(0.37).to_bits());
        let x: Vec<f64> = (0..30).map(|k| k as f64 / 29.0).collect();
        let com = UniformSpline::fit(&x, &x.iter().map(|s| s * s).collect::<Vec<_>>(), 8, 1e-9).unwrap();
        let back: UniformSpline = ron::from_str(&ron::to_string(&com).unwrap()).unwrap();
        assert_eq!(back, com);
        // A file that cannot be a profile is refused, not read as one.
        assert!(ron::from_str::<ForceCurve>("(values: [1.0])").is_err());
        assert!(ron::from_str::<PeriodicSpline>("(values: [1.0, 2.0, 3.0], period: 0.0)").is_err());
        assert!(ron::from_str::<UniformSpline>("(coefficients: [1.0], offset: 0.0)").is_err());
    }
}
