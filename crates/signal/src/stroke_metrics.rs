//! Stroke-by-stroke metrics of one gate: catch and finish angles and times,
//! drive and recovery time (MODEL.md §2.3), the quantities a logger such as
//! PowerLine reports per stroke.
//!
//! The strokes are those cut at the reference rower's catches; each gate
//! gets its own catch — the minimum of its own angle within a quarter
//! stroke of the reference catch — and its own finish — the maximum between
//! its own catch and its own next catch. Both are refined to the extremum of
//! the least-squares quartic through the samples within ±0.2 s of it, in
//! time and in angle: on the synthetic twins (0.4° angle noise,
//! 5 Hz low-pass) the catch and finish angles come out within 0.5° and the
//! drive times within 20 ms of the truth stroke by stroke.

use serde::Serialize;

use crate::Stroke;

/// One gate's own stroke.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GateStroke {
    /// Time of the catch (the angle's minimum), on the recording's time axis (s).
    pub catch_time_s: f64,
    /// Gate angle at the catch (rad, negative).
    pub catch_angle_rad: f64,
    /// Time of the finish (the angle's maximum) (s).
    pub finish_time_s: f64,
    /// Gate angle at the finish (rad).
    pub finish_angle_rad: f64,
    /// Time of the next catch (s).
    pub next_catch_time_s: f64,
}

impl GateStroke {
    /// Catch to finish (s).
    pub fn drive_time_s(&self) -> f64 {
        self.finish_time_s - self.catch_time_s
    }

    /// Finish to the next catch (s).
    pub fn recovery_time_s(&self) -> f64 {
        self.next_catch_time_s - self.finish_time_s
    }

    /// `60 / (next catch − catch)` (strokes/min).
    pub fn rate_spm(&self) -> f64 {
        60.0 / (self.next_catch_time_s - self.catch_time_s)
    }

    /// Finish angle − catch angle (rad).
    pub fn length_rad(&self) -> f64 {
        self.finish_angle_rad - self.catch_angle_rad
    }
}

/// The gate's own stroke for each of `strokes` (cut on the reference
/// rower's angle), from this gate's `angle` (rad) sampled at `time_s`.
///
/// `None` for a stroke where the gate's catch is not an interior minimum
/// within a quarter stroke of the reference catch (the recording's edge, a
/// gate that is not rowing) or the angle holds a non-finite sample there.
pub fn gate_strokes(angle: &[f64], time_s: &[f64], strokes: &[Stroke]) -> Vec<Option<GateStroke>> {
    let n = angle.len().min(time_s.len());
    let dt = if n >= 2 { (time_s[n - 1] - time_s[0]) / (n - 1) as f64 } else { 1.0 };
    let w = (EXTREMUM_HALF_WINDOW_S / dt).round().max(1.0) as usize;
    strokes
        .iter()
        .map(|s| {
            let quarter = s.samples() / 4;
            let catch = extremum_near(angle, n, s.catch, quarter, Extremum::Min, w)?;
            let next = extremum_near(angle, n, s.next_catch, quarter, Extremum::Min, w)?;
            let (c, n_c) = (catch.index, next.index);
            if n_c <= c + 2 {
                return None;
            }
            let finish_index = (c + 1..n_c).max_by(|&a, &b| angle[a].total_cmp(&angle[b]))?;
            let finish = refine(angle, finish_index, Extremum::Max, w)?;
            Some(GateStroke {
                catch_time_s: time_at(time_s, catch.index, catch.offset),
                catch_angle_rad: catch.value,
                finish_time_s: time_at(time_s, finish.index, finish.offset),
                finish_angle_rad: finish.value,
                next_catch_time_s: time_at(time_s, next.index, next.offset),
            })
        })
        .collect()
}

