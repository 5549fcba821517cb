//! Writing a twin as a session: the canonical CSV or a PowerLine trace
//! export, its manifest (through serde, [`rowdyn_session::file`]) and
//! `truth.json`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use rowdyn_dynamics::Crew;
use rowdyn_session::{file, DataFormat};
use rowdyn_signal::{Channel, MarkerStyle, Recording, Units};

use crate::{Truth, Twin, TwinError};

/// How the twin's export is written: marker style and separator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ExportStyle {
    /// `===== <Section>` (as PowerLine writes) or `#ERROR!,<Section>` (after a spreadsheet).
    pub markers: MarkerStyle,
    /// `,` or tab.
    pub separator: char,
}

impl Default for ExportStyle {
    fn default() -> Self {
        ExportStyle { markers: MarkerStyle::Equals, separator: ',' }
    }
}

/// The files a twin session is written as.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SessionLayout {
    /// The canonical CSV and its manifest.
    Csv,
    /// A PowerLine trace export and its manifest.
    PowerLineTrace,
    /// A whole PowerLine CSV export (with its markers' style) and its small manifest.
    PowerLineExport(ExportStyle),
}

/// The files of a twin session in one layout, by name (in its folder).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SessionFiles {
    /// The data file.
    pub data: String,
    /// The manifest.
    pub manifest: String,
    /// The twin's truth.
    pub truth: String,
}

impl SessionLayout {
    /// The names of the files a twin called `twin_name` is written as in
    /// this layout, so that a caller can check them before they are written
    /// (`rowdyn synth` refuses to replace its own crew file).
    pub fn files(self, twin_name: &str) -> SessionFiles {
        let stem = file_stem(twin_name);
        let (data, manifest) = match self {
            SessionLayout::Csv => (format!("{stem}.csv"), format!("{stem}.ron")),
            SessionLayout::PowerLineTrace => (format!("{stem}.txt"), format!("{stem}_powerline.ron")),
            SessionLayout::PowerLineExport(_) => (format!("{stem}_export.csv"), format!("{stem}_export.ron")),
        };
        SessionFiles { data, manifest, truth: TRUTH_FILE.to_owned() }
    }
}

/// The name of the twin's truth file in its session's folder.
const TRUTH_FILE: &str = "truth.json";

/// The comment line that opens every manifest the twin writes.
const MANIFEST_HEADER: &str = "// Synthetic twin written by `rowdyn synth`; the truth is in truth.json.\n";

impl Twin {
    /// Writes `NAME.ron`, `NAME.csv` (raw logger units: kgf, deg, mm) and
    /// `truth.json` into `dir`; returns the manifest's path.
    ///
    /// # Errors
    /// The simulation failing, or a file that cannot be written.
    pub fn write_session(&self, dir: &Path) -> Result<PathBuf, TwinError> {
        let (recording, truth) = self.record_outing()?;
        let manifest = self.write_csv_recording(dir, &recording, truth.mean_speed_mps)?;
        write_truth(dir, &truth)?;
        Ok(manifest)
    }

    /// Writes `recording` (e.g. the twin's with some channels removed) as a
    /// canonical CSV and its manifest; returns the manifest's path.
    ///
    /// # Errors
    /// A file that cannot be written.
    pub fn write_csv_recording(&self, dir: &Path, recording: &Recording, mean_speed_mps: f64) -> Result<PathBuf, TwinError> {
        create_dir(dir)?;
        let files = SessionLayout::Csv.files(&self.spec.name);
        write_canonical_csv(recording, &dir.join(&files.data))?;
        let manifest = self.manifest_of(recording, &files.data, mean_speed_mps, DataFormat::Csv);
        let manifest_path = dir.join(&files.manifest);
        write_manifest(&manifest_path, &manifest)?;
        Ok(manifest_path)
    }

    /// Writes `NAME.txt` (a PowerLine trace export, see
    /// [`write_powerline_trace`]) and its manifest `NAME_powerline.ron`
    /// (`format: PowerLineTrace`) and `truth.json` into `dir`; returns the
    /// manifest's path.
    ///
    /// # Errors
    /// The simulation failing, or a file that cannot be written.
    pub fn write_powerline_session(&self, dir: &Path) -> Result<PathBuf, TwinError> {
        let (recording, truth) = self.record_outing()?;
        let manifest = self.write_powerline_recording(dir, &recording, truth.mean_speed_mps)?;
        write_truth(dir, &truth)?;
        Ok(manifest)
    }

