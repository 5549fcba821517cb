//! The report's crew sections: stroke by stroke, synchrony, force-curve
//! matching and technique what-ifs.

use rowdyn::dynamics::{Analysis, CrewModel, Spread, StrokeByStroke};
use rowdyn::rigging::TechniqueWhatIfs;
use rowdyn::{AnalysisReport, Cell, Column, Table};

use crate::figures::Figure;
use crate::svg::{HeatMap, Series};
use crate::Section;

/// Work per stroke and speed per stroke over the piece, each with its trend line.
pub fn stroke_section(strokes: &StrokeByStroke, calibrated: bool) -> Section {
    let t: Vec<f64> = strokes.rows.iter().map(|r| r.start_s).collect();
    let ends = |trend: Option<rowdyn::dynamics::Trend>| {
        trend.filter(|_| t.len() >= 2).map(|tr| {
            let (a, b) = (t[0], t[t.len() - 1]);
            (vec![a, b], vec![tr.at(a), tr.at(b)])
        })
    };
    let mut work = Figure::new(
        "strokes-work",
        "Handle work of each rower in every kept stroke (dots) and its least-squares trend over the piece (dashed).",
        "Handle work per stroke",
        "time of the catch (s)",
        "handle work per stroke (J)",
    );
    for (i, seat) in strokes.seats.iter().enumerate() {
        let y: Vec<f64> = strokes.rows.iter().map(|r| r.work_j[i]).collect();
        work.chart.series.push(Series::points(&format!("strokes-work-r{seat}"), &format!("seat {seat}"), t.clone(), y, i));
        if let Some((x, y)) = ends(strokes.work_trend.get(i).copied().flatten()) {
            work.chart.series.push(Series::dashed(&format!("strokes-work-r{seat}-trend"), "", x, y, i));
        }
    }
    let mut speed = Figure::new(
        "strokes-speed",
        &format!("Mean boat speed of every kept stroke (dots; from {}) and its trend over the piece (dashed).", strokes.speed_source),
        "Boat speed per stroke",
        "time of the catch (s)",
        "mean boat speed (m/s)",
    );
    speed.chart.series.push(Series::points(
        "strokes-speed-mean",
        "stroke",
        t.clone(),
        strokes.rows.iter().map(|r| r.mean_speed_mps).collect(),
        0,
    ));
    if let Some((x, y)) = ends(strokes.speed_trend) {
        speed.chart.series.push(Series::dashed("strokes-speed-trend", "trend", x, y, 6));
    }
    let per_minute = |v: Option<f64>, d: usize| Cell::signed(v.map(|s| s * 60.0), d);
    let mut rows = vec![vec![Cell::text("boat speed (m/s per min)"), per_minute(strokes.speed_trend.map(|t| t.slope_per_s), 4)]];
    for (seat, trend) in strokes.seats.iter().zip(&strokes.work_trend) {
        rows.push(vec![Cell::text(format!("handle work seat {seat} (J per min)")), per_minute(trend.map(|t| t.slope_per_s), 1)]);
    }
    let skill: Vec<f64> = strokes.rows.iter().filter_map(|r| r.skill).collect();
    let mut text = vec![format!(
        "Every kept stroke modelled on its own ({} of {} kept strokes; {} skipped, {} dropped by the duration filter){}. `rowdyn strokes` writes the table.",
        strokes.rows.len(),
        strokes.kept,
        strokes.skipped.len(),
        strokes.dropped,
        if calibrated { ", with the calibrated foot forces" } else { "" }
    )];
    if let Some(s) = Spread::of(&skill) {
        text.push(format!(
            "Skill of the m_sys model stroke by stroke (1 − RMSE/SD of the measured boat acceleration): {:.2} ± {:.2}.",
            s.mean, s.sd
        ));
    }
    Section {
        title: "Stroke by stroke".to_owned(),
        text,
        tables: vec![Table::new("stroke-trends", "Trends over the piece", vec![Column::new("quantity"), Column::new("trend")], rows)],
        figures: vec![work, speed],
    }
}

