//! Plausibility after parsing: every value a parser accepted is checked
//! against what a rowing boat can produce, the time axis against the sample
//! rate (see `time_axis.rs`), and channels that carry no signal are named.
//!
//! A cell like `1e300` or `3.4e38` (a common logger error value) is a valid
//! number, so the readers accept it; one such cell in a gate force makes
//! every RMSE infinite. [`screen_recording`] is the step after reading that
//! refuses it with the file, line, column, channel and the limit — or, under
//! [`BadDataPolicy::DropStrokes`], replaces the implausible samples by linear
//! interpolation (so that the zero-phase filter does not smear a 10³⁰⁰ spike
//! over the whole recording) and marks them so that every stroke containing
//! one is dropped and counted.
//!
//! # The limits ([`Plausibility`], settable in a manifest's `limits:`)
//!
//! | kind | default | why |
//! |---|---|---|
//! | force (gate, foot stretcher) | ±5000 N | a world-class sweep rower peaks near 1500 N at the gate, 2000 N at the stretcher; 5000 N leaves room for any crew and catches kgf read as N ×10 |
//! | gate angle | ±120° | catch angles reach −70°, finish angles +50°; degree data declared `angle: Rad` reads 60° as 3438° |
//! | gate angle rate | ±3000 °/s | the drive's peak is ~500 °/s |
//! | boat acceleration | ±100 m/s² | the surge stays within ±20 m/s², a knock within 10 g |
//! | seat position | ±2 m | the slide is ~0.7 m long; millimetres declared as metres read 700 m |
//! | seat velocity | ±10 m/s | peaks ~2 m/s |
//! | boat speed | ±20 m/s | the fastest boats average 6.5 m/s |
//!
//! Dead channels: a force whose standard deviation over the recording is
//! below 2 N, an angle below 0.2°, an acceleration below 0.02 m/s², a seat
//! position below 2 mm (a working sensor in a rowing boat varies by hundreds
//! of newtons, tens of degrees, metres per second squared and decimetres).

use crate::{Channel, Exclusion, Quantity, Recording, SignalError};

/// What to do with implausible samples and holes in the time axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum BadDataPolicy {
    /// The first implausible value or hole is an error naming file, line,
    /// column, channel and the limit (the default).
    #[default]
    Reject,
    /// Implausible samples are replaced by linear interpolation between
    /// their plausible neighbours and every stroke that contains one — or
    /// crosses a hole in the time axis — is dropped and counted.
    DropStrokes,
}

/// Plausible ranges of every channel kind and of the time axis (see the
/// module documentation for the reasons). All limits are magnitudes in SI
/// units except the angles, in degrees as people think of them.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default, deny_unknown_fields, rename = "Limits")]
pub struct Plausibility {
    /// Largest |force| (N), gate and foot stretcher.
    pub force_n: f64,
    /// Largest |gate angle| (degrees).
    pub angle_deg: f64,
    /// Largest |gate angle rate| (degrees/s).
    pub angular_rate_deg_s: f64,
    /// Largest |boat acceleration| (m/s²).
    pub accel_mps2: f64,
    /// Largest |seat position| (m).
    pub seat_pos_m: f64,
    /// Largest |seat velocity| (m/s).
    pub seat_vel_mps: f64,
    /// Largest |boat speed| (m/s).
    pub speed_mps: f64,
    /// Lowest plausible sample rate (Hz).
    pub min_sample_rate_hz: f64,
    /// Highest plausible sample rate (Hz).
    pub max_sample_rate_hz: f64,
    /// Largest relative difference between the rate the time column shows
    /// and the manifest's `sample_rate_hz` (default 0.02, i.e. 2 %).
    pub sample_rate_tolerance: f64,
    /// A time step longer than this many median steps is a hole; one shorter
    /// than its inverse is an irregular stamp (default 1.5).
    pub time_step_factor: f64,
    /// A force whose standard deviation is below this is dead (N).
    pub dead_force_n: f64,
    /// An angle whose standard deviation is below this is dead (degrees).
    pub dead_angle_deg: f64,
    /// A boat acceleration whose standard deviation is below this is dead (m/s²).
    pub dead_accel_mps2: f64,
    /// A seat position whose standard deviation is below this is dead (m).
    pub dead_seat_pos_m: f64,
}

