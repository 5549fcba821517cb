//! Every gate of a filtered recording measured once for all the sections
//! of `analyze` that read it — the synchrony (docs/model.md §2.3), the
//! signatures (§2.7) and the coach's table (§3.1): the angle's sine and
//! cosine, the gate force perpendicular to the oar `F_pin = F_X·cos θ +
//! F_Y·sin θ` ((3.5)) and the gate's own strokes
//! ([`rowdyn_signal::gate_strokes`]) over the kept strokes. Each section
//! used to compute them for itself; the values are the same numbers, only
//! computed once.

use rayon::prelude::*;
use rowdyn_signal::{gate_strokes, Channel, ChannelKind, GateStroke, Recording, Seat, Side, Stroke};

use crate::{Crew, CrewStroke};

/// One gate, sample by sample and stroke by stroke.
#[derive(Debug, Clone)]
pub struct GateTrace<'a> {
    /// The gate's seat.
    pub seat: Seat,
    /// Its side.
    pub side: Side,
    /// The gate angle θ (rad).
    pub angle: &'a [f64],
    /// `sin θ`, sample by sample.
    pub sin: Vec<f64>,
    /// `cos θ`, sample by sample.
    pub cos: Vec<f64>,
    /// `F_pin = F_X·cos θ + F_Y·sin θ` (N, docs/model.md (3.5)).
    pub pin_force_n: Vec<f64>,
    /// The gate's own stroke in each of the strokes it was measured over.
    pub strokes: Vec<Option<GateStroke>>,
    /// The recording's sample rate (Hz).
    pub recording_rate_hz: f64,
    /// The recording's first time (s).
    pub recording_t0_s: f64,
}

impl<'a> GateTrace<'a> {
    /// The gate of `seat` on `side` of `recording` over `strokes`; `None`
    /// when its angle or a force channel is missing.
    pub fn of(recording: &'a Recording, strokes: &[Stroke], seat: Seat, side: Side) -> Option<GateTrace<'a>> {
        let gate = |kind| recording.get(&Channel::gate(kind, seat, Some(side)));
        let (angle, fx, fy) = (gate(ChannelKind::GateAngle)?, gate(ChannelKind::GateForceX)?, gate(ChannelKind::GateForceY)?);
        let (sin, cos): (Vec<f64>, Vec<f64>) = angle.iter().map(|th| th.sin_cos()).unzip();
        let pin_force_n = cos.iter().zip(&sin).zip(fx.iter().zip(fy)).map(|((c, s), (x, y))| x * c + y * s).collect();
        Some(GateTrace {
            seat,
            side,
            angle,
            sin,
            cos,
            pin_force_n,
            strokes: gate_strokes(angle, &recording.time_s, strokes),
            recording_rate_hz: recording.sample_rate_hz,
            recording_t0_s: recording.time_s.first().copied().unwrap_or(0.0),
        })
    }
}

/// Every gate of a crew (those with their three channels).
#[derive(Debug, Clone)]
pub struct CrewGates<'a> {
    /// The recording they were measured on.
    pub recording: &'a Recording,
    /// Strokes they were measured over.
    pub strokes: &'a [Stroke],
    gates: Vec<GateTrace<'a>>,
}

impl<'a> CrewGates<'a> {
    /// The gates of `crew` in the kept strokes of `stroke`, on its filtered recording.
    pub fn of(stroke: &'a CrewStroke, crew: &Crew) -> CrewGates<'a> {
        CrewGates::of_strokes(&stroke.filtered, &stroke.strokes.kept, crew)
    }

    /// The gates of `crew` in `strokes` of `recording`, one gate a task
    /// (each is measured alone: the same numbers on any number of cores).
    pub fn of_strokes(recording: &'a Recording, strokes: &'a [Stroke], crew: &Crew) -> CrewGates<'a> {
        let wanted: Vec<(Seat, Side)> = crew.rowers.iter().flat_map(|r| r.gate_sides().iter().map(move |side| (r.seat, *side))).collect();
        let gates = wanted.par_iter().filter_map(|&(seat, side)| GateTrace::of(recording, strokes, seat, side)).collect();
        CrewGates { recording, strokes, gates }
    }

    /// The gate of `seat` on `side`; `None` when a channel of it is missing.
    pub fn gate(&self, seat: Seat, side: Side) -> Option<&GateTrace<'a>> {
        self.gates.iter().find(|g| g.seat == seat && g.side == side)
    }
}
