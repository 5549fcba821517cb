//! `analyze`: every method of the thesis on one session, with its quality
//! measures (docs/model.md §5, thesis tables 6.1/6.2; JSON keys: docs/cli.md).

use serde::Serialize;

use crate::motion::{rmse, skill, standard_deviation, stroke_mean, NEGATIVE_SKILL_NOTE};
use crate::{
    AccelBias, CrewGates, CrewModel, CrewSignatures, CrewTotal, DynamicsError, FootCorrection, HullMass, KinematicParameters,
    KinematicReport, RowerMotion, RowerMotionMethod, SeatSynchrony, Synchrony, Variant,
};

/// Options of an analysis.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct AnalysisOptions {
    /// Measured or modelled boat acceleration in the rowers' equations.
    pub variant: Variant,
    /// Foot-force correction to apply (default: none, gain 1 offset 0).
    pub correction: Option<FootCorrection>,
    /// How the coach's table of the same strokes is measured
    /// ([`crate::coach_table`]; the facade's analysis report carries it).
    pub coach: crate::CoachSettings,
    /// How the kinematic rower model is fitted where the model carries none
    /// (the facade fits it; default clarabel).
    pub kinematic_solver: crate::KinematicSolver,
}

/// The strokes found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StrokeSummary {
    /// Complete strokes detected (catches − 1).
    pub detected: usize,
    /// Strokes kept by the duration filter.
    pub kept: usize,
    /// Strokes dropped by the duration filter.
    pub dropped: usize,
    /// File-wide data-row indices of every detected catch of the reference rower.
    pub catch_indices: Vec<usize>,
    /// Stroke rate (strokes/min) of the kept strokes.
    pub rate_spm: f64,
    /// Mean kept stroke duration (s).
    pub period_s: f64,
    /// Samples per averaged stroke.
    pub samples: usize,
    /// Seat of the reference rower.
    pub reference_seat: rowdyn_signal::Seat,
}

/// A boat-acceleration method's quality.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoatAccelResult {
    /// RMSE against the measured boat acceleration (m/s²), `null` when skipped.
    pub rmse_mps2: Option<f64>,
    /// `1 − RMSE/SD(measured)`: 1 perfect, 0 no better than a constant, `null` when skipped.
    pub skill: Option<f64>,
    /// "worse than a constant" when the skill is negative.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    /// Why the method could not run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub skipped: Option<String>,
    /// For `m_sys`: which rower-motion method fed it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rower_motion: Option<&'static str>,
    /// The modelled series (not in JSON).
    #[serde(skip)]
    pub series: Option<Vec<f64>>,
}

/// A rower-motion method's quality.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowerMotionResult {
    /// Return error per rower, bow first (m), `null` when skipped.
    pub return_error_m: Option<Vec<f64>>,
    /// RMSE of the `m_sys` boat acceleration driven by this motion (m/s²).
    pub m_sys_rmse_mps2: Option<f64>,
    /// Skill of that boat acceleration, `1 − RMSE/SD(measured)`.
    pub m_sys_skill: Option<f64>,
    /// A remark on the numbers ("worse than a constant", or why an RMSE says nothing).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    /// Why the method could not run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub skipped: Option<String>,
    /// `crew` only: the crew's total motion and what its return error implies.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub crew_total: Option<CrewTotal>,
    /// `kinematic` only: the fitted parameters.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub parameters: Option<KinematicParameters>,
    /// `kinematic` only: how the fit went, its cross-validated skill.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fit: Option<KinematicReport>,
    /// Relative positions per rower, `M + 1` samples (not in JSON).
    #[serde(skip)]
    pub positions_m: Option<Vec<Vec<f64>>>,
    /// The `m_sys` boat acceleration driven by this motion (not in JSON).
    #[serde(skip)]
    pub m_sys_series: Option<Vec<f64>>,
}

