//! A session from a whole PowerLine CSV export (README, "PowerLine CSV
//! exports"): the crew, the boat class, the piece and its mean speed come
//! from the file; what the file lacks comes from a small manifest
//! (`format: PowerLineExport`) or from the class defaults below; every
//! value says where it came from ([`Source`]).
//!
//! | value | from the file | else |
//! |---|---|---|
//! | rowers (seats) | Boat Info `Seats`, else the Periodic channels' seats | manifest `rowers` |
//! | sweep / sculling | Boat Info rig type, else Rig Info, else `P `/`S ` channels | manifest `class` |
//! | coxed, cox mass | Boat Info `Coxed`, Crew Info `Cox` row | manifest `cox_kg`, else 55 kg |
//! | name, mass of each rower | Crew Info | manifest `Rower(...)` (a manifest value wins) |
//! | side of a sweep rower | Rig Info | manifest `side` |
//! | oar length, inboard, span/spread | Parameter Info (`Oar Length`, `Inboard`, `Span`, `Spread`) | manifest, else class default |
//! | window | the chosen Piece's Start and End | manifest `window_s` wins |
//! | `v_avg` | the Piece's Distance / (End − Start) | manifest `Model(v_avg)` wins |
//! | boat mass, length, oar mass and centres | — | manifest, else class default |
//!
//! Class defaults (World Rowing minimum boat weights; the fixture twins'
//! oars): boat mass 1x 14, 2x/2- 27, 2+ 32, 4- 50, 4+ 51, 4x 52, 4x+ 53,
//! 8+/8x 96 kg; hull length 1x 8.2, 2x/2-/2+ 10.0, fours 12.8, eights
//! 17.5 m; sculls 2.88 m, 1.5 kg, handle centre 0.04 m, blade centre
//! 0.225 m, inboard 0.88 m, span 1.58 m; sweep oars 3.74 m, 2.6 kg, handle
//! centre 0.15 m, blade centre 0.25 m, inboard 1.15 m, spread 0.84 m; cox 55 kg.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use rowdyn_signal::{
    is_powerline_export, read_powerline_export, BoatRig, ExportPiece, ParameterInfo, PowerLineExport, ReadOptions, SeatRig, Units,
};
use serde::{Deserialize, Serialize};

use crate::file::{ExportRower as RawExportRower, ExportSession as RawExportSession};
use crate::session::{channel_requests, check_constants, invalid, powerline_options};
use crate::{
    parse_ron, Boat, BoatClass, Crew, DataFormat, DynamicsError, Manifest, ModelConstants, ModelOverrides, Oar, Provenance, Rigging, Rower,
    Seat, Session, Side,
};

/// Where a value of a session came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Source {
    /// The data file (a section of the export).
    File,
    /// The manifest.
    Manifest,
    /// rowdyn's class default (module documentation).
    Default,
}

/// A value and where it came from.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sourced<T> {
    /// The value (SI units).
    pub value: T,
    /// Where it came from.
    pub source: Source,
}

fn sourced<T>(value: T, source: Source) -> Sourced<T> {
    Sourced { value, source }
}

/// One rower's values and their sources.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowerSources {
    /// Seat, 1 = bow.
    pub seat: Seat,
    /// Name.
    pub name: Sourced<String>,
    /// Body mass (kg).
    pub mass_kg: Sourced<f64>,
    /// Side of a sweep rower.
    pub side: Option<Sourced<Side>>,
    /// Inboard (m).
    pub inboard_m: Sourced<f64>,
    /// Span (sculling) or spread (sweep) (m).
    pub span_m: Sourced<f64>,
    /// Oar length (m).
    pub oar_length_m: Sourced<f64>,
    /// Foot-stretcher position (m).
    pub foot_stretcher_m: Sourced<f64>,
}

