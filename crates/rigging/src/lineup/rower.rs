//! A rower taken out of her session (docs/model.md §8, "A crew from rowers
//! recorded apart"): what the forward model needs of her to put her in
//! another boat, and the RON file that carries a squad of them.

use std::path::Path;

use rowdyn_dynamics::{Blade, CrewModel, Oar, RowerProfile, Seat, Side};
use serde::{Deserialize, Serialize};

use super::LineupError;
use crate::change::RiggingChange;
use crate::model::RiggingModel;

/// The rigging a rower was recorded with.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RecordedRigging {
    /// Inboard (m).
    pub inboard_m: f64,
    /// Span of a sculler, spread of a sweep rower (m).
    pub span_m: f64,
    /// Her oars (length, mass, centres).
    pub oar: Oar,
}

/// One rower's stroke as the forward model needs it, taken out of an
/// analysed session (foot sensors or gate sensors only): her handle force
/// and centre of mass over her drive position, her recovery paths over her
/// period, her handle work per stroke, her rate, her mass, her blade law
/// (with the session's speed-matching factor), her timing relative to her
/// session's stroke seat and her rigging.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LineupRower {
    /// Her name (unique within a squad; line-ups name rowers by it).
    pub name: String,
    /// The session she was recorded in.
    pub session: String,
    /// The session's boat class, e.g. `2x`.
    pub session_class: String,
    /// Her seat there.
    pub seat: Seat,
    /// Her side for a sweep rower; `None` for a sculler.
    pub side: Option<Side>,
    /// Oars she pulls (2 sculling, 1 sweep).
    pub oars: usize,
    /// Body mass (kg).
    pub mass_kg: f64,
    /// Her stroke rate in the session (str/min).
    pub rate_spm: f64,
    /// Her handle work per stroke (J, both oars of a sculler): what she keeps.
    pub work_j: f64,
    /// Her effort `λ` in the session's periodic stroke (a first guess elsewhere).
    pub effort: f64,
    /// Her blade law, `C2` with the session's speed-matching factor.
    pub blade: Blade,
    /// Her `C2` at the low and the high end of the session's mean-speed
    /// band (docs/model.md §9), when the session's speed has one.
    #[serde(default)]
    pub c2_band: Option<[f64; 2]>,
    /// The session's mean boat speed (m/s).
    pub session_mean_speed_mps: f64,
    /// Strokes the session's average kept.
    pub kept_strokes: usize,
    /// Her catch after her session's stroke seat's (s; + = late).
    pub catch_offset_s: f64,
    /// Her catch and finish angles at her rigging (deg).
    pub catch_deg: f64,
    /// See [`LineupRower::catch_deg`].
    pub finish_deg: f64,
    /// Her rigging in the session.
    pub rigging: RecordedRigging,
    /// Her profiles over her own period, her catch at time 0.
    pub profile: RowerProfile,
}

impl LineupRower {
    /// Her stroke period (s).
    pub fn period_s(&self) -> f64 {
        60.0 / self.rate_spm
    }

    /// Every rower of a session, taken out of its `Hydrodynamic` rigging
    /// model `rigging` (built on `model`), named `session`.
    ///
    /// # Errors
    /// [`LineupError::NoBladeFit`] when the model has no forward model (its
    /// blades could not be fitted), [`LineupError::NoKeptStrokes`] when the
    /// session kept no strokes.
    pub fn from_session(model: &CrewModel, rigging: &RiggingModel, session: &str) -> Result<Vec<LineupRower>, LineupError> {
        let Some(hydro) = rigging.hydro() else {
            let reason = match rigging.blade_fit() {
                Err(e) => e.to_string(),
                Ok(_) => format!("the rigging model is in mode {}, not Hydrodynamic", rigging.mode().name()),
            };
            return Err(LineupError::NoBladeFit { session: session.to_owned(), reason });
        };
        let kept = model.stroke.strokes.kept.len();
        let n = model.rowers.len();
        let crew = hydro.crew(&vec![RiggingChange::NONE; n]);
        let state = hydro.baseline_state();
        let band: Option<[Vec<f64>; 2]> = match rigging.speed_band() {
            Some(Ok(band)) => {
                let [low, high] = band.ends();
                match (low.hydro(), high.hydro()) {
                    (Some(l), Some(h)) => Some([l.c2_n_s2_per_m2().to_vec(), h.c2_n_s2_per_m2().to_vec()]),
                    _ => None,
                }
            }
            _ => None,
        };
        let Some(stroke_seat) = crew.rowers.last() else {
            return Err(LineupError::Invalid {
                context: format!("session `{session}`"),
                field: "rowers".to_owned(),
                value: "0".to_owned(),
                limit: "needs at least one".to_owned(),
            });
        };
        let stroke_catch = stroke_seat.profile.catch_s;
        let rate_spm = 60.0 / crew.period_s;
        let mut out = Vec::with_capacity(n);
        for (i, r) in crew.rowers.iter().enumerate() {
            let rower = &model.crew.rowers[i];
            let name = if rower.name.trim().is_empty() { format!("{session} seat {}", rower.seat) } else { rower.name.clone() };
            if kept == 0 {
                return Err(LineupError::NoKeptStrokes { rower: name, session: session.to_owned() });
            }
            let p = &r.profile;
            let lin = r.oar.inboard_star_m;
            let angle = |u: f64| (u / lin).clamp(-1.0, 1.0).asin().to_degrees();
            let work_j = match r.effort {
                rowdyn_dynamics::Effort::Work(w) => w,
                rowdyn_dynamics::Effort::Force(_) => state.result.rowers[i].handle_j,
            };
            out.push(LineupRower {
                name,
                session: session.to_owned(),
                session_class: model.crew.boat.class.name(),
                seat: rower.seat,
                side: rower.side,
                oars: r.oars,
                mass_kg: rower.mass_kg,
                rate_spm,
                work_j,
                effort: state.efforts.get(i).copied().unwrap_or(1.0),
                blade: r.blade,
                c2_band: band.as_ref().map(|[l, h]| [l[i], h[i]]),
                session_mean_speed_mps: hydro.baseline_mean_speed_mps(),
                kept_strokes: kept,
                catch_offset_s: p.catch_s - stroke_catch,
                catch_deg: angle(p.handle_catch_m),
                finish_deg: angle(p.handle_catch_m + p.handle_travel_m),
                rigging: RecordedRigging {
                    inboard_m: rower.rigging.inboard_m,
                    span_m: rower.rigging.span_m,
                    oar: Oar { length_m: model.crew.oar_length_m(rower), ..model.crew.oar.clone() },
                },
                // Her catch at 0: her timing is `catch_offset_s`.
                profile: p.delayed(-p.catch_s),
            });
        }
        Ok(out)
    }

