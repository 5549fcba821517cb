//! Which mean speed the model uses, and why (docs/model.md §9, "Instruments").
//!
//! An instrument, when the data carry a good one, gives `v̄`: the
//! manifest's own `v_avg`, a piece's distance over its time, a `Distance`
//! channel that increases (`v̄ = Δd/Δt` by least squares over the kept
//! strokes, band `±σ√2/Δt` for a fix noise `σ`), or a `Speed` channel that
//! reads like a calibrated impeller. Otherwise the physics gives it: the
//! momentum balance of [`crate::SpeedEstimates`], with its band. Either
//! way the physics is checked against the instrument: a `Speed` channel
//! outside the physics' band is named ("reads 8 % low") and not used; a
//! distance or a given `v_avg` outside it is a named disagreement with the
//! inputs that would reconcile them.

use rowdyn_signal::Channel;

use crate::{BandedSpeed, CrewModel, DistanceReading, GivenSpeed, InputShift, PhysicsCheck, SpeedChoice, SpeedInput, SpeedSource};

impl CrewModel {
    /// The `Distance` channel over the kept strokes, if recorded.
    pub fn distance_reading(&self) -> Option<DistanceReading> {
        let recording = &self.stroke.filtered;
        let distance = recording.get(&Channel::BOAT_DISTANCE)?;
        let kept = &self.stroke.strokes.kept;
        let (first, last) = (kept.first()?.catch, kept.last()?.next_catch.min(distance.len()));
        let points: Vec<(f64, f64)> =
            (first..last).filter(|&k| distance[k].is_finite()).map(|k| (recording.time_s[k], distance[k])).collect();
        if points.len() < 2 {
            return None;
        }
        if points.iter().all(|(_, d)| d.abs() < 0.5) {
            return Some(DistanceReading::AllZero);
        }
        let n = points.len() as f64;
        let (mt, md) = points.iter().fold((0.0, 0.0), |(a, b), (t, d)| (a + t / n, b + d / n));
        let (stt, std) = points.iter().fold((0.0, 0.0), |(a, b), (t, d)| (a + (t - mt) * (t - mt), b + (t - mt) * (d - md)));
        let slope = std / stt;
        // A NaN slope (no time span) counts as not increasing.
        if slope.is_nan() || slope <= 0.0 {
            return Some(DistanceReading::Backwards { slope_mps: slope });
        }
        let residual = (points.iter().map(|(t, d)| (d - md - slope * (t - mt)).powi(2)).sum::<f64>() / n).sqrt();
        let window_s = points[points.len() - 1].0 - points[0].0;
        Some(DistanceReading::Speed { mean_mps: slope, uncertainty_mps: residual * 2.0_f64.sqrt() / window_s, window_s })
    }

    /// Chooses the mean speed (module docs), in this order: an export's own
    /// piece; a calibrated `Speed` channel the momentum balance agrees with
    /// (or cannot check); the manifest's piece or `v_avg` (`given`); a
    /// `Distance` channel that increases; the momentum balance. A `Speed`
    /// channel the physics contradicts is named and passed over.
    pub fn choose_speed(&self, given: Option<GivenSpeed>) -> SpeedChoice {
        let estimates = self.speed_estimates();
        let distance = self.distance_reading();
        let channel = self.speed_channel.as_ref().filter(|c| c.rejection().is_none()).map(|c| c.mean_mps);
        let mut choice = SpeedChoice {
            source: SpeedSource::Momentum,
            mean_mps: self.constants.v_avg,
            low_mps: self.constants.v_avg,
            high_mps: self.constants.v_avg,
            estimates,
            distance,
            speed_channel_mps: channel,
            physics_check: None,
            notes: Vec::new(),
        };
        match &choice.distance {
            Some(DistanceReading::AllZero) => {
                choice.notes.push("the Distance channel reads 0 throughout: no GPS or impeller distance".to_owned())
            }
            Some(DistanceReading::Backwards { slope_mps }) => {
                choice.notes.push(format!("the Distance channel runs backwards over the kept strokes ({slope_mps:+.3} m/s): ignored"))
            }
            _ => {}
        }
        if let Some(g) = given.filter(|g| g.source == SpeedSource::ExportPiece) {
            return self.instrument_choice(choice, g.source, g.mean_mps, 0.0);
        }
        if let Some(value) = channel {
            match choice.estimates.momentum.clone() {
                None => {
                    choice.notes.push(format!(
                        "mean speed {value:.3} m/s from the Speed channel (the momentum balance gives no speed to check it against)"
                    ));
                    return SpeedChoice { source: SpeedSource::SpeedChannel, mean_mps: value, low_mps: value, high_mps: value, ..choice };
                }
                Some(m) => {
                    let check = self.physics_check(&m, value, 0.0);
                    if check.agrees {
                        return SpeedChoice {
                            source: SpeedSource::SpeedChannel,
                            mean_mps: value,
                            low_mps: value,
                            high_mps: value,
                            physics_check: Some(check),
                            ..choice
                        };
                    }
                    choice.notes.push(format!(
                        "the Speed channel reads {:.0} % {} ({value:.3} m/s against the momentum balance's {:.3} [{:.3}, {:.3}] m/s){}: not used",
                        (check.ratio - 1.0).abs() * 100.0,
                        if check.ratio < 1.0 { "low" } else { "high" },
                        m.mean_mps,
                        m.low_mps,
                        m.high_mps,
                        unit_hint(check.ratio)
                    ));
                    choice.physics_check = Some(check);
                }
            }
        }
        if let Some(g) = given {
            return self.instrument_choice(choice, g.source, g.mean_mps, 0.0);
        }
        if let Some(DistanceReading::Speed { mean_mps, uncertainty_mps, .. }) = choice.distance {
            choice.notes.push(format!("mean speed {mean_mps:.3} m/s from {}", SpeedSource::Distance.describe()));
            return self.instrument_choice(choice, SpeedSource::Distance, mean_mps, uncertainty_mps);
        }
        self.momentum_choice(choice)
    }

