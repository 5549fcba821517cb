//! `analyze`: every method on a session's averaged stroke, its blade fit and,
//! for an export, what the export adds; and the same per steady segment or
//! per piece of a whole recording (docs/cli.md `analyze --segments`).

use rowdyn_dynamics::{
    AccelBias, Analysis, AnalysisOptions, BoatAccelResult, CoachSettings, CoachTable, CrewGates, CrewModel, CrewStroke, Provenance,
};
use rowdyn_signal::SteadySettings;
use serde::Serialize;

use crate::{blade_section, coach_tables, export_extras, BladeSection, Error, ExportExtras, Session, Table};

/// `rowdyn analyze --json`: the analysis, the blade fit (docs/model.md §8)
/// and, for a PowerLine CSV export, its sources, sections and pieces.
#[derive(Debug, Clone, Serialize)]
pub struct AnalysisReport {
    /// Every method and its quality measures.
    #[serde(flatten)]
    pub analysis: Analysis,
    /// The blade fit.
    pub blade: BladeSection,
    /// Every value the session assumed, once (docs/cli.md, "Assumed values").
    pub assumed: Vec<crate::Assumed>,
    /// The coach's per-seat table over the kept strokes (docs/model.md
    /// §3.1) and how it was measured; `None` when the recording cannot give it.
    #[serde(serialize_with = "crate::coach::summary_only")]
    pub coach: Option<CoachTable>,
    /// Why the recording gives no coach's table.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coach_skipped: Option<String>,
    /// What an export adds.
    #[serde(flatten)]
    pub export: Option<ExportExtras>,
    /// The crew's seats, bow first.
    #[serde(skip)]
    pub seats: Vec<rowdyn_dynamics::Seat>,
}

impl AnalysisReport {
    fn of(
        analysis: Analysis,
        model: &CrewModel,
        export: Option<ExportExtras>,
        assumed: &[crate::Assumed],
        coach: &CoachSettings,
    ) -> Result<AnalysisReport, Error> {
        let gates = CrewGates::of(&model.stroke, &model.crew);
        AnalysisReport::assemble(analysis, Sections::of(model, &gates, coach), model, export, assumed)
    }

    /// The report of `analysis` and its `sections`, both of `model`.
    fn assemble(
        analysis: Analysis,
        sections: Sections,
        model: &CrewModel,
        export: Option<ExportExtras>,
        assumed: &[crate::Assumed],
    ) -> Result<AnalysisReport, Error> {
        let (coach, coach_skipped) = match sections.coach? {
            Ok(table) => (Some(table), None),
            Err(why) => (None, Some(why)),
        };
        Ok(AnalysisReport {
            analysis,
            blade: sections.blade,
            assumed: assumed.to_vec(),
            coach,
            coach_skipped,
            export,
            seats: model.crew.seats(),
        })
    }

    /// The coach's table over the kept strokes as tables of at most
    /// [`crate::COACH_SEATS_PER_TABLE`] seats (none without the table).
    pub fn coach_tables(&self) -> Vec<Table> {
        self.coach.as_ref().map(coach_tables).unwrap_or_default()
    }
}

/// The sections of a report that do not need the analysis: the blade fit
/// and the coach's table.
struct Sections {
    blade: BladeSection,
    coach: Result<Result<CoachTable, String>, Error>,
}

impl Sections {
    /// Both sections of `model`, each on its own core when there is one
    /// (independent computations: the same numbers in any order).
    fn of(model: &CrewModel, gates: &CrewGates, coach: &CoachSettings) -> Sections {
        let (blade, coach) = rayon::join(|| blade_section(model), || crate::coach::coach_of(model, gates, coach));
        Sections { blade, coach }
    }
}

/// One steady segment's (or piece's) row (docs/cli.md, `analyze --segments --json`).
#[derive(Debug, Clone, Serialize)]
pub struct SegmentRow {
    /// The export's piece this segment is.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub piece: Option<usize>,
    /// Start on the recording's time axis (s).
    pub start_s: f64,
    /// End (s).
    pub end_s: f64,
    /// Strokes in it.
    pub strokes: usize,
    /// Stroke rate (strokes/min).
    pub rate_spm: f64,
    /// Mean boat speed (m/s).
    pub mean_speed_mps: Option<f64>,
    /// Where `v_avg` came from.
    pub v_avg_source: Option<Provenance>,
    /// The boat-acceleration methods on this segment.
    pub boat_accel: Option<SegmentAccel>,
    /// The accelerometer bias on this segment.
    pub accel_bias: Option<AccelBias>,
    /// Why it could not be analysed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub skipped: Option<String>,
}

/// A segment's boat-acceleration methods.
#[derive(Debug, Clone, Serialize)]
pub struct SegmentAccel {
    /// `m_sys`.
    pub m_sys: BoatAccelResult,
    /// `F_foots`.
    pub f_foots: BoatAccelResult,
    /// `m_sys` with the kinematic rower model.
    pub m_sys_kinematic: BoatAccelResult,
    /// Cross-validated skill of the kinematic model on this segment.
    pub kinematic_cross_validated_skill: Option<f64>,
}