    /// Checks what a line-up needs of her: a stroke, a rate, a work and a blade.
    ///
    /// # Errors
    /// [`LineupError::NoKeptStrokes`] or [`LineupError::Invalid`] naming the value.
    pub fn validate(&self) -> Result<(), LineupError> {
        if self.kept_strokes == 0 {
            return Err(LineupError::NoKeptStrokes { rower: self.name.clone(), session: self.session.clone() });
        }
        let bad = |field: &str, value: f64, limit: &str| {
            Err(LineupError::Invalid {
                context: format!("rower {}", self.name),
                field: field.to_owned(),
                value: value.to_string(),
                limit: limit.to_owned(),
            })
        };
        if !(self.rate_spm > 0.0 && self.rate_spm.is_finite()) {
            return bad("rate_spm", self.rate_spm, "must be > 0");
        }
        if !(self.work_j > 0.0 && self.work_j.is_finite()) {
            return bad("work_j", self.work_j, "must be > 0");
        }
        if !(self.mass_kg > 0.0 && self.mass_kg.is_finite()) {
            return bad("mass_kg", self.mass_kg, "must be > 0");
        }
        if !(self.blade.c2_n_s2_per_m2 > 0.0 && self.blade.c2_n_s2_per_m2.is_finite()) {
            return bad("blade.c2_n_s2_per_m2", self.blade.c2_n_s2_per_m2, "must be > 0 (no blade fit?)");
        }
        if !(self.oars == 1 || self.oars == 2) {
            return bad("oars", self.oars as f64, "must be 1 (sweep) or 2 (sculling)");
        }
        if (self.oars == 1) != self.side.is_some() {
            return bad("oars", self.oars as f64, "a sweep rower (1 oar) has a side, a sculler (2) none");
        }
        if !self.catch_offset_s.is_finite() {
            return bad("catch_offset_s", self.catch_offset_s, "must be finite");
        }
        if (self.profile.handle_path.period() - self.period_s()).abs() > 1e-6 * self.period_s() {
            return bad("rate_spm", self.rate_spm, "must be the rate of her profiles' period");
        }
        Ok(())
    }
}

/// A squad file: rowers taken out of their sessions (`Squad(rowers: [...])`, RON).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Squad")]
pub struct Squad {
    /// The rowers.
    pub rowers: Vec<LineupRower>,
}

impl Squad {
    /// The squad with every name that occurs more than once (seat labels
    /// such as `bow` in several sessions) qualified by its session,
    /// `session:name`: line-ups name rowers, so names must be unique. Names
    /// that still clash (one session given twice) are left for
    /// [`super::rank_lineups`] to refuse.
    pub fn with_unique_names(mut self) -> Squad {
        let names: Vec<String> = self.rowers.iter().map(|r| r.name.clone()).collect();
        for r in &mut self.rowers {
            if names.iter().filter(|n| **n == r.name).count() > 1 {
                r.name = format!("{}:{}", r.session, r.name);
            }
        }
        self
    }

    /// Reads a squad file (RON).
    ///
    /// # Errors
    /// [`LineupError::File`] with the file, line and column, or a rower's
    /// [`LineupRower::validate`] error.
    pub fn load(path: &Path) -> Result<Squad, LineupError> {
        let squad: Squad =
            rowdyn_session::read_ron_file(path).map_err(|e| LineupError::File { path: path.to_owned(), problem: e.to_string() })?;
        for r in &squad.rowers {
            r.validate()?;
        }
        Ok(squad)
    }

    /// The squad as RON text (every number written so that it reads back to the same bits).
    ///
    /// # Errors
    /// [`LineupError::Invalid`] when a value cannot be written (a non-finite number).
    pub fn to_ron(&self) -> Result<String, LineupError> {
        let config = ron::ser::PrettyConfig::new().depth_limit(3);
        ron::ser::to_string_pretty(self, config).map_err(|e| LineupError::Invalid {
            context: "squad".to_owned(),
            field: "file".to_owned(),
            value: e.to_string(),
            limit: "must be writable as RON".to_owned(),
        })
    }

    /// Writes the squad to `path` (RON).
    ///
    /// # Errors
    /// [`LineupError::File`].
    pub fn save(&self, path: &Path) -> Result<(), LineupError> {
        let text = self.to_ron()?;
        std::fs::write(path, text).map_err(|e| LineupError::File { path: path.to_owned(), problem: e.to_string() })
    }
}
