//! The twin written as a whole PowerLine CSV export (docs/formats.md, "PowerLine
//! CSV exports"): every section of the publicly described layout,
//! the Periodic channels of [`Twin::record_outing`], one Piece row per piece
//! of the outing and an `Aperiodic 0x800A` table computed from the twin's own
//! true stroke — the reference rowdyn's per-stroke metrics are checked
//! against. The layout is constructed from the public description, not
//! copied from a real file.

use std::path::{Path, PathBuf};

use rowdyn_session::{file, DataFormat};
use rowdyn_signal::{PowerLineExportWriter, Seat, Side};
use serde::Serialize;

use crate::write::{create_dir, file_stem, powerline_trace_text, write_file, write_truth, ExportStyle};
use crate::{Twin, TwinError, TwinSpec};

/// The share of the peak handle force that starts and ends the effective
/// drive, for the twin's catch and finish slips (written to Parameter Info).
pub const TWIN_SLIP_THRESHOLD: f64 = 0.3;

/// One rower's metrics in one stroke of the twin, as the `0x800A` table
/// reports them: the twin's own truth, from its noiseless profiles.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TwinGateMetrics {
    /// Seat.
    pub seat: Seat,
    /// Mean handle power of her oars over the stroke, `l_in*·F_handle,v·θ̇` (W), (5.1).
    pub swivel_power_w: f64,
    /// Catch (minimum) angle (deg).
    pub catch_deg: f64,
    /// Finish (maximum) angle (deg).
    pub finish_deg: f64,
    /// Catch to finish (s).
    pub drive_time_s: f64,
    /// Finish to the next catch (s).
    pub recovery_time_s: f64,
    /// Angle at the peak handle force (deg).
    pub angle_max_force_deg: f64,
    /// Angle where the handle force first reaches 70 % of its peak (deg).
    pub angle_70_force_deg: f64,
    /// Angle from the catch until the force reaches [`TWIN_SLIP_THRESHOLD`] of its peak (deg).
    pub catch_slip_deg: f64,
    /// Angle from where the force falls below the threshold to the finish (deg).
    pub finish_slip_deg: f64,
    /// Share of the drive's handle work per quarter of the drive time (%).
    pub work_quarter_pct: [f64; 4],
    /// Time of the peak force as a share of the drive time (%).
    pub max_force_pct: f64,
}

/// One stroke of the twin's `0x800A` table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TwinStrokeRow {
    /// Time of the catch on the export's time axis (s).
    pub time_s: f64,
    /// 1-based piece.
    pub piece: usize,
    /// Stroke rate (strokes/min).
    pub rate_spm: f64,
    /// Mean boat speed (m/s).
    pub boat_speed_mps: f64,
    /// Per rower, bow first.
    pub rowers: Vec<TwinGateMetrics>,
}

/// A piece of the twin's outing on the export's time axis.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TwinPiece {
    /// Time of the first sample (s).
    pub start_s: f64,
    /// Time of the last sample (s).
    pub end_s: f64,
    /// Stroke rate (strokes/min).
    pub rate_spm: f64,
    /// Period (s).
    pub period_s: f64,
    /// Mean boat speed of its periodic steady state (m/s).
    pub mean_speed_mps: f64,
}

impl TwinPiece {
    /// The distance rowed from the first to the last sample (m).
    pub fn distance_m(&self) -> f64 {
        self.mean_speed_mps * (self.end_s - self.start_s)
    }
}

impl Twin {
    /// The twins of the outing's pieces, each with its start sample, as [`Twin::record_outing`] lays them out.
    fn outing(&self) -> Result<Vec<(Twin, usize, usize)>, TwinError> {
        let fs = self.spec.sample_rate_hz;
        let samples = |duration_s: f64| (duration_s * fs).round() as usize;
        if self.spec.pieces.is_empty() {
            return Ok(vec![(self.clone(), 0, samples(self.spec.duration_s))]);
        }
        let mut out = Vec::with_capacity(self.spec.pieces.len());
        let mut start = 0;
        for (k, piece) in self.spec.pieces.iter().enumerate() {
            let spec = TwinSpec {
                rate_spm: piece.rate_spm,
                duration_s: piece.duration_s,
                seed: self.spec.seed + k as u64,
                pieces: Vec::new(),
                ..self.spec.clone()
            };
            let n = samples(piece.duration_s);
            out.push((Twin::new(spec)?, start, n));
            start += n;
        }
        Ok(out)
    }

