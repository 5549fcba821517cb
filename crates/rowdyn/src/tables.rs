//! The tables of an analysis and of an export, as the terminal and the
//! report both show them.

use rowdyn_dynamics::{Analysis, BoatAccelResult, LoggerComparison, MetricDifference, RowerMotionResult};
use rowdyn_session::{ExportSources, Source};
use rowdyn_signal::{MarkerStyle, SectionStatus};

use crate::table::{Cell, Column, Table};
use crate::{AnalysisReport, ExportExtras};

/// The boat-acceleration methods, as (ident, symbol, detail) and their result.
fn boat_methods(a: &Analysis) -> [(Cell, &BoatAccelResult); 4] {
    let method = |ident, symbol, detail| Cell::Method { ident, symbol, detail };
    [
        (method("f_foots", "F_foots", " (m_hull*)"), &a.boat_accel.f_foots),
        (method("f_foots", "F_foots", " (thesis m_b*)"), &a.boat_accel.f_foots_thesis_mass),
        (method("m_sys", "m_sys", ""), &a.boat_accel.m_sys),
        (method("m_sys", "m_sys", " (kinematic)"), &a.boat_accel.m_sys_kinematic),
    ]
}

/// The rower-motion methods in the order the thesis lists them.
pub(crate) fn rower_methods(a: &Analysis) -> [(&'static str, &RowerMotionResult); 6] {
    let m = &a.rower_motion;
    [("forces", &m.forces), ("system", &m.system), ("handle", &m.handle), ("seat", &m.seat), ("crew", &m.crew), ("kinematic", &m.kinematic)]
}

impl AnalysisReport {
    /// Thesis tables 6.1/6.2's boat side: every boat-acceleration method's
    /// RMSE against the measured boat and its skill; a method that cannot
    /// run says why (`note`), `m_sys` which rower motion fed it.
    pub fn boat_methods_table(&self) -> Table {
        let a = &self.analysis;
        let rows = boat_methods(a)
            .into_iter()
            .map(|(method, r)| {
                let note = match (&r.skipped, r.rower_motion) {
                    (Some(reason), _) => Cell::Skipped(reason.clone()),
                    (None, Some(m)) => Cell::text(format!("rower motion: {m}")),
                    _ => Cell::Empty,
                };
                vec![method, Cell::number(r.rmse_mps2, 3), Cell::Skill(r.skill), note]
            })
            .collect();
        Table::new(
            "boat-methods",
            format!(
                "Boat acceleration: RMSE against the measured boat and skill = 1 − RMSE/SD (SD of the measured stroke {:.3} m/s²; 0 is no better than a constant)",
                a.measured_accel_sd_mps2
            ),
            vec![Column::new("method"), Column::with_unit("RMSE", "m/s²"), Column::new("skill"), Column::new("note")],
            rows,
        )
    }

    /// The rower side: each method's return error per rower (a rower must
    /// end where she started) and the `m_sys` boat acceleration it drives.
    /// A method that cannot run has its reason in the first rower's cell.
    pub fn rower_methods_table(&self) -> Table {
        let mut columns = vec![Column::new("method")];
        columns.extend(self.seats.iter().map(|s| Column::with_unit(format!("return error seat {s}"), "cm")));
        columns.push(Column::with_unit("m_sys RMSE", "m/s²"));
        columns.push(Column::new("m_sys skill"));
        let rows = rower_methods(&self.analysis)
            .into_iter()
            .map(|(name, r)| {
                let mut row = vec![Cell::Method { ident: name, symbol: name, detail: "" }];
                match &r.return_error_m {
                    Some(errors) => row.extend(errors.iter().map(|e| Cell::number(e * 100.0, 1))),
                    None => {
                        row.push(Cell::Skipped(r.skipped.clone().unwrap_or_default()));
                        row.extend(self.seats.iter().skip(1).map(|_| Cell::number(None, 1)));
                    }
                }
                row.push(Cell::number(r.m_sys_rmse_mps2, 3));
                // The crew's motion is solved from the boat: its m_sys fit says nothing.
                row.push(if name == "crew" { Cell::Dash("by construction") } else { Cell::Skill(r.m_sys_skill) });
                row
            })
            .collect();
        Table::new("rower-methods", "Rower motion: return error (a rower must end where she started)", columns, rows)
    }

    /// Each seat's timing relative to the stroke seat, mean ± SD over the strokes.
    pub fn synchrony_table(&self) -> Table {
        let sync = &self.analysis.synchrony;
        let reference = sync.first().map_or_else(String::new, |s| s.relative_to_seat.to_string());
        let rows = sync
            .iter()
            .map(|s| {
                let skipped = (s.skipped > 0).then(|| format!("{} skipped", s.skipped));
                vec![
                    Cell::text(s.seat.to_string()),
                    Cell::spread(s.catch_ms, 1.0, 1),
                    Cell::spread(s.finish_ms, 1.0, 1),
                    Cell::spread(s.peak_force_ms, 1.0, 1),
                    Cell::spread(s.force_70_ms, 1.0, 1),
                    Cell::spread(s.rise_to_70_ms, 1.0, 0),
                    Cell::spread(s.angle_at_peak_rad, 180.0 / std::f64::consts::PI, 1),
                    Cell::Count { value: s.strokes, note: skipped },
                ]
            })
            .collect();
        let ms = |label: &str| Column::with_unit(label, "ms");
        Table::new(
            "synchrony",
            format!("Timing relative to the stroke seat {reference} (mean ± SD over the strokes; + = later)"),
            vec![
                Column::new("seat"),
                ms("catch"),
                ms("finish"),
                ms("peak force"),
                ms("70 % of peak"),
                ms("catch → 70 %"),
                Column::with_unit("angle at peak", "°"),
                Column::new("strokes"),
            ],
            rows,
        )
    }
}

fn source(s: Source) -> &'static str {
    match s {
        Source::File => "file",
        Source::Manifest => "manifest",
        Source::Default => "default",
    }
}

