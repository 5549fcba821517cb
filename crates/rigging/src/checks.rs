//! The validity checks of a rigging change (thesis appendix C, docs/model.md
//! §7), the same for every engine but for which factors its mode can use.

use std::ops::ControlFlow;

use crate::baseline::Baseline;
use crate::change::RiggingChange;
use crate::error::Infeasible;
use crate::mode::Mode;
use crate::param::Param;

/// What the checks ask of an engine: which of the factors its mode uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Rules {
    /// The mode, for the messages.
    pub(crate) mode: Mode,
    /// It has a blade law, so a blade area factor means something.
    pub(crate) blade_law: bool,
    /// It keeps each rower's work, so a power factor means something.
    pub(crate) keeps_work: bool,
    /// It moves a shifted stroke's profiles itself, so the checks see that
    /// her drive stays inside the stroke (the lever engines check it when
    /// they move her outcome).
    pub(crate) checks_catch_shift: bool,
}

/// Hands every failure to `found`; returns from the enclosing check when it says stop.
macro_rules! fail {
    ($found:expr, $e:expr) => {
        if $found($e).is_break() {
            return ControlFlow::Break(());
        }
    };
}

impl Baseline {
    /// The first validity check of rower index `i`'s change that fails.
    pub(crate) fn validate_rower_at(&self, rules: &Rules, i: usize, change: &RiggingChange) -> Result<(), Infeasible> {
        let mut first = None;
        self.check_rower(rules, i, change, &mut |e| {
            first = Some(e);
            ControlFlow::Break(())
        });
        first.map_or(Ok(()), Err)
    }

    /// Every validity check that `change` (one per rower, bow first) fails:
    /// each rower's own checks in order, bow first, then every neighbouring pair.
    pub(crate) fn violations_at(&self, rules: &Rules, change: &[RiggingChange]) -> Vec<Infeasible> {
        let mut all = Vec::new();
        for (i, c) in change.iter().enumerate() {
            self.check_rower(rules, i, c, &mut |e| {
                all.push(e);
                ControlFlow::Continue(())
            });
        }
        for i in 1..change.len() {
            if let Err(e) = self.validate_pair(i - 1, change[i - 1].foot_stretcher_m, change[i].foot_stretcher_m) {
                all.push(e);
            }
        }
        all
    }

    /// Runs the checks of one rower's change, handing every failure to
    /// `found` until it says stop. One implementation for the sweep (first
    /// failure) and for the list of every violation.
    fn check_rower(&self, rules: &Rules, i: usize, change: &RiggingChange, found: &mut dyn FnMut(Infeasible) -> ControlFlow<()>) {
        if self.check_factors(rules, i, change, found).is_continue() {
            let _ = self.check_geometry(i, change, found);
        }
    }

    /// Every change finite, the factors positive and usable in the mode, a
    /// catch shift the mode moves itself inside the stroke. `Break` when
    /// `found` said stop or a change is not finite (the other checks would
    /// then compare NaNs).
    fn check_factors(
        &self,
        rules: &Rules,
        i: usize,
        change: &RiggingChange,
        found: &mut dyn FnMut(Infeasible) -> ControlFlow<()>,
    ) -> ControlFlow<()> {
        let seat = self.rowers[i].seat;
        let mut finite = true;
        for p in Param::ALL {
            let v = change.get(p);
            if !v.is_finite() {
                finite = false;
                fail!(
                    found,
                    Infeasible::Invalid { seat, parameter: p.column().to_owned(), value: v, limit: "must be a finite change".to_owned() }
                );
            }
        }
        if !finite {
            return ControlFlow::Break(());
        }
        let factor = |parameter: &str, value: f64, limit: &str| Infeasible::InvalidFactor {
            seat,
            parameter: parameter.to_owned(),
            value,
            limit: limit.to_owned(),
        };
        if change.blade_area <= 0.0 {
            fail!(found, factor("blade_area", change.blade_area, "must be > 0: a blade needs an area to push"));
        }
        if change.power <= 0.0 {
            fail!(found, factor("power", change.power, "must be > 0: a rower who does no work cannot row"));
        }
        let mode = rules.mode;
        if (change.blade_area - 1.0).abs() > 1e-12 && !rules.blade_law {
            fail!(
                found,
                factor(
                    "blade_area",
                    change.blade_area,
                    &format!("changes nothing in mode {}: only Hydrodynamic has a blade law", mode.name())
                )
            );
        }
        if (change.power - 1.0).abs() > 1e-12 && !rules.keeps_work {
            fail!(
                found,
                factor(
                    "power",
                    change.power,
                    &format!("needs mode Hydrodynamic or PowerConstrained (mode {} keeps the force, not the work)", mode.name()),
                )
            );
        }
        if change.catch_shift_ms != 0.0 && rules.checks_catch_shift {
            // Her drive must stay inside the stroke, as the lever engines ask.
            if let Err(e) = self.check_catch_shift(i, change.catch_shift_ms) {
                fail!(found, e);
            }
        }
        ControlFlow::Continue(())
    }