/// Every value of an export session that came from the file, the manifest or a default.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExportSources {
    /// The manifest, if one was given.
    pub manifest: Option<PathBuf>,
    /// Boat class, e.g. `8+`.
    pub class: Sourced<String>,
    /// Hull mass (kg).
    pub boat_mass_kg: Sourced<f64>,
    /// Hull length (m).
    pub boat_length_m: Sourced<f64>,
    /// Cox mass (kg).
    pub cox_kg: Sourced<f64>,
    /// Oar mass (kg).
    pub oar_mass_kg: Sourced<f64>,
    /// Handle tip to handle centre (m).
    pub oar_handle_center_m: Sourced<f64>,
    /// Blade tip to blade centre (m).
    pub oar_blade_center_m: Sourced<f64>,
    /// Per rower, bow first.
    pub rowers: Vec<RowerSources>,
    /// The analysed piece (1-based), if any.
    pub piece: Option<usize>,
    /// The analysed window on the recording's time axis (s), if any.
    pub window_s: Option<Sourced<(f64, f64)>>,
    /// `v_avg` before the analysis (m/s); a calibrated speed channel may
    /// still replace a default or manifest value (see the analysis' `v_avg_source`).
    pub v_avg_mps: Sourced<f64>,
    /// What else the reader decided: the piece chosen, values not used, …
    pub notes: Vec<String>,
}

/// How to load an export session.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ExportOptions {
    /// Analyse this piece (1-based); default: the manifest's `piece`, else the longest.
    pub piece: Option<usize>,
    /// Keep the whole recording (no piece window), e.g. to analyse every piece in turn.
    pub whole_recording: bool,
}

/// A session from a PowerLine CSV export, with its file and the sources of its values.
#[derive(Debug, Clone)]
pub struct ExportSession {
    /// The session, ready to analyse (its recording windowed to the piece).
    pub session: Session,
    /// The export's sections, pieces and PowerLine's own stroke table.
    pub export: PowerLineExport,
    /// Where every value came from.
    pub sources: ExportSources,
}

/// Whether `path` is a PowerLine CSV export itself or a manifest with `format: PowerLineExport`.
pub(crate) fn is_export_source(path: &Path) -> bool {
    use std::io::Read as _;
    let Ok(file) = std::fs::File::open(path) else {
        return false;
    };
    let mut head = Vec::with_capacity(4096);
    if file.take(64 * 1024).read_to_end(&mut head).is_err() {
        return false;
    }
    if is_powerline_export(&head) {
        return true;
    }
    #[derive(Deserialize)]
    #[serde(rename = "Session")]
    struct Probe {
        #[serde(default)]
        format: Option<DataFormat>,
    }
    let Ok(text) = std::str::from_utf8(&head) else {
        return false;
    };
    // A manifest is small: read it whole for the probe.
    let looks_like_ron = text.contains("Session");
    looks_like_ron
        && std::fs::read_to_string(path)
            .ok()
            .is_some_and(|full| crate::ron_options().from_str::<Probe>(&full).is_ok_and(|p| p.format == Some(DataFormat::PowerLineExport)))
}

impl ExportSession {
    /// Whether `path` is a PowerLine CSV export itself or a manifest with
    /// `format: PowerLineExport` (reads at most the first 64 KiB of a data file).
    pub fn detect(path: &Path) -> bool {
        is_export_source(path)
    }

    /// Loads an export session from the export itself (`path` is the CSV:
    /// no manifest) or from a small manifest with `format: PowerLineExport`.
    ///
    /// # Errors
    ///
    /// The manifest or the export cannot be read; a value the model needs is
    /// in neither (naming the seat, the section and what to add to the
    /// manifest); the Periodic data is missing or malformed.
    pub fn load(path: &Path, options: &ExportOptions) -> Result<ExportSession, DynamicsError> {
        let (manifest, export, sources) = ExportSession::load_manifest(path, options)?;
        let recording = export.recording(&powerline_options(&manifest.crew, &manifest.read_options))?;
        let session = Session::screened(manifest, recording)?;
        Ok(ExportSession { session, export, sources })
    }