impl SegmentAccel {
    fn of(analysis: &Analysis) -> SegmentAccel {
        SegmentAccel {
            m_sys: analysis.boat_accel.m_sys.clone(),
            f_foots: analysis.boat_accel.f_foots.clone(),
            m_sys_kinematic: analysis.boat_accel.m_sys_kinematic.clone(),
            kinematic_cross_validated_skill: analysis.rower_motion.kinematic.fit.as_ref().and_then(|f| f.cross_validated_skill),
        }
    }
}

/// The strokes of the whole recording.
#[derive(Debug, Clone, Serialize)]
pub struct StrokeTotals {
    /// Detected.
    pub detected: usize,
    /// Kept by the duration filter.
    pub kept: usize,
    /// Dropped.
    pub dropped: usize,
    /// Inside the segments.
    pub in_segments: usize,
}

/// `rowdyn analyze --segments --json`: the longest segment's analysis at
/// the top level, the recording's strokes, and one row per segment.
#[derive(Debug, Clone, Serialize)]
pub struct SegmentedReport {
    /// The longest segment (most strokes).
    #[serde(flatten)]
    pub longest: AnalysisReport,
    /// Strokes of the whole recording.
    pub recording_strokes: StrokeTotals,
    /// Every segment.
    pub segments: Vec<SegmentRow>,
    /// What a user should know about how the recording was split.
    #[serde(skip)]
    pub notes: Vec<String>,
}

/// One steady segment of a whole recording and its crew model (or why it has none).
pub(crate) struct SteadySegment {
    pub start_s: f64,
    pub end_s: f64,
    pub strokes: usize,
    pub rate_spm: f64,
    pub model: Result<CrewModel, rowdyn_dynamics::DynamicsError>,
}

impl Session {
    /// Every method on the session's crew model with its quality measures
    /// (`rowdyn analyze`); what loading noted comes first among the notes.
    ///
    /// # Errors
    /// [`Error::Analyse`] when the model cannot be built; [`Error::Dynamics`]
    /// when an export's per-stroke metrics cannot be computed.
    pub fn analyse(&self, options: &AnalysisOptions) -> Result<AnalysisReport, Error> {
        self.analyse_model(self.model()?, options)
    }

    /// [`Session::analyse`] of another model of this session (e.g. with
    /// another correction profile).
    ///
    /// # Errors
    /// As [`Session::analyse`].
    pub fn analyse_model(&self, model: &CrewModel, options: &AnalysisOptions) -> Result<AnalysisReport, Error> {
        // The analysis (the kinematic fit, then every method) and the
        // sections that do not need it run side by side (the machine's cores
        // share the work; each result is computed as it would be alone).
        let gates = CrewGates::of(&model.stroke, &model.crew);
        let (mut analysis, sections) =
            rayon::join(|| crate::pipeline::analyse_with(model, options, &gates), || Sections::of(model, &gates, &options.coach));
        analysis.notes.splice(0..0, self.loaded().notes.iter().cloned());
        let export = self.extras(self.loaded(), model)?;
        AnalysisReport::assemble(analysis, sections, model, export, &self.loaded().assumed)
    }

    fn extras(&self, session: &rowdyn_session::Session, model: &CrewModel) -> Result<Option<ExportExtras>, Error> {
        self.export().map(|e| export_extras(&e.export, &e.sources, session, model)).transpose()
    }

    /// The whole recording split into parts, each analysed (`rowdyn analyze
    /// --segments`): an export's pieces, else steady-pace segments
    /// (docs/model.md §2.9). Open the session with
    /// [`crate::OpenOptions::whole_recording`].
    ///
    /// # Errors
    /// [`Error::Segment`] when the recording cannot be split,
    /// [`Error::Segments`] when no part can be analysed.
    pub fn segments(&self, options: &AnalysisOptions) -> Result<SegmentedReport, Error> {
        match self.export() {
            Some(e) if !e.export.pieces.is_empty() => self.pieces(options),
            export => {
                let mut report = self.steady_report(options)?;
                if export.is_some() {
                    report
                        .notes
                        .push(format!("{}: the export has no pieces: steady-pace segments of the whole recording", self.path().display()));
                }
                Ok(report)
            }
        }
    }

    /// The whole recording's steady-pace segments, each with its crew model.
    pub(crate) fn steady_segments(&self) -> Result<(rowdyn_signal::StrokeSet, Vec<SteadySegment>), Error> {
        let session = self.loaded();
        let split = CrewStroke::segments(&session.crew, &session.recording, &Default::default(), &SteadySettings::default())
            .map_err(|source| Error::Segment { path: self.path().to_owned(), source: Box::new(source) })?;
        let time = &session.recording.time_s;
        let at = |k: usize| time.get(k).copied().unwrap_or(k as f64 * session.recording.dt_s());
        let segments = split
            .segments
            .into_iter()
            .map(|(segment, stroke)| SteadySegment {
                start_s: at(segment.start_sample),
                end_s: at(segment.end_sample),
                strokes: segment.strokes,
                rate_spm: segment.rate_spm,
                // Each segment's average goes through the whole recording's checks (energy, docs/model.md §1.1;
                // sensor faults, §2.10): a segment that fails one is skipped with the finding as its reason.
                model: stroke.and_then(|stroke| session.model_of(stroke)),
            })
            .collect();
        Ok((split.strokes, segments))
    }

