//! Session manifests as written (docs/formats.md, "Manifest"): one struct per RON
//! struct, named as in the file (`Session(...)`, `Boat(...)`, …), optional
//! fields `None` when omitted. Unknown fields are errors, so that a misspelt
//! field is named rather than ignored. [`crate::Manifest`] is the checked form;
//! tools that write manifests (the twin, `rowdyn serve`'s "Save") build these
//! and serialise them with [`to_ron`], never with `format!`.

use std::collections::BTreeMap;
use std::path::PathBuf;

use rowdyn_signal::GapPolicy;
use serde::{Deserialize, Serialize};

use rowdyn_dynamics::{ModelOverrides, Side};

/// The layout of a session's data file (`format:` in the manifest).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum DataFormat {
    /// The canonical CSV of docs/formats.md, "CSV" (the default).
    #[default]
    Csv,
    /// A Peach PowerLine "trace data" export (docs/formats.md, "Real logger exports").
    PowerLineTrace,
    /// A whole Peach PowerLine CSV export of sections (crew, rig, pieces,
    /// Periodic data): the crew and the piece come from the file, the
    /// manifest gives only what it lacks (docs/formats.md, "PowerLine CSV exports").
    PowerLineExport,
}

/// A session manifest as written: `Session(name: …, data: …, boat: Boat(…), …)` (docs/formats.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Session", deny_unknown_fields)]
pub struct Session {
    /// The session's name, for tables and messages.
    pub name: String,
    /// The data file, relative to the manifest's folder unless absolute.
    pub data: PathBuf,
    /// Sample rate (Hz); optional when the data file has a time column.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sample_rate_hz: Option<f64>,
    /// Units of the data file's columns (default kgf, deg, mm).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub units: Option<Units>,
    /// The hull.
    pub boat: Boat,
    /// The oars (defaults: docs/model.md §1).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub oar: Option<Oar>,
    /// The rowers, in any order (seats 1..N from the bow).
    pub rowers: Vec<Rower>,
    /// Model constants that override docs/model.md's defaults.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<Model>,
    /// Canonical channel name → the data file's own header.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub columns: Option<BTreeMap<String, String>>,
    /// Only analyse samples with `from ≤ t ≤ to` (s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub window_s: Option<(f64, f64)>,
    /// The data file's layout (default: the canonical CSV).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub format: Option<DataFormat>,
    /// What to do with empty cells in used channels (default: reject).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gaps: Option<GapPolicy>,
    /// What to do with implausible samples and time-axis holes (default: reject).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bad_data: Option<rowdyn_signal::BadDataPolicy>,
    /// Plausible ranges of the data (default: [`rowdyn_signal::Plausibility::default`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub limits: Option<rowdyn_signal::Plausibility>,
    /// Plausible ranges of the crew constants (default: [`rowdyn_dynamics::CrewLimits::default`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub crew_limits: Option<rowdyn_dynamics::CrewLimits>,
    /// The piece rowed over the window (or the whole recording): its
    /// distance gives the mean speed `v_avg` when no impeller was fitted.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub piece: Option<Piece>,
}

/// `piece: (distance_m: 500.0)`: the distance rowed over the analysed
/// window (`window_s`, or the whole recording without one). Its mean speed,
/// distance over the window's duration, is `v_avg` (instead of
/// `model.v_avg`; a calibrated speed channel still takes precedence).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Piece", deny_unknown_fields)]
pub struct Piece {
    /// Distance rowed over the window (m).
    pub distance_m: f64,
}

/// `Units(force: Kgf, angle: Deg, length: Mm)`; omitted fields take those defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Units", deny_unknown_fields)]
pub struct Units {
    /// Force columns.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub force: Option<rowdyn_signal::ForceUnit>,
    /// Angle columns.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle: Option<rowdyn_signal::AngleUnit>,
    /// Length columns (seat position, and per second).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length: Option<rowdyn_signal::LengthUnit>,
}

/// `Boat(class: "2x", mass_kg: …, length_m: …)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Boat", deny_unknown_fields)]
pub struct Boat {
    /// Boat class as written, e.g. `2x`, `8+`.
    pub class: String,
    /// Hull and riggers `m_b` (kg).
    pub mass_kg: f64,
    /// Hull length (m).
    pub length_m: f64,
    /// Hull width for the added-mass formula (4.1) (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width_m: Option<f64>,
    /// Cox mass (kg), coxed classes only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cox_kg: Option<f64>,
}

/// `Oar(mass_kg: …, length_m: …, handle_center_m: …, blade_center_m: …)`; omitted fields take docs/model.md's defaults.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Oar", deny_unknown_fields)]
pub struct Oar {
    /// One oar's mass (kg).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_kg: Option<f64>,
    /// Oar length (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length_m: Option<f64>,
    /// Handle tip to handle centre (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub handle_center_m: Option<f64>,
    /// Blade tip to blade centre (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub blade_center_m: Option<f64>,
}

/// `Rower(seat: 1, name: "bow", mass_kg: …, rigging: Rigging(…))`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Rower", deny_unknown_fields)]
pub struct Rower {
    /// Seat number, 1 = bow.
    pub seat: usize,
    /// Name (default `seat N`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Body mass (kg).
    pub mass_kg: f64,
    /// Oar side of a sweep rower.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub side: Option<Side>,
    /// Her rigging.
    pub rigging: Rigging,
}