/// How an export marks its sections.
pub fn marker_name(m: MarkerStyle) -> &'static str {
    match m {
        MarkerStyle::Equals => "`=====`",
        MarkerStyle::Spreadsheet => "`#ERROR!`",
        MarkerStyle::Mixed => "mixed",
    }
}

/// A section's status in words.
pub fn section_status(s: SectionStatus) -> &'static str {
    match s {
        SectionStatus::Read => "read",
        SectionStatus::Skipped => "skipped",
        SectionStatus::Malformed => "malformed",
    }
}

fn sources_rows(s: &ExportSources) -> Vec<Vec<Cell>> {
    let row = |name: &str, value: String, from: Source| vec![Cell::text(name), Cell::text(value), Cell::text(source(from))];
    let mut rows = vec![
        row("boat class", s.class.value.clone(), s.class.source),
        row("boat mass (kg)", s.boat_mass_kg.value.to_string(), s.boat_mass_kg.source),
        row("hull length (m)", s.boat_length_m.value.to_string(), s.boat_length_m.source),
        row("cox (kg)", s.cox_kg.value.to_string(), s.cox_kg.source),
        row("oar mass (kg)", s.oar_mass_kg.value.to_string(), s.oar_mass_kg.source),
        row(
            "oar handle / blade centre (m)",
            format!("{} / {}", s.oar_handle_center_m.value, s.oar_blade_center_m.value),
            s.oar_handle_center_m.source,
        ),
    ];
    for r in &s.rowers {
        let side = r.side.as_ref().map(|x| format!(", {:?} ({})", x.value, source(x.source))).unwrap_or_default();
        let value = format!(
            "{} ({}), {} kg ({}){side}, inboard {} m ({}), {} {} m ({}), oar {} m ({})",
            r.name.value,
            source(r.name.source),
            r.mass_kg.value,
            source(r.mass_kg.source),
            r.inboard_m.value,
            source(r.inboard_m.source),
            if r.side.is_some() { "spread" } else { "span" },
            r.span_m.value,
            source(r.span_m.source),
            r.oar_length_m.value,
            source(r.oar_length_m.source)
        );
        rows.push(vec![Cell::text(format!("seat {}", r.seat)), Cell::text(value), Cell::Empty]);
    }
    if let Some(w) = &s.window_s {
        let piece = s.piece.map(|p| format!(" (piece {p})")).unwrap_or_default();
        rows.push(row("window (s)", format!("{:.3} – {:.3}{piece}", w.value.0, w.value.1), w.source));
    }
    rows.push(row("v_avg (m/s)", format!("{:.4}", s.v_avg_mps.value), s.v_avg_mps.source));
    rows
}