    /// The manifest an export session resolves to (crew, constants, read
    /// options with the piece's window), the export's sections and the sources.
    ///
    /// # Errors
    ///
    /// As [`ExportSession::load`], except for the Periodic data's cells.
    pub fn load_manifest(path: &Path, options: &ExportOptions) -> Result<(Manifest, PowerLineExport, ExportSources), DynamicsError> {
        let head = std::fs::read(path).map_err(|source| DynamicsError::Io { path: path.to_owned(), source })?;
        if is_powerline_export(&head) {
            let export = PowerLineExport::parse(path, head)?;
            return resolve(path, None, None, export, options);
        }
        let text = String::from_utf8(head).map_err(|e| DynamicsError::Manifest {
            path: path.to_owned(),
            line: 1,
            column: 1,
            problem: format!("not UTF-8 text: {e}"),
        })?;
        let raw: RawExportSession = parse_ron(path, &text)?;
        if raw.data.as_os_str().is_empty() {
            return Err(invalid(path.display().to_string(), "data", "\"\"", "must name the PowerLine export"));
        }
        let data_path = path.parent().unwrap_or(Path::new("")).join(&raw.data);
        let export = read_powerline_export(&data_path)?;
        resolve(&data_path, Some(path), Some(raw), export, options)
    }

    /// The session of piece `number` (1-based) of a session loaded with
    /// `whole_recording`: its window of the recording, `v_avg` from its
    /// distance and duration (unless the manifest gives `v_avg`).
    ///
    /// # Errors
    ///
    /// No such piece, or its window holds no samples.
    pub fn piece_session(&self, number: usize) -> Result<Session, DynamicsError> {
        let piece = self.export.piece(number)?;
        let (from, to) = piece.window_s();
        let time = &self.session.recording.time_s;
        let start = time.partition_point(|&t| t < from);
        let end = time.partition_point(|&t| t <= to);
        if start >= end {
            return Err(rowdyn_signal::SignalError::Time {
                path: self.session.data_path.clone(),
                problem: format!(
                    "piece {number} ({from} s to {to} s, line {}) holds no samples of the Periodic data ({} s to {} s)",
                    piece.line,
                    time.first().copied().unwrap_or(0.0),
                    time.last().copied().unwrap_or(0.0)
                ),
            }
            .into());
        }
        let mut session = self.session.clone();
        session.recording = self.session.recording.slice(start, end);
        session.read_options.window_s = Some((from, to));
        session.constants = piece_constants(&session.model, &session.constants, piece);
        Ok(session)
    }
}

/// The constants with `v_avg` from `piece`, unless the manifest gives it.
fn piece_constants(model: &ModelOverrides, constants: &ModelConstants, piece: &ExportPiece) -> ModelConstants {
    match (model.v_avg, piece.mean_speed_mps()) {
        (None, Some(v)) => ModelConstants { v_avg: v, v_avg_source: Provenance::File, ..constants.clone() },
        (None, None) => ModelConstants { v_avg: 4.5, v_avg_source: Provenance::Default, ..constants.clone() },
        _ => constants.clone(),
    }
}

// ---------------------------------------------------------------------------
// Class defaults.

struct ClassDefaults {
    boat_mass_kg: f64,
    boat_length_m: f64,
    oar: Oar,
    inboard_m: f64,
    span_m: f64,
}

/// Cox mass when the boat is coxed and neither file nor manifest gives it (kg).
const DEFAULT_COX_KG: f64 = 55.0;

