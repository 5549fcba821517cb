//! One sensor in two places (docs/model.md §2.10, "Duplicated channels"):
//! two used channels that hold the same values sample for sample. Two
//! sensors never do — each has its own noise, and no two rowers or gates
//! move identically to the last digit — so it is a `columns` map that sends
//! two canonical names to one column, or a logger that wrote one sensor
//! twice. Each channel is hashed once, so the check is linear.

use std::collections::BTreeMap;
use std::hash::{Hash, Hasher};

use rowdyn_signal::{Channel, Recording};

use super::stuck::used_channels;
use super::{FaultKind, SensorFault};
use crate::Crew;

/// Every pair of used channels of `crew` that hold the same values.
pub fn duplicated_channels(crew: &Crew, recording: &Recording) -> Vec<SensorFault> {
    let mut groups: BTreeMap<u64, Vec<Channel>> = BTreeMap::new();
    for channel in used_channels(crew, recording) {
        let Some(values) = recording.get(&channel) else { continue };
        let mut hasher = std::collections::hash_map::DefaultHasher::new();
        format!("{:?}", channel.quantity()).hash(&mut hasher);
        values.iter().for_each(|v| v.to_bits().hash(&mut hasher));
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