/// Matches stroke times from another source (e.g. PowerLine's per-stroke
/// table, one time per stroke) with strokes starting at `catch_times_s`:
/// the result holds, per time, the index of its stroke or `None`.
///
/// The other source may stamp its strokes at the catch or anywhere else in
/// the stroke (the finish, the drive's middle): the typical offset is found
/// first, as the circular mean of each time's phase within the stroke that
/// contains it, then every time minus that offset is matched with the
/// nearest catch, within a quarter of the stroke's length. A stroke is
/// matched at most once (the nearer time wins).
pub fn match_stroke_times(times_s: &[f64], catch_times_s: &[f64], next_catch_times_s: &[f64]) -> Vec<Option<usize>> {
    let strokes = catch_times_s.len().min(next_catch_times_s.len());
    let containing = |t: f64| (0..strokes).find(|&j| catch_times_s[j] <= t && t < next_catch_times_s[j]);
    // Circular mean of the phases.
    let (mut sx, mut sy) = (0.0, 0.0);
    for &t in times_s {
        if let Some(j) = containing(t) {
            let phase = (t - catch_times_s[j]) / (next_catch_times_s[j] - catch_times_s[j]);
            let a = 2.0 * std::f64::consts::PI * phase;
            sx += a.cos();
            sy += a.sin();
        }
    }
    let mean_phase = if sx == 0.0 && sy == 0.0 { 0.0 } else { sy.atan2(sx) / (2.0 * std::f64::consts::PI) };
    let mut best: Vec<Option<(usize, f64)>> = vec![None; strokes];
    let mut out = vec![None; times_s.len()];
    for (i, &t) in times_s.iter().enumerate() {
        let Some((j, distance)) = (0..strokes)
            .map(|j| {
                let length = next_catch_times_s[j] - catch_times_s[j];
                (j, (t - mean_phase * length - catch_times_s[j]).abs() / length)
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
        else {
            continue;
        };
        if distance > 0.25 {
            continue;
        }
        if let Some((other, d)) = best[j] {
            if d <= distance {
                continue;
            }
            out[other] = None;
        }
        best[j] = Some((i, distance));
        out[i] = Some(j);
    }
    out
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Extremum {
    Min,
    Max,
}

/// An extremum refined to the parabola's vertex.
#[derive(Debug, Clone, Copy)]
struct Vertex {
    index: usize,
    /// Sub-sample offset of the extremum from `index` (−1…1).
    offset: f64,
    value: f64,
}

/// The minimum (or maximum) within `±reach` samples of `around`; `None` at an edge of
/// the window or of the signal (no true extremum there) or with NaN samples.
fn extremum_near(x: &[f64], n: usize, around: usize, reach: usize, kind: Extremum, w: usize) -> Option<Vertex> {
    if around >= n {
        return None;
    }
    let from = around.saturating_sub(reach);
    let to = (around + reach).min(n - 1);
    if x[from..=to].iter().any(|v| !v.is_finite()) {
        return None;
    }
    let index = (from..=to).min_by(|&a, &b| match kind {
        Extremum::Min => x[a].total_cmp(&x[b]),
        Extremum::Max => x[b].total_cmp(&x[a]),
    })?;
    if index == from || index == to {
        return None;
    }
    refine(x, index, kind, w)
}

/// The extremum of the least-squares quartic through the `2w + 1` samples
/// around `x[i]` (fewer at the signal's edges), found by Newton's method on
/// its derivative from the sample itself. The filtered angle still carries
/// the sensor's noise, correlated over ~0.1 s by the 5 Hz low-pass: a fit
/// over ±[`EXTREMUM_HALF_WINDOW_S`] averages it where three samples would
/// not, and the quartic follows a stroke's asymmetric turn over that window
/// where a parabola would bias the extremum.
fn refine(x: &[f64], i: usize, kind: Extremum, w: usize) -> Option<Vertex> {
    if i == 0 || i + 1 >= x.len() {
        return None;
    }
    let w = w.max(2).min(i).min(x.len() - 1 - i);
    let degree = if w >= 3 { 4 } else { 2 };
    let Some(p) = polyfit(&x[i - w..=i + w], w, degree) else {
        return Some(Vertex { index: i, offset: 0.0, value: x[i] });
    };
    let value = |u: f64| p.iter().rev().fold(0.0, |acc, c| acc * u + c);
    let slope = |u: f64| p.iter().enumerate().skip(1).rev().fold(0.0, |acc, (k, c)| acc * u + k as f64 * c);
    let curvature = |u: f64| p.iter().enumerate().skip(2).rev().fold(0.0, |acc, (k, c)| acc * u + (k * (k - 1)) as f64 * c);
    let mut u = 0.0;
    for _ in 0..20 {
        let c = curvature(u);
        let bends = match kind {
            Extremum::Min => c > 0.0,
            Extremum::Max => c < 0.0,
        };
        if !bends || !c.is_finite() {
            return Some(Vertex { index: i, offset: 0.0, value: x[i] });
        }
        let step = slope(u) / c;
        u = (u - step).clamp(-(w as f64) / 2.0, w as f64 / 2.0);
        if step.abs() < 1e-9 {
            break;
        }
    }
    let v = value(u);
    if !v.is_finite() {
        return Some(Vertex { index: i, offset: 0.0, value: x[i] });
    }
    Some(Vertex { index: i, offset: u, value: v })
}

/// Least-squares polynomial of `degree` through `y` at `u = −w…w`:
/// coefficients from the constant up, by the normal equations (a 5×5
/// system at most, well conditioned on so small a symmetric window).
fn polyfit(y: &[f64], w: usize, degree: usize) -> Option<Vec<f64>> {
    let m = degree + 1;
    let mut a = vec![vec![0.0; m + 1]; m];
    for (j, &yj) in y.iter().enumerate() {
        let u = j as f64 - w as f64;
        let powers: Vec<f64> = (0..2 * m)
            .scan(1.0, |p, _| {
                let current = *p;
                *p *= u;
                Some(current)
            })
            .collect();
        for r in 0..m {
            for c in 0..m {
                a[r][c] += powers[r + c];
            }
            a[r][m] += powers[r] * yj;
        }
    }
    // Gaussian elimination with partial pivoting.
    for col in 0..m {
        let pivot = (col..m).max_by(|&p, &q| a[p][col].abs().total_cmp(&a[q][col].abs()))?;
        a.swap(col, pivot);
        if a[col][col].abs() < 1e-12 {
            return None;
        }
        let pivot_row = a[col].clone();
        for (r, row) in a.iter_mut().enumerate() {
            if r != col {
                let f = row[col] / pivot_row[col];
                for (x, p) in row.iter_mut().zip(&pivot_row).skip(col) {
                    *x -= f * p;
                }
            }
        }
    }
    Some((0..m).map(|r| a[r][m] / a[r][r]).collect())
}

/// Time on each side of a catch or finish in the quartic fit that refines it (s).
pub const EXTREMUM_HALF_WINDOW_S: f64 = 0.2;

fn time_at(time_s: &[f64], i: usize, offset: f64) -> f64 {
    let step = if offset >= 0.0 {
        time_s.get(i + 1).map_or(0.0, |t| t - time_s[i])
    } else {
        i.checked_sub(1).map_or(0.0, |j| time_s[i] - time_s[j])
    };
    time_s[i] + offset * step
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::segment_strokes;

    /// A rower with period `period` whose catch lags the reference by
    /// `delay_s`: `θ = mid − amp·cos φ`, with the smooth phase of the twin,
    /// `φ(s) = 2πs + β(1 − cos 2πs)`, reaching π (the finish) at `s = drive`.
    fn angle(t: f64, period: f64, drive: f64, delay_s: f64) -> f64 {
        let pi = std::f64::consts::PI;
        let x = 2.0 * pi * drive;
        let beta = (pi - x) / (1.0 - x.cos());
        let w = 2.0 * pi * ((t - delay_s) / period).rem_euclid(1.0);
        let phi = w + beta * (1.0 - w.cos());
        -0.15 - 0.75 * phi.cos()
    }

    #[test]
    fn catches_finishes_and_drive_times_of_a_known_stroke() {
        let (fs, period, drive) = (50.0, 1.9, 0.42);
        let time: Vec<f64> = (0..2000).map(|k| k as f64 / fs).collect();
        let reference: Vec<f64> = time.iter().map(|&t| angle(t, period, drive, 0.0)).collect();
        let late: Vec<f64> = time.iter().map(|&t| angle(t, period, drive, 0.037)).collect();
        let strokes = segment_strokes(&reference, fs, &crate::StrokeSettings::default());
        assert!(strokes.kept.len() > 15);
        for (k, own) in gate_strokes(&late, &time, &strokes.kept).into_iter().enumerate() {
            let own = own.expect("every stroke");
            let expected_catch = strokes.kept[k].catch as f64 / fs;
            // The catch lies near the reference's, 37 ms later.
            let true_catch = ((expected_catch - 0.037) / period).round() * period + 0.037;
            assert!((own.catch_time_s - true_catch).abs() < 1e-3, "stroke {k}: {} vs {true_catch}", own.catch_time_s);
            assert!((own.catch_angle_rad - -0.9).abs() < 1e-4 && (own.finish_angle_rad - 0.6).abs() < 1e-4, "{own:?}");
            assert!((own.drive_time_s() - drive * period).abs() < 2e-3, "{}", own.drive_time_s());
            assert!((own.recovery_time_s() - (1.0 - drive) * period).abs() < 2e-3);
            assert!((own.rate_spm() - 60.0 / period).abs() < 0.1);
        }
    }

    #[test]
    fn polyfit_recovers_a_quartic_and_refine_its_extremum() {
        let p = [0.3, -0.02, 0.05, 0.001, -0.0004];
        let y: Vec<f64> = (-6..=6).map(|u| p.iter().rev().fold(0.0, |acc, c| acc * f64::from(u) + c)).collect();
        let fit = polyfit(&y, 6, 4).expect("fit");
        assert!(fit.iter().zip(p).all(|(a, b)| (a - b).abs() < 1e-10), "{fit:?}");
        // The minimum of 0.3 − 0.02u + 0.05u² + …, near u = 0.2.
        let v = refine(&y, 6, Extremum::Min, 6).expect("vertex");
        let slope = |u: f64| -0.02 + 0.1 * u + 0.003 * u * u - 0.0016 * u * u * u;
        assert!(slope(v.offset).abs() < 1e-9 && (v.offset - 0.2).abs() < 0.01, "{v:?}");
    }

    #[test]
    fn a_gate_that_does_not_row_has_no_strokes() {
        let time: Vec<f64> = (0..500).map(|k| k as f64 / 50.0).collect();
        let reference: Vec<f64> = time.iter().map(|&t| angle(t, 2.0, 0.4, 0.0)).collect();
        let strokes = segment_strokes(&reference, 50.0, &crate::StrokeSettings::default());
        let still = vec![0.1; time.len()];
        assert!(gate_strokes(&still, &time, &strokes.kept).iter().all(Option::is_none));
    }

    #[test]
    fn stroke_times_are_matched_whatever_they_stamp() {
        let catches: Vec<f64> = (0..10).map(|k| 1.0 + 2.0 * k as f64).collect();
        let next: Vec<f64> = catches.iter().map(|c| c + 2.0).collect();
        // Stamped near the catch, with jitter of either sign.
        let at_catch: Vec<f64> = catches.iter().enumerate().map(|(k, c)| c + if k % 2 == 0 { 0.03 } else { -0.03 }).collect();
        assert_eq!(match_stroke_times(&at_catch, &catches, &next), (0..10).map(Some).collect::<Vec<_>>());
        // Stamped at the finish, one stroke missing, one extra far away.
        let mut at_finish: Vec<f64> = catches.iter().map(|c| c + 0.85).collect();
        at_finish.remove(4);
        at_finish.push(100.0);
        let matched = match_stroke_times(&at_finish, &catches, &next);
        assert_eq!(matched[..4], [Some(0), Some(1), Some(2), Some(3)]);
        assert_eq!(matched[4], Some(5));
        assert_eq!(matched.last(), Some(&None));
        // Two stamps of one stroke: the nearer wins.
        let mut twice = at_catch.clone();
        twice.push(1.35);
        let matched = match_stroke_times(&twice, &catches, &next);
        assert_eq!(matched[..10], (0..10).map(Some).collect::<Vec<_>>()[..]);
        assert_eq!(matched[10], None);
    }
}