fn class_defaults(class: BoatClass) -> ClassDefaults {
    let boat_mass_kg = match (class.rowers, class.sculling, class.coxed) {
        (1, _, _) => 14.0,
        (2, _, false) => 27.0,
        (2, _, true) => 32.0,
        (4, false, false) => 50.0,
        (4, false, true) => 51.0,
        (4, true, false) => 52.0,
        (4, true, true) => 53.0,
        _ => 96.0,
    };
    let boat_length_m = match class.rowers {
        1 => 8.2,
        2 => 10.0,
        4 => 12.8,
        _ => 17.5,
    };
    if class.sculling {
        ClassDefaults { boat_mass_kg, boat_length_m, oar: Oar::default(), inboard_m: 0.88, span_m: 1.58 }
    } else {
        ClassDefaults {
            boat_mass_kg,
            boat_length_m,
            oar: Oar { mass_kg: 2.6, length_m: 3.74, handle_center_m: 0.15, blade_center_m: 0.25 },
            inboard_m: 1.15,
            span_m: 0.84,
        }
    }
}

// ---------------------------------------------------------------------------
// Resolution.

/// A length parameter of Parameter Info per seat (m): a unit in its name
/// (`(cm)`, `(mm)`, `(m)`) is obeyed; without one the scale (m, cm or mm)
/// that puts the value in `plausible` is taken. One value applies to every
/// seat; as many values as seats are per seat, bow first.
fn length_parameter(
    parameters: Option<&ParameterInfo>,
    names: &[&str],
    seats: usize,
    plausible: (f64, f64),
    notes: &mut Vec<String>,
) -> Option<Vec<f64>> {
    let info = parameters?;
    let p = info.parameters.iter().find(|p| {
        let base: String =
            p.name.split('(').next().unwrap_or("").chars().filter(char::is_ascii_alphanumeric).collect::<String>().to_lowercase();
        names.contains(&base.as_str())
    })?;
    let lower = p.name.to_lowercase();
    // Divisors to m (a division by 100 is exact where a product with 0.01 is not).
    let explicit = if lower.contains("(cm)") {
        Some(100.0)
    } else if lower.contains("(mm)") {
        Some(1000.0)
    } else if lower.contains("(m)") {
        Some(1.0)
    } else {
        None
    };
    let numbers: Vec<f64> = p.values.iter().filter_map(|v| v.trim().parse::<f64>().ok()).collect();
    let values = match numbers.len() {
        1 => vec![numbers[0]; seats],
        n if n == seats => numbers,
        n => {
            notes.push(format!("Parameter Info `{}` (line {}) has {n} values for {seats} seats: not used", p.name, p.line));
            return None;
        }
    };
    let fits = |divisor: f64| values.iter().all(|v| (plausible.0..=plausible.1).contains(&(v / divisor)));
    let divisor = match explicit {
        Some(d) => Some(d).filter(|d| fits(*d)),
        None => [1.0, 100.0, 1000.0].into_iter().find(|d| fits(*d)),
    };
    match divisor {
        Some(d) => Some(values.iter().map(|v| v / d).collect()),
        None => {
            notes.push(format!(
                "Parameter Info `{}` (line {}) = {:?} is no plausible length ({}–{} m): not used",
                p.name, p.line, p.values, plausible.0, plausible.1
            ));
            None
        }
    }
}