    /// The oar, the span or spread, the handles' overlap and the stretcher.
    fn check_geometry(&self, i: usize, change: &RiggingChange, found: &mut dyn FnMut(Infeasible) -> ControlFlow<()>) -> ControlFlow<()> {
        let r = &self.rowers[i];
        let limits = &self.options.limits;
        let bad = |parameter: &str, value: f64, limit: String| Infeasible::Invalid {
            seat: r.seat,
            parameter: parameter.to_owned(),
            value,
            limit,
        };
        let length = r.length_m + change.oar_length_m;
        let inboard = r.inboard_m + change.inboard_m;
        let span = r.span_m + change.span_m;
        let span_name = if r.sweep { "spread" } else { "span" };
        if inboard - self.handle_center_m <= 0.0 {
            fail!(found, bad("inboard", inboard, format!("must exceed the handle centre offset {} m", self.handle_center_m)));
        }
        if length <= inboard {
            fail!(found, bad("inboard", inboard, format!("must be shorter than the oar ({length} m)")));
        }
        if length - inboard - self.blade_center_m <= 0.0 {
            fail!(
                found,
                bad("oar_length", length, format!("leaves an outboard shorter than the blade centre offset {} m", self.blade_center_m))
            );
        }
        // Span, or twice the spread for a sweep rower.
        let width = if r.sweep { 2.0 * span } else { span };
        let width_name = if r.sweep { "2·spread" } else { "span" };
        if width < self.hull_width_m {
            fail!(found, bad(width_name, width, format!("must not be smaller than the hull width {} m", self.hull_width_m)));
        }
        if width < inboard {
            fail!(found, bad(width_name, width, format!("must not be smaller than the inboard {inboard} m")));
        }
        if !r.sweep {
            let overlap = 2.0 * inboard - span;
            if overlap > limits.max_handle_overlap_m {
                fail!(found, bad("handle overlap 2·inboard − span", overlap, format!("must not exceed {} m", limits.max_handle_overlap_m)));
            }
        }
        if span <= 0.0 {
            fail!(found, bad(span_name, span, "must be > 0".to_owned()));
        }
        // A changed parameter stays within real equipment (Limits::equipment).
        let ranges = &limits.equipment;
        let (span_range, length_range, inboard_range, kind) = if r.sweep {
            (ranges.spread_m, ranges.sweep_oar_length_m, ranges.sweep_inboard_m, "a sweep oar")
        } else {
            (ranges.span_m, ranges.scull_length_m, ranges.scull_inboard_m, "a scull")
        };
        for (changed, name, value, range) in [
            (change.span_m != 0.0, span_name, span, span_range),
            (change.oar_length_m != 0.0, "oar_length", length, length_range),
            (change.inboard_m != 0.0, "inboard", inboard, inboard_range),
        ] {
            if changed && !(range[0]..=range[1]).contains(&value) {
                let limit = format!("must stay within {}–{} m for {kind} (the range of real equipment)", range[0], range[1]);
                fail!(found, bad(name, value, limit));
            }
        }
        if change.foot_stretcher_m > limits.stretcher_stern_of_pin_m {
            fail!(
                found,
                bad(
                    "foot_stretcher",
                    change.foot_stretcher_m,
                    format!("moves the stretcher behind its own gate (it sits {} m sternward of the pin)", limits.stretcher_stern_of_pin_m),
                )
            );
        }
        ControlFlow::Continue(())
    }

    /// Every neighbouring pair of `changes` (one per rower, bow first).
    pub(crate) fn validate_neighbours_at(&self, changes: &[RiggingChange]) -> Result<(), Infeasible> {
        for i in 1..self.rowers.len().min(changes.len()) {
            self.validate_pair(i - 1, changes[i - 1].foot_stretcher_m, changes[i].foot_stretcher_m)?;
        }
        Ok(())
    }

    /// The check between neighbouring rowers: their spaces must not overlap.
    pub(crate) fn validate_pair(&self, bow: usize, bow_shift: f64, stern_shift: f64) -> Result<(), Infeasible> {
        // Seat `bow+1` sits sternward of seat `bow`; its space closes on the
        // bow rower's when it moves towards the bow or hers moves sternward.
        let closing = stern_shift - bow_shift;
        let limit = self.options.limits.rower_clearance_m;
        if closing > limit {
            return Err(Infeasible::SpacesOverlap {
                bow_seat: self.rowers[bow].seat,
                stern_seat: self.rowers[bow + 1].seat,
                bow_shift_m: bow_shift,
                stern_shift_m: stern_shift,
                closing_m: closing,
                limit_m: limit,
            });
        }
        Ok(())
    }
}