    /// Every rower's true metrics of one stroke (docs/model.md §5: power (5.1)),
    /// from the noiseless profiles on a grid of `grid` points per period.
    pub fn true_stroke_metrics(&self, grid: usize) -> Vec<TwinGateMetrics> {
        let period = self.period_s();
        let h = period / grid as f64;
        let oars = self.crew.boat.class.oars_per_rower() as f64;
        let drive = self.spec.drive_fraction * period;
        (0..self.crew.rowers.len())
            .map(|i| {
                let states: Vec<_> = (0..grid).map(|m| self.rower_at(i, m as f64 * h)).collect();
                let angle: Vec<f64> = states.iter().map(|s| s.angle).collect();
                // Handle force ⊥ the oar, (3.9) read backwards: the twin's handle forces are its truth.
                let force: Vec<f64> = states.iter().map(|s| s.handle_x * s.angle.cos() + s.handle_y * s.angle.sin()).collect();
                let power: Vec<f64> = (0..grid)
                    .map(|m| {
                        let velocity = (angle[(m + 1) % grid] - angle[(m + grid - 1) % grid]) / (2.0 * h);
                        oars * self.oars[i].inboard_star_m * force[m] * velocity
                    })
                    .collect();
                let drive_end = ((drive / h).round() as usize).min(grid);
                let (peak_at, peak) =
                    force[..drive_end].iter().copied().enumerate().fold((0, f64::MIN), |b, (m, f)| if f > b.1 { (m, f) } else { b });
                let first_above = |share: f64| force[..drive_end].iter().position(|&f| f >= share * peak).unwrap_or(0);
                let last_above = force[..drive_end].iter().rposition(|&f| f >= TWIN_SLIP_THRESHOLD * peak).unwrap_or(drive_end - 1);
                let deg = f64::to_degrees;
                let stroke = &self.spec.rowers[i].stroke;
                let drive_work: f64 = power[..drive_end].iter().sum::<f64>() * h;
                let mut quarters = [0.0; 4];
                for (m, p) in power[..drive_end].iter().enumerate() {
                    quarters[(4 * m / drive_end.max(1)).min(3)] += p * h;
                }
                TwinGateMetrics {
                    seat: self.crew.rowers[i].seat,
                    swivel_power_w: power.iter().sum::<f64>() / grid as f64,
                    catch_deg: stroke.catch_deg,
                    finish_deg: stroke.finish_deg,
                    drive_time_s: drive,
                    recovery_time_s: period - drive,
                    angle_max_force_deg: deg(angle[peak_at]),
                    angle_70_force_deg: deg(angle[first_above(0.7)]),
                    catch_slip_deg: deg(angle[first_above(TWIN_SLIP_THRESHOLD)]) - stroke.catch_deg,
                    finish_slip_deg: stroke.finish_deg - deg(angle[last_above]),
                    work_quarter_pct: quarters.map(|w| 100.0 * w / drive_work),
                    max_force_pct: 100.0 * peak_at as f64 * h / drive,
                }
            })
            .collect()
    }