/// Both boat-acceleration methods.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoatAccelResults {
    /// `F_foots` with `m_hull*` (3.20).
    pub f_foots: BoatAccelResult,
    /// `F_foots` with the thesis' `m_b*`.
    pub f_foots_thesis_mass: BoatAccelResult,
    /// `m_sys` (4.18).
    pub m_sys: BoatAccelResult,
    /// `m_sys` (4.18) with the fitted `kinematic` rower motion (for crews without
    /// foot or seat sensors the informative one; its cross-validated skill is under
    /// `rower_motion.kinematic.fit`).
    pub m_sys_kinematic: BoatAccelResult,
}

/// All rower-motion methods.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowerMotionResults {
    /// Foot and handle forces.
    pub forces: RowerMotionResult,
    /// System equation.
    pub system: RowerMotionResult,
    /// Handle kinematics.
    pub handle: RowerMotionResult,
    /// Seat position.
    pub seat: RowerMotionResult,
    /// The crew's total motion from the boat, split by handle path.
    pub crew: RowerMotionResult,
    /// The fitted kinematic rower model.
    pub kinematic: RowerMotionResult,
}

/// The result of `analyze`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Analysis {
    /// Strokes.
    pub strokes: StrokeSummary,
    /// Boat-acceleration methods.
    pub boat_accel: BoatAccelResults,
    /// Rower-motion methods.
    pub rower_motion: RowerMotionResults,
    /// Mean boat speed over the stroke (m/s), from the measurement and `v_avg`.
    pub mean_speed_mps: f64,
    /// Mean speed of the `m_sys` model integrated from the catch speed (m/s).
    pub modelled_mean_speed_mps: Option<f64>,
    /// The `v_avg` used (m/s) and where it came from.
    pub v_avg_mps: f64,
    /// `manifest`, `default` or `measured`.
    pub v_avg_source: crate::Provenance,
    /// Which mean speed the model uses, its band and the physics' estimates
    /// (docs/model.md §9); `null` for a model not built by
    /// [`crate::CrewModel::from_stroke`].
    pub speed: Option<crate::SpeedChoice>,
    /// Handle work per stroke per rower, bow first (J).
    pub handle_work_j: Vec<f64>,
    /// Peak handle power per rower (W).
    pub peak_handle_power_w: Vec<f64>,
    /// The measured/modelled variant used.
    pub variant: Variant,
    /// Each seat's catch, finish and force timing relative to the stroke
    /// seat over the kept strokes, bow first.
    pub synchrony: Vec<SeatSynchrony>,
    /// Every rower's normalised force–angle signature and how alike they are
    /// (`null` when a rower's cannot be built: see `signatures_skipped`).
    pub signatures: Option<CrewSignatures>,
    /// Why there are no signatures.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub signatures_skipped: Option<String>,
    /// SD of the measured averaged boat acceleration (m/s²), after the bias:
    /// the RMSE of the best constant, the scale of every skill.
    pub measured_accel_sd_mps2: f64,
    /// The accelerometer bias and what was removed before every RMSE.
    pub accel_bias: AccelBias,
    /// What a user should know about these numbers (an ignored speed channel,
    /// a removed bias, …), one sentence each.
    pub notes: Vec<String>,
    /// Results skipped because a number in them came out non-finite (each
    /// says so in its `skipped`, and `notes` lists them): never output.
    pub non_finite_skipped: usize,
    /// What was done to the data: gaps filled, strokes dropped and why, dead channels.
    pub data: crate::DataReport,
}

/// `skill` and its "worse than a constant" note.
fn skill_and_note(rmse_mps2: Option<f64>, sd: f64) -> (Option<f64>, Option<String>) {
    let s = rmse_mps2.and_then(|r| skill(r, sd));
    (s, s.filter(|v| *v < 0.0).map(|_| NEGATIVE_SKILL_NOTE.to_owned()))
}

impl BoatAccelResult {
    fn computed(measured: &[f64], series: Vec<f64>, sd: f64, rower_motion: Option<&'static str>) -> BoatAccelResult {
        let rmse_mps2 = rmse(measured, &series);
        let (skill, note) = skill_and_note(Some(rmse_mps2), sd);
        BoatAccelResult { rmse_mps2: Some(rmse_mps2), skill, note, skipped: None, rower_motion, series: Some(series) }
    }

