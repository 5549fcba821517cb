//! The rigging model (docs/model.md §7, §8, thesis chapter 5): one calibrated
//! baseline and the engine of one [`Mode`], chosen once when it is built.

use std::sync::Arc;

use rowdyn_calibration::{blade_findings, fit_blades, BladeFit, BladeFitSettings};
use rowdyn_dynamics::{CrewModel, Evaluation, FootCorrection, Provenance, RowerMotion, RowerMotionMethod, Seat, Variant};

use crate::band::{at_band_end, ChangeBand};
use crate::baseline::{Baseline, FittedBlades};
use crate::change::{CrewChange, RiggingChange};
use crate::engine::hydrodynamic::Hydrodynamic;
use crate::engine::linear::{ForceConstrained, PowerConstrained};
use crate::engine::periodic::PeriodicDrag;
use crate::engine::Engine;
use crate::error::{BladeFitError, Infeasible, RiggingError};
use crate::hydro::HydroModel;
use crate::mode::Mode;
use crate::options::RiggingOptions;
use crate::outcome::{Outcome, PeriodicSolution, RowerOutcome, RowerSummary};
use crate::sweep_file::SweepFile;

/// The rigging model on one calibrated baseline, in one [`Mode`] (docs/model.md §7).
#[derive(Debug, Clone)]
pub struct RiggingModel {
    /// What every mode shares.
    pub(crate) base: Baseline,
    /// The mode's engine.
    pub(crate) engine: Arc<dyn Engine>,
    /// The same model at both ends of the mean speed's band, when the
    /// session's speed has one (docs/model.md §9), or why it could not be built.
    pub(crate) band: Option<Result<Arc<SpeedBand>, String>>,
}

impl RiggingModel {
    /// The model on `model`'s baseline with the foot-force `correction`
    /// (the calibrated `m_sys` model, `forces` rower motion, measured variant),
    /// in the one default mode, [`Mode::default`] (`Hydrodynamic`).
    ///
    /// # Errors
    /// As [`RiggingModel::with_options`]; in `Hydrodynamic` also a session
    /// whose blades cannot be fitted (e.g. no boat speed).
    pub fn new(model: &CrewModel, correction: &FootCorrection) -> Result<RiggingModel, RiggingError> {
        RiggingModel::with_options(model, correction, RiggingOptions::default())
    }

    /// As [`RiggingModel::new`] in the thesis' [`Mode::ForceConstrained`]
    /// (docs/model.md §7), asked for by name.
    ///
    /// # Errors
    /// As [`RiggingModel::with_options`].
    pub fn thesis(model: &CrewModel, correction: &FootCorrection) -> Result<RiggingModel, RiggingError> {
        RiggingModel::with_options(model, correction, RiggingOptions { mode: Mode::ForceConstrained, ..RiggingOptions::default() })
    }

    /// As [`RiggingModel::new`] with options, the mode among them.
    ///
    /// # Errors
    /// A correction of another crew, too short a stroke, an unusable drag coefficient, or a baseline rigging that fails a check ([`RiggingError::Baseline`]).
    pub fn with_options(model: &CrewModel, correction: &FootCorrection, options: RiggingOptions) -> Result<RiggingModel, RiggingError> {
        let central = RiggingModel::with_options_at(model, correction, options.clone())?;
        Ok(central.banded(model, |end| RiggingModel::with_options_at(end, correction, options.clone())))
    }

    fn with_options_at(model: &CrewModel, correction: &FootCorrection, options: RiggingOptions) -> Result<RiggingModel, RiggingError> {
        if model.samples() < 3 {
            return Err(RiggingError::TooFewSamples { samples: model.samples() });
        }
        let baseline = model.evaluate(correction, Variant::Measured)?;
        RiggingModel::from_baseline(model, baseline, RowerMotionMethod::Forces, options)
    }

    /// The model of a crew with gate sensors only: the baseline's rower
    /// motion is the `crew` method's (the crew's total motion from the
    /// measured boat acceleration, split by handle path; no foot force is
    /// needed), so the baseline's boat acceleration is the measured one and
    /// the unchanged rigging reproduces the measured mean speed.
    ///
    /// # Errors
    /// Too few samples per stroke, an impossible drag coefficient.
    pub fn for_crew_motion(model: &CrewModel, options: RiggingOptions) -> Result<RiggingModel, RiggingError> {
        let central = RiggingModel::for_crew_motion_at(model, options.clone())?;
        Ok(central.banded(model, |end| RiggingModel::for_crew_motion_at(end, options.clone())))
    }

