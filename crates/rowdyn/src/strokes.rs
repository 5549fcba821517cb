//! `strokes`: every kept stroke evaluated on its own, of the session or of
//! each steady segment of its whole recording.

use rowdyn_calibration::CalibrationSettings;
use rowdyn_dynamics::{CoachSettings, CoachTable, CrewModel, FootCorrection, StrokeByStroke};
use serde::Serialize;

use crate::{Error, Session};

/// `rowdyn strokes --json` of one piece of rowing.
#[derive(Debug, Clone, Serialize)]
pub struct StrokesReport {
    /// The session's name.
    pub session: String,
    /// Whether the foot forces were calibrated first.
    pub calibrated: bool,
    /// One row per stroke.
    #[serde(flatten)]
    pub strokes: StrokeByStroke,
    /// The coach's table (docs/model.md §3.1), every kept stroke and the
    /// mean over them; `None` when the recording cannot give it.
    pub coach: Option<CoachTable>,
    /// Why the recording gives no coach's table.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coach_skipped: Option<String>,
    /// Every value the session assumed rather than read, once (docs/cli.md,
    /// "Assumed values").
    pub assumed: Vec<crate::Assumed>,
}

/// One steady segment's strokes.
#[derive(Debug, Clone, Serialize)]
pub struct SegmentStrokes {
    /// 1-based number.
    pub segment: usize,
    /// Start on the recording's time axis (s).
    pub start_s: f64,
    /// End (s).
    pub end_s: f64,
    /// Stroke rate (strokes/min).
    pub rate_spm: f64,
    /// Its strokes.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub strokes: Option<StrokeByStroke>,
    /// The coach's table of its strokes.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coach: Option<CoachTable>,
    /// Why the segment gives no coach's table.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coach_skipped: Option<String>,
    /// Why it could not be evaluated.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub skipped: Option<String>,
}

/// `rowdyn strokes --segments --json`.
#[derive(Debug, Clone, Serialize)]
pub struct SegmentedStrokes {
    /// The session's name.
    pub session: String,
    /// Whether each segment was calibrated first.
    pub calibrated: bool,
    /// Every steady segment.
    pub segments: Vec<SegmentStrokes>,
    /// Every value the session assumed rather than read, once.
    pub assumed: Vec<crate::Assumed>,
}

impl Session {
    /// Every kept stroke evaluated on its own (`rowdyn strokes`), as measured
    /// or (`calibrate`) with the foot forces calibrated first, and the
    /// coach's table of the same strokes measured by `coach`.
    ///
    /// # Errors
    /// The model cannot be built, the calibration fails, or the slip
    /// threshold is not a force above 0.
    pub fn strokes(&self, calibrate: bool, coach: &CoachSettings) -> Result<StrokesReport, Error> {
        let model = self.model()?;
        let strokes = crate::stroke_by_stroke(model, &self.correction_for(model, calibrate)?)?;
        let (coach, coach_skipped) = split(crate::coach::coach(model, coach)?);
        Ok(StrokesReport {
            session: self.name().to_owned(),
            calibrated: calibrate,
            strokes,
            coach,
            coach_skipped,
            assumed: self.assumed().to_vec(),
        })
    }

    /// [`Session::strokes`] of every steady segment of the whole recording,
    /// each calibrated on its own. Open the session with
    /// [`crate::OpenOptions::whole_recording`].
    ///
    /// # Errors
    /// The recording cannot be split, or has no steady segment; the slip
    /// threshold is not a force above 0.
    pub fn segment_strokes(&self, calibrate: bool, coach: &CoachSettings) -> Result<SegmentedStrokes, Error> {
        coach.slip_threshold(&self.crew().boat.class)?;
        let (strokes, steady) = self.steady_segments()?;
        let mut fault: Option<String> = None;
        let segments: Vec<SegmentStrokes> = steady
            .into_iter()
            .enumerate()
            .map(|(k, segment)| {
                if let (None, Err(e @ rowdyn_dynamics::DynamicsError::SensorFault { .. })) = (&fault, &segment.model) {
                    fault = Some(e.to_string());
                }
                let result = segment.model.map_err(Error::from).and_then(|model| {
                    let strokes = crate::stroke_by_stroke(&model, &self.correction_for(&model, calibrate)?)?;
                    Ok((strokes, crate::coach::coach(&model, coach)?))
                });
                let (strokes, skipped, (coach, coach_skipped)) = match result {
                    Ok((s, c)) => (Some(s), None, split(c)),
                    Err(e) => (None, Some(crate::error::chain(&e)), (None, None)),
                };
                SegmentStrokes {
                    segment: k + 1,
                    start_s: segment.start_s,
                    end_s: segment.end_s,
                    rate_spm: segment.rate_spm,
                    strokes,
                    coach,
                    coach_skipped,
                    skipped,
                }
            })
            .collect();
        if segments.is_empty() {
            return Err(Error::Segments {
                path: self.path().to_owned(),
                problem: format!("no steady segment found in {} strokes", strokes.detected()),
            });
        }
        if let Some(reason) = fault.filter(|_| segments.iter().all(|s| s.strokes.is_none())) {
            // Every segment refused and a sensor fault among the reasons (one over the whole recording, docs/model.md
            // §2.10): an error naming it, not a table of skips that exits 0.
            return Err(Error::Segments {
                path: self.path().to_owned(),
                problem: format!("none of the {} steady segments could be analysed: {reason}", segments.len()),
            });
        }
        Ok(SegmentedStrokes { session: self.name().to_owned(), calibrated: calibrate, segments, assumed: self.assumed().to_vec() })
    }

    /// The identity, or the balanced calibration of `model` of this session.
    fn correction_for(&self, model: &CrewModel, calibrate: bool) -> Result<FootCorrection, Error> {
        if !calibrate {
            return Ok(FootCorrection::identity(&model.crew));
        }
        Ok(crate::calibrate_session(self.loaded(), model, &CalibrationSettings::default(), None)?.correction())
    }
}

/// A coach's table or why there is none, as the two fields of a report.
fn split(coach: Result<CoachTable, String>) -> (Option<CoachTable>, Option<String>) {
    match coach {
        Ok(table) => (Some(table), None),
        Err(why) => (None, Some(why)),
    }
}