impl Default for Plausibility {
    fn default() -> Self {
        Plausibility {
            force_n: 5000.0,
            angle_deg: 120.0,
            angular_rate_deg_s: 3000.0,
            accel_mps2: 100.0,
            seat_pos_m: 2.0,
            seat_vel_mps: 10.0,
            speed_mps: 20.0,
            min_sample_rate_hz: 5.0,
            max_sample_rate_hz: 20_000.0,
            sample_rate_tolerance: 0.02,
            time_step_factor: 1.5,
            dead_force_n: 2.0,
            dead_angle_deg: 0.2,
            dead_accel_mps2: 0.02,
            dead_seat_pos_m: 0.002,
        }
    }
}

/// A channel kind's limit: the largest magnitude in SI, the setting's name,
/// and how to show a value (unit and factor from SI).
struct KindLimit {
    limit_si: f64,
    setting: &'static str,
    unit: &'static str,
    show: f64,
}

impl Plausibility {
    /// Checks the settings themselves.
    ///
    /// # Errors
    ///
    /// [`SignalError::InvalidSetting`] naming the first limit that is not a
    /// finite positive number (or a rate range that is empty).
    pub fn validate(&self) -> Result<(), SignalError> {
        let fields = [
            ("force_n", self.force_n),
            ("angle_deg", self.angle_deg),
            ("angular_rate_deg_s", self.angular_rate_deg_s),
            ("accel_mps2", self.accel_mps2),
            ("seat_pos_m", self.seat_pos_m),
            ("seat_vel_mps", self.seat_vel_mps),
            ("speed_mps", self.speed_mps),
            ("min_sample_rate_hz", self.min_sample_rate_hz),
            ("max_sample_rate_hz", self.max_sample_rate_hz),
            ("sample_rate_tolerance", self.sample_rate_tolerance),
            ("time_step_factor", self.time_step_factor),
            ("dead_force_n", self.dead_force_n),
            ("dead_angle_deg", self.dead_angle_deg),
            ("dead_accel_mps2", self.dead_accel_mps2),
            ("dead_seat_pos_m", self.dead_seat_pos_m),
        ];
        for (name, value) in fields {
            if !(value.is_finite() && value >= 0.0) {
                return Err(SignalError::InvalidSetting {
                    name: format!("limits.{name}"),
                    value: format!("{value}"),
                    limit: "must be a finite number ≥ 0".to_owned(),
                });
            }
        }
        if self.min_sample_rate_hz > self.max_sample_rate_hz {
            return Err(SignalError::InvalidSetting {
                name: "limits.min_sample_rate_hz".to_owned(),
                value: format!("{}", self.min_sample_rate_hz),
                limit: format!("must not exceed limits.max_sample_rate_hz = {}", self.max_sample_rate_hz),
            });
        }
        if self.time_step_factor <= 1.0 {
            return Err(SignalError::InvalidSetting {
                name: "limits.time_step_factor".to_owned(),
                value: format!("{}", self.time_step_factor),
                limit: "must be > 1".to_owned(),
            });
        }
        Ok(())
    }

    fn kind_limit(&self, kind: Quantity) -> Option<KindLimit> {
        let deg = std::f64::consts::PI / 180.0;
        let limit = |limit_si, setting, unit, show| Some(KindLimit { limit_si, setting, unit, show });
        match kind {
            Quantity::Force => limit(self.force_n, "force_n", "N", 1.0),
            Quantity::Angle => limit(self.angle_deg * deg, "angle_deg", "°", 1.0 / deg),
            Quantity::AngularRate => limit(self.angular_rate_deg_s * deg, "angular_rate_deg_s", "°/s", 1.0 / deg),
            Quantity::Acceleration => limit(self.accel_mps2, "accel_mps2", "m/s²", 1.0),
            Quantity::Length => limit(self.seat_pos_m, "seat_pos_m", "m", 1.0),
            Quantity::LengthRate => limit(self.seat_vel_mps, "seat_vel_mps", "m/s", 1.0),
            Quantity::Speed => limit(self.speed_mps, "speed_mps", "m/s", 1.0),
            _ => None,
        }
    }