    fn for_crew_motion_at(model: &CrewModel, options: RiggingOptions) -> Result<RiggingModel, RiggingError> {
        if model.samples() < 3 {
            return Err(RiggingError::TooFewSamples { samples: model.samples() });
        }
        let motions = model.periodic_crew_split();
        let baseline = Evaluation { boat_accel: model.boat_accel_m_sys(&motions), motions };
        RiggingModel::from_baseline(model, baseline, RowerMotionMethod::Crew, options)
    }

    /// The model in the mode (and with the (5.3) option) a sweep file asks for.
    ///
    /// # Errors
    /// As [`RiggingModel::with_options`].
    pub fn for_sweep(model: &CrewModel, correction: &FootCorrection, file: &SweepFile) -> Result<RiggingModel, RiggingError> {
        RiggingModel::with_options(model, correction, RiggingModel::sweep_options(file))
    }

    /// The `crew`-motion model ([`RiggingModel::for_crew_motion`]) in the
    /// mode a sweep file asks for: what a sweep of a gate-only crew uses.
    ///
    /// # Errors
    /// As [`RiggingModel::for_crew_motion`].
    pub fn for_sweep_crew_motion(model: &CrewModel, file: &SweepFile) -> Result<RiggingModel, RiggingError> {
        RiggingModel::for_crew_motion(model, RiggingModel::sweep_options(file))
    }

    fn sweep_options(file: &SweepFile) -> RiggingOptions {
        RiggingOptions {
            thesis_5_3: file.spec.thesis_5_3,
            mode: file.spec.mode,
            blade_law: file.spec.blade_law,
            ..RiggingOptions::default()
        }
    }

    /// The rigging model on a given baseline (its rower motions and `m_sys`
    /// boat acceleration), which came from `rower_motion`.
    fn from_baseline(
        model: &CrewModel,
        baseline: Evaluation,
        rower_motion: RowerMotionMethod,
        options: RiggingOptions,
    ) -> Result<RiggingModel, RiggingError> {
        let m = model.samples();
        if m < 3 {
            return Err(RiggingError::TooFewSamples { samples: m });
        }
        let drag_c1 = model.constants.drag_c1;
        if !drag_c1.is_finite() || drag_c1 < 0.0 {
            return Err(RiggingError::BadDrag { c1: drag_c1 });
        }
        let blade_fit = fit_blade_law(model, &baseline.motions, &options);
        let engine = engine_for(options.mode, model, &blade_fit)?;
        let mut base = Baseline::new(model, baseline, rower_motion, options, blade_fit)?;
        // The baseline work (docs/model.md §3 (5.1, 5.2)) by the very same route
        // as a changed rigging, so that no change gives s_i = 1 exactly. It
        // uses the full F_handle,v (the rower's real work) even when the
        // thesis' (5.3) is asked for.
        let rules = engine.rules();
        base.baseline_work_j = (0..base.rowers.len())
            .map(|i| base.lever_parts(&rules, i, &RiggingChange::NONE, false).map(|(o, _)| o.work_j).map_err(RiggingError::Baseline))
            .collect::<Result<_, _>>()?;
        Ok(RiggingModel { base, engine, band: None })
    }

    /// This model with its speed band, each end built by `build`.
    fn banded(mut self, model: &CrewModel, build: impl Fn(&CrewModel) -> Result<RiggingModel, RiggingError>) -> RiggingModel {
        self.band = SpeedBand::of(model, build).map(|band| band.map(Arc::new).map_err(|e| e.to_string()));
        self
    }

    /// The model at both ends of the mean speed's band, when the session's
    /// speed is estimated or measured with a stated uncertainty.
    ///
    /// # Errors
    /// Why the model could not be built at a band end.
    pub fn speed_band(&self) -> Option<Result<&SpeedBand, &str>> {
        self.band.as_ref().map(|b| b.as_ref().map(Arc::as_ref).map_err(String::as_str))
    }

    /// The band of `changes`' mean-speed change over the speed band's ends
    /// and the central model; `None` without a band or where an end cannot
    /// solve the change.
    pub fn change_band(&self, changes: &CrewChange) -> Option<ChangeBand> {
        let Some(Ok(band)) = self.speed_band() else { return None };
        let central = self.evaluate(changes).ok()?.mean_speed_mps - self.baseline_mean_speed_mps();
        let [low, high] = band.changes(changes);
        Some(ChangeBand::of(central, [low?, high?]))
    }