    /// The outing's pieces and its `0x800A` table: one row per complete
    /// stroke of every piece, stamped at its catch.
    ///
    /// # Errors
    ///
    /// A piece's twin is invalid or does not reach its periodic steady state.
    pub fn powerline_stroke_table(&self) -> Result<(Vec<TwinPiece>, Vec<TwinStrokeRow>), TwinError> {
        let fs = self.spec.sample_rate_hz;
        let mut pieces = Vec::new();
        let mut rows = Vec::new();
        for (k, (twin, start, n)) in self.outing()?.into_iter().enumerate() {
            let steady = twin.steady_state(1000)?;
            let period = twin.period_s();
            let piece = TwinPiece {
                start_s: start as f64 / fs,
                end_s: (start + n - 1) as f64 / fs,
                rate_spm: twin.spec.rate_spm,
                period_s: period,
                mean_speed_mps: steady.mean_speed_mps,
            };
            let metrics = twin.true_stroke_metrics(4000);
            let strokes = ((n as f64 / fs) / period).floor() as usize;
            for j in 0..strokes {
                rows.push(TwinStrokeRow {
                    time_s: piece.start_s + j as f64 * period,
                    piece: k + 1,
                    rate_spm: twin.spec.rate_spm,
                    boat_speed_mps: steady.mean_speed_mps,
                    rowers: metrics.clone(),
                });
            }
            pieces.push(piece);
        }
        Ok((pieces, rows))
    }

    /// The whole export of `recording` (the twin's outing, possibly with
    /// channels removed) as text.
    ///
    /// # Errors
    ///
    /// As [`Twin::powerline_stroke_table`].
    pub fn powerline_export_text(&self, recording: &rowdyn_signal::Recording, style: ExportStyle) -> Result<String, TwinError> {
        let (pieces, strokes) = self.powerline_stroke_table()?;
        let sep = style.separator;
        let mut w = PowerLineExportWriter::new(sep, style.markers, 16);
        self.write_info_sections(&mut w);
        write_piece_sections(&mut w, &pieces);
        self.write_stroke_sections(&mut w, &strokes);

        w.section(&["Periodic"]);
        // As the logger writes it (GateForceY's sign, docs/model.md §9).
        w.raw(&powerline_trace_text(&self.as_powerline_logged(recording), &self.crew, sep));
        w.section(&["Aperiodic", "0x8001"]);
        w.row(&["Time", "Event"]);
        w.row(&["0", "Start"]);
        Ok(w.finish())
    }

    /// The export's sections before the pieces: file, GPS, crew, rig, venue,
    /// boat, parameter and sensor info.
    fn write_info_sections(&self, w: &mut PowerLineExportWriter) {
        let crew = &self.crew;
        let n = crew.rowers.len();
        let stem = file_stem(&self.spec.name);
        w.section(&["File Info"]);
        w.row(&["Filename", "Start Time", "Software"]);
        w.row(&[format!("{stem}.peach"), "synthetic twin".to_owned(), "rowdyn synth".to_owned()]);
        w.section(&["GPS Info"]);
        w.row(&["Lat", "Lon", "UTC"]);
        w.row(&["52.0000", "4.3600", "00:00:00"]);

        w.section(&["Crew Info"]);
        w.row(&[
            "Position",
            "Name",
            "Abbr",
            "ID",
            "First Name",
            "Last Name",
            "Abbreviation",
            "Squad",
            "Email",
            "Birthdate",
            "Height",
            "Weight",
        ]);
        for rower in &crew.rowers {
            let abbr: String = rower.name.split_whitespace().filter_map(|p| p.chars().next()).collect::<String>().to_uppercase();
            let mut cells = vec![rower.seat.to_string(), rower.name.clone(), abbr.clone(), String::new()];
            cells.extend([String::new(), String::new(), abbr, String::new(), String::new(), String::new(), String::new()]);
            cells.push(format!("{}", rower.mass_kg));
            w.row(&cells);
        }
        if crew.boat.cox_kg > 0.0 {
            w.row(&[
                "Cox".to_owned(),
                "cox".to_owned(),
                "CX".to_owned(),
                String::new(),
                String::new(),
                String::new(),
                String::new(),
                String::new(),
                String::new(),
                String::new(),
                String::new(),
                format!("{}", crew.boat.cox_kg),
            ]);
        }
        w.row(&["Coach"]);

        w.section(&["Rig Info"]);
        w.row(&["Position", "Rig"]);
        for rower in &crew.rowers {
            let rig = match rower.side {
                Some(Side::Port) => "Port",
                Some(Side::Starboard) => "Stbd",
                None => "Scull",
            };
            w.row(&[rower.seat.to_string(), rig.to_owned()]);
        }
        w.section(&["Venue Info"]);
        w.row(&["Venue", "Altitude", "Lat", "Lon"]);
        w.row(&["rowdyn twin lake", "0", "52.0000", "4.3600"]);
        w.section(&["Misc Info"]);
        w.row(&["Comments", "Session Name"]);
        w.row(&["constructed by rowdyn synth from the public description of the layout".to_owned(), self.spec.name.clone()]);
        w.section(&["Boat Info"]);
        w.row(&["Boat Name", "Seats", "Coxed", "Rig Type"]);
        let coxed = if crew.boat.class.coxed { "Yes" } else { "No" };
        let rig = if crew.boat.class.sculling { "Scull" } else { "Sweep" };
        w.row(&[self.spec.name.clone(), n.to_string(), coxed.to_owned(), rig.to_owned()]);

        w.section(&["Parameter Info"]);
        w.row(&["Parameter", "Value"]);
        let cm = |m: f64| format!("{:.1}", m * 100.0);
        let mut oar_length = vec!["Oar Length (cm)".to_owned()];
        let mut inboard = vec!["Inboard (cm)".to_owned()];
        for rower in &crew.rowers {
            oar_length.push(cm(crew.oar_length_m(rower)));
            inboard.push(cm(rower.rigging.inboard_m));
        }
        w.row(&oar_length);
        w.row(&inboard);
        w.row(&["Slip Threshold (% of max force)".to_owned(), format!("{:.0}", 100.0 * TWIN_SLIP_THRESHOLD)]);

        w.section(&["Sensor Info"]);
        w.row(&["Channel", "Seat", "Serial"]);
        for rower in &crew.rowers {
            for channel in ["GateAngle", "GateForceX", "StretcherForceX"] {
                w.row(&[channel.to_owned(), rower.seat.to_string(), format!("TW-{:02}{}", rower.seat.number(), &channel[..1])]);
            }
        }
    }