    /// The standard deviation below which a channel of `kind` is dead, with its unit.
    fn dead_floor(&self, kind: Quantity) -> Option<(f64, &'static str, f64)> {
        let deg = std::f64::consts::PI / 180.0;
        match kind {
            Quantity::Force => Some((self.dead_force_n, "N", 1.0)),
            Quantity::Angle => Some((self.dead_angle_deg * deg, "°", 1.0 / deg)),
            Quantity::Acceleration => Some((self.dead_accel_mps2, "m/s²", 1.0)),
            Quantity::Length => Some((self.dead_seat_pos_m, "m", 1.0)),
            _ => None,
        }
    }
}

/// What [`screen_recording`] found, beyond what it stored in the recording.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ScreenReport {
    /// Implausible samples replaced (only under [`BadDataPolicy::DropStrokes`]).
    pub implausible_samples: usize,
    /// Holes in the time axis (only under [`BadDataPolicy::DropStrokes`]).
    pub time_holes: usize,
    /// Channels found dead.
    pub dead_channels: usize,
}

/// Checks a freshly read recording (the channels in `channels`, the time
/// axis) against `limits`; under [`BadDataPolicy::DropStrokes`] repairs what
/// it can and marks it in [`Recording::excluded`]. Dead channels are named
/// in [`Recording::dead_channels`] (never an error here: what needs them
/// decides).
///
/// # Errors
///
/// [`SignalError::InvalidSetting`] for bad limits; [`SignalError::Time`] for a
/// sample rate that disagrees with the time column, a rate outside the
/// plausible range (naming a ms/s confusion when it is one), or — under
/// [`BadDataPolicy::Reject`] — a hole in the time axis;
/// [`SignalError::Implausible`] for the first value outside its kind's range
/// under `Reject`, or for a channel with no plausible value at all.
pub fn screen_recording(
    recording: &mut Recording,
    channels: &[Channel],
    limits: &Plausibility,
    policy: BadDataPolicy,
) -> Result<ScreenReport, SignalError> {
    limits.validate()?;
    let mut report = ScreenReport { time_holes: crate::time_axis::check_time_axis(recording, limits, policy)?, ..ScreenReport::default() };
    for &name in channels {
        let Some(limit) = limits.kind_limit(name.quantity()) else { continue };
        let Ok(values) = recording.channel(&name) else { continue };
        // NaN is bad too (the readers never let one through; belt and braces).
        let bad = |v: f64| v.is_nan() || v.abs() > limit.limit_si;
        let Some(first) = values.iter().position(|&v| bad(v)) else { continue };
        let bad_count = values.iter().filter(|&&v| bad(v)).count();
        if policy == BadDataPolicy::Reject || bad_count == values.len() {
            // Many implausible samples: a unit mix-up rather than a glitch.
            let systematic = bad_count * 10 > values.len();
            return Err(implausible(recording, name, first, values[first], &limit, policy, systematic));
        }
        let values = recording.channel_mut(&name)?;
        let mut count = 0usize;
        let mut spans = Vec::new();
        let mut k = first;
        let n = values.len();
        while k < n {
            if !bad(values[k]) {
                k += 1;
                continue;
            }
            let start = k;
            while k < n && bad(values[k]) {
                k += 1;
            }
            let (a, b) = (start.checked_sub(1).map(|i| values[i]), values.get(k).copied());
            let run = k - start;
            for (step, v) in values[start..k].iter_mut().enumerate() {
                *v = match (a, b) {
                    (Some(a), Some(b)) => a + (b - a) * (step + 1) as f64 / (run + 1) as f64,
                    (Some(a), None) => a,
                    (None, Some(b)) => b,
                    (None, None) => 0.0,
                };
            }
            count += run;
            spans.push((start, k));
        }
        for (start, end) in spans {
            recording.excluded.push(Exclusion { start, end, reason: format!("an implausible value in `{name}`") });
        }
        *recording.implausible_samples.entry(name).or_insert(0) += count;
        report.implausible_samples += count;
    }
    recording.excluded.sort_by_key(|x| (x.start, x.end));
    for &name in channels {
        let Some((floor, unit, show)) = limits.dead_floor(name.quantity()) else { continue };
        let Ok(values) = recording.channel(&name) else { continue };
        if let Some(reason) = dead_reason(values, recording.sample_rate_hz, floor, unit, show) {
            recording.dead_channels.insert(name, reason);
            report.dead_channels += 1;
        }
    }
    Ok(report)
}