    /// The mode in use.
    pub fn mode(&self) -> Mode {
        self.engine.mode()
    }

    /// Where the baseline's rower motion came from: `forces` (calibrated
    /// foot forces) or `crew` (a gate-only crew's motion from the boat).
    pub fn rower_motion(&self) -> RowerMotionMethod {
        self.base.rower_motion
    }

    /// Every rower's baseline handle work per stroke (J), bow first: what
    /// [`Mode::PowerConstrained`] keeps.
    pub fn baseline_work_j(&self) -> &[f64] {
        &self.base.baseline_work_j
    }

    /// Number of rowers.
    pub fn rowers(&self) -> usize {
        self.base.rowers.len()
    }

    /// The seats, bow first.
    pub fn seats(&self) -> Vec<Seat> {
        self.base.seats()
    }

    /// The index (0 = bow) of `seat`.
    ///
    /// # Errors
    /// [`RiggingError::UnknownSeat`] when the crew has no such seat.
    pub fn index_of(&self, seat: Seat) -> Result<usize, RiggingError> {
        self.base.rowers.iter().position(|r| r.seat == seat).ok_or(RiggingError::UnknownSeat { seat, rowers: self.base.rowers.len() })
    }

    /// Samples per stroke `M`.
    pub fn samples(&self) -> usize {
        self.base.samples()
    }

    /// The options it was built with.
    pub fn options(&self) -> &RiggingOptions {
        &self.base.options
    }

    /// The calibrated baseline's `m_sys` boat acceleration (m/s²).
    pub fn baseline_boat_accel(&self) -> &[f64] {
        &self.base.baseline_boat_accel
    }

    /// The baseline's mean speed (m/s): the calibrated `m_sys` model's
    /// (docs/model.md §7), or in [`Mode::Hydrodynamic`] the forward simulation's
    /// with no change, which is the measured mean speed (docs/model.md §8).
    pub fn baseline_mean_speed_mps(&self) -> f64 {
        self.engine.baseline_mean_speed_mps(&self.base)
    }

    /// The calibrated `m_sys` model's mean speed (m/s) in every mode.
    pub fn calibrated_mean_speed_mps(&self) -> f64 {
        self.base.calibrated_mean_speed_mps
    }

    /// The blade law fitted on the baseline (docs/model.md §8), or why it
    /// could not be (the energy audit then leaves its blade-law ratio out).
    ///
    /// # Errors
    /// [`BladeFitError`] saying why there is no fit.
    pub fn blade_fit(&self) -> Result<&BladeFit, &BladeFitError> {
        self.base.blade_fit.as_ref().map(|f| f.fit.as_ref())
    }

    /// The forward model, in [`Mode::Hydrodynamic`].
    pub fn hydro(&self) -> Option<&HydroModel> {
        self.engine.hydro()
    }

    /// In [`Mode::Hydrodynamic`], the mean-speed gain of `changes` over the
    /// session's rigging with the forward simulation's steps halved (m/s,
    /// [`HydroModel::gain_at_half_step`]); its difference from the gain at
    /// the model's own steps is how far the discretisation moves the answer.
    /// `None` in the §7 modes (no forward simulation) and when either crew
    /// cannot be solved at the finer steps.
    pub fn gain_at_half_step(&self, changes: &CrewChange) -> Option<f64> {
        let all = changes.per_rower(&self.seats()).ok()?;
        self.engine.gain_at_half_step(&all)
    }

    /// The part of the mean speed that no rigging change touches:
    /// `v_init + w·(−F_drag − F_air − Σm_r*·ü_r)/m_sys*` (m/s). A
    /// configuration's mean speed is this plus every rower's
    /// [`RowerSummary::speed_contribution_mps`].
    pub fn fixed_mean_speed_mps(&self) -> f64 {
        self.base.fixed_mean_speed_mps
    }

    /// The validity checks of the change of the rower in `seat` (thesis appendix C).
    ///
    /// # Errors
    /// [`RiggingError::UnknownSeat`], or [`RiggingError::Infeasible`] naming the failed check.
    pub fn validate_rower(&self, seat: Seat, change: &RiggingChange) -> Result<(), RiggingError> {
        Ok(self.base.validate_rower_at(&self.engine.rules(), self.index_of(seat)?, change)?)
    }