    /// The per-stroke metrics section (`Aperiodic 0x800A`): each gate's
    /// metrics, then the boat's, one row a stroke.
    fn write_stroke_sections(&self, w: &mut PowerLineExportWriter, strokes: &[TwinStrokeRow]) {
        let crew = &self.crew;
        let n = crew.rowers.len();
        w.section(&["Aperiodic", "0x800A"]);
        let metric_names = [
            "SwivelPower",
            "MinAngle",
            "CatchSlip",
            "MaxAngle",
            "FinishSlip",
            "DriveStartT",
            "RowerSwivelPower",
            "DriveTime",
            "RecoveryTime",
            "AngleMaxF",
            "Angle0.7F",
            "WorkPCQ1",
            "WorkPCQ2",
            "WorkPCQ3",
            "WorkPCQ4",
            "MaxForcePC",
        ];
        // A sculler's per-oar columns carry `P `/`S `; a sweep rower's none.
        let gates: Vec<(&str, f64)> = if crew.boat.class.sculling { vec![("P ", 0.5), ("S ", 0.5)] } else { vec![("", 1.0)] };
        let mut names = vec!["Time".to_owned()];
        let mut seats = vec![String::new()];
        for metric in metric_names {
            for (prefix, _) in &gates {
                for rower in &crew.rowers {
                    names.push(format!("{prefix}{metric}"));
                    seats.push(rower.seat.to_string());
                }
            }
        }
        for boat in ["Rating", "AvgBoatSpeed", "StrokeNumber", "Dist/Stroke", "Average Power"] {
            names.push(boat.to_owned());
            seats.push("Boat".to_owned());
        }
        w.row(&names);
        w.row(&seats);
        for (number, stroke) in strokes.iter().enumerate() {
            let mut cells = vec![format!("{}", (stroke.time_s * 1e3).round() as i64)];
            for metric in metric_names {
                for (_, share) in &gates {
                    for r in &stroke.rowers {
                        let value = match metric {
                            "SwivelPower" | "RowerSwivelPower" => share * r.swivel_power_w,
                            "MinAngle" => r.catch_deg,
                            "CatchSlip" => r.catch_slip_deg,
                            "MaxAngle" => r.finish_deg,
                            "FinishSlip" => r.finish_slip_deg,
                            "DriveStartT" => 0.0,
                            "DriveTime" => r.drive_time_s,
                            "RecoveryTime" => r.recovery_time_s,
                            "AngleMaxF" => r.angle_max_force_deg,
                            "Angle0.7F" => r.angle_70_force_deg,
                            "WorkPCQ1" => r.work_quarter_pct[0],
                            "WorkPCQ2" => r.work_quarter_pct[1],
                            "WorkPCQ3" => r.work_quarter_pct[2],
                            "WorkPCQ4" => r.work_quarter_pct[3],
                            _ => r.max_force_pct,
                        };
                        let decimals = if metric.ends_with("Time") { 3 } else { 1 };
                        cells.push(format!("{value:.decimals$}"));
                    }
                }
            }
            let period = 60.0 / stroke.rate_spm;
            let mean_power = stroke.rowers.iter().map(|r| r.swivel_power_w).sum::<f64>() / n as f64;
            cells.push(format!("{:.1}", stroke.rate_spm));
            cells.push(format!("{:.3}", stroke.boat_speed_mps));
            cells.push(format!("{}", number + 1));
            cells.push(format!("{:.2}", stroke.boat_speed_mps * period));
            cells.push(format!("{mean_power:.1}"));
            w.row(&cells);
        }
    }

