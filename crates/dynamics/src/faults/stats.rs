//! Small robust statistics the fault checks share: medians, correlations,
//! a decimated copy for lag searches, the period of a periodic signal and
//! the lag between two signals. All are linear in the samples (the lag
//! searches times a fixed number of lags).

use rowdyn_signal::Stroke;

/// Median of `values` (NaN-free); `None` when empty.
pub(crate) fn median(values: &[f64]) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mut v = values.to_vec();
    let mid = v.len() / 2;
    let (_, m, _) = v.select_nth_unstable_by(mid, f64::total_cmp);
    let m = *m;
    if v.len() % 2 == 1 {
        Some(m)
    } else {
        let below = v[..mid].iter().copied().fold(f64::NEG_INFINITY, f64::max);
        Some(0.5 * (below + m))
    }
}

/// Pearson's correlation of `a` and `b` (equal lengths); `None` when either is constant.
pub(crate) fn correlation(a: &[f64], b: &[f64]) -> Option<f64> {
    let n = a.len().min(b.len());
    if n < 3 {
        return None;
    }
    let (a, b) = (&a[..n], &b[..n]);
    // Both sums in one pass, each in `Iterator::sum`'s order from its start at −0.
    let (sum_a, sum_b) = a.iter().zip(b).fold((-0.0_f64, -0.0_f64), |(sa, sb), (x, y)| (sa + x, sb + y));
    let (ma, mb) = (sum_a / n as f64, sum_b / n as f64);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        let (x, y) = (x - ma, y - mb);
        sab += x * y;
        saa += x * x;
        sbb += y * y;
    }
    let r = sab / (saa * sbb).sqrt();
    r.is_finite().then_some(r)
}

/// The samples of `values` inside the kept strokes, in order, each stroke
/// `catch..next_catch` (the next catch belongs to the next stroke).
pub(crate) fn over_strokes<'a>(values: &'a [f64], kept: &'a [Stroke]) -> impl Iterator<Item = &'a [f64]> + 'a {
    kept.iter().map(move |s| &values[s.catch.min(values.len())..s.next_catch.min(values.len())])
}

/// The span `first catch .. last next catch` of the kept strokes, clipped to `n`.
pub(crate) fn kept_span(kept: &[Stroke], n: usize) -> Option<(usize, usize)> {
    let start = kept.iter().map(|s| s.catch).min()?;
    let end = kept.iter().map(|s| s.next_catch).max()?.min(n);
    (end > start + 2).then_some((start, end))
}

/// Block means of `values` over `factor` samples (the last partial block dropped).
pub(crate) fn decimate(values: &[f64], factor: usize) -> Vec<f64> {
    if factor <= 1 {
        return values.to_vec();
    }
    values.chunks_exact(factor).map(|c| c.iter().sum::<f64>() / factor as f64).collect()
}

/// The decimation factor that brings `sample_rate_hz` to at most `target_hz`.
pub(crate) fn decimation(sample_rate_hz: f64, target_hz: f64) -> usize {
    (sample_rate_hz / target_hz).ceil().max(1.0) as usize
}

/// Normalised cross-correlation of `a` with `b` shifted by `lag` samples
/// (`b[k + lag]` against `a[k]`), both mean-removed over their overlap.
fn correlation_at(a: &[f64], b: &[f64], lag: isize) -> Option<f64> {
    let n = a.len().min(b.len()) as isize;
    let (from, to) = (0.max(-lag), n.min(n - lag));
    if to - from < 3 {
        return None;
    }
    let (from, to) = (from as usize, to as usize);
    // `b[k + lag]` for `k` in `from..to` is one contiguous slice of `b`.
    let shift = |k: usize| (k as isize + lag) as usize;
    correlation(&a[from..to], &b[shift(from)..shift(to)])
}