    /// Every validity check (thesis appendix C, docs/model.md §7) that `changes`
    /// fail: each rower's own checks in order, bow first, then every
    /// neighbouring pair. A user interface shows them all where they apply;
    /// [`RiggingModel::evaluate`] stops at the first, so it fails whenever
    /// this is not empty. (A handle out of reach is found by evaluating,
    /// not by a check.)
    ///
    /// # Errors
    /// [`RiggingError::UnknownSeat`] for a seat the crew does not have.
    pub fn violations(&self, changes: &CrewChange) -> Result<Vec<Infeasible>, RiggingError> {
        Ok(self.base.violations_at(&self.engine.rules(), &changes.per_rower(&self.seats())?))
    }

    /// The check between neighbouring rowers: their spaces must not overlap.
    ///
    /// # Errors
    /// [`RiggingError::UnknownSeat`], or [`RiggingError::Infeasible`] naming the two rowers.
    pub fn validate_neighbours(&self, changes: &CrewChange) -> Result<(), RiggingError> {
        Ok(self.base.validate_neighbours_at(&changes.per_rower(&self.seats())?)?)
    }

    /// The rower in `seat` under `change`: her new angle, blade x-force,
    /// power, work; in [`Mode::PowerConstrained`] with her handle force
    /// scaled by `s_i` so that her work is her baseline's (docs/model.md §7).
    /// In [`Mode::Hydrodynamic`], which solves the crew whole, the §7 lever's.
    ///
    /// # Errors
    /// [`RiggingError::UnknownSeat`], or [`RiggingError::Infeasible`] with the reason.
    pub fn rower_outcome(&self, seat: Seat, change: &RiggingChange) -> Result<RowerOutcome, RiggingError> {
        Ok(self.engine.rower_outcome(&self.base, self.index_of(seat)?, change)?)
    }

    /// The scalars of the rower in `seat` under `change` (what a sweep combines).
    ///
    /// # Errors
    /// [`RiggingError::UnknownSeat`], or [`RiggingError::Infeasible`] with the reason.
    pub fn rower_summary(&self, seat: Seat, change: &RiggingChange) -> Result<RowerSummary, RiggingError> {
        let o = self.engine.rower_outcome(&self.base, self.index_of(seat)?, change)?;
        Ok(self.base.summarise(&o))
    }

    /// The whole crew under `changes` (seats not named keep their rigging).
    ///
    /// # Errors
    /// [`RiggingError::UnknownSeat`] for a change of a seat the crew lacks;
    /// [`RiggingError::Infeasible`] when the configuration cannot be rowed.
    pub fn evaluate(&self, changes: &CrewChange) -> Result<Outcome, RiggingError> {
        let all = changes.per_rower(&self.seats())?;
        Ok(self.engine.evaluate(&self.base, &all)?)
    }

    /// The periodic steady state of [`Mode::PeriodicDrag`] (docs/model.md §7,
    /// beyond the thesis) for the crew's total blade x-force `blade_x_n` (N,
    /// `M` samples), in any mode: the boat ODE
    /// `m_sys*·v̇ = ΣF_blade,X' − F_air − Σm_r*·ü_r − C1·v|v|` (4.18 with the
    /// drag (3.28) from the predicted speed) over one stroke and the `v_init`
    /// with `v'(T) = v'(0)`, by Newton's method on the trapezoidal rule. If
    /// `velocity` is given it receives the `M + 1` speeds.
    ///
    /// # Errors
    /// [`Infeasible::NotPeriodic`] with the iterations and the reason.
    pub fn periodic_speed(&self, blade_x_n: &[f64], velocity: Option<&mut Vec<f64>>) -> Result<PeriodicSolution, Infeasible> {
        PeriodicDrag::default().solve(&self.base, blade_x_n, self.base.v_init, velocity)
    }
}

/// The blade law of the baseline (docs/model.md §8): the slipping blade of
/// [`Mode::Hydrodynamic`], the blade-law ratio of the others. The §7 modes
/// compare the lever's blade force with the pointwise law (the best
/// description of force against slip on the baseline's own samples); only
/// the forward simulation needs the speed matching.
fn fit_blade_law(model: &CrewModel, motions: &[RowerMotion], options: &RiggingOptions) -> Result<FittedBlades, BladeFitError> {
    let match_speed = options.mode == Mode::Hydrodynamic;
    let settings = BladeFitSettings {
        law: options.blade_law,
        threshold_share: options.blade_threshold_share,
        match_speed,
        ..BladeFitSettings::default()
    };
    match fit_blades(model, motions, &settings) {
        Ok(fit) if fit.speed_match.is_some() || !match_speed => Ok(FittedBlades::new(fit)),
        Ok(fit) => Err(BladeFitError::NoSpeedMatch(fit.speed_match_skipped.unwrap_or_default())),
        Err(e) => Err(BladeFitError::Fit(e.to_string())),
    }
}

