//! Each rower's force–angle signature and how alike the crew's are
//! (docs/model.md §2.7; the measure is [`rowdyn_signal::similarity`]'s).
//!
//! The force is the gate force perpendicular to the oar, `F_pin` (docs/model.md
//! (3.5)), and the strokes are each oar's *own* (its own catch, finish and
//! next catch, [`rowdyn_signal::gate_strokes`]), so a rower who is late on
//! the stroke seat is not cut off at the stroke seat's catch. Each oar's
//! drive curve (§2.7, 50 points) is normalised to unit mean (unit work per
//! radian); a sculler's two oars are averaged.

use rowdyn_signal::{
    force_angle_curve, similarity_matrix, GateStroke, NormalisedSignature, PhaseCurve, Recording, Seat, Side, SimilarityMatrix, Stroke,
    StrokeSet,
};
use serde::Serialize;

use crate::{Crew, CrewGates, CrewStroke, DynamicsError, GateTrace, Rower};

/// Points per drive of a signature (docs/model.md §2.7's default).
pub const SIGNATURE_POINTS: usize = 50;

/// One rower's signature.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowerSignature {
    /// Her seat.
    pub seat: Seat,
    /// Her drive curve normalised to unit mean force, catch → finish.
    pub normalised: NormalisedSignature,
    /// Her drive curve in newtons against the gate angle (one oar; a
    /// sculler's first oar), not in JSON.
    #[serde(skip)]
    pub drive: PhaseCurve,
    /// Strokes it is averaged over (per oar).
    pub strokes: usize,
}

/// The crew's signatures and their similarity (`analyze --json` key `signatures`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CrewSignatures {
    /// What is compared, in words.
    pub measure: &'static str,
    /// The seats, in the order of the matrices' rows and columns.
    pub seats: Vec<Seat>,
    /// Each rower's signature.
    pub rowers: Vec<RowerSignature>,
    /// Every pair's correlation and RMS difference.
    #[serde(flatten)]
    pub matrix: SimilarityMatrix,
    /// The seat whose signature is least like the others' (three rowers or more).
    pub odd_one_out_seat: Option<Seat>,
}

/// The measure, as reported.
pub const SIGNATURE_MEASURE: &str = "gate force perpendicular to the oar over each oar's own drive, 50 points of the normalised arc, \
     divided by its mean (unit work per radian); correlation = Pearson's r, rms_difference = RMS of the difference in units of the mean force";

impl CrewSignatures {
    /// The signatures of every rower of `stroke` (its kept strokes on its filtered recording).
    ///
    /// # Errors
    /// A rower whose signature cannot be built (missing gate channel, no
    /// stroke of her own, no pull), named by seat.
    pub fn of(stroke: &CrewStroke, crew: &Crew) -> Result<CrewSignatures, DynamicsError> {
        CrewSignatures::of_strokes(&stroke.filtered, &stroke.strokes.kept, crew)
    }

    /// The signatures over `strokes` (cut at the reference catches) of `recording`.
    ///
    /// # Errors
    /// As [`CrewSignatures::of`].
    pub fn of_strokes(recording: &Recording, strokes: &[Stroke], crew: &Crew) -> Result<CrewSignatures, DynamicsError> {
        CrewSignatures::of_gates(&CrewGates::of_strokes(recording, strokes, crew), crew)
    }

    /// The signatures over the strokes `gates` were measured over.
    ///
    /// # Errors
    /// As [`CrewSignatures::of`].
    pub fn of_gates(gates: &CrewGates, crew: &Crew) -> Result<CrewSignatures, DynamicsError> {
        let rowers = crew
            .rowers
            .iter()
            .map(|r| signature_of_gates(r, |side| gates.gate(r.seat, side).map(std::borrow::Cow::Borrowed), gates.strokes.len()))
            .collect::<Result<Vec<_>, _>>()?;
        let refs: Vec<&NormalisedSignature> = rowers.iter().map(|r| &r.normalised).collect();
        let matrix = similarity_matrix(&refs)?;
        let odd_one_out_seat = matrix.odd_one_out.map(|i| rowers[i].seat);
        Ok(CrewSignatures { measure: SIGNATURE_MEASURE, seats: crew.seats(), rowers, matrix, odd_one_out_seat })
    }

