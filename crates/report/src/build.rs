//! The whole report of one session: what `rowdyn report` writes.

use std::path::Path;

use rowdyn::calibration::{BootstrapSettings, Calibration, CalibrationSettings};
use rowdyn::dynamics::{AnalysisOptions, CoachSettings, FootCorrection, Variant};
use rowdyn::rigging::Mode;
use rowdyn::{PreparedSweep, Session};

use crate::analysis::{blade_section, calibration_section, crew_table, methods_tables};
use crate::crew::{matching_section, stroke_section, synchrony_section, technique_section};
use crate::figures::{session_figures, Calibrated, Figure};
use crate::{Report, ReportError, Section};

/// The report of `session`: its analysis by every method with figures,
/// the blades, the foot-force calibration with `resamples` bootstrap
/// resamples (when there are foot forces), every stroke, the crew's
/// synchrony and technique, for an export its sources and rowdyn vs
/// PowerLine, the coach's table measured by `coach`, and with `sweep` a
/// rigging section of that sweep file.
///
/// # Errors
/// The session cannot be modelled or calibrated, or the sweep file prepared.
pub fn session_report(session: &Session, sweep: Option<&Path>, resamples: usize, coach: &CoachSettings) -> Result<Report, ReportError> {
    let model = session.model()?;
    let report = session.analyse(&AnalysisOptions { coach: *coach, ..AnalysisOptions::default() })?;
    let analysis = &report.analysis;
    let calibration = if model.stroke.has_all_foot_forces() {
        let boot = BootstrapSettings { resamples, ..BootstrapSettings::default() };
        Some(session.calibrate(&CalibrationSettings::default(), Some(&boot))?)
    } else {
        None
    };
    let evaluation = match &calibration {
        Some(c) => Some(model.evaluate(&c.correction(), Variant::Measured).map_err(rowdyn::Error::from)?),
        None => None,
    };
    let calibrated = evaluation.as_ref().map(|e| Calibrated { evaluation: e, label: "calibrated" });
    let mut figures = session_figures(model, analysis, calibrated.as_ref());
    let take = |figures: &mut Vec<Figure>, prefix: &str| -> Vec<Figure> {
        let (hit, rest): (Vec<Figure>, Vec<Figure>) = std::mem::take(figures).into_iter().partition(|f| f.name.starts_with(prefix));
        *figures = rest;
        hit
    };
    let stroke_figures = [take(&mut figures, "gate-"), take(&mut figures, "signature")].concat();
    let s = &analysis.strokes;
    let intro = [
        format!(
            "{} strokes detected, {} kept, {} dropped by the duration filter · {:.1} str/min · period {:.3} s · reference rower: seat {}.",
            s.detected, s.kept, s.dropped, s.rate_spm, s.period_s, s.reference_seat
        ),
        format!("Mean boat speed {:.3} m/s (v_avg {:.3} m/s, {:?}).", analysis.mean_speed_mps, analysis.v_avg_mps, analysis.v_avg_source),
    ];
    let intro: Vec<String> = intro.into_iter().chain(analysis.notes.iter().map(|n| format!("Note: {n}."))).collect();
    let mut sections = vec![
        Section { title: "Crew".to_owned(), tables: vec![crew_table(model)], ..Section::default() },
        Section {
            title: "The averaged stroke".to_owned(),
            text: vec![
                "Gate force and angle averaged over the kept strokes (bands: ±1 SD), and each rower's force–angle signature.".to_owned()
            ],
            figures: stroke_figures,
            ..Section::default()
        },
        Section {
            title: "Boat and rowers, every method".to_owned(),
            text: vec![
                "The model's boat acceleration by each method against the measured one, and each rower's motion relative to the boat. \
                 A large return error of the forces method points at a foot-force sensor error. Skill = 1 − RMSE/SD of the measured \
                 stroke: 1 is perfect, 0 no better than predicting a constant, below 0 worse than that."
                    .to_owned(),
                "Without foot-stretcher or seat sensors two methods remain: crew, the system equation solved for the crew's total \
                 motion from the measured boat acceleration (its return error checks the data: drag, v_avg, masses, accelerometer), \
                 split into rowers by their handle paths; and kinematic, each rower's centre of mass as a function of her handle path \
                 fitted to the boat by bounded least squares, its skill cross-validated on every other stroke."
                    .to_owned(),
            ],
            tables: methods_tables(&report, model),
            figures,
        },
    ];
    if let Some(extras) = &report.export {
        sections.splice(1..1, crate::export::export_sections(extras));
    }
    if let Some(table) = rowdyn::assumed_table(session.assumed()) {
        let text = vec!["The recording does not carry these values: every number below rests on them.".to_owned()];
        sections.insert(1, Section { title: "Assumed values".to_owned(), text, tables: vec![table], ..Section::default() });
    }
    sections.push(blade_section(&report.blade));
    // Crew technique, with the calibrated foot forces where there are any.
    let correction = calibration.as_ref().map_or_else(|| FootCorrection::identity(&model.crew), Calibration::correction);
    let strokes = rowdyn::stroke_by_stroke(model, &correction)?;
    sections.push(crate::crew::coach_section(&report));
    sections.push(stroke_section(&strokes, calibration.is_some()));
    sections.push(synchrony_section(&report));
    sections.push(matching_section(analysis));
    sections.push(match rowdyn::technique(model, &correction, Mode::PeriodicDrag) {
        Ok(what) => technique_section(&what, model, calibration.is_some()),
        Err(e) => Section::text("Technique what-ifs", vec![format!("Not possible: {e}")]),
    });
    sections.push(match &calibration {
        Some(c) => calibration_section(model, c),
        None => Section::text(
            "Foot-force calibration",
            vec!["Nothing to calibrate: the recording has no foot-stretcher force for every rower (a boat with gate sensors only). \
                 The forces, system and F_foots methods are skipped for that reason (see the tables above); the crew's motion comes \
                 from the boat instead (crew method), and a rigging sweep takes its baseline from it."
                .to_owned()],
        ),
    });
    if let Some(sweep) = sweep {
        sections.push(crate::rigging::rigging_section(&PreparedSweep::load(sweep)?)?);
    }
    Ok(Report { title: format!("rowdyn report: {}", session.name()), intro, sections })
}
