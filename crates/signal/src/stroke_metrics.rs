//! Stroke-by-stroke metrics of one gate: catch and finish angles and times,
//! drive and recovery time (docs/model.md §2.3), the quantities a logger such as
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
    // Consecutive strokes share a catch (one's next catch is the next one's
    // catch, searched over the same reach when they are as long): the last
    // search is kept, so each catch is refined once.
    let mut last: Option<((usize, usize), Option<Vertex>)> = None;
    let mut catch_near = |around: usize, reach: usize| -> Option<Vertex> {
        if let Some((key, found)) = last {
            if key == (around, reach) {
                return found;
            }
        }
        let found = extremum_near(angle, n, around, reach, Extremum::Min, w);
        last = Some(((around, reach), found));
        found
    };
    strokes
        .iter()
        .map(|s| {
            let quarter = s.samples() / 4;
            let catch = catch_near(s.catch, quarter)?;
            let next = catch_near(s.next_catch, quarter)?;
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
    // On the stack (degree ≤ 4): it runs twice per oar per stroke, and a
    // heap row per sample was most of `rowdyn strokes`' synchrony time.
    const MAX_TERMS: usize = 5;
    if degree >= MAX_TERMS {
        return None;
    }
    let m = degree + 1;
    let mut rows = [[0.0; MAX_TERMS + 1]; MAX_TERMS];
    let a = &mut rows[..m];
    let mut powers = [0.0; 2 * MAX_TERMS];
    for (j, &yj) in y.iter().enumerate() {
        let u = j as f64 - w as f64;
        let mut p = 1.0;
        for power in &mut powers[..2 * m] {
            *power = p;
            p *= u;
        }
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
        let pivot_row = a[col];
        for (r, row) in a.iter_mut().enumerate() {
            if r != col {
                let f = row[col] / pivot_row[col];
                for (x, p) in row[..=m].iter_mut().zip(&pivot_row[..=m]).skip(col) {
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

/// Share of the peak force whose first crossing in the drive is the
/// force's rise time ("time to 70 % of peak force").
pub const RISE_SHARE: f64 = 0.7;

/// The force timing of one gate's own drive: when the force peaks, how soon
/// it gets there, and where along the arc.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DriveForce {
    /// Time of the peak force, refined to the vertex of the parabola
    /// through the three samples around the largest one (s, on the
    /// recording's time axis).
    pub peak_time_s: f64,
    /// The peak force (the parabola's vertex value, N).
    pub peak_force_n: f64,
    /// Time at which the force first reaches [`RISE_SHARE`] of its peak in
    /// the drive, interpolated linearly between samples (s).
    pub rise_time_s: f64,
    /// Gate angle at the peak force, interpolated linearly (rad).
    pub angle_at_peak_rad: f64,
}

impl DriveForce {
    /// From the gate's own catch to [`RISE_SHARE`] of the peak force (s).
    pub fn rise_from_catch_s(&self, gate: &GateStroke) -> f64 {
        self.rise_time_s - gate.catch_time_s
    }
}

/// The drive-force timing of one gate for each of its own strokes `gates`
/// (from [`gate_strokes`] on the same gate's `angle`), from its `force`
/// (the force whose curve is studied, e.g. the gate force perpendicular to
/// the oar, docs/model.md (3.5)).
///
/// The drive runs from the gate's own catch to its own finish (the samples
/// between the refined times). `None` for a stroke without a gate stroke,
/// with fewer than three drive samples, a non-finite sample in the drive, or
/// a peak force that is not positive (a gate that does not pull).
pub fn drive_forces(angle: &[f64], force: &[f64], time_s: &[f64], gates: &[Option<GateStroke>]) -> Vec<Option<DriveForce>> {
    let n = angle.len().min(force.len()).min(time_s.len());
    if n < 3 {
        return vec![None; gates.len()];
    }
    let (t0, dt) = (time_s[0], (time_s[n - 1] - time_s[0]) / (n - 1) as f64);
    gates
        .iter()
        .map(|gate| {
            let gate = gate.as_ref()?;
            if !(dt.is_finite() && dt > 0.0) {
                return None;
            }
            let position = |t: f64| (t - t0) / dt;
            let first = position(gate.catch_time_s).ceil().max(0.0) as usize;
            let last = (position(gate.finish_time_s).floor().max(0.0) as usize).min(n - 1);
            if last < first + 2 || force[first..=last].iter().chain(&angle[first..=last]).any(|v| !v.is_finite()) {
                return None;
            }
            let top = (first..=last).max_by(|&a, &b| force[a].total_cmp(&force[b]))?;
            let (offset, peak_force_n) = vertex(force, top);
            if !(peak_force_n.is_finite() && peak_force_n > 0.0) {
                return None;
            }
            let at = |x: &[f64], p: f64| {
                let i = (p.floor().max(0.0) as usize).min(n - 1);
                let j = (i + 1).min(n - 1);
                x[i] + (x[j] - x[i]) * (p - i as f64)
            };
            let peak_position = top as f64 + offset;
            let threshold = RISE_SHARE * peak_force_n;
            // The first sample at or above the threshold; the crossing lies
            // between it and the sample before (or on the drive's first sample).
            let k = (first..=top).find(|&k| force[k] >= threshold).unwrap_or(top);
            let rise_position = if k > first && force[k] > force[k - 1] {
                (k - 1) as f64 + (threshold - force[k - 1]) / (force[k] - force[k - 1])
            } else {
                k as f64
            };
            Some(DriveForce {
                peak_time_s: t0 + peak_position * dt,
                peak_force_n,
                rise_time_s: t0 + rise_position * dt,
                angle_at_peak_rad: at(angle, peak_position),
            })
        })
        .collect()
}

/// The vertex of the parabola through `x[i−1], x[i], x[i+1]` of a maximum at
/// `i`: its offset from `i` (±0.5) and its value; `(0, x[i])` at an edge or
/// where the samples do not bend downwards.
fn vertex(x: &[f64], i: usize) -> (f64, f64) {
    if i == 0 || i + 1 >= x.len() {
        return (0.0, x[i]);
    }
    let (a, b, c) = (x[i - 1], x[i], x[i + 1]);
    let curvature = a - 2.0 * b + c;
    if !(curvature.is_finite() && curvature < 0.0) {
        return (0.0, b);
    }
    let offset = (0.5 * (a - c) / curvature).clamp(-0.5, 0.5);
    (offset, b + 0.5 * (c - a) * offset + 0.5 * curvature * offset * offset)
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

    #[test]
    fn drive_force_timing_of_a_known_force_curve() {
        // Force sin²(π·s)·(1 + 0.3·cos(π·s)) over the drive (s = 0 → 1 in
        // the twin's phase); its peak and 70 % crossing are found on a
        // fine grid and compared with the 50 Hz estimate.
        let (fs, period, drive) = (50.0, 1.9, 0.42);
        let pi = std::f64::consts::PI;
        let x = 2.0 * pi * drive;
        let beta = (pi - x) / (1.0 - x.cos());
        let phase = |t: f64, delay: f64| {
            let w = 2.0 * pi * ((t - delay) / period).rem_euclid(1.0);
            w + beta * (1.0 - w.cos())
        };
        let force_at = |t: f64, delay: f64| {
            let phi = phase(t, delay);
            if phi <= pi {
                500.0 * phi.sin().powi(2) * (1.0 + 0.3 * phi.cos())
            } else {
                0.0
            }
        };
        let time: Vec<f64> = (0..2000).map(|k| k as f64 / fs).collect();
        for delay in [0.0, 0.015, 0.03] {
            let gate_angle: Vec<f64> = time.iter().map(|&t| angle(t, period, drive, delay)).collect();
            let force: Vec<f64> = time.iter().map(|&t| force_at(t, delay)).collect();
            let reference: Vec<f64> = time.iter().map(|&t| angle_fn(t, period, drive)).collect();
            let strokes = segment_strokes(&reference, fs, &crate::StrokeSettings::default());
            let gates = gate_strokes(&gate_angle, &time, &strokes.kept);
            let forces = drive_forces(&gate_angle, &force, &time, &gates);
            // Truth on a 0.1 ms grid over the first stroke after the catch.
            let fine: Vec<f64> = (0..19_000).map(|k| k as f64 * 1e-4).collect();
            let (peak_t, peak_f) = fine.iter().map(|&t| (t, force_at(t, 0.0))).fold((0.0, f64::MIN), |b, p| if p.1 > b.1 { p } else { b });
            let rise_t = fine.iter().copied().find(|&t| force_at(t, 0.0) >= 0.7 * peak_f).unwrap_or(0.0);
            for (gate, f) in gates.iter().zip(&forces) {
                let (gate, f) = (gate.expect("stroke"), f.expect("force"));
                let catch = gate.catch_time_s;
                assert!((f.peak_time_s - catch - peak_t).abs() < 3e-3, "{delay}: {} vs {peak_t}", f.peak_time_s - catch);
                assert!((f.peak_force_n - peak_f).abs() < 0.01 * peak_f, "{} vs {peak_f}", f.peak_force_n);
                assert!((f.rise_from_catch_s(&gate) - rise_t).abs() < 3e-3, "{} vs {rise_t}", f.rise_from_catch_s(&gate));
                let expected = angle(f.peak_time_s, period, drive, delay);
                assert!((f.angle_at_peak_rad - expected).abs() < 2e-3, "{} vs {expected}", f.angle_at_peak_rad);
            }
        }
    }

    fn angle_fn(t: f64, period: f64, drive: f64) -> f64 {
        angle(t, period, drive, 0.0)
    }

    #[test]
    fn drive_force_refuses_what_it_cannot_time() {
        let time: Vec<f64> = (0..500).map(|k| k as f64 / 50.0).collect();
        let reference: Vec<f64> = time.iter().map(|&t| angle(t, 2.0, 0.4, 0.0)).collect();
        let strokes = segment_strokes(&reference, 50.0, &crate::StrokeSettings::default());
        let gates = gate_strokes(&reference, &time, &strokes.kept);
        // No pull at all: no peak to time.
        assert!(drive_forces(&reference, &vec![0.0; 500], &time, &gates).iter().all(Option::is_none));
        // A NaN in a drive: that stroke only.
        let mut force: Vec<f64> = time.iter().map(|&t| (t * 3.0).sin().abs() * 100.0 + 1.0).collect();
        let first = gates[0].expect("stroke");
        force[((first.catch_time_s + first.finish_time_s) / 2.0 * 50.0) as usize] = f64::NAN;
        let out = drive_forces(&reference, &force, &time, &gates);
        assert!(out[0].is_none() && out[1..].iter().all(Option::is_some));
        // Too short a recording, or no gate stroke.
        assert!(drive_forces(&[0.0; 2], &[0.0; 2], &[0.0, 0.02], &[None]).iter().all(Option::is_none));
        assert!(drive_forces(&reference, &force, &time, &[None]).iter().all(Option::is_none));
    }
}