    fn skipped(reason: String) -> BoatAccelResult {
        BoatAccelResult { rmse_mps2: None, skill: None, note: None, skipped: Some(reason), rower_motion: None, series: None }
    }
}

impl RowerMotionResult {
    fn computed(model: &CrewModel, motions: Vec<RowerMotion>, sd: f64) -> RowerMotionResult {
        let measured = model.measured_boat_accel();
        let m_sys = model.boat_accel_m_sys(&motions);
        let m_sys_rmse_mps2 = rmse(measured, &m_sys);
        let (m_sys_skill, note) = skill_and_note(Some(m_sys_rmse_mps2), sd);
        RowerMotionResult {
            return_error_m: Some(motions.iter().map(|m| m.return_error_m()).collect()),
            m_sys_rmse_mps2: Some(m_sys_rmse_mps2),
            m_sys_skill,
            note,
            skipped: None,
            crew_total: None,
            parameters: None,
            fit: None,
            positions_m: Some(motions.into_iter().map(|m| m.position_m).collect()),
            m_sys_series: Some(m_sys),
        }
    }

    fn skipped(reason: String) -> RowerMotionResult {
        RowerMotionResult {
            return_error_m: None,
            m_sys_rmse_mps2: None,
            m_sys_skill: None,
            note: None,
            skipped: Some(reason),
            crew_total: None,
            parameters: None,
            fit: None,
            positions_m: None,
            m_sys_series: None,
        }
    }
}

/// The first non-finite number among `values`, as `label[index] = value`.
fn first_non_finite<'a>(label: &str, values: impl IntoIterator<Item = &'a f64>) -> Option<String> {
    values.into_iter().enumerate().find(|(_, v)| !v.is_finite()).map(|(i, v)| format!("{label}[{i}] = {v}"))
}

/// The first non-finite optional number among `(label, value)` pairs.
fn first_non_finite_of(values: &[(&str, Option<f64>)]) -> Option<String> {
    values.iter().find_map(|(label, v)| v.filter(|v| !v.is_finite()).map(|v| format!("{label} = {v}")))
}

impl BoatAccelResult {
    /// The first non-finite number of the result, named.
    fn non_finite(&self) -> Option<String> {
        first_non_finite_of(&[("rmse_mps2", self.rmse_mps2), ("skill", self.skill)])
            .or_else(|| self.series.as_ref().and_then(|s| first_non_finite("series", s)))
    }

    /// Replaces a result with a non-finite number by a skip that says so, and
    /// records `name` in `skipped`.
    fn skip_if_non_finite(&mut self, name: &str, skipped: &mut Vec<String>) {
        if let Some(what) = self.non_finite() {
            *self = BoatAccelResult::skipped(format!("non-finite result ({what}): the inputs make the equation blow up"));
            skipped.push(format!("{name} ({what})"));
        }
    }
}