    /// Writes the twin as a boat with gate sensors only would record it
    /// (no foot-stretcher or seat channels, see [`Twin::gates_only`]), in
    /// `layout`, with its manifest and `truth.json`; returns the manifest's path.
    ///
    /// # Errors
    /// The simulation failing, or a file that cannot be written.
    pub fn write_gates_only_session(&self, dir: &Path, layout: SessionLayout) -> Result<PathBuf, TwinError> {
        let (mut recording, truth) = self.record_outing()?;
        self.gates_only(&mut recording);
        let manifest = match layout {
            SessionLayout::Csv => self.write_csv_recording(dir, &recording, truth.mean_speed_mps)?,
            SessionLayout::PowerLineTrace => self.write_powerline_recording(dir, &recording, truth.mean_speed_mps)?,
            SessionLayout::PowerLineExport(style) => self.write_powerline_export_recording(dir, &recording, style)?,
        };
        write_truth(dir, &truth)?;
        Ok(manifest)
    }

    /// Writes `recording` (e.g. the twin's with some channels removed, as a
    /// boat without foot-stretcher sensors) as a PowerLine trace export and
    /// its manifest; returns the manifest's path.
    ///
    /// # Errors
    /// A file that cannot be written.
    pub fn write_powerline_recording(&self, dir: &Path, recording: &Recording, mean_speed_mps: f64) -> Result<PathBuf, TwinError> {
        create_dir(dir)?;
        let files = SessionLayout::PowerLineTrace.files(&self.spec.name);
        // As the logger writes it (GateForceY's sign); the manifest is the recording's.
        write_powerline_trace(&self.as_powerline_logged(recording), &self.crew, &dir.join(&files.data))?;
        let manifest = self.manifest_of(recording, &files.data, mean_speed_mps, DataFormat::PowerLineTrace);
        let manifest_path = dir.join(&files.manifest);
        write_manifest(&manifest_path, &manifest)?;
        Ok(manifest_path)
    }

    /// [`Twin::manifest`], with the mean speed as the distance rowed over
    /// `recording` (`piece: (distance_m: …)`) when the spec's speed sensor
    /// asks for it, or without any mean speed (`unknown_speed`).
    fn manifest_of(&self, recording: &Recording, data_file: &str, mean_speed_mps: f64, format: DataFormat) -> file::Session {
        let mut manifest = self.manifest(data_file, mean_speed_mps, format);
        if self.spec.speed_sensor.unknown_speed {
            if let Some(model) = manifest.model.as_mut() {
                model.v_avg = None;
            }
        } else if self.spec.speed_sensor.piece_distance {
            let span = match (recording.time_s.first(), recording.time_s.last()) {
                (Some(a), Some(b)) => b - a,
                _ => 0.0,
            };
            if let Some(model) = manifest.model.as_mut() {
                model.v_avg = None;
            }
            manifest.piece = Some(file::Piece { distance_m: mean_speed_mps * span });
        }
        manifest
    }

    /// The session manifest of the twin as written, `data` pointing at
    /// `data_file` in layout `format`, `v_avg` the twin's true mean speed.
    pub fn manifest(&self, data_file: &str, mean_speed_mps: f64, format: DataFormat) -> file::Session {
        let crew = &self.crew;
        let rowers = crew
            .rowers
            .iter()
            .map(|r| {
                let (span_m, spread_m) = if r.side.is_some() { (None, Some(r.rigging.span_m)) } else { (Some(r.rigging.span_m), None) };
                file::Rower {
                    seat: r.seat.number(),
                    name: Some(r.name.clone()),
                    mass_kg: r.mass_kg,
                    side: r.side,
                    rigging: file::Rigging {
                        inboard_m: r.rigging.inboard_m,
                        span_m,
                        spread_m,
                        foot_stretcher_m: Some(r.rigging.foot_stretcher_m),
                        oar_length_m: None,
                    },
                }
            })
            .collect();
        let o = &crew.oar;
        file::Session {
            name: self.spec.name.clone(),
            data: PathBuf::from(data_file),
            sample_rate_hz: Some(self.spec.sample_rate_hz),
            units: Some(file::Units {
                force: Some(rowdyn_signal::ForceUnit::Kgf),
                angle: Some(rowdyn_signal::AngleUnit::Deg),
                length: Some(rowdyn_signal::LengthUnit::Mm),
            }),
            boat: file::Boat {
                class: self.spec.class.clone(),
                mass_kg: crew.boat.mass_kg,
                length_m: crew.boat.length_m,
                width_m: None,
                cox_kg: (crew.boat.cox_kg > 0.0).then_some(crew.boat.cox_kg),
            },
            oar: Some(file::Oar {
                mass_kg: Some(o.mass_kg),
                length_m: Some(o.length_m),
                handle_center_m: Some(o.handle_center_m),
                blade_center_m: Some(o.blade_center_m),
            }),
            rowers,
            model: Some(file::Model {
                rower_boat_fraction: Some(self.constants.rower_boat_fraction),
                added_mass_fraction: Some(self.constants.added_mass_fraction),
                drag_c1: Some(self.constants.drag_c1),
                v_avg: Some(mean_speed_mps),
                ..file::Model::default()
            }),
            columns: None,
            window_s: None,
            format: (format != DataFormat::Csv).then_some(format),
            gaps: None,
            piece: None,
            bad_data: None,
            limits: None,
            crew_limits: None,
        }
    }
}