    /// The crew's mean normalised shape.
    ///
    /// # Errors
    /// Never for a crew built by [`CrewSignatures::of`] (one grid); kept fallible for others.
    pub fn mean_shape(&self) -> Result<NormalisedSignature, DynamicsError> {
        let refs: Vec<&NormalisedSignature> = self.rowers.iter().map(|r| &r.normalised).collect();
        Ok(NormalisedSignature::mean_of(&refs)?)
    }
}

/// One rower's signature over her own strokes.
///
/// # Errors
/// [`DynamicsError::InvalidValue`] naming the rower and the gate: a gate
/// channel missing, no stroke of her own, or a drive without force to
/// normalise.
pub fn rower_signature(recording: &Recording, strokes: &[Stroke], rower: &Rower) -> Result<RowerSignature, DynamicsError> {
    signature_of_gates(rower, |side| GateTrace::of(recording, strokes, rower.seat, side).map(std::borrow::Cow::Owned), strokes.len())
}

/// [`rower_signature`] of her gates as `gate` gives them (measured over `strokes` strokes).
fn signature_of_gates<'g, 'a: 'g>(
    rower: &Rower,
    gate: impl Fn(Side) -> Option<std::borrow::Cow<'g, GateTrace<'a>>>,
    strokes: usize,
) -> Result<RowerSignature, DynamicsError> {
    let context = || format!("signature of {}", rower.label());
    let mut normalised = Vec::new();
    let mut first_drive = None;
    let mut counted = usize::MAX;
    for side in rower.gate_sides() {
        let trace = gate(*side).ok_or_else(|| DynamicsError::InvalidValue {
            context: context(),
            field: format!("{side:?} gate"),
            value: "missing".to_owned(),
            limit: "needs the gate's angle and both force channels".to_owned(),
        })?;
        let own = own_strokes(trace.recording_rate_hz, trace.recording_t0_s, trace.angle, &trace.strokes);
        if own.kept.is_empty() {
            return Err(DynamicsError::InvalidValue {
                context: context(),
                field: format!("{side:?} gate strokes"),
                value: "0".to_owned(),
                limit: format!("none of the {strokes} strokes has an own catch and finish of this oar"),
            });
        }
        counted = counted.min(own.kept.len());
        let curve = force_angle_curve(trace.angle, &trace.pin_force_n, &own, SIGNATURE_POINTS)?;
        normalised.push(NormalisedSignature::from_drive(&curve.drive).map_err(|e| DynamicsError::InvalidValue {
            context: context(),
            field: format!("{side:?} drive force"),
            value: e.to_string(),
            limit: "a signature needs a pull".to_owned(),
        })?);
        first_drive.get_or_insert(curve.drive);
    }
    let refs: Vec<&NormalisedSignature> = normalised.iter().collect();
    Ok(RowerSignature {
        seat: rower.seat,
        normalised: NormalisedSignature::mean_of(&refs)?,
        drive: first_drive.unwrap_or_default(),
        strokes: counted,
    })
}

/// This oar's own strokes (its own catch, finish and next catch, as sample
/// indices) of its `gates` on a recording sampled at `fs` from `t0`;
/// strokes it has none for are left out.
fn own_strokes(fs: f64, t0: f64, angle: &[f64], gates: &[Option<GateStroke>]) -> StrokeSet {
    let index = |t: f64| ((t - t0) * fs).round().max(0.0) as usize;
    let kept = gates
        .iter()
        .flatten()
        .map(|g| Stroke::new(index(g.catch_time_s), index(g.finish_time_s), index(g.next_catch_time_s)))
        .filter(|s| s.catch < s.finish && s.finish < s.next_catch && s.next_catch < angle.len())
        .collect();
    StrokeSet { catches: Vec::new(), kept, dropped: Vec::new(), sample_rate_hz: fs }
}