impl RowerMotionResult {
    /// The first non-finite number of the result, named.
    fn non_finite(&self) -> Option<String> {
        let mut scalars: Vec<(&str, Option<f64>)> = vec![("m_sys_rmse_mps2", self.m_sys_rmse_mps2), ("m_sys_skill", self.m_sys_skill)];
        if let Some(t) = &self.crew_total {
            scalars.extend([
                ("crew_total.rowers_star_kg", Some(t.rowers_star_kg)),
                ("crew_total.return_error_m", Some(t.return_error_m)),
                ("crew_total.return_velocity_mps", Some(t.return_velocity_mps)),
                ("crew_total.closing_drag_c1", t.closing_drag_c1),
                ("crew_total.closing_v_avg_mps", t.closing_v_avg_mps),
                ("crew_total.handle_share", Some(t.handle_share)),
                ("crew_total.return_check.bound_m", t.return_check.as_ref().map(|c| c.bound_m)),
            ]);
        }
        if let Some(f) = &self.fit {
            scalars.extend([("fit.in_sample_skill", f.in_sample_skill), ("fit.cross_validated_skill", f.cross_validated_skill)]);
            for fold in &f.folds {
                scalars.extend([("fit.folds.rmse_mps2", Some(fold.rmse_mps2)), ("fit.folds.skill", fold.skill)]);
            }
        }
        first_non_finite_of(&scalars)
            .or_else(|| self.return_error_m.as_ref().and_then(|r| first_non_finite("return_error_m", r)))
            .or_else(|| {
                self.parameters.as_ref().and_then(|p| {
                    let values: Vec<f64> = std::iter::once(p.window_s).chain(p.rowers.iter().flat_map(|s| s.to_array())).collect();
                    first_non_finite("parameters", &values)
                })
            })
            .or_else(|| self.positions_m.as_ref().and_then(|p| p.iter().find_map(|r| first_non_finite("positions_m", r))))
            .or_else(|| self.m_sys_series.as_ref().and_then(|s| first_non_finite("m_sys_series", s)))
    }

    /// As [`BoatAccelResult::skip_if_non_finite`].
    fn skip_if_non_finite(&mut self, name: &str, skipped: &mut Vec<String>) {
        if let Some(what) = self.non_finite() {
            *self = RowerMotionResult::skipped(format!("non-finite result ({what}): the inputs make the equation blow up"));
            skipped.push(format!("{name} ({what})"));
        }
    }
}

impl RowerMotionResults {
    /// Every result with its method.
    fn iter_mut(&mut self) -> [(RowerMotionMethod, &mut RowerMotionResult); 6] {
        [
            (RowerMotionMethod::Forces, &mut self.forces),
            (RowerMotionMethod::System, &mut self.system),
            (RowerMotionMethod::Handle, &mut self.handle),
            (RowerMotionMethod::Seat, &mut self.seat),
            (RowerMotionMethod::Crew, &mut self.crew),
            (RowerMotionMethod::Kinematic, &mut self.kinematic),
        ]
    }
}

impl BoatAccelResults {
    /// Every result with its JSON key.
    fn iter_mut(&mut self) -> [(&'static str, &mut BoatAccelResult); 4] {
        [
            ("f_foots", &mut self.f_foots),
            ("f_foots_thesis_mass", &mut self.f_foots_thesis_mass),
            ("m_sys", &mut self.m_sys),
            ("m_sys_kinematic", &mut self.m_sys_kinematic),
        ]
    }
}

fn skipped_reason(model: &CrewModel, error: &DynamicsError) -> String {
    match error {
        DynamicsError::MissingChannel { channel, .. } => match model.stroke.filtered.dead_channels.get(channel) {
            Some(reason) => format!("channel `{channel}` is dead: {reason}"),
            None => format!("the recording has no `{channel}` channel"),
        },
        other => other.to_string(),
    }
}

impl RowerMotionResults {
    /// Every rower-motion method on `model`, fed the boat acceleration `feed`.
    fn of(model: &CrewModel, correction: &FootCorrection, feed: &[f64], sd: f64) -> RowerMotionResults {
        let motion_result = |method: RowerMotionMethod| match model.crew_motion(method, correction, feed) {
            Ok(motions) => RowerMotionResult::computed(model, motions, sd),
            Err(e) => RowerMotionResult::skipped(skipped_reason(model, &e)),
        };
        let mut total = model.crew_total();
        total.return_check = Some(model.crew_return_check());
        let mut crew = RowerMotionResult::computed(model, model.split_crew_total(&total), sd);
        crew.note = Some(
            "solved from the measured boat acceleration: its m_sys boat acceleration is the measurement by construction \
             (RMSE ≈ 0 tests nothing); its return error is the check"
                .to_owned(),
        );
        crew.crew_total = Some(total);
        let kinematic = match &model.kinematic {
            Some(fitted) => {
                let mut result = motion_result(RowerMotionMethod::Kinematic);
                result.parameters = Some(fitted.parameters.clone());
                result.fit = Some(fitted.report.clone());
                result
            }
            None => RowerMotionResult::skipped(
                "not fitted: the kinematic rower model is fitted by rowdyn_calibration::fit_kinematic (rowdyn::analyse fits it)".to_owned(),
            ),
        };
        RowerMotionResults {
            forces: motion_result(RowerMotionMethod::Forces),
            system: motion_result(RowerMotionMethod::System),
            handle: motion_result(RowerMotionMethod::Handle),
            seat: motion_result(RowerMotionMethod::Seat),
            crew,
            kinematic,
        }
    }

