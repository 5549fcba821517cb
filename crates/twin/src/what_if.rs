//! The truth of a rigging question about the recorded crew: a twin with a
//! blade law is simulated again at a changed rigging, every rower keeping
//! the handle work per stroke she does in the recording (docs/model.md §8,
//! "The rower who keeps her effort"), and `truth.json` gets the change in
//! mean speed a rigging model should predict from the recording. Unlike
//! [`crate::TwinChange`] (whose second rigging is the one recorded), the
//! recording stays at the spec's rigging: this is the answer to a
//! question asked of it ("+2 cm inboard for every rower").

use rowdyn_dynamics::{solve_periodic, Effort, ForwardCrew, ForwardSettings, OarGeometry, PeriodicState, Seat, SolveOptions};

use crate::{Twin, TwinError, WhatIf, WhatIfTruth};

impl WhatIf {
    fn applies_to(&self, seat: Seat) -> bool {
        self.seats.is_empty() || self.seats.contains(&seat)
    }
}

impl Twin {
    /// Checks the spec's `what_if` questions; `context` names the twin.
    pub(crate) fn check_what_if(spec: &crate::TwinSpec, context: &str) -> Result<(), TwinError> {
        let invalid = |field: &str, value: String, limit: &str| TwinError::InvalidValue {
            context: context.to_owned(),
            field: field.to_owned(),
            value,
            limit: limit.to_owned(),
        };
        if spec.what_if.is_empty() {
            return Ok(());
        }
        if spec.blade.is_none() {
            return Err(invalid(
                "what_if",
                format!("{} questions", spec.what_if.len()),
                "a rigging question needs a blade law (`blade: Some(TwinBlade(...))`): only a forward simulation answers it",
            ));
        }
        if !spec.pieces.is_empty() {
            return Err(invalid("what_if", format!("{} questions", spec.what_if.len()), "is answered for one piece, not an outing"));
        }
        for q in &spec.what_if {
            if let Some(seat) = q.seats.iter().find(|s| !spec.rowers.iter().any(|r| r.seat == **s)) {
                return Err(invalid("what_if.seats", seat.to_string(), "must be a seat of the crew"));
            }
            let finite_below = |v: f64| v.is_finite() && v.abs() < 0.3;
            if !finite_below(q.inboard_m) {
                return Err(invalid("what_if.inboard_m", format!("{}", q.inboard_m), "must be a change below 0.3 m"));
            }
            if !finite_below(q.foot_stretcher_m) {
                return Err(invalid("what_if.foot_stretcher_m", format!("{}", q.foot_stretcher_m), "must be a change below 0.3 m"));
            }
            for (field, v) in [("what_if.blade_area", q.blade_area), ("what_if.power", q.power)] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(invalid(field, format!("{v}"), "must be > 0"));
                }
            }
        }
        Ok(())
    }

    /// Answers every `what_if` question of the spec from the recorded
    /// rigging's forward crew and periodic state.
    ///
    /// # Errors
    /// A changed rigging without a periodic steady state (named with its question).
    pub(crate) fn what_if_truth(&self, crew: &ForwardCrew, recorded: &PeriodicState) -> Result<Vec<WhatIfTruth>, TwinError> {
        let settings = ForwardSettings::default();
        let mut answers = Vec::with_capacity(self.spec.what_if.len());
        for q in &self.spec.what_if {
            let mut changed = crew.clone();
            let mut inboard = Vec::with_capacity(changed.rowers.len());
            for (i, r) in changed.rowers.iter_mut().enumerate() {
                let work = recorded.result.rowers[i].handle_j;
                let recorded_inboard = self.crew.rowers[i].rigging.inboard_m;
                if q.applies_to(r.seat) {
                    // The same oar with its button moved (docs/model.md §7): length fixed.
                    r.oar = OarGeometry::new(
                        self.crew.oar.length_m,
                        recorded_inboard + q.inboard_m,
                        self.crew.oar.handle_center_m,
                        self.crew.oar.blade_center_m,
                        self.crew.oar.mass_kg,
                    );
                    r.handle_shift_m += q.foot_stretcher_m;
                    r.blade.c2_n_s2_per_m2 *= q.blade_area;
                    r.effort = Effort::Work(work * q.power);
                    inboard.push(recorded_inboard + q.inboard_m);
                } else {
                    r.effort = Effort::Work(work);
                    inboard.push(recorded_inboard);
                }
            }
            let options = SolveOptions {
                start_speed_mps: Some(recorded.start_speed_mps),
                efforts: Some(recorded.efforts.clone()),
                ..SolveOptions::default()
            };
            let state = solve_periodic(&changed, &settings, &options).map_err(|e| TwinError::InvalidValue {
                context: format!("twin `{}`", self.spec.name),
                field: "what_if".to_owned(),
                value: q.name.clone(),
                limit: format!("the changed rigging must reach a periodic steady state: {e}"),
            })?;
            let base = recorded.result.mean_speed_mps;
            answers.push(WhatIfTruth {
                question: q.clone(),
                base_mean_speed_mps: base,
                mean_speed_mps: state.result.mean_speed_mps,
                mean_speed_change_mps: state.result.mean_speed_mps - base,
                work_j: state.result.rowers.iter().map(|a| a.handle_j).collect(),
                effort: state.efforts.clone(),
                inboard_m: inboard,
                iterations: state.iterations,
            });
        }
        Ok(answers)
    }
}