/// A file name from a twin's name: lower-case ASCII letters and digits, the
/// rest `_` (so `m8+_36` becomes `m8__36`).
pub(crate) fn file_stem(name: &str) -> String {
    let stem: String = name.chars().map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_lowercase() } else { '_' }).collect();
    let stem = stem.trim_matches('_').to_owned();
    if stem.is_empty() {
        "twin".to_owned()
    } else {
        stem
    }
}

pub(crate) fn create_dir(dir: &Path) -> Result<(), TwinError> {
    std::fs::create_dir_all(dir).map_err(|source| TwinError::Write { path: dir.to_owned(), source })
}

pub(crate) fn write_manifest(path: &Path, manifest: &file::Session) -> Result<(), TwinError> {
    let text = file::to_ron(manifest).map_err(|e| TwinError::Write { path: path.to_owned(), source: std::io::Error::other(e) })?;
    write_file(path, format!("{MANIFEST_HEADER}{text}\n").as_bytes())
}

/// Writes `truth.json` into `dir`.
pub(crate) fn write_truth(dir: &Path, truth: &Truth) -> Result<(), TwinError> {
    let path = dir.join(TRUTH_FILE);
    let json =
        serde_json::to_string_pretty(truth).map_err(|e| TwinError::Write { path: path.clone(), source: std::io::Error::other(e) })?;
    write_file(&path, json.as_bytes())
}

/// Writes `bytes` to `path` by the output rule of every rowdyn command
/// (docs/cli.md, "Outputs"): a regular file (or a new one) is written under
/// the hidden temporary name `.NAME.rowdyn-PID-N.tmp` beside it and renamed
/// over it, so it is complete or absent (`rowdyn synth`'s interrupt handler
/// removes such names); a device, a FIFO or a link to one is written in
/// place, as a rename would replace it by a regular file.
pub(crate) fn write_file(path: &Path, bytes: &[u8]) -> Result<(), TwinError> {
    static COUNTER: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let failed = |source| TwinError::Write { path: path.to_owned(), source };
    if std::fs::metadata(path).is_ok_and(|m| !m.is_file()) {
        return std::fs::write(path, bytes).map_err(failed);
    }
    let name = path.file_name().map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
    let n = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let temp = path.with_file_name(format!(".{name}.rowdyn-{}-{n}.tmp", std::process::id()));
    let result = std::fs::write(&temp, bytes).and_then(|()| std::fs::rename(&temp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&temp);
    }
    result.map_err(failed)
}

/// The factor that turns an SI value of `channel` back into logger units
/// (kgf, deg, mm), the units the twin's files are written in.
fn logger_factor(channel: &Channel) -> f64 {
    1.0 / Units::default().factor(channel.quantity())
}

