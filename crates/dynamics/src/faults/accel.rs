//! The accelerometer's sign (docs/model.md §2.10, "The accelerometer's
//! sign").
//!
//! The speed-swing check of §1.1 compares spreads, which a sensor mounted
//! backwards keeps. Its sign shows against two references:
//!
//! * **the speed channel**, when one gives `v_avg`: within each stroke, the
//!   speed integrated from the accelerometer (`v_meas`, §2.8) and the speed
//!   sensor's reading, each less its stroke's mean, rise and fall together
//!   (0.9999 on the shipped crews); a correlation below
//!   −[`MIN_SPEED_CORRELATION`] is a sensor that reads the other way;
//! * **the drive**: the pins push the hull forward through the drive, so
//!   over the averaged stroke the hull's acceleration correlates positively
//!   with the crew's `ΣF_gate,X` (0.12–0.66 on the shipped crews), and the
//!   hull gains speed from the catch to the finish ([`drive_gain`]: 0.20–0.54
//!   of the stroke's speed swing). Both negative is a sensor mounted
//!   backwards (either alone can be weak: it needs both).

use rowdyn_signal::Channel;

use super::stats::{correlation, over_strokes};
use super::{FaultKind, SensorFault};
use crate::CrewModel;

/// The accelerometer reads against the speed channel below minus this correlation.
pub const MIN_SPEED_CORRELATION: f64 = 0.3;

/// The speed channel must swing at least this much within the strokes (m/s SD) to say anything.
const MIN_SPEED_SWING_MPS: f64 = 0.02;

/// Within-stroke correlation of the integrated accelerometer with the speed channel, when it can be had.
pub fn speed_correlation(model: &CrewModel) -> Option<f64> {
    let channel = model.speed_channel.as_ref()?;
    if channel.rejection().is_some() || channel.within_stroke_sd_mps < MIN_SPEED_SWING_MPS {
        return None;
    }
    let filtered = &model.stroke.filtered;
    let (speed, velocity) = (filtered.get(&Channel::BOAT_SPEED)?, filtered.get(&Channel::BOAT_VELOCITY)?);
    let kept = &model.stroke.strokes.kept;
    let (mut a, mut b) = (Vec::new(), Vec::new());
    for (s, v) in over_strokes(speed, kept).zip(over_strokes(velocity, kept)) {
        let n = s.len().min(v.len());
        if n < 3 || s[..n].iter().any(|x| !x.is_finite()) {
            continue;
        }
        let (ms, mv) = (s[..n].iter().sum::<f64>() / n as f64, v[..n].iter().sum::<f64>() / n as f64);
        a.extend(s[..n].iter().map(|x| x - ms));
        b.extend(v[..n].iter().map(|x| x - mv));
    }
    correlation(&a, &b)
}

/// Correlation of the averaged hull acceleration with the crew's `ΣF_gate,X` over the stroke.
pub fn force_correlation(model: &CrewModel) -> Option<f64> {
    let m = model.samples();
    let total: Vec<f64> = (0..m).map(|k| model.rowers.iter().map(|r| r.gate_x_n.get(k).copied().unwrap_or(0.0)).sum()).collect();
    correlation(&model.stroke.boat_accel[..m.min(model.stroke.boat_accel.len())], &total)
}

/// The hull's speed gain over the drive, `∫ẍ_b dt` from the catch (sample
/// 0) to the reference rower's finish (her angle's maximum), over the
/// stroke's speed swing (max − min of that integral): about +1 when the
/// hull gains its speed through the drive.
pub fn drive_gain(model: &CrewModel) -> Option<f64> {
    let reference = model.rowers.iter().find(|r| r.seat == model.stroke.reference_seat)?;
    let accel = &model.stroke.boat_accel;
    let m = model.samples().min(accel.len()).min(reference.angle_rad.len());
    if m < 4 {
        return None;
    }
    let finish = (0..m).max_by(|&a, &b| reference.angle_rad[a].total_cmp(&reference.angle_rad[b]))?;
    let mean = accel[..m].iter().sum::<f64>() / m as f64;
    let dt = model.dt_s();
    let mut v = 0.0;
    let (mut lo, mut hi, mut at_finish) = (0.0_f64, 0.0_f64, 0.0);
    for (k, a) in accel[..m].iter().enumerate() {
        if k == finish {
            at_finish = v;
        }
        v += (a - mean) * dt;
        (lo, hi) = (lo.min(v), hi.max(v));
    }
    let swing = hi - lo;
    (swing > 0.0).then_some(at_finish / swing)
}

/// An accelerometer that reads against the speed channel or the gate forces.
pub fn accel_faults(model: &CrewModel) -> Vec<SensorFault> {
    if model.stroke.filtered.dead_channels.contains_key(&Channel::BOAT_ACCEL) {
        return Vec::new();
    }
    let speed = speed_correlation(model);
    let force = force_correlation(model);
    let gain = drive_gain(model);
    let against_speed = speed.is_some_and(|r| r < -MIN_SPEED_CORRELATION);
    // Both measures of the drive must say so: either alone is weak on some crews (0.12 on the blade eight).
    let against_force = force.is_some_and(|r| r < 0.0) && gain.is_some_and(|g| g < 0.0);
    if !(against_speed || against_force) {
        return Vec::new();
    }
    let mut measured = Vec::new();
    if let Some(r) = speed.filter(|_| against_speed) {
        measured.push(format!("within the strokes the speed integrated from it correlates {r:.2} with `boat_speed`"));
    }
    if let (Some(r), Some(g)) = (force, gain) {
        if against_force {
            measured.push(format!(
                "over the averaged stroke it correlates {r:.2} with the crew's gate force ΣF_gate,X and the hull loses speed \
                 through the drive ({:.0} % of the stroke's swing)",
                g * 100.0
            ));
        }
    }
    vec![SensorFault {
        kind: FaultKind::AccelSign,
        subject: "channel `boat_accel`".to_owned(),
        channels: vec![Channel::BOAT_ACCEL.to_string()],
        measured: measured.join(", and "),
        limit: format!(
            "the hull speeds up while the pins push it, and the speed sensor sees it: a correlation with the speed channel above \
             {}, and with the gate forces and the drive's speed gain positive",
            -MIN_SPEED_CORRELATION
        ),
        cause: "likely an accelerometer mounted (or wired) backwards: + must point towards the bow (docs/model.md §0); negate \
                `boat_accel`"
            .to_owned(),
        span: None,
    }]
}