    /// With a dead accelerometer (`reason`): the methods fed the boat's
    /// acceleration are skipped, the others keep their return errors but
    /// nothing compared with the boat.
    fn without_boat_accel(&mut self, reason: &str) {
        for result in [&mut self.forces, &mut self.system, &mut self.crew, &mut self.kinematic] {
            *result = RowerMotionResult::skipped(reason.to_owned());
        }
        for result in [&mut self.handle, &mut self.seat] {
            result.m_sys_rmse_mps2 = None;
            result.m_sys_skill = None;
            result.note = None;
            result.m_sys_series = None;
        }
    }
}

impl BoatAccelResults {
    /// Every boat-acceleration method on `model`, all skipped when the
    /// accelerometer is dead (`dead_accel`, the reason).
    fn of(
        model: &CrewModel,
        correction: &FootCorrection,
        sd: f64,
        dead_accel: Option<&str>,
        rower_motion: &RowerMotionResults,
    ) -> BoatAccelResults {
        let measured = model.measured_boat_accel();
        let f_foots = |mass| match (dead_accel, model.boat_accel_f_foots(correction, mass)) {
            (Some(reason), _) => BoatAccelResult::skipped(reason.to_owned()),
            (None, Ok(series)) => BoatAccelResult::computed(measured, series, sd, None),
            (None, Err(e)) => BoatAccelResult::skipped(skipped_reason(model, &e)),
        };
        let m_sys = match dead_accel {
            Some(reason) => BoatAccelResult::skipped(reason.to_owned()),
            None => Analysis::m_sys(rower_motion),
        };
        let m_sys_kinematic = match (dead_accel, &rower_motion.kinematic.m_sys_series, &rower_motion.kinematic.skipped) {
            (Some(reason), _, _) => BoatAccelResult::skipped(reason.to_owned()),
            (None, Some(series), _) => BoatAccelResult::computed(measured, series.clone(), sd, Some(RowerMotionMethod::Kinematic.name())),
            (None, None, reason) => BoatAccelResult::skipped(format!("kinematic: {}", reason.as_deref().unwrap_or("not computed"))),
        };
        BoatAccelResults { f_foots: f_foots(HullMass::Hull), f_foots_thesis_mass: f_foots(HullMass::Thesis), m_sys, m_sys_kinematic }
    }
}

impl StrokeSummary {
    /// The strokes behind `model`'s averaged stroke.
    fn of(model: &CrewModel) -> StrokeSummary {
        StrokeSummary {
            detected: model.stroke.strokes.detected(),
            kept: model.stroke.strokes.kept.len(),
            dropped: model.stroke.strokes.dropped.len(),
            catch_indices: model.stroke.strokes.catches.iter().map(|c| c + model.stroke.filtered.first_row).collect(),
            rate_spm: 60.0 / model.stroke.period_s(),
            period_s: model.stroke.period_s(),
            samples: model.samples(),
            reference_seat: model.stroke.reference_seat,
        }
    }
}

/// The analysis' notes: the speed channel's, the speed choice's (docs/model.md
/// §9), the accelerometer bias removed, the crew's return beyond its bound,
/// inverted foot sensors (the `forces` methods use such a sensor as
/// recorded; the user should know why they fail), and the results skipped
/// for non-finite numbers.
fn notes(model: &CrewModel, rower_motion: &RowerMotionResults, non_finite: &[String]) -> Vec<String> {
    let mut notes = Vec::new();
    if let Some(note) = model.speed_channel.as_ref().and_then(|c| c.note(&model.constants)) {
        notes.push(note);
    }
    if let Some(choice) = &model.speed {
        notes.extend(choice.notes.iter().cloned());
    }
    if model.accel_bias.removed() {
        notes.push(model.accel_bias.describe());
    }
    // A crew return beyond its bound is a finding (docs/model.md §9): said where every note is.
    if let Some(check) = rower_motion.crew.crew_total.as_ref().and_then(|t| t.return_check.as_ref()).filter(|c| !c.within) {
        notes.push(check.message.clone());
    }
    notes.extend(model.inverted_foot_sensors());
    if !non_finite.is_empty() {
        notes.push(format!("{} result(s) skipped for non-finite numbers: {}", non_finite.len(), non_finite.join("; ")));
    }
    notes
}

impl Analysis {
    /// Runs every method on `model`. Methods that need a channel the recording
    /// lacks are reported as skipped with the reason, not failed.
    pub fn run(model: &CrewModel, options: &AnalysisOptions) -> Analysis {
        Analysis::run_with(model, options, &CrewGates::of(&model.stroke, &model.crew))
    }