    /// Writes `NAME_export.csv` (the outing as a whole PowerLine CSV export,
    /// see [`Twin::powerline_export_text`]), its small manifest
    /// `NAME_export.ron` (`format: PowerLineExport`, only what the export
    /// lacks: boat mass and length, oar inertia, spans, model constants) and
    /// `truth.json` into `dir`; returns the manifest's path.
    ///
    /// # Errors
    ///
    /// The twin cannot be simulated, or a file cannot be written.
    pub fn write_powerline_export(&self, dir: &Path, style: ExportStyle) -> Result<PathBuf, TwinError> {
        let (recording, truth) = self.record_outing()?;
        let manifest = self.write_powerline_export_recording(dir, &recording, style)?;
        write_truth(dir, &truth)?;
        Ok(manifest)
    }

    /// Writes `recording` (e.g. the twin's without its foot-stretcher
    /// channels) as a whole export and its small manifest; returns the manifest's path.
    ///
    /// # Errors
    ///
    /// As [`Twin::write_powerline_export`].
    pub fn write_powerline_export_recording(
        &self,
        dir: &Path,
        recording: &rowdyn_signal::Recording,
        style: ExportStyle,
    ) -> Result<PathBuf, TwinError> {
        create_dir(dir)?;
        let files = crate::SessionLayout::PowerLineExport(style).files(&self.spec.name);
        write_file(&dir.join(&files.data), self.powerline_export_text(recording, style)?.as_bytes())?;
        let manifest_path = dir.join(&files.manifest);
        write_export_manifest(&manifest_path, &self.export_manifest(&files.data))?;
        Ok(manifest_path)
    }

    /// The small manifest of an export: only what the file lacks (boat
    /// mass and length, oar inertia, spans, model constants), written through
    /// serde ([`file::ExportSession`]).
    pub fn export_manifest(&self, data_file: &str) -> file::ExportSession {
        let o = &self.crew.oar;
        file::ExportSession {
            name: None,
            data: PathBuf::from(data_file),
            format: DataFormat::PowerLineExport,
            piece: None,
            sample_rate_hz: None,
            units: None,
            boat: Some(file::ExportBoat {
                mass_kg: Some(self.crew.boat.mass_kg),
                length_m: Some(self.crew.boat.length_m),
                ..file::ExportBoat::default()
            }),
            oar: Some(file::Oar {
                mass_kg: Some(o.mass_kg),
                length_m: None,
                handle_center_m: Some(o.handle_center_m),
                blade_center_m: Some(o.blade_center_m),
            }),
            rowers: Some(
                self.crew
                    .rowers
                    .iter()
                    .map(|r| {
                        let rigging = if r.side.is_some() {
                            file::ExportRigging { spread_m: Some(r.rigging.span_m), ..file::ExportRigging::default() }
                        } else {
                            file::ExportRigging { span_m: Some(r.rigging.span_m), ..file::ExportRigging::default() }
                        };
                        file::ExportRower { seat: r.seat.number(), name: None, mass_kg: None, side: None, rigging: Some(rigging) }
                    })
                    .collect(),
            ),
            model: Some(file::Model {
                rower_boat_fraction: Some(self.constants.rower_boat_fraction),
                added_mass_fraction: Some(self.constants.added_mass_fraction),
                drag_c1: Some(self.constants.drag_c1),
                ..file::Model::default()
            }),
            window_s: None,
            gaps: None,
        }
    }
}