/// Writes a recording as a canonical CSV in logger units (kgf, deg, mm).
///
/// # Errors
/// A file that cannot be written.
pub fn write_canonical_csv(recording: &Recording, path: &Path) -> Result<(), TwinError> {
    let columns: Vec<(String, &[f64], f64)> = recording.channels().map(|(c, v)| (c.to_string(), v, logger_factor(c))).collect();
    let mut out = String::with_capacity(recording.len() * (columns.len() + 1) * 10);
    out.push_str("time");
    for (name, _, _) in &columns {
        out.push(',');
        out.push_str(name);
    }
    out.push('\n');
    for k in 0..recording.len() {
        let _ = write!(out, "{:.3}", recording.time_s[k]);
        for (_, values, factor) in &columns {
            let _ = write!(out, ",{:.5}", values[k] * factor);
        }
        out.push('\n');
    }
    write_file(path, out.as_bytes())
}

/// Writes a recording as a PowerLine "trace data" export (docs/formats.md, "Real
/// logger exports"): tab separated with trailing tabs, channel names in row 1
/// and seats in row 2, time in ms, values in logger units (kgf, deg, mm).
/// A sculler's gates are prefixed `P `/`S `, a sweep rower's (one side) not.
/// Channels the recording lacks are left out; values are written with the
/// same precision as [`write_canonical_csv`], so both files read back alike.
///
/// # Errors
/// A file that cannot be written.
pub fn write_powerline_trace(recording: &Recording, crew: &Crew, path: &Path) -> Result<(), TwinError> {
    write_file(path, powerline_trace_text(recording, crew, '\t').as_bytes())
}

/// The text of [`write_powerline_trace`] with cells separated by `sep`
/// (tab, or `,` inside a comma-separated whole PowerLine CSV export).
pub(crate) fn powerline_trace_text(recording: &Recording, crew: &Crew, sep: char) -> String {
    use rowdyn_signal::{ChannelKind as K, Side};
    // (PowerLine name, seat cell, channel)
    let mut layout: Vec<(String, String, Channel)> = Vec::new();
    const GATE: [(&str, K); 4] =
        [("GateAngle", K::GateAngle), ("GateForceX", K::GateForceX), ("GateForceY", K::GateForceY), ("GateAngleVel", K::GateAngleVelocity)];
    const OWN: [(&str, K); 4] = [
        ("StretcherForceX", K::FootForceX),
        ("Stretcher Z", K::FootForceZ),
        ("Seat Posn", K::SeatPosition),
        ("Seat Posn Vel", K::SeatVelocity),
    ];
    for rower in &crew.rowers {
        let seat_cell = rower.seat.to_string();
        let gates: Vec<(&str, Side)> = match rower.side {
            None => vec![("P ", Side::Port), ("S ", Side::Starboard)],
            Some(side) => vec![("", side)],
        };
        for (prefix, side) in gates {
            for (name, kind) in GATE {
                layout.push((format!("{prefix}{name}"), seat_cell.clone(), Channel::gate(kind, rower.seat, Some(side))));
            }
        }
        for (name, kind) in OWN {
            layout.push((name.to_owned(), seat_cell.clone(), Channel::rower(kind, rower.seat)));
        }
    }
    for (name, channel) in [
        ("Speed", Channel::BOAT_SPEED),
        ("Distance", Channel::BOAT_DISTANCE),
        ("Accel", Channel::BOAT_ACCEL),
        ("Pitch Angle", Channel::BOAT_PITCH),
    ] {
        layout.push((name.to_owned(), "Boat".to_owned(), channel));
    }
    let columns: Vec<(&str, &str, &[f64], f64)> = layout
        .iter()
        .filter_map(|(name, seat, channel)| recording.get(channel).map(|v| (name.as_str(), seat.as_str(), v, logger_factor(channel))))
        .collect();
    let mut out = String::with_capacity(recording.len() * (columns.len() + 1) * 10);
    out.push_str("Time");
    out.push(sep);
    for (name, _, _, _) in &columns {
        out.push_str(name);
        out.push(sep);
    }
    out.push('\n');
    out.push(sep);
    for (_, seat, _, _) in &columns {
        out.push_str(seat);
        out.push(sep);
    }
    out.push('\n');
    for k in 0..recording.len() {
        let _ = write!(out, "{}{sep}", (recording.time_s[k] * 1e3).round() as i64);
        for (_, _, values, factor) in &columns {
            let _ = write!(out, "{:.5}{sep}", values[k] * factor);
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_stems_are_ascii() {
        assert_eq!(file_stem("m8+_36"), "m8__36");
        assert_eq!(file_stem("  "), "twin");
        assert_eq!(file_stem("LW2x 32"), "lw2x_32");
    }
}
