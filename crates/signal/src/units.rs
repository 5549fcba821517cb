//! Units of the logger's channels and their conversion to SI (MODEL.md §1).

use serde::{Deserialize, Serialize};

/// Newtons per kilogram-force (standard gravity).
pub const NEWTONS_PER_KGF: f64 = 9.80665;

/// Unit of the force columns of a data file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum ForceUnit {
    /// Kilogram-force, as PowerLine loggers record.
    #[default]
    Kgf,
    /// Newton.
    N,
}

/// Unit of the angle columns of a data file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum AngleUnit {
    /// Degrees.
    #[default]
    Deg,
    /// Radians.
    Rad,
}

/// Unit of the length columns (seat position) of a data file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum LengthUnit {
    /// Millimetres.
    #[default]
    Mm,
    /// Centimetres.
    Cm,
    /// Metres.
    M,
}

/// The units of a data file's columns, as written in the session manifest.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
pub struct Units {
    /// Force columns.
    pub force: ForceUnit,
    /// Angle columns.
    pub angle: AngleUnit,
    /// Length columns (and length rates, per second).
    pub length: LengthUnit,
}

impl Units {
    /// SI units throughout (N, rad, m).
    pub const SI: Units = Units { force: ForceUnit::N, angle: AngleUnit::Rad, length: LengthUnit::M };

    /// The factor that turns a raw value of a channel of this kind into SI.
    pub fn factor(&self, kind: ChannelKind) -> f64 {
        match kind {
            ChannelKind::Force => match self.force {
                ForceUnit::Kgf => NEWTONS_PER_KGF,
                ForceUnit::N => 1.0,
            },
            ChannelKind::Angle | ChannelKind::AngularRate => match self.angle {
                AngleUnit::Deg => std::f64::consts::PI / 180.0,
                AngleUnit::Rad => 1.0,
            },
            ChannelKind::Length | ChannelKind::LengthRate => match self.length {
                LengthUnit::Mm => 1e-3,
                LengthUnit::Cm => 1e-2,
                LengthUnit::M => 1.0,
            },
            ChannelKind::Acceleration | ChannelKind::Speed | ChannelKind::Distance | ChannelKind::Other => 1.0,
            ChannelKind::Time => 1.0,
        }
    }
}

/// What physical quantity a channel holds, which decides its conversion.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChannelKind {
    /// Sample time (s in canonical CSVs; PowerLine exports use ms).
    Time,
    /// A force (gate, foot stretcher).
    Force,
    /// A gate angle.
    Angle,
    /// An angular rate (gate angle velocity).
    AngularRate,
    /// A length along the slide (seat position).
    Length,
    /// A length per second (seat velocity).
    LengthRate,
    /// Boat acceleration, always m/s².
    Acceleration,
    /// Boat speed, always m/s.
    Speed,
    /// Distance, always m.
    Distance,
    /// Anything else, kept unconverted (roll, pitch, yaw in the file's unit).
    Other,
}

impl ChannelKind {
    /// The kind of a canonical channel name (FORMAT.md, "CSV").
    pub fn of(name: &str) -> ChannelKind {
        if name == "time" {
            ChannelKind::Time
        } else if name == "boat_accel" {
            ChannelKind::Acceleration
        } else if name == "boat_speed" {
            ChannelKind::Speed
        } else if name == "boat_distance" {
            ChannelKind::Distance
        } else if name.ends_with("_gate_fx") || name.ends_with("_gate_fy") || name.ends_with("_foot_fx") || name.ends_with("_foot_fz") {
            ChannelKind::Force
        } else if name.ends_with("_angle") {
            ChannelKind::Angle
        } else if name.ends_with("_angle_vel") {
            ChannelKind::AngularRate
        } else if name.ends_with("_seat_pos") {
            ChannelKind::Length
        } else if name.ends_with("_seat_vel") {
            ChannelKind::LengthRate
        } else {
            ChannelKind::Other
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kgf_deg_mm_convert_to_si() {
        let u = Units::default();
        assert!((u.factor(ChannelKind::Force) - 9.80665).abs() < 1e-15);
        assert!((u.factor(ChannelKind::Angle) * 180.0 - std::f64::consts::PI).abs() < 1e-15);
        assert!((u.factor(ChannelKind::Length) - 1e-3).abs() < 1e-18);
        assert!((u.factor(ChannelKind::Acceleration) - 1.0).abs() < 1e-18);
    }

    #[test]
    fn canonical_names_have_kinds() {
        assert_eq!(ChannelKind::of("r1_port_gate_fx"), ChannelKind::Force);
        assert_eq!(ChannelKind::of("r2_stbd_angle"), ChannelKind::Angle);
        assert_eq!(ChannelKind::of("r3_foot_fx"), ChannelKind::Force);
        assert_eq!(ChannelKind::of("r3_seat_pos"), ChannelKind::Length);
        assert_eq!(ChannelKind::of("r3_seat_vel"), ChannelKind::LengthRate);
        assert_eq!(ChannelKind::of("boat_accel"), ChannelKind::Acceleration);
    }
}
