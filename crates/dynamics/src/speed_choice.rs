//! The mean speed the model uses, where it came from and what the physics
//! says of it (docs/model.md §9, "Instruments"): the record of the choice
//! that [`crate::CrewModel::choose_speed`] makes.

use serde::Serialize;

use crate::{Provenance, SpeedEstimates};

/// Where the chosen mean speed came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SpeedSource {
    /// The manifest's `model.v_avg`.
    Manifest,
    /// The manifest's `piece`: its distance over the analysed window.
    Piece,
    /// A sectioned export's own piece: its distance over its duration.
    ExportPiece,
    /// The recording's `Distance` channel.
    Distance,
    /// The recording's `Speed` channel (a calibrated impeller).
    SpeedChannel,
    /// The momentum balance of the gate forces (docs/model.md §9).
    Momentum,
}

impl SpeedSource {
    /// The source as a phrase.
    pub fn describe(self) -> &'static str {
        match self {
            SpeedSource::Manifest => "the manifest's v_avg",
            SpeedSource::Piece => "the manifest's piece distance over the window",
            SpeedSource::ExportPiece => "the export's piece (its distance over its duration)",
            SpeedSource::Distance => "the Distance channel",
            SpeedSource::SpeedChannel => "the Speed channel",
            SpeedSource::Momentum => "the momentum balance of the gate forces (estimated)",
        }
    }

    /// The constants' provenance of a `v_avg` from this source.
    pub fn provenance(self) -> Provenance {
        match self {
            SpeedSource::Manifest => Provenance::Manifest,
            SpeedSource::Piece => Provenance::Piece,
            SpeedSource::ExportPiece => Provenance::File,
            SpeedSource::Distance | SpeedSource::SpeedChannel => Provenance::Measured,
            SpeedSource::Momentum => Provenance::Estimated,
        }
    }
}

/// What the `Distance` channel says.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum DistanceReading {
    /// Every value 0 (or nearly): no GPS or impeller distance.
    AllZero,
    /// It runs backwards over the kept strokes: ignored.
    Backwards {
        /// The slope (m/s).
        slope_mps: f64,
    },
    /// It increases: a mean speed.
    Speed {
        /// Least-squares slope over the kept strokes (m/s).
        mean_mps: f64,
        /// `σ√2/Δt` (m/s), `σ` the RMS residual about the line.
        uncertainty_mps: f64,
        /// `Δt` (s).
        window_s: f64,
    },
}

/// The physics against an instrument.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhysicsCheck {
    /// The instrument's mean speed over the momentum balance's.
    pub ratio: f64,
    /// Whether the instrument lies within the physics' band widened by its own uncertainty.
    pub agrees: bool,
    /// The inputs that alone would bring the momentum balance to the
    /// instrument, smallest move (in units of each input's range) first.
    pub reconcilers: Vec<crate::Reconciler>,
}

/// The mean speed the model uses.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpeedChoice {
    /// Where it came from.
    pub source: SpeedSource,
    /// The value (m/s).
    pub mean_mps: f64,
    /// The band's low end (m/s).
    pub low_mps: f64,
    /// The band's high end (m/s).
    pub high_mps: f64,
    /// The physics' estimates.
    pub estimates: SpeedEstimates,
    /// The `Distance` channel, if recorded.
    pub distance: Option<DistanceReading>,
    /// The `Speed` channel's mean over the kept strokes (m/s), if recorded
    /// and plausible as a speed at all.
    pub speed_channel_mps: Option<f64>,
    /// The physics against the chosen instrument (or the rejected `Speed` channel).
    pub physics_check: Option<PhysicsCheck>,
    /// Sentences for the notes: what was chosen, what was named.
    pub notes: Vec<String>,
}

/// What the data or the manifest give of the mean speed, before the choice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GivenSpeed {
    /// The value (m/s).
    pub mean_mps: f64,
    /// Its source: [`SpeedSource::Manifest`], [`SpeedSource::Piece`] or
    /// [`SpeedSource::ExportPiece`].
    pub source: SpeedSource,
}
