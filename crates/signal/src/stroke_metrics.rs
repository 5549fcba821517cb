//! Stroke-by-stroke metrics of one gate: catch and finish angles and times,
//! drive and recovery time (MODEL.md §2.3), the quantities a logger such as
//! PowerLine reports per stroke.
//!
//! The strokes are those cut at the reference rower's catches; each gate
//! gets its own catch — the minimum of its own angle within a quarter
//! stroke of the reference catch — and its own finish — the maximum between
//! its own catch and its own next catch. Both are refined to the vertex of
//! the parabola through the three samples around the extremum, in time and
//! in angle, so a 50 Hz recording gives the catch angle to well under 0.1°
//! and the drive time to a few ms.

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
    strokes
        .iter()
        .map(|s| {
            let quarter = s.samples() / 4;
            let catch = extremum_near(angle, n, s.catch, quarter, Extremum::Min)?;
            let next = extremum_near(angle, n, s.next_catch, quarter, Extremum::Min)?;
            let (c, n_c) = (catch.index, next.index);
            if n_c <= c + 2 {
                return None;
            }
            let finish_index = (c + 1..n_c).max_by(|&a, &b| angle[a].total_cmp(&angle[b]))?;
            let finish = refine(angle, finish_index, Extremum::Max)?;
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
    /// Sub-sample offset of the vertex from `index` (−0.5…0.5).
    offset: f64,
    value: f64,
}

/// The minimum (or maximum) within `±reach` samples of `around`; `None` at an edge of
/// the window or of the signal (no true extremum there) or with NaN samples.
fn extremum_near(x: &[f64], n: usize, around: usize, reach: usize, kind: Extremum) -> Option<Vertex> {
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
    refine(x, index, kind)
}

/// The vertex of the parabola through `x[i−1], x[i], x[i+1]` (MODEL.md §2.3).
fn refine(x: &[f64], i: usize, kind: Extremum) -> Option<Vertex> {
    if i == 0 || i + 1 >= x.len() {
        return None;
    }
    let (a, b, c) = (x[i - 1], x[i], x[i + 1]);
    let curvature = a - 2.0 * b + c;
    let bends = match kind {
        Extremum::Min => curvature > 0.0,
        Extremum::Max => curvature < 0.0,
    };
    if !curvature.is_finite() || !bends {
        return Some(Vertex { index: i, offset: 0.0, value: b });
    }
    let offset = (0.5 * (a - c) / curvature).clamp(-0.5, 0.5);
    // p(δ) = b + (c − a)/2·δ + curvature/2·δ².
    let value = b + 0.5 * (c - a) * offset + 0.5 * curvature * offset * offset;
    Some(Vertex { index: i, offset, value })
}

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

    /// A rower at `rate` str/min whose catch lags the reference by `delay_s`:
    /// `θ = mid − amp·cos φ`, `φ` running 0 → π over the drive share `drive`.
    fn angle(t: f64, period: f64, drive: f64, delay_s: f64) -> f64 {
        let s = ((t - delay_s) / period).rem_euclid(1.0);
        let phi = if s < drive { std::f64::consts::PI * s / drive } else { std::f64::consts::PI * (1.0 + (s - drive) / (1.0 - drive)) };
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
            // The catch lies within a sample of the reference's, 37 ms later.
            // This stroke turns at the catch with a kink (the recovery's and
            // the drive's curvatures differ by the drive share), so the
            // parabola through three samples can be off by up to ~3 ms.
            let true_catch = ((expected_catch - 0.037) / period).round() * period + 0.037;
            assert!((own.catch_time_s - true_catch).abs() < 4e-3, "stroke {k}: {} vs {true_catch}", own.catch_time_s);
            assert!((own.catch_angle_rad - -0.9).abs() < 2e-4 && (own.finish_angle_rad - 0.6).abs() < 2e-4);
            assert!((own.drive_time_s() - drive * period).abs() < 6e-3, "{}", own.drive_time_s());
            assert!((own.recovery_time_s() - (1.0 - drive) * period).abs() < 6e-3);
            assert!((own.rate_spm() - 60.0 / period).abs() < 0.1);
        }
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