/// Why `values` carry no signal, or `None` when they vary like a working sensor.
fn dead_reason(values: &[f64], sample_rate_hz: f64, floor_si: f64, unit: &str, show: f64) -> Option<String> {
    let n = values.len();
    if n == 0 {
        return None;
    }
    let mean = values.iter().sum::<f64>() / n as f64;
    let var = values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n as f64;
    let std = var.sqrt();
    let seconds = n as f64 / sample_rate_hz;
    let (lo, hi) = values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    if hi <= lo {
        return Some(format!("constant {} {unit} over {seconds:.1} s", round_sig(lo * show)));
    }
    if std < floor_si {
        return Some(format!(
            "standard deviation {} {unit} over {seconds:.1} s, below the {} {unit} of a working sensor (limits.dead_*)",
            round_sig(std * show),
            round_sig(floor_si * show)
        ));
    }
    None
}

/// A number with 4 significant digits, for messages.
pub(crate) fn round_sig(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let magnitude = v.abs().log10();
    if !(-3.0..6.0).contains(&magnitude) {
        format!("{v:.3e}")
    } else {
        let decimals = (3.0 - magnitude.floor()).max(0.0) as usize;
        let text = format!("{v:.decimals$}");
        if text.contains('.') {
            text.trim_end_matches('0').trim_end_matches('.').to_owned()
        } else {
            text
        }
    }
}

fn implausible(
    recording: &Recording,
    name: Channel,
    k: usize,
    value: f64,
    limit: &KindLimit,
    policy: BadDataPolicy,
    systematic: bool,
) -> SignalError {
    let column = recording.columns.get(&name).cloned().unwrap_or_default();
    let shown = value * limit.show;
    let mut problem =
        format!("outside the plausible ±{} {} (limits.{})", round_sig(limit.limit_si * limit.show), limit.unit, limit.setting);
    match unit_hint(name.quantity(), value, limit).filter(|_| systematic) {
        Some(hint) => problem.push_str(&hint),
        None if policy == BadDataPolicy::Reject => problem.push_str(
            "; if this is a logger glitch, `bad_data: DropStrokes` in the manifest (or `--drop-bad-strokes`) drops the strokes \
             that contain such values; if the data are right, raise the limit in `limits: Limits(...)`",
        ),
        None => problem.push_str(": every sample of the channel is implausible"),
    }
    SignalError::Implausible(Box::new(crate::ImplausibleValue {
        path: recording.source.clone(),
        line: recording.line_of(k),
        column_number: column.number,
        column: column.header,
        channel: name.to_string(),
        value: format!("{} {}", round_sig(shown), limit.unit),
        problem,
    }))
}