/// Each seat's timing relative to the stroke seat: table and chart.
pub fn synchrony_section(report: &AnalysisReport) -> Section {
    let sync = &report.analysis.synchrony;
    let table = report.synchrony_table();
    let mut chart = Figure::new(
        "synchrony-timing",
        "Each seat's catch, finish and peak force relative to the stroke seat's, mean ± SD over the kept strokes (+ = later).",
        "Crew timing per seat",
        "seat (1 = bow)",
        "relative to the stroke seat (ms)",
    );
    let x: Vec<f64> = sync.iter().map(|s| s.seat.number() as f64).collect();
    for (k, (name, label, pick)) in [
        ("catch", "catch", (|s: &rowdyn::dynamics::SeatSynchrony| s.catch_ms) as fn(&rowdyn::dynamics::SeatSynchrony) -> Option<Spread>),
        ("finish", "finish", |s| s.finish_ms),
        ("peak-force", "peak force", |s| s.peak_force_ms),
    ]
    .into_iter()
    .enumerate()
    {
        // Spread the three markers of a seat a little apart.
        let offset = (k as f64 - 1.0) * 0.12;
        let (mut xs, mut ys, mut sds) = (Vec::new(), Vec::new(), Vec::new());
        for (xv, s) in x.iter().zip(sync) {
            if let Some(v) = pick(s) {
                xs.push(xv + offset);
                ys.push(v.mean);
                sds.push(v.sd);
            }
        }
        chart.chart.series.push(Series::points_with_bars(&format!("synchrony-{name}"), label, xs, ys, &sds, k));
    }
    Section {
        title: "Crew synchrony".to_owned(),
        text: vec![
            "Every oar's own catch and finish (its angle's minimum and maximum, refined between samples) and its force timing over its own drive \
             (gate force perpendicular to the oar), taken against the stroke seat's in the same stroke."
                .to_owned(),
        ],
        tables: vec![table],
        figures: vec![chart],
    }
}

/// The similarity of the rowers' normalised force–angle signatures.
pub fn matching_section(analysis: &Analysis) -> Section {
    let Some(sig) = &analysis.signatures else {
        return Section::text(
            "Force-curve matching",
            vec![format!("Not possible: {}", analysis.signatures_skipped.as_deref().unwrap_or("no signatures"))],
        );
    };
    let seats: Vec<f64> = sig.seats.iter().map(|s| s.number() as f64).collect();
    let labels: Vec<String> = sig.seats.iter().map(|s| format!("seat {s}")).collect();
    let map = HeatMap {
        id: "signature-similarity".to_owned(),
        title: "RMS difference of the normalised signatures".to_owned(),
        x_label: "seat".to_owned(),
        y_label: "seat".to_owned(),
        x: seats.clone(),
        y: seats,
        values: sig.matrix.rms_difference.iter().map(|row| row.iter().map(|v| Some(*v)).collect()).collect(),
        unit: "RMS difference (mean force)".to_owned(),
        decimals: 3,
        tick_labels: Some((labels.clone(), labels)),
        marked: Vec::new(),
    };
    let figure = Figure::heat_map(
        "signature-similarity",
        "RMS difference of every pair of rowers' drive signatures, each normalised to its mean force (0 = the same shape; 0.1 = 10 % of the mean force).",
        map,
    );
    let columns: Vec<Column> =
        std::iter::once(Column::new("seat")).chain(sig.seats.iter().map(|s| Column::new(format!("seat {s}")))).collect();
    let rows = sig
        .seats
        .iter()
        .zip(&sig.matrix.correlation)
        .map(|(s, row)| std::iter::once(Cell::text(s.to_string())).chain(row.iter().map(|c| Cell::number(*c, 4))).collect())
        .collect();
    let mut text = vec![format!("Measure: {}.", sig.measure)];
    if let Some(odd) = sig.odd_one_out_seat {
        let idx = sig.seats.iter().position(|s| *s == odd).unwrap_or(0);
        text.push(format!(
            "Seat {odd} rows the shape least like the others (mean RMS difference {:.3}).",
            sig.matrix.mean_rms_difference.get(idx).copied().unwrap_or(f64::NAN)
        ));
    }
    text.push("`rowdyn match A.ron B.ron …` compares rowers across sessions and lists the closest line-ups.".to_owned());
    Section {
        title: "Force-curve matching".to_owned(),
        text,
        tables: vec![Table::new("signature-correlation", "Correlation of the signatures", columns, rows)],
        figures: vec![figure],
    }
}