/// Where the correlation of `a` with `b` is greatest for lags within
/// `±max_lag` samples, refined by the parabola through its neighbours:
/// `(lag in samples, correlation there)`. A positive lag means `b` runs
/// later than `a`.
pub(crate) fn best_lag(a: &[f64], b: &[f64], max_lag: usize) -> Option<(f64, f64)> {
    let max_lag = max_lag as isize;
    let values: Vec<(isize, f64)> = (-max_lag..=max_lag).filter_map(|l| correlation_at(a, b, l).map(|r| (l, r))).collect();
    let (i, &(lag, r)) = values.iter().enumerate().max_by(|x, y| x.1 .1.total_cmp(&y.1 .1))?;
    let offset = match (i.checked_sub(1).and_then(|j| values.get(j)), values.get(i + 1)) {
        (Some(&(_, left)), Some(&(_, right))) => parabola_offset(left, r, right),
        _ => 0.0,
    };
    Some((lag as f64 + offset, r))
}

/// The vertex offset (−0.5…0.5) of the parabola through `(−1, l), (0, c), (1, r)`.
fn parabola_offset(l: f64, c: f64, r: f64) -> f64 {
    let curvature = l - 2.0 * c + r;
    if curvature.abs() < 1e-12 {
        0.0
    } else {
        (0.5 * (l - r) / curvature).clamp(-0.5, 0.5)
    }
}

/// The period of `values` (samples at `sample_rate_hz`), as the first peak
/// of its autocorrelation above `min_peak` at lags within `lags_s`:
/// `(period in s, autocorrelation there)`. The signal is decimated to at
/// most 25 Hz first (a stroke's angle has nothing above 5 Hz, §2.2), so the
/// cost is the samples times at most 25·`lags_s.1` lags.
pub(crate) fn fundamental_period_s(values: &[f64], sample_rate_hz: f64, lags_s: (f64, f64), min_peak: f64) -> Option<(f64, f64)> {
    let factor = decimation(sample_rate_hz, 25.0);
    let x = decimate(values, factor);
    let fs = sample_rate_hz / factor as f64;
    let (lo, hi) = ((lags_s.0 * fs).floor().max(1.0) as usize, (lags_s.1 * fs).ceil() as usize);
    if x.len() < 2 * hi.max(1) {
        return None;
    }
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let centred: Vec<f64> = x.iter().map(|v| v - mean).collect();
    let energy: f64 = centred.iter().map(|v| v * v).sum();
    if energy <= 0.0 {
        return None;
    }
    // Unbiased normalisation: each lag's sum over its own overlap.
    let n = centred.len();
    let r = |lag: usize| -> f64 {
        let s: f64 = centred[..n - lag].iter().zip(&centred[lag..]).map(|(a, b)| a * b).sum();
        s / energy * n as f64 / (n - lag) as f64
    };
    let values: Vec<f64> = (lo.saturating_sub(1)..=hi + 1).map(r).collect();
    for i in 1..values.len() - 1 {
        let (l, c, rr) = (values[i - 1], values[i], values[i + 1]);
        if c >= min_peak && c >= l && c > rr {
            let lag = (lo.saturating_sub(1) + i) as f64 + parabola_offset(l, c, rr);
            return Some((lag / fs, c));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn medians_of_odd_and_even_counts() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), Some(2.5));
        assert_eq!(median(&[]), None);
    }

    #[test]
    fn the_period_of_a_stroke_like_wave_and_the_lag_of_a_copy() {
        let fs = 50.0;
        let wave = |t: f64| (2.0 * std::f64::consts::PI * t / 1.8).sin() + 0.3 * (4.0 * std::f64::consts::PI * t / 1.8).cos();
        let a: Vec<f64> = (0..2000).map(|k| wave(k as f64 / fs)).collect();
        let (period, r) = fundamental_period_s(&a, fs, (0.6, 7.0), 0.5).expect("periodic");
        assert!((period - 1.8).abs() < 0.01 && r > 0.95, "{period} {r}");
        let b: Vec<f64> = (0..2000).map(|k| wave(k as f64 / fs - 0.03)).collect();
        let (lag, r) = best_lag(&a, &b, 5).expect("lag");
        assert!((lag / fs - 0.03).abs() < 0.003 && r > 0.99, "{lag} {r}");
    }
}