/// A hint when the value would be plausible had the column been in another unit.
fn unit_hint(kind: Quantity, value_si: f64, limit: &KindLimit) -> Option<String> {
    let (unit_field, candidates): (&str, &[(&str, f64)]) = match kind {
        Quantity::Angle | Quantity::AngularRate => ("angle", &[("Rad", 1.0), ("Deg", std::f64::consts::PI / 180.0)]),
        Quantity::Force => ("force", &[("N", 1.0), ("Kgf", crate::NEWTONS_PER_KGF)]),
        Quantity::Length | Quantity::LengthRate => ("length", &[("M", 1.0), ("Cm", 1e-2), ("Mm", 1e-3)]),
        _ => return None,
    };
    // The raw value as written is value_si / factor_declared; we do not know
    // which unit was declared, so try every pair of (declared, meant).
    for &(declared, f_declared) in candidates {
        for &(meant, f_meant) in candidates {
            if declared == meant {
                continue;
            }
            let raw = value_si / f_declared;
            let reread = raw * f_meant;
            if reread.abs() <= limit.limit_si && raw.is_finite() && reread.abs() * 4.0 > limit.limit_si * 1e-3 && f_meant < f_declared {
                return Some(format!(
                    " (is the column in another unit? read as `{unit_field}: {meant}` instead of `{declared}` it would be {} {})",
                    round_sig(reread * limit.show),
                    limit.unit
                ));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ch(name: &str) -> Channel {
        name.parse().expect("a canonical channel name")
    }

    fn recording(name: &str, values: Vec<f64>) -> Recording {
        let n = values.len();
        let mut r = Recording::new("f.csv", 50.0, (0..n).map(|k| k as f64 / 50.0).collect());
        r.header_lines = 1;
        r.columns.insert(ch(name), crate::SourceColumn { number: 3, header: "GateForceX P1".to_owned() });
        r.insert(ch(name), values).expect("length");
        r
    }

    fn wave(n: usize, amplitude: f64) -> Vec<f64> {
        (0..n).map(|k| amplitude * (k as f64 * 0.2).sin()).collect()
    }

    #[test]
    fn a_glitch_is_an_error_naming_line_column_channel_and_limit() {
        let mut v = wave(100, 500.0);
        v[41] = 3.4e38;
        let mut r = recording("r1_port_gate_fx", v);
        let err = screen_recording(&mut r, &[ch("r1_port_gate_fx")], &Plausibility::default(), BadDataPolicy::Reject).expect_err("glitch");
        let msg = err.to_string();
        for part in ["f.csv:43:3", "`r1_port_gate_fx`", "GateForceX P1", "3.400e38 N", "±5000 N", "limits.force_n"] {
            assert!(msg.contains(part), "{msg} lacks {part}");
        }
    }

    #[test]
    fn under_drop_strokes_a_glitch_is_interpolated_and_excluded() {
        let mut v = wave(100, 500.0);
        v[40] = 1e300;
        v[41] = -1e300;
        let before = (v[39], v[42]);
        let mut r = recording("r1_port_gate_fx", v);
        let report =
            screen_recording(&mut r, &[ch("r1_port_gate_fx")], &Plausibility::default(), BadDataPolicy::DropStrokes).expect("repaired");
        assert_eq!(report.implausible_samples, 2);
        let x = r.channel(&ch("r1_port_gate_fx")).expect("channel");
        assert!((x[40] - (before.0 + (before.1 - before.0) / 3.0)).abs() < 1e-9);
        assert_eq!(r.excluded.len(), 1);
        assert_eq!((r.excluded[0].start, r.excluded[0].end), (40, 42));
        assert_eq!(r.implausible_samples.get(&ch("r1_port_gate_fx")), Some(&2));
    }

    #[test]
    fn degrees_declared_as_radians_get_a_unit_hint() {
        let mut r = recording("r1_port_angle", wave(100, 60.0));
        let err = screen_recording(&mut r, &[ch("r1_port_angle")], &Plausibility::default(), BadDataPolicy::Reject).expect_err("rad");
        let msg = err.to_string();
        assert!(msg.contains("angle: Deg") && msg.contains("±120 °"), "{msg}");
    }

    #[test]
    fn dead_channels_are_named_not_refused() {
        let mut r = recording("r1_foot_fx", vec![0.0; 100]);
        let report = screen_recording(&mut r, &[ch("r1_foot_fx")], &Plausibility::default(), BadDataPolicy::Reject).expect("ok");
        assert_eq!(report.dead_channels, 1);
        assert!(r.dead_channels[&ch("r1_foot_fx")].contains("constant 0 N"), "{:?}", r.dead_channels);
        let mut r = recording("boat_accel", wave(100, 0.001));
        screen_recording(&mut r, &[ch("boat_accel")], &Plausibility::default(), BadDataPolicy::Reject).expect("ok");
        assert!(r.dead_channels[&ch("boat_accel")].contains("below the 0.02 m/s²"), "{:?}", r.dead_channels);
        let mut r = recording("boat_accel", wave(100, 3.0));
        screen_recording(&mut r, &[ch("boat_accel")], &Plausibility::default(), BadDataPolicy::Reject).expect("ok");
        assert!(r.dead_channels.is_empty());
    }

    #[test]
    fn bad_limits_are_refused() {
        let limits = Plausibility { force_n: f64::NAN, ..Plausibility::default() };
        assert!(matches!(limits.validate(), Err(SignalError::InvalidSetting { .. })));
        let limits = Plausibility { time_step_factor: 0.5, ..Plausibility::default() };
        assert!(limits.validate().is_err());
    }

    #[test]
    fn numbers_in_messages_are_short() {
        assert_eq!(round_sig(5000.0), "5000");
        assert_eq!(round_sig(0.02), "0.02");
        assert_eq!(round_sig(3.4e38), "3.400e38");
        assert_eq!(round_sig(2.094_395), "2.094");
    }
}