    /// [`Analysis::run`] with the crew's gates measured once for every
    /// section that reads them (`gates` of [`CrewGates::of`] on `model`'s
    /// stroke and crew: the synchrony and the signatures here, the coach's
    /// table beside).
    pub fn run_with(model: &CrewModel, options: &AnalysisOptions, gates: &CrewGates) -> Analysis {
        let correction = options.correction.clone().unwrap_or_else(|| FootCorrection::identity(&model.crew));
        let measured = model.measured_boat_accel();
        let feed = match options.variant {
            Variant::Measured => measured.to_vec(),
            Variant::Modelled => model.evaluate(&correction, Variant::Measured).map(|e| e.boat_accel).unwrap_or_else(|_| measured.to_vec()),
        };
        let sd = standard_deviation(measured);
        let mut rower_motion = RowerMotionResults::of(model, &correction, &feed, sd);
        // A dead accelerometer: nothing can be compared with the boat, and the
        // rower equations that take the boat's acceleration are fed zeros (the
        // crew total is solved from it, the kinematic model fitted to it).
        let dead_accel = model
            .stroke
            .filtered
            .dead_channels
            .get(&rowdyn_signal::Channel::BOAT_ACCEL)
            .map(|r| format!("channel `boat_accel` is dead: {r}"));
        if let Some(reason) = &dead_accel {
            rower_motion.without_boat_accel(reason);
        }
        // A result with a non-finite number (an input the screen let through
        // that still makes an equation blow up) is skipped, said why, and
        // counted: it is never output (docs/cli.md, "Exit status and messages").
        let mut non_finite = Vec::new();
        for (method, result) in rower_motion.iter_mut() {
            result.skip_if_non_finite(&format!("rower_motion.{}", method.name()), &mut non_finite);
        }
        let mut boat_accel = BoatAccelResults::of(model, &correction, sd, dead_accel.as_deref(), &rower_motion);
        for (name, result) in boat_accel.iter_mut() {
            result.skip_if_non_finite(&format!("boat_accel.{name}"), &mut non_finite);
        }
        let dt = model.dt_s();
        let signatures = CrewSignatures::of_gates(gates, &model.crew);
        let modelled_mean_speed_mps = boat_accel.m_sys.series.as_ref().map(|accel| {
            let velocity = model.boat_velocity(accel);
            stroke_mean(&velocity, model.samples())
        });
        let modelled_mean_speed_mps = match modelled_mean_speed_mps {
            Some(v) if !v.is_finite() => {
                non_finite.push(format!("modelled_mean_speed_mps ({v})"));
                None
            }
            v => v,
        };
        let notes = notes(model, &rower_motion, &non_finite);
        Analysis {
            strokes: StrokeSummary::of(model),
            boat_accel,
            rower_motion,
            mean_speed_mps: stroke_mean(&model.boat_speed_mps, model.samples()),
            modelled_mean_speed_mps,
            v_avg_mps: model.constants.v_avg,
            v_avg_source: model.constants.v_avg_source,
            speed: model.speed.clone(),
            handle_work_j: model.rowers.iter().map(|r| r.handle_work_j(dt)).collect(),
            peak_handle_power_w: model.rowers.iter().map(|r| r.handle_power_w.iter().cloned().fold(f64::MIN, f64::max)).collect(),
            variant: options.variant,
            synchrony: Synchrony::of_gates(gates, &model.crew).seats,
            signatures: signatures.as_ref().ok().cloned(),
            signatures_skipped: signatures.err().map(|e| e.to_string()),
            measured_accel_sd_mps2: sd,
            accel_bias: model.accel_bias.clone(),
            non_finite_skipped: non_finite.len(),
            notes,
            data: crate::DataReport::of(&model.stroke),
        }
    }