/// `Rigging(inboard_m: …, span_m: … | spread_m: …, foot_stretcher_m: …)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Rigging", deny_unknown_fields)]
pub struct Rigging {
    /// Inboard `l_in` (m).
    pub inboard_m: f64,
    /// Pin-to-pin span of a sculler (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub span_m: Option<f64>,
    /// Pin-to-centre-line spread of a sweep rower (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spread_m: Option<f64>,
    /// Foot-stretcher position, + towards the bow (m; default 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub foot_stretcher_m: Option<f64>,
    /// Her own oar length when it differs from the crew's (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub oar_length_m: Option<f64>,
}

/// `Model(...)`: the fields of [`ModelOverrides`] under their RON names.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename = "Model", deny_unknown_fields)]
pub struct Model {
    /// `%rb`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rower_boat_fraction: Option<f64>,
    /// `%added`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub added_mass_fraction: Option<f64>,
    /// `C1` (N/(m/s)²).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub drag_c1: Option<f64>,
    /// Wave-drag share of the crew-size formula.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wave_drag: Option<f64>,
    /// Mean boat speed (m/s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub v_avg: Option<f64>,
    /// Arm length of the handle method (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub arms_m: Option<f64>,
    /// Whether the rowers' air drag is on.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub air_drag: Option<bool>,
}

impl From<Model> for ModelOverrides {
    fn from(m: Model) -> ModelOverrides {
        // A struct literal, so that a new ModelOverrides field fails to compile here.
        ModelOverrides {
            rower_boat_fraction: m.rower_boat_fraction,
            added_mass_fraction: m.added_mass_fraction,
            drag_c1: m.drag_c1,
            wave_drag: m.wave_drag,
            v_avg: m.v_avg,
            arms_m: m.arms_m,
            air_drag: m.air_drag,
        }
    }
}

/// The small manifest of a whole PowerLine CSV export (`format:
/// PowerLineExport`): only what the export lacks, every field optional but
/// `data` and `format` (docs/formats.md, "PowerLine CSV exports").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Session", deny_unknown_fields)]
pub struct ExportSession {
    /// The session's name (default: the file's stem and the piece).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The export, relative to the manifest's folder unless absolute.
    pub data: PathBuf,
    /// Must be `PowerLineExport`.
    pub format: DataFormat,
    /// The piece to analyse (1-based; default: the longest).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub piece: Option<usize>,
    /// Sample rate (Hz; default: from the time column).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sample_rate_hz: Option<f64>,
    /// Units of the Periodic channels (default kgf, deg, mm).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub units: Option<Units>,
    /// What the export does not say about the hull.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub boat: Option<ExportBoat>,
    /// The oars.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub oar: Option<Oar>,
    /// Per-seat values the export lacks or that override it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rowers: Option<Vec<ExportRower>>,
    /// Model constants.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub model: Option<Model>,
    /// A window in place of the piece's (s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub window_s: Option<(f64, f64)>,
    /// What to do with empty cells in used channels.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gaps: Option<GapPolicy>,
}

/// `Boat(...)` of an export manifest: every field optional.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename = "Boat", deny_unknown_fields)]
pub struct ExportBoat {
    /// Boat class, e.g. `8+` (default: from the export).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub class: Option<String>,
    /// Hull and riggers (kg).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_kg: Option<f64>,
    /// Hull length (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length_m: Option<f64>,
    /// Hull width (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width_m: Option<f64>,
    /// Cox mass (kg).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cox_kg: Option<f64>,
}

/// `Rower(seat: …, …)` of an export manifest: every field but `seat` optional.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Rower", deny_unknown_fields)]
pub struct ExportRower {
    /// Seat number, 1 = bow.
    pub seat: usize,
    /// Name.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Body mass (kg).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_kg: Option<f64>,
    /// Oar side of a sweep rower.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub side: Option<Side>,
    /// Her rigging.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rigging: Option<ExportRigging>,
}

/// `Rigging(...)` of an export manifest: every field optional.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename = "Rigging", deny_unknown_fields)]
pub struct ExportRigging {
    /// Inboard (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inboard_m: Option<f64>,
    /// Span of a sculler (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub span_m: Option<f64>,
    /// Spread of a sweep rower (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spread_m: Option<f64>,
    /// Foot-stretcher position (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub foot_stretcher_m: Option<f64>,
    /// Her oar length (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub oar_length_m: Option<f64>,
}

/// Serialises a file struct as pretty RON with struct names, optional fields
/// written bare (the `IMPLICIT_SOME` extension every rowdyn file is read with).
///
/// # Errors
/// When `value` cannot be represented in RON (not for the types of this module).
pub fn to_ron<T: Serialize>(value: &T) -> Result<String, ron::Error> {
    let config = ron::ser::PrettyConfig::new()
        .struct_names(true)
        .depth_limit(2)
        .extensions(ron::extensions::Extensions::IMPLICIT_SOME)
        .new_line("\n".to_owned())
        .indentor("    ".to_owned());
    ron::ser::to_string_pretty(value, config)
}
