//! # rowdyn-signal
//!
//! Turns a raw in-boat recording into averaged strokes: units, the canonical
//! CSV reader, zero-phase Butterworth filtering that matches scipy, catch
//! detection, stroke segmentation with a duration filter, resampling and
//! averaging, periodic derivatives, force–angle curves, velocity from
//! acceleration and steady-pace segments. It knows nothing about rowers'
//! masses or oars: that is `rowdyn-dynamics`.
//!
//! The specification is `MODEL.md` §1–2 of the rowdyn repository.

#![deny(missing_docs)]

mod average;
mod catches;
mod derivative;
mod error;
mod filter;
mod integrate;
mod powerline;
mod read;
mod recording;
mod signature;
mod steady;
mod strokes;
mod units;
mod velocity;

pub use average::{average_strokes, resample_stroke, AveragedStroke, ChannelAverage, ChannelSpec};
pub use catches::{detect_catches, find_finish};
pub use derivative::{periodic_derivative, periodic_second_derivative, spectral_derivative};
pub use error::SignalError;
pub use filter::{Butterworth, FilterKind, FilterSettings};
pub use integrate::{cumulative_trapezoid, periodic_cumulative_trapezoid};
pub use powerline::{parse_powerline, read_powerline, GateSide, PowerLineOptions};
pub use read::{parse_csv, read_csv, ChannelRequest, GapPolicy, ReadOptions, MAX_GAP_SAMPLES};
pub use recording::Recording;
pub use signature::{force_angle_curve, ForceAngleCurve, PhaseCurve};
pub use steady::{steady_segments, SteadySegment, SteadySettings};
pub use strokes::{filter_durations, parabolic_vertex_offset, segment_strokes, DroppedStroke, Stroke, StrokeSet, StrokeSettings};
pub use units::{AngleUnit, ChannelKind, ForceUnit, LengthUnit, Units, NEWTONS_PER_KGF};
pub use velocity::velocity_from_acceleration;