fn difference(d: Option<MetricDifference>, decimals: usize, scale: f64) -> [Cell; 2] {
    [Cell::signed(d.map(|d| d.mean_difference * scale), decimals), Cell::number(d.map(|d| d.max_abs_difference * scale), decimals)]
}

impl ExportExtras {
    /// Where each value of the session came from: the file, the manifest or a class default.
    pub fn sources_table(&self) -> Table {
        Table::new(
            "export-sources",
            "Where each value came from",
            vec![Column::new("value"), Column::new(""), Column::new("source")],
            sources_rows(&self.sources),
        )
    }

    /// The export's sections, read, skipped or malformed.
    pub fn sections_table(&self) -> Table {
        let x = &self.export;
        let rows = x
            .sections
            .iter()
            .map(|s| {
                vec![
                    Cell::text(s.name.clone()),
                    Cell::text(s.line.to_string()),
                    Cell::text(s.rows.to_string()),
                    Cell::text(section_status(s.status)),
                    Cell::text(s.note.clone().unwrap_or_default()),
                ]
            })
            .collect();
        Table::new(
            "export-sections",
            format!("Sections of {} ({} markers)", x.file.display(), marker_name(x.markers)),
            ["section", "line", "rows", "status", "note"].into_iter().map(Column::new).collect(),
            rows,
        )
    }
}

/// rowdyn vs PowerLine per gate: the mean and largest difference of each
/// metric (rowdyn − PowerLine), and the powers side by side.
pub fn comparison_table(c: &LoggerComparison) -> Table {
    let rows = c
        .gates
        .iter()
        .map(|g| {
            let power = c.rowers.iter().find(|r| r.seat == g.seat);
            let p = power
                .and_then(|r| r.power_w)
                .map_or(Cell::number(None, 0), |p| Cell::text(format!("{:.0} / {:.0}", p.rowdyn_mean, p.logger_mean)));
            let mut row = vec![Cell::text(format!("{} {}", g.seat, g.side.tag()))];
            row.extend(difference(g.catch_angle_deg, 2, 1.0));
            row.extend(difference(g.finish_angle_deg, 2, 1.0));
            row.extend(difference(g.drive_time_s, 0, 1e3));
            row.push(p);
            row.push(Cell::signed(power.and_then(|r| r.power_relative).map(|r| r * 100.0), 1));
            row
        })
        .collect();
    Table::new(
        "rowdyn-vs-powerline",
        "rowdyn vs PowerLine per gate",
        vec![
            Column::new("gate"),
            Column::with_unit("catch Δ mean", "°"),
            Column::with_unit("catch |Δ| max", "°"),
            Column::with_unit("finish Δ mean", "°"),
            Column::with_unit("finish |Δ| max", "°"),
            Column::with_unit("drive Δ mean", "ms"),
            Column::with_unit("drive |Δ| max", "ms"),
            Column::with_unit("power rowdyn / PowerLine", "W"),
            Column::with_unit("power Δ", "%"),
        ],
        rows,
    )
}

/// Every value a session assumed rather than read (docs/cli.md, "Assumed
/// values"): the manifest field that would give it, the value taken and why;
/// `None` when nothing was assumed.
pub fn assumed_table(assumed: &[crate::Assumed]) -> Option<Table> {
    if assumed.is_empty() {
        return None;
    }
    let columns = vec![Column::new("field"), Column::new("value"), Column::new("why")];
    let rows = assumed.iter().map(|a| vec![Cell::text(a.field.clone()), Cell::text(a.value.clone()), Cell::text(a.why.clone())]).collect();
    let mut table = Table::new("assumed", "Values not in the files, assumed", columns, rows);
    table.notes.push("Give them in the manifest to replace them; `rowdyn init` writes one for a trace export.".to_owned());
    Some(table)
}