/// What each rower would gain by being in time, and by rowing the crew's mean shape.
pub fn technique_section(what: &TechniqueWhatIfs, model: &CrewModel, calibrated: bool) -> Section {
    let mut columns = vec![Column::new("what-if"), Column::with_unit("speed gain", "mm/s"), Column::with_unit("mean speed", "m/s")];
    columns.extend(model.crew.seats().iter().map(|s| Column::with_unit(format!("work seat {s}"), "J")));
    let rows = what
        .rows
        .iter()
        .map(|r| {
            let name = if r.catch_shift_ms.is_empty() {
                r.name.clone()
            } else {
                let shifts: Vec<String> = r.catch_shift_ms.iter().map(|(s, ms)| format!("seat {s} {ms:+.1} ms")).collect();
                format!("{} ({})", r.name, shifts.join(", "))
            };
            let mut row = vec![
                Cell::text(name),
                Cell::signed(r.speed_gain_mps.map(|g| g * 1000.0), 3),
                r.mean_speed_mps
                    .map_or_else(|| Cell::text(format!("infeasible: {}", r.reason.as_deref().unwrap_or(""))), |v| Cell::number(v, 4)),
            ];
            match &r.work_j {
                Some(w) => row.extend(w.iter().map(|w| Cell::number(*w, 0))),
                None => row.extend(model.crew.seats().iter().map(|_| Cell::number(None, 0))),
            }
            row
        })
        .collect();
    Section {
        title: "Technique what-ifs".to_owned(),
        text: vec![
            format!(
                "Through the rigging model in mode {} (drag from the predicted speed, periodic steady state){}: each rower's whole stroke moved \
                 in time so her catch meets the stroke seat's (CatchShift, her work kept), and each rower rowing the crew's mean force-curve \
                 shape at her own work. Baseline {:.4} m/s.",
                what.mode.name(),
                if calibrated { ", calibrated foot forces" } else { "" },
                what.baseline_mean_speed_mps
            ),
            "In a surge-only model the crew's impulse fixes the mean drag, so timing changes only the speed's fluctuation over the stroke \
             (v̄² = F̄/C1 − var v): being in time is worth hundredths of a mm/s here, and the synthetic twins' own physics agrees. Synchrony's \
             other effects — yaw and roll, and the blade's slip (docs/model.md §8) — are outside this mode."
                .to_owned(),
        ],
        tables: vec![Table::new("technique", "Technique what-ifs", columns, rows)],
        figures: Vec::new(),
    }
}

/// The coach's table (docs/model.md §3.1): the tables the terminal prints.
pub fn coach_section(report: &AnalysisReport) -> Section {
    let mut text =
        vec!["Per seat, as PowerLine and BioRow show it, mean ± SD over the kept strokes: catch and finish angle, total arc, the \
         slips (from the catch until the gate force first reaches the threshold, and from where it last falls below it until \
         the finish), effective arc, drive time, rhythm (drive time over the stroke period), peak gate force and the angle at \
         it, mean drive force, work and mean power. Every gate is measured on its own stroke."
            .to_owned()];
    if let Some(why) = &report.coach_skipped {
        text.push(format!("Not possible: {why}"));
    }
    Section { title: "The coach's table".to_owned(), text, tables: report.coach_tables(), ..Section::default() }
}