/// The engine of `mode`: the one place a mode is chosen.
fn engine_for(mode: Mode, model: &CrewModel, blade_fit: &Result<FittedBlades, BladeFitError>) -> Result<Arc<dyn Engine>, RiggingError> {
    Ok(match mode {
        Mode::ForceConstrained => Arc::new(ForceConstrained),
        Mode::PowerConstrained => Arc::new(PowerConstrained),
        Mode::PeriodicDrag => Arc::new(PeriodicDrag::default()),
        Mode::Hydrodynamic => {
            let fit = blade_fit
                .as_ref()
                .map_err(|e| RiggingError::Hydro(format!("mode Hydrodynamic needs the blade law fitted on the session: {e}")))?;
            // A blade fit outside what a blade can be, on a mean speed that
            // no instrument gave, means the estimated inputs and the data
            // disagree (docs/model.md §9): no answer rather than a wrong one.
            // With a given speed the findings stay the blade section's and
            // the crew method's warnings.
            let estimated = model.constants.v_avg_source == Provenance::Estimated;
            let speed_half_width = model.speed.as_ref().map_or(0.0, |s| 0.5 * (s.high_mps - s.low_mps));
            let findings = if estimated { blade_findings(model, &fit.fit, speed_half_width) } else { Vec::new() };
            let mut reasons: Vec<String> = findings.into_iter().map(|f| f.message).collect();
            // So does a crew whose centre of mass does not come back within
            // what the inputs' uncertainties allow (docs/model.md §9).
            if estimated {
                let check = model.crew_return_check();
                if !check.within {
                    reasons.push(check.message);
                }
            }
            if !reasons.is_empty() {
                return Err(RiggingError::Hydro(format!("mode Hydrodynamic declines: {}", reasons.join("; "))));
            }
            Arc::new(Hydrodynamic::new(model, &fit.fit)?)
        }
    })
}

/// The rigging model at both ends of the mean speed's band.
#[derive(Debug, Clone)]
pub struct SpeedBand {
    /// The band's low end (m/s).
    pub low_mps: f64,
    /// The band's high end (m/s).
    pub high_mps: f64,
    /// The model at the low end.
    pub(crate) low: RiggingModel,
    /// The model at the high end.
    pub(crate) high: RiggingModel,
}

impl SpeedBand {
    /// The band of `model`'s chosen speed, built with `build` at each end;
    /// `None` when the speed has no band (an instrument without a stated
    /// uncertainty, or no speed choice).
    ///
    /// # Errors
    /// The model at a band end cannot be built (named with the end).
    pub fn of(
        model: &CrewModel,
        build: impl Fn(&CrewModel) -> Result<RiggingModel, RiggingError>,
    ) -> Option<Result<SpeedBand, RiggingError>> {
        let speed = model.speed.as_ref()?;
        let (low_mps, high_mps) = (speed.low_mps, speed.high_mps);
        if !(low_mps.is_finite() && high_mps.is_finite() && low_mps < high_mps && low_mps > 0.0) {
            return None;
        }
        let end =
            |v: f64| build(&at_band_end(model, v)).map_err(|e| RiggingError::Hydro(format!("at the speed band's end v̄ = {v:.3} m/s: {e}")));
        Some((|| Ok(SpeedBand { low_mps, high_mps, low: end(low_mps)?, high: end(high_mps)? }))())
    }

    /// The mean-speed change of `changes` at the band's ends, low end
    /// first; `None` at an end where the change is infeasible.
    pub fn changes(&self, changes: &CrewChange) -> [Option<f64>; 2] {
        [&self.low, &self.high].map(|m| m.evaluate(changes).ok().map(|o| o.mean_speed_mps - m.baseline_mean_speed_mps()))
    }

    /// The models at the low and the high end.
    pub fn ends(&self) -> [&RiggingModel; 2] {
        [&self.low, &self.high]
    }
}