fn resolve(
    data_path: &Path,
    manifest_path: Option<&Path>,
    mut raw: Option<RawExportSession>,
    export: PowerLineExport,
    options: &ExportOptions,
) -> Result<(Manifest, PowerLineExport, ExportSources), DynamicsError> {
    let context = manifest_path.unwrap_or(data_path).display().to_string();
    let file = data_path.display().to_string();
    let mut notes: Vec<String> = Vec::new();
    if let Some(raw) = &raw {
        if raw.format != DataFormat::PowerLineExport {
            return Err(invalid(context, "format", format!("{:?}", raw.format), "an export manifest says `format: PowerLineExport`"));
        }
    }
    let raw_model = raw.as_mut().and_then(|r| r.model.take());
    let raw_boat = raw.as_ref().and_then(|r| r.boat.as_ref());
    let raw_rowers: BTreeMap<usize, &RawExportRower> =
        raw.as_ref().and_then(|r| r.rowers.as_ref()).map(|rs| rs.iter().map(|r| (r.seat, r)).collect()).unwrap_or_default();

    // Seats, sweep or sculling, cox.
    let manifest_class = match raw_boat.and_then(|b| b.class.as_deref()) {
        Some(class) => Some(BoatClass::parse(class, &context)?),
        None => None,
    };
    let crew_info = export.crew.as_ref();
    let file_rowers = export
        .boat
        .as_ref()
        .and_then(|b| b.seats)
        .or_else(|| (!export.periodic_header.seats.is_empty()).then_some(export.periodic_header.seats.len()));
    let (rowers, rowers_source) =
        match (manifest_class, file_rowers) {
            (Some(c), _) => (c.rowers, Source::Manifest),
            (None, Some(n)) => (n, Source::File),
            (None, None) => return Err(invalid(
                file,
                "Boat Info",
                "missing",
                "neither Boat Info nor the Periodic channels say how many rowers there are: give `boat: Boat(class: \"4x\")` in a manifest",
            )),
        };
    let rig_sculling = export.rig.as_ref().and_then(|r| {
        let rigs: BTreeSet<bool> = r.seats.values().map(|s| *s == SeatRig::Scull).collect();
        (rigs.len() == 1).then(|| rigs.contains(&true))
    });
    let file_sculling = export
        .boat
        .as_ref()
        .and_then(|b| b.rig)
        .map(|r| r == BoatRig::Scull)
        .or(rig_sculling)
        .or_else(|| (!export.periodic_header.seats.is_empty()).then_some(!export.periodic_header.sculling_seats.is_empty()));
    let sculling = match (manifest_class, file_sculling) {
        (Some(c), _) => c.sculling,
        (None, Some(s)) => s,
        (None, None) => {
            return Err(invalid(file, "Boat Info", "no rig type", "say sweep or sculling: give `boat: Boat(class: …)` in a manifest"))
        }
    };
    let file_cox = crew_info.and_then(|c| c.cox()).and_then(|c| c.weight_kg);
    let file_coxed = export.boat.as_ref().and_then(|b| b.coxed).or_else(|| file_cox.map(|_| true));
    let coxed = match (manifest_class, file_coxed) {
        (Some(c), _) => c.coxed,
        (None, Some(c)) => c,
        (None, None) => false,
    };
    let class_text = format!(
        "{rowers}{}",
        match (sculling, coxed) {
            (true, false) => "x",
            (true, true) => "x+",
            (false, false) => "-",
            (false, true) => "+",
        }
    );
    let class = BoatClass::parse(&class_text, &context)?;
    let class_source = if manifest_class.is_some() { Source::Manifest } else { rowers_source };
    let defaults = class_defaults(class);

    // Boat.
    let pick = |manifest: Option<f64>, file: Option<f64>, default: f64| match (manifest, file) {
        (Some(v), _) => sourced(v, Source::Manifest),
        (None, Some(v)) => sourced(v, Source::File),
        (None, None) => sourced(default, Source::Default),
    };
    let boat_mass = pick(raw_boat.and_then(|b| b.mass_kg), None, defaults.boat_mass_kg);
    let boat_length = pick(raw_boat.and_then(|b| b.length_m), None, defaults.boat_length_m);
    let cox = if class.coxed {
        pick(raw_boat.and_then(|b| b.cox_kg), file_cox, DEFAULT_COX_KG)
    } else {
        pick(raw_boat.and_then(|b| b.cox_kg), None, 0.0)
    };
    if !class.coxed && file_cox.is_some() {
        notes.push("Crew Info lists a cox, but the boat is coxless: the cox is not used".to_owned());
    }
    let raw_oar = raw.as_ref().and_then(|r| r.oar.as_ref());
    let parameters = export.parameters.as_ref();
    let oar_lengths = length_parameter(parameters, &["oarlength", "oar", "oarlen"], rowers, (2.0, 4.5), &mut notes);
    let inboards = length_parameter(parameters, &["inboard"], rowers, (0.6, 1.4), &mut notes);
    let spans = if sculling {
        length_parameter(parameters, &["span"], rowers, (1.3, 1.9), &mut notes)
    } else {
        length_parameter(parameters, &["spread"], rowers, (0.6, 1.1), &mut notes)
    };
    let oar_mass = pick(raw_oar.and_then(|o| o.mass_kg), None, defaults.oar.mass_kg);
    let handle_center = pick(raw_oar.and_then(|o| o.handle_center_m), None, defaults.oar.handle_center_m);
    let blade_center = pick(raw_oar.and_then(|o| o.blade_center_m), None, defaults.oar.blade_center_m);
    // The crew's oar length: the manifest's, else the file's first seat, else the default.
    let crew_oar_length = pick(raw_oar.and_then(|o| o.length_m), oar_lengths.as_ref().map(|v| v[0]), defaults.oar.length_m);

    // Rowers.
    if let Some(info) = crew_info {
        if let Some(extra) =
            info.rowers().iter().find(|m| matches!(m.position, rowdyn_signal::CrewPosition::Seat(s) if s.number() > rowers))
        {
            notes.push(format!("Crew Info lists {} (line {}) but the boat has {rowers} seats: not used", describe(extra), extra.line));
        }
    }
    if let Some(seat) = raw_rowers.keys().find(|s| **s == 0 || **s > rowers) {
        return Err(invalid(format!("{context}: rowers"), "seat", seat.to_string(), format!("the boat has seats 1..={rowers}")));
    }
    let mut crew_rowers = Vec::with_capacity(rowers);
    let mut rower_sources = Vec::with_capacity(rowers);
    for number in 1..=rowers {
        let Some(seat) = Seat::new(number) else {
            continue;
        };
        let m = raw_rowers.get(&number).copied();
        let member = crew_info.and_then(|c| c.seat(seat));
        let name = match (m.and_then(|r| r.name.clone()), member.map(|x| x.name.clone()).filter(|n| !n.is_empty())) {
            (Some(n), _) => sourced(n, Source::Manifest),
            (None, Some(n)) => sourced(n, Source::File),
            (None, None) => sourced(format!("seat {seat}"), Source::Default),
        };
        let mass = match (m.and_then(|r| r.mass_kg), member.and_then(|x| x.weight_kg)) {
            (Some(v), _) => sourced(v, Source::Manifest),
            (None, Some(v)) => sourced(v, Source::File),
            (None, None) => {
                let why = match (crew_info, member) {
                    (None, _) => match export.require_crew() {
                        Err(e) => e.to_string(),
                        Ok(_) => "no Crew Info".to_owned(),
                    },
                    (Some(_), None) => format!("Crew Info (line {}) has no row for seat {seat}", crew_info.map_or(0, |c| c.line)),
                    (Some(_), Some(x)) => format!("Crew Info has no weight for seat {seat} (line {}, column {})", x.line, x.weight_column),
                };
                return Err(invalid(
                    format!("{context}: rower {seat}"),
                    "mass_kg",
                    "missing",
                    format!("{why}; give it in a manifest: `rowers: [Rower(seat: {seat}, mass_kg: …)]`"),
                ));
            }
        };
        let side = if sculling {
            None
        } else {
            let file_side = export.rig.as_ref().and_then(|r| r.seats.get(&seat)).and_then(|r| match r {
                SeatRig::Port => Some(Side::Port),
                SeatRig::Stbd => Some(Side::Starboard),
                SeatRig::Scull => None,
            });
            Some(match (m.and_then(|r| r.side), file_side) {
                (Some(s), _) => sourced(s, Source::Manifest),
                (None, Some(s)) => sourced(s, Source::File),
                (None, None) => {
                    let why = match &export.rig {
                        None => "the export has no (readable) Rig Info".to_owned(),
                        Some(r) => format!("Rig Info (line {}) gives no Port or Stbd for seat {seat}", r.line),
                    };
                    return Err(invalid(
                        format!("{context}: rower {seat}"),
                        "side",
                        "missing",
                        format!("{why}; give it in a manifest: `rowers: [Rower(seat: {seat}, side: Port)]`"),
                    ));
                }
            })
        };
        let rigging = m.and_then(|r| r.rigging.as_ref());
        let inboard = pick(rigging.and_then(|r| r.inboard_m), inboards.as_ref().map(|v| v[number - 1]), defaults.inboard_m);
        let manifest_span = if sculling { rigging.and_then(|r| r.span_m) } else { rigging.and_then(|r| r.spread_m) };
        if let Some(r) = rigging {
            let (given, wrong) = if sculling { (r.spread_m, "spread_m") } else { (r.span_m, "span_m") };
            if given.is_some() {
                return Err(invalid(
                    format!("{context}: rower {seat}"),
                    wrong,
                    format!("{given:?}"),
                    if sculling {
                        "a sculler's rigging gives span_m (pin to pin)"
                    } else {
                        "a sweep rower's rigging gives spread_m (pin to centre line)"
                    },
                ));
            }
        }
        let span = pick(manifest_span, spans.as_ref().map(|v| v[number - 1]), defaults.span_m);
        let own_oar = match (rigging.and_then(|r| r.oar_length_m), oar_lengths.as_ref().map(|v| v[number - 1])) {
            (Some(v), _) => sourced(v, Source::Manifest),
            (None, Some(v)) if crew_oar_length.source != Source::Manifest => sourced(v, Source::File),
            _ => crew_oar_length.clone(),
        };
        let foot = pick(rigging.and_then(|r| r.foot_stretcher_m), None, 0.0);
        crew_rowers.push(Rower {
            seat,
            name: name.value.clone(),
            mass_kg: mass.value,
            side: side.as_ref().map(|s| s.value),
            rigging: Rigging {
                inboard_m: inboard.value,
                span_m: span.value,
                foot_stretcher_m: foot.value,
                oar_length_m: ((own_oar.value - crew_oar_length.value).abs() > 0.0).then_some(own_oar.value),
            },
        });
        rower_sources.push(RowerSources {
            seat,
            name,
            mass_kg: mass,
            side,
            inboard_m: inboard,
            span_m: span,
            oar_length_m: own_oar,
            foot_stretcher_m: foot,
        });
    }
    let crew = Crew {
        boat: Boat {
            class,
            mass_kg: boat_mass.value,
            length_m: boat_length.value,
            width_m: raw_boat.and_then(|b| b.width_m),
            cox_kg: cox.value,
        },
        oar: Oar {
            mass_kg: oar_mass.value,
            length_m: crew_oar_length.value,
            handle_center_m: handle_center.value,
            blade_center_m: blade_center.value,
        },
        rowers: crew_rowers,
    };
    crew.validate(&context)?;

    // Piece and window.
    let manifest_window = raw.as_ref().and_then(|r| r.window_s);
    if let Some((from, to)) = manifest_window {
        if !from.is_finite() || !to.is_finite() || from >= to {
            return Err(invalid(context, "window_s", format!("({from}, {to})"), "must be two finite times in s with from < to"));
        }
    }
    let asked = options.piece.or_else(|| raw.as_ref().and_then(|r| r.piece));
    let piece: Option<&ExportPiece> = match asked {
        Some(n) => Some(export.piece(n)?),
        None => {
            // The longest; the first of equally long ones.
            let longest = export.pieces.iter().fold(None::<&ExportPiece>, |best, p| match best {
                Some(b) if b.elapsed_s() >= p.elapsed_s() => Some(b),
                _ => Some(p),
            });
            if let (Some(p), true) = (longest, export.pieces.len() > 1) {
                if !options.whole_recording {
                    notes.push(format!(
                        "piece {} of {} (the longest) analysed; choose another with --piece N, or all with --segments",
                        p.number,
                        export.pieces.len()
                    ));
                }
            }
            longest
        }
    };
    let window_s = match (options.whole_recording, manifest_window, piece) {
        (true, _, _) => None,
        (false, Some(w), _) => Some(sourced(w, Source::Manifest)),
        (false, None, Some(p)) => Some(sourced(p.window_s(), Source::File)),
        (false, None, None) => None,
    };

    // Model constants; v_avg from the piece.
    let model: ModelOverrides = raw_model.map(ModelOverrides::from).unwrap_or_default();
    let mut constants = ModelConstants::resolve(&model, &crew);
    if let Some(p) = piece {
        constants = piece_constants(&model, &constants, p);
        if model.v_avg.is_none() && p.mean_speed_mps().is_none() {
            notes.push(format!("piece {} (line {}) has no Distance: v_avg is not taken from the file", p.number, p.line));
        }
    }
    check_constants(&context, &model, &constants)?;
    let v_avg = sourced(
        constants.v_avg,
        match constants.v_avg_source {
            Provenance::File => Source::File,
            Provenance::Manifest => Source::Manifest,
            _ => Source::Default,
        },
    );

    let sample_rate_hz = raw.as_ref().and_then(|r| r.sample_rate_hz);
    if let Some(fs) = sample_rate_hz {
        if !fs.is_finite() || fs <= 0.0 {
            return Err(invalid(context, "sample_rate_hz", format!("{fs}"), "must be a finite number > 0"));
        }
    }
    let units = raw.as_ref().and_then(|r| r.units.as_ref()).map_or(Units::default(), |u| Units {
        force: u.force.unwrap_or_default(),
        angle: u.angle.unwrap_or_default(),
        length: u.length.unwrap_or_default(),
    });
    let read_options = ReadOptions {
        units,
        columns: BTreeMap::new(),
        channels: channel_requests(&crew),
        sample_rate_hz,
        window_s: window_s.as_ref().map(|w| w.value),
        gaps: raw.as_ref().and_then(|r| r.gaps).unwrap_or_default(),
    };
    let stem = data_path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "export".to_owned());
    let piece = if options.whole_recording { None } else { piece };
    let name = raw.as_ref().and_then(|r| r.name.clone()).unwrap_or_else(|| match piece {
        Some(p) if !p.label.is_empty() => format!("{stem} · piece {}: {}", p.number, p.label),
        Some(p) => format!("{stem} · piece {}", p.number),
        None => stem.clone(),
    });
    let sources = ExportSources {
        manifest: manifest_path.map(Path::to_owned),
        class: sourced(class_text, class_source),
        boat_mass_kg: boat_mass,
        boat_length_m: boat_length,
        cox_kg: cox,
        oar_mass_kg: oar_mass,
        oar_handle_center_m: handle_center,
        oar_blade_center_m: blade_center,
        rowers: rower_sources,
        piece: piece.map(|p| p.number),
        window_s,
        v_avg_mps: v_avg,
        notes,
    };
    // The same plausibility checks as a full manifest's, at their defaults.
    crate::CrewLimits::default().check(&crew, &constants, &data_path.display().to_string())?;
    let manifest = Manifest {
        name,
        manifest_path: manifest_path.unwrap_or(data_path).to_owned(),
        data_path: data_path.to_owned(),
        format: DataFormat::PowerLineExport,
        crew,
        model,
        constants,
        read_options,
        limits: rowdyn_signal::Plausibility::default(),
        crew_limits: crate::CrewLimits::default(),
        bad_data: rowdyn_signal::BadDataPolicy::default(),
        // The export's own piece gives `v_avg` (above), not a manifest's.
        piece: None,
    };
    Ok((manifest, export, sources))
}

fn describe(member: &rowdyn_signal::CrewMember) -> String {
    match member.position {
        rowdyn_signal::CrewPosition::Seat(s) => format!("seat {s} ({})", member.name),
        _ => member.name.clone(),
    }
}