    /// `m_sys` with the rowers' motion from `forces` when every rower has a
    /// foot force, else `seat`, else `handle` (docs/cli.md), taken from the
    /// rower-motion results that already computed it.
    fn m_sys(motion: &RowerMotionResults) -> BoatAccelResult {
        let mut reasons = Vec::new();
        for (method, result) in [
            (RowerMotionMethod::Forces, &motion.forces),
            (RowerMotionMethod::Seat, &motion.seat),
            (RowerMotionMethod::Handle, &motion.handle),
        ] {
            match (&result.m_sys_series, result.m_sys_rmse_mps2) {
                (Some(series), Some(rmse_mps2)) => {
                    return BoatAccelResult {
                        rmse_mps2: Some(rmse_mps2),
                        skill: result.m_sys_skill,
                        note: result.m_sys_skill.filter(|s| *s < 0.0).map(|_| NEGATIVE_SKILL_NOTE.to_owned()),
                        skipped: None,
                        rower_motion: Some(method.name()),
                        series: Some(series.clone()),
                    };
                }
                _ => reasons.push(format!("{}: {}", method.name(), result.skipped.as_deref().unwrap_or("not computed"))),
            }
        }
        BoatAccelResult::skipped(reasons.join("; "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn motion(return_error: f64) -> RowerMotion {
        RowerMotion { position_m: vec![0.0, 0.1, return_error], velocity_mps: vec![0.0; 3], accel_mps2: vec![0.0; 3] }
    }

    #[test]
    fn a_non_finite_result_is_skipped_named_and_counted() {
        let mut skipped = Vec::new();
        let mut fine = BoatAccelResult::computed(&[0.0, 1.0, -1.0], vec![0.1, 0.9, -1.1], 0.8, None);
        fine.skip_if_non_finite("boat_accel.m_sys", &mut skipped);
        assert!(fine.skipped.is_none() && skipped.is_empty());

        let mut bad = BoatAccelResult::computed(&[0.0, 1.0, -1.0], vec![0.1, f64::NAN, -1.1], 0.8, None);
        bad.skip_if_non_finite("boat_accel.m_sys", &mut skipped);
        assert_eq!((bad.rmse_mps2, bad.skill, &bad.series), (None, None, &None));
        assert!(bad.skipped.as_deref().is_some_and(|s| s.contains("non-finite") && s.contains("NaN")), "{bad:?}");

        let mut rower = RowerMotionResult::skipped(String::new());
        rower.skipped = None;
        rower.return_error_m = Some(vec![motion(0.01).return_error_m(), motion(f64::INFINITY).return_error_m()]);
        rower.skip_if_non_finite("rower_motion.system", &mut skipped);
        assert!(rower.return_error_m.is_none());
        assert!(rower.skipped.as_deref().is_some_and(|s| s.contains("return_error_m[1] = inf")), "{rower:?}");
        assert_eq!(skipped.len(), 2);
        assert!(skipped[1].starts_with("rower_motion.system"), "{skipped:?}");
    }
}
