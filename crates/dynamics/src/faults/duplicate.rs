//! One sensor in two places (docs/model.md §2.10, "Duplicated channels"):
//! two used channels that hold the same values sample for sample. Two
//! sensors never do — each has its own noise, and no two rowers or gates
//! move identically to the last digit — so it is a `columns` map that sends
//! two canonical names to one column, or a logger that wrote one sensor
//! twice. Each channel is hashed once, so the check is linear.
//!
//! The argument needs a recording long enough for noise to tell two sensors
//! apart: one shorter than [`MIN_RECORDING_S`] (one stroke at the slowest
//! rate rowdyn keeps, 10 str/min, §2.4) or with fewer than
//! [`MIN_RECORDING_SAMPLES`] samples holds no stroke to analyse at every
//! plausible rate, and a handful of hand-written rows (the format examples
//! of docs/formats.md) may repeat across columns. It is not checked.

use std::collections::BTreeMap;
use std::hash::{Hash, Hasher};

use rowdyn_signal::{Channel, Recording};

use super::stuck::used_channels;
use super::{FaultKind, SensorFault};
use crate::Crew;

/// Recordings shorter than this (s) are not checked: one stroke at 10 str/min.
pub const MIN_RECORDING_S: f64 = 6.0;

/// Recordings with fewer samples than this are not checked.
pub const MIN_RECORDING_SAMPLES: usize = 100;

/// Whether `recording` is long enough for the check (see the module documentation).
pub fn long_enough(recording: &Recording) -> bool {
    let n = recording.len();
    n >= MIN_RECORDING_SAMPLES && recording.sample_rate_hz > 0.0 && n as f64 / recording.sample_rate_hz >= MIN_RECORDING_S
}

/// A cheap fingerprint of the samples' bits (a multiply–rotate mix, one
/// step a sample): equal channels have equal fingerprints, and a collision
/// only costs the comparison of the group's values that follows.
fn fingerprint(values: &[f64]) -> u64 {
    const K: u64 = 0x9E37_79B9_7F4A_7C15;
    values.iter().fold(values.len() as u64, |h, v| (h.rotate_left(5) ^ v.to_bits()).wrapping_mul(K))
}

/// Every pair of used channels of `crew` that hold the same values; none
/// for a recording too short to tell ([`long_enough`]).
pub fn duplicated_channels(crew: &Crew, recording: &Recording) -> Vec<SensorFault> {
    if !long_enough(recording) {
        return Vec::new();
    }
    let mut groups: BTreeMap<u64, Vec<Channel>> = BTreeMap::new();
    for channel in used_channels(crew, recording) {
        let Some(values) = recording.get(&channel) else { continue };
        let mut hasher = std::collections::hash_map::DefaultHasher::new();
        format!("{:?}", channel.quantity()).hash(&mut hasher);
        fingerprint(values).hash(&mut hasher);
        groups.entry(hasher.finish()).or_default().push(channel);
    }
    let mut faults = Vec::new();
    for channels in groups.values().filter(|g| g.len() > 1) {
        let first = channels[0];
        let same: Vec<Channel> = channels[1..].iter().copied().filter(|c| recording.get(c) == recording.get(&first)).collect();
        if same.is_empty() {
            continue;
        }
        let column = |c: &Channel| recording.columns.get(c).map(|s| format!(" (column `{}`)", s.header)).unwrap_or_default();
        let others: Vec<String> = same.iter().map(|c| format!("`{c}`{}", column(c))).collect();
        let mut names = vec![first.to_string()];
        names.extend(same.iter().map(Channel::to_string));
        faults.push(SensorFault {
            kind: FaultKind::DuplicateChannel,
            subject: format!("channel `{first}`{}", column(&first)),
            channels: names,
            measured: format!("holds the same {} values as {}, sample for sample", recording.len(), others.join(", ")),
            limit: "two sensors never agree to the last digit (each has its own noise)".to_owned(),
            cause: "likely one sensor read into two places: check the manifest's `columns` (two names sent to one column) \
                    or the logger's channel assignment"
                .to_owned(),
            span: None,
        });
    }
    faults
}