    /// `choice` set to an instrument's `mean_mps` (± `uncertainty`), checked
    /// against the momentum balance; a disagreement is a note naming the
    /// inputs that would reconcile them.
    fn instrument_choice(&self, mut choice: SpeedChoice, source: SpeedSource, mean_mps: f64, uncertainty: f64) -> SpeedChoice {
        if let Some(m) = choice.estimates.momentum.clone() {
            let check = self.physics_check(&m, mean_mps, uncertainty);
            if !check.agrees {
                choice.notes.push(disagreement(source, mean_mps, &check));
            }
            // A rejected Speed channel's check stays the one reported.
            if choice.physics_check.is_none() {
                choice.physics_check = Some(check);
            }
        }
        SpeedChoice { source, mean_mps, low_mps: mean_mps - uncertainty, high_mps: mean_mps + uncertainty, ..choice }
    }

    fn momentum_choice(&self, mut choice: SpeedChoice) -> SpeedChoice {
        match &choice.estimates.momentum {
            Some(BandedSpeed { mean_mps, low_mps, high_mps, .. }) => {
                let (mean_mps, low_mps, high_mps) = (*mean_mps, *low_mps, *high_mps);
                choice.notes.push(format!(
                    "mean speed {mean_mps:.3} m/s [{low_mps:.3}, {high_mps:.3}] estimated from the momentum balance of the gate forces (no instrument gives it)"
                ));
                choice = SpeedChoice { mean_mps, low_mps, high_mps, ..choice };
            }
            // No estimate: the model's own v_avg, as it came.
            None => choice.notes.push(format!(
                "the momentum balance gives no speed (the blades' mean push does not balance any positive speed): v_avg {:.3} m/s kept",
                self.constants.v_avg
            )),
        }
        if let Some(c) = &choice.estimates.contradiction {
            choice.notes.push(c.describe());
        }
        SpeedChoice { source: SpeedSource::Momentum, ..choice }
    }

    /// The momentum balance `estimate` against an instrument's `value`
    /// (± `uncertainty`).
    fn physics_check(&self, estimate: &BandedSpeed, value: f64, uncertainty: f64) -> PhysicsCheck {
        let agrees = value + uncertainty >= estimate.low_mps && value - uncertainty <= estimate.high_mps;
        let rule = crate::SpeedBandRule::for_model(self);
        let reconcilers = if agrees {
            Vec::new()
        } else {
            crate::speed_estimate::reconcilers(&rule, |shift: &InputShift| Some(self.momentum_speed_mps(shift)? - value))
        };
        PhysicsCheck { ratio: value / estimate.mean_mps, agrees, reconcilers }
    }
}

/// A speed ratio that is a unit's factor, as a question: 3.6 is km/h read
/// as m/s, 1.944 knots.
fn unit_hint(ratio: f64) -> &'static str {
    const UNITS: [(f64, &str); 4] = [
        (3.6, ", 3.6×: in km/h but read as m/s?"),
        (1.0 / 3.6, ", 1/3.6×: in m/s but declared km/h?"),
        (1.943_844, ", 1.94×: in knots but read as m/s?"),
        (2.236_936, ", 2.24×: in mph but read as m/s?"),
    ];
    UNITS.iter().find(|(factor, _)| (ratio / factor - 1.0).abs() < 0.05).map_or("", |(_, hint)| hint)
}

fn disagreement(source: SpeedSource, value: f64, check: &PhysicsCheck) -> String {
    let causes: Vec<String> = check
        .reconcilers
        .iter()
        .filter(|r| r.input != SpeedInput::RestTime)
        .map(|r| format!("{} ({:.1} × its uncertainty)", r.input.describe(r.shift), r.ranges))
        .collect();
    let causes =
        if causes.is_empty() { "no single input explains it".to_owned() } else { format!("it would take {}", causes.join(", or ")) };
    format!(
        "{} gives {value:.3} m/s, {:.0} % {} than the momentum balance of the gate forces allows: {causes}",
        source.describe(),
        (check.ratio - 1.0).abs() * 100.0,
        if check.ratio < 1.0 { "slower" } else { "faster" }
    )
}