/// The pieces (`Piece`) and the GPS at 1 Hz over the whole recording
/// (`Aperiodic 0x8013`, skipped by readers of the model's data).
fn write_piece_sections(w: &mut PowerLineExportWriter, pieces: &[TwinPiece]) {
    w.section(&["Piece"]);
    w.row(&["Start", "End", "#", "Duration", "Distance", "Rating", "Pace", "comment", "Wind", "Stream", "Validated"]);
    for (k, piece) in pieces.iter().enumerate() {
        w.row(&[
            format!("{}", (piece.start_s * 1e3).round() as i64),
            format!("{}", (piece.end_s * 1e3).round() as i64),
            format!("piece {} at {} str/min", k + 1, piece.rate_spm),
            clock(piece.end_s - piece.start_s),
            format!("{:.6}", piece.distance_m()),
            format!("{:.1}", piece.rate_spm),
            clock(500.0 / piece.mean_speed_mps),
        ]);
    }

    // GPS at 1 Hz over the whole recording (skipped by readers of the model's data).
    w.section(&["Aperiodic", "0x8013"]);
    w.row(&["Time", "Lat", "Lon", "Speed"]);
    let mut distance = 0.0;
    let mut second = 0;
    for piece in pieces {
        while (second as f64) <= piece.end_s {
            let t = second as f64;
            if t >= piece.start_s {
                w.row(&[
                    format!("{}", second * 1000),
                    format!("{:.6}", 52.0 + distance / 111_320.0),
                    "4.360000".to_owned(),
                    format!("{:.2}", piece.mean_speed_mps),
                ]);
                distance += piece.mean_speed_mps;
            }
            second += 1;
        }
    }
}

/// The comment that opens the export's small manifest.
const EXPORT_MANIFEST_HEADER: &str = "// Synthetic twin written by `rowdyn synth --format powerline-export`. Crew names,\n\
// weights and sides, the boat class, oar length and inboard, the pieces and their\n\
// mean speed come from the export; this manifest gives only what it lacks.\n";

/// Writes the export manifest as RON, opened by its comment.
fn write_export_manifest(path: &Path, manifest: &file::ExportSession) -> Result<(), TwinError> {
    let ron = file::to_ron(manifest).map_err(|e| TwinError::Write { path: path.to_owned(), source: std::io::Error::other(e) })?;
    write_file(path, format!("{EXPORT_MANIFEST_HEADER}{ron}\n").as_bytes())
}

/// `mm:ss.s` (or `h:mm:ss.s`).
fn clock(seconds: f64) -> String {
    let tenths = (seconds * 10.0).round() as i64;
    let (h, rest) = (tenths / 36_000, tenths % 36_000);
    let (m, t) = (rest / 600, rest % 600);
    if h > 0 {
        format!("{h}:{m:02}:{:02}.{}", t / 10, t % 10)
    } else {
        format!("{m:02}:{:02}.{}", t / 10, t % 10)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clock_times_read_back() {
        assert_eq!(clock(152.04), "02:32.0");
        assert_eq!(clock(90.06), "01:30.1");
        assert_eq!(clock(3752.0), "1:02:32.0");
    }
}
