//! Who a sweep axis moves: one rower by seat (`rower: 3`), or a group moved
//! together by one value (`rower: All`, `Port`, `Starboard`) — "everyone
//! +2 cm" as one axis instead of eight moved in step (docs/formats.md,
//! "Sweep files").

use rowdyn_dynamics::{Seat, Side};
use serde::{Deserialize, Serialize};

/// A group of rowers an axis moves together.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum RowerGroup {
    /// Every rower of the crew.
    All,
    /// The sweep rowers rowing on port (stroke side).
    Port,
    /// The sweep rowers rowing on starboard (bow side).
    Starboard,
}

impl RowerGroup {
    /// The group in column names: `all`, `port`, `starboard` (`all_inboard`).
    pub fn column(self) -> &'static str {
        match self {
            RowerGroup::All => "all",
            RowerGroup::Port => "port",
            RowerGroup::Starboard => "starboard",
        }
    }

    /// Every group.
    pub const ALL: [RowerGroup; 3] = [RowerGroup::All, RowerGroup::Port, RowerGroup::Starboard];

    /// The group of a column prefix (`all`, `port`, `starboard`).
    pub fn from_column(prefix: &str) -> Option<RowerGroup> {
        RowerGroup::ALL.into_iter().find(|g| g.column() == prefix)
    }

    /// The seats of the group in a crew of `(seat, side)` (bow first), bow
    /// first; empty when no rower belongs to it (a side of a sculling crew).
    pub fn seats(self, crew: &[(Seat, Option<Side>)]) -> Vec<Seat> {
        let side = match self {
            RowerGroup::All => return crew.iter().map(|(seat, _)| *seat).collect(),
            RowerGroup::Port => Side::Port,
            RowerGroup::Starboard => Side::Starboard,
        };
        crew.iter().filter(|(_, s)| *s == Some(side)).map(|(seat, _)| *seat).collect()
    }
}

/// The `rower:` of an `Axis(...)`: a seat number or a [`RowerGroup`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AxisRowers {
    /// One rower (`rower: 3`).
    Seat(Seat),
    /// A group moved together (`rower: All`).
    Group(RowerGroup),
}

impl From<Seat> for AxisRowers {
    fn from(seat: Seat) -> AxisRowers {
        AxisRowers::Seat(seat)
    }
}

impl Serialize for AxisRowers {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        match self {
            AxisRowers::Seat(seat) => seat.serialize(serializer),
            AxisRowers::Group(group) => group.serialize(serializer),
        }
    }
}

/// `rower:` as written: a number or a name. (Untagged, so that RON hands a
/// bare identifier such as `All` over by its name: a plain `deserialize_any`
/// sees only a unit value.)
#[derive(Deserialize)]
#[serde(untagged)]
enum RowersAsWritten {
    Number(u64),
    Name(String),
}

impl TryFrom<RowersAsWritten> for AxisRowers {
    type Error = String;

    fn try_from(written: RowersAsWritten) -> Result<AxisRowers, String> {
        match written {
            RowersAsWritten::Number(n) => {
                let number = usize::try_from(n).map_err(|_| format!("seat {n} is not a seat number"))?;
                Seat::try_from(number).map(AxisRowers::Seat)
            }
            RowersAsWritten::Name(name) => RowerGroup::ALL
                .into_iter()
                .find(|g| g.column().eq_ignore_ascii_case(&name))
                .map(AxisRowers::Group)
                .ok_or_else(|| format!("rower `{name}`: give a seat number (1 = bow), All, Port or Starboard")),
        }
    }
}

impl<'de> Deserialize<'de> for AxisRowers {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<AxisRowers, D::Error> {
        let written = RowersAsWritten::deserialize(deserializer)
            .map_err(|_| serde::de::Error::custom("rower: give a seat number (1 = bow), All, Port or Starboard"))?;
        AxisRowers::try_from(written).map_err(serde::de::Error::custom)
    }
}

impl std::fmt::Display for AxisRowers {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            AxisRowers::Seat(seat) => write!(f, "{seat}"),
            AxisRowers::Group(group) => write!(f, "{group:?}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seat(n: usize) -> Seat {
        Seat::new(n).expect("seat")
    }

    #[test]
    fn a_rower_reads_as_a_seat_number_or_a_group_name() {
        let read = |text: &str| ron::from_str::<AxisRowers>(text);
        assert_eq!(read("3").ok(), Some(AxisRowers::Seat(seat(3))));
        assert_eq!(read("All").ok(), Some(AxisRowers::Group(RowerGroup::All)));
        assert_eq!(read("Starboard").ok(), Some(AxisRowers::Group(RowerGroup::Starboard)));
        assert_eq!(read("\"port\"").ok(), Some(AxisRowers::Group(RowerGroup::Port)));
        for bad in ["0", "Everyone", "-1", "2.5"] {
            assert!(read(bad).is_err(), "{bad}");
        }
        let written = ron::to_string(&AxisRowers::Group(RowerGroup::All)).expect("writes");
        assert_eq!(written, "All");
    }

    #[test]
    fn a_side_is_the_rowers_on_it_and_all_is_every_seat() {
        let eight: Vec<(Seat, Option<Side>)> =
            (1..=8).map(|n| (seat(n), Some(if n % 2 == 1 { Side::Starboard } else { Side::Port }))).collect();
        assert_eq!(RowerGroup::All.seats(&eight).len(), 8);
        assert_eq!(RowerGroup::Port.seats(&eight), [2, 4, 6, 8].map(seat));
        assert_eq!(RowerGroup::Starboard.seats(&eight), [1, 3, 5, 7].map(seat));
        let double = [(seat(1), None), (seat(2), None)];
        assert!(RowerGroup::Port.seats(&double).is_empty());
    }
}