    fn steady_report(&self, options: &AnalysisOptions) -> Result<SegmentedReport, Error> {
        let (strokes, segments) = self.steady_segments()?;
        let mut rows = Vec::new();
        let mut longest: Option<(usize, AnalysisReport)> = None;
        for segment in segments {
            let mut row = SegmentRow {
                piece: None,
                start_s: segment.start_s,
                end_s: segment.end_s,
                strokes: segment.strokes,
                rate_spm: segment.rate_spm,
                mean_speed_mps: None,
                v_avg_source: None,
                boat_accel: None,
                accel_bias: None,
                skipped: None,
            };
            match segment.model {
                Ok(model) => {
                    let analysis = crate::analyse(&model, options);
                    fill(&mut row, &analysis);
                    if longest.as_ref().is_none_or(|(n, _)| segment.strokes > *n) {
                        longest =
                            Some((segment.strokes, AnalysisReport::of(analysis, &model, None, &self.loaded().assumed, &options.coach)?));
                    }
                }
                Err(e) => row.skipped = Some(e.to_string()),
            }
            rows.push(row);
        }
        let in_segments = rows.iter().map(|r| r.strokes).sum();
        let steady = SteadySettings::default();
        let first_skip = rows.iter().find_map(|r| r.skipped.clone());
        let (_, longest) = longest.ok_or_else(|| Error::Segments {
            path: self.path().to_owned(),
            problem: match &first_skip {
                // Every segment found was refused (a sensor fault over the whole recording): its reason, not "none found".
                Some(reason) => format!("none of the {} steady segments could be analysed: {reason}", rows.len()),
                None => format!(
                    "no steady segment of at least {} strokes within ±{} str/min was found in {} strokes",
                    steady.min_strokes,
                    steady.tolerance_spm,
                    strokes.detected()
                ),
            },
        })?;
        Ok(SegmentedReport {
            longest,
            recording_strokes: StrokeTotals {
                detected: strokes.detected(),
                kept: strokes.kept.len(),
                dropped: strokes.dropped.len(),
                in_segments,
            },
            segments: rows,
            notes: Vec::new(),
        })
    }

    /// Every piece of an export analysed on its own.
    fn pieces(&self, options: &AnalysisOptions) -> Result<SegmentedReport, Error> {
        let Some(export) = self.export() else {
            return self.steady_report(options);
        };
        let mut rows = Vec::new();
        let mut longest: Option<(usize, Analysis, rowdyn_session::Session, CrewModel)> = None;
        let mut totals = StrokeTotals { detected: 0, kept: 0, dropped: 0, in_segments: 0 };
        for piece in &export.export.pieces {
            let session = export.piece_session(piece.number)?;
            let (start_s, end_s) = piece.window_s();
            let mut row = SegmentRow {
                piece: Some(piece.number),
                start_s,
                end_s,
                strokes: 0,
                rate_spm: piece.rating_spm.unwrap_or(f64::NAN),
                mean_speed_mps: None,
                v_avg_source: None,
                boat_accel: None,
                accel_bias: None,
                skipped: None,
            };
            match crate::model(&session) {
                Ok(model) => {
                    let analysis = crate::analyse(&model, options);
                    row.strokes = analysis.strokes.kept;
                    row.rate_spm = analysis.strokes.rate_spm;
                    fill(&mut row, &analysis);
                    totals.detected += analysis.strokes.detected;
                    totals.kept += analysis.strokes.kept;
                    totals.dropped += analysis.strokes.dropped;
                    if longest.as_ref().is_none_or(|(n, ..)| analysis.strokes.kept > *n) {
                        longest = Some((analysis.strokes.kept, analysis, session, model));
                    }
                }
                Err(e) => row.skipped = Some(e.to_string()),
            }
            if !row.rate_spm.is_finite() {
                row.rate_spm = 0.0;
            }
            rows.push(row);
        }
        totals.in_segments = totals.kept;
        let (_, analysis, session, model) = longest.ok_or_else(|| Error::Segments {
            path: self.path().to_owned(),
            problem: format!("none of the export's {} pieces could be analysed", rows.len()),
        })?;
        let export = self.extras(&session, &model)?;
        let longest = AnalysisReport::of(analysis, &model, export, &session.assumed, &options.coach)?;
        Ok(SegmentedReport { longest, recording_strokes: totals, segments: rows, notes: Vec::new() })
    }
}

fn fill(row: &mut SegmentRow, analysis: &Analysis) {
    row.mean_speed_mps = Some(analysis.mean_speed_mps);
    row.v_avg_source = Some(analysis.v_avg_source);
    row.boat_accel = Some(SegmentAccel::of(analysis));
    row.accel_bias = Some(analysis.accel_bias.clone());
}
