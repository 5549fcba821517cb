//! # rowdyn-signal
//!
//! Turns a raw in-boat recording into averaged strokes: seats, sides and
//! typed channel names ([`Channel`]), units, the canonical
//! CSV reader, zero-phase Butterworth filtering that matches scipy, catch
//! detection, stroke segmentation with a duration filter, resampling and
//! averaging, periodic derivatives, force–angle curves, velocity from
//! acceleration and steady-pace segments. It knows nothing about rowers'
//! masses or oars: that is `rowdyn-dynamics`.
//!
//! The specification is `docs/model.md` §1–2 of the rowdyn repository.
//!
//! ## Example: from a raw angle and force to an averaged stroke
//!
//! ```
//! use rowdyn_signal::{
//!     average_strokes, segment_strokes, Channel, ChannelKind, ChannelSpec, FilterSettings, Recording, Seat, Side,
//!     StrokeSettings,
//! };
//!
//! // 40 s at 50 Hz of a rower at 30 str/min: angle and a drive-only force.
//! let fs = 50.0;
//! let time: Vec<f64> = (0..2000).map(|k| k as f64 / fs).collect();
//! let phase = |t: f64| 2.0 * std::f64::consts::PI * t / 2.0;
//! let angle: Vec<f64> = time.iter().map(|&t| -0.9 * phase(t).cos() - 0.1).collect();
//! let force: Vec<f64> = time.iter().map(|&t| 400.0 * phase(t).sin().max(0.0)).collect();
//!
//! // Bow's port gate: `r1_port_angle` and `r1_port_gate_fx`.
//! let angle_channel = Channel::gate(ChannelKind::GateAngle, Seat::BOW, Some(Side::Port));
//! let force_channel = Channel::gate(ChannelKind::GateForceX, Seat::BOW, Some(Side::Port));
//! assert_eq!(force_channel.to_string(), "r1_port_gate_fx");
//!
//! let mut recording = Recording::new("example.csv", fs, time);
//! // Zero-phase 4th-order 5 Hz low-pass, exactly scipy's `filtfilt`.
//! let filter = FilterSettings::default().lowpass(fs)?;
//! recording.insert(angle_channel, filter.filtfilt(&angle)?)?;
//! recording.insert(force_channel, filter.filtfilt(&force)?)?;
//!
//! // Catches on the angle, strokes checked against the median duration.
//! let strokes = segment_strokes(recording.channel(&angle_channel)?, fs, &StrokeSettings::default());
//! // Catches at 2, 4, … 38 s (the first sample is no local minimum): 18 strokes.
//! assert_eq!(strokes.detected(), 18);
//! assert!(strokes.dropped.is_empty());
//!
//! // Every kept stroke resampled onto 100 points and averaged.
//! let specs = [ChannelSpec::single(angle_channel), ChannelSpec::single(force_channel)];
//! let stroke = average_strokes(&recording, &strokes, &specs, Some(100))?;
//! assert!((stroke.period_s - 2.0).abs() < 1e-3);
//! let peak = stroke.mean(&force_channel)?.iter().cloned().fold(f64::MIN, f64::max);
//! assert!((peak - 400.0).abs() < 20.0);
//! # Ok::<(), rowdyn_signal::SignalError>(())
//! ```

#![deny(missing_docs)]

mod average;
mod catches;
mod channel;
mod decimal;
mod derivative;
mod drive_metrics;
mod error;
mod excursion;
mod filter;
mod gaps;
pub mod input;
mod integrate;
mod limits;
mod powerline;
mod powerline_export;
mod read;
mod recording;
mod screen;
mod shift;
mod shown;
mod signature;
mod similarity;
mod steady;
mod stroke_metrics;
mod strokes;
pub mod text;
mod time_axis;
mod units;
mod velocity;

pub use average::{average_strokes, resample_stroke, AveragedStroke, ChannelAverage, ChannelSpec};
pub use catches::{detect_catches, find_finish};
pub use channel::{Channel, ChannelKind, Quantity, Seat, Side};
pub use derivative::{periodic_derivative, periodic_second_derivative, spectral_derivative};
pub use drive_metrics::{drive_metrics, DriveMetrics};
pub use error::{ImplausibleValue, SignalError};
pub use excursion::stroke_sized_catches;
pub use filter::{Butterworth, FilterKind, FilterSettings};
pub use gaps::MAX_GAP_SAMPLES;
pub use input::{read_input, InputKind};
pub use integrate::{cumulative_trapezoid, periodic_cumulative_trapezoid};
pub use limits::{BadDataPolicy, Plausibility};
pub use powerline::{
    is_powerline_trace, parse_powerline, parse_powerline_header, read_powerline, PowerLineOptions, TraceColumn, TraceHeader,
};
pub use powerline_export::{
    is_powerline_export, read_powerline_export, BoatInfo, BoatRig, CrewInfo, CrewMember, CrewPosition, ExportParameter, ExportPiece,
    ExportProblem, ExportSection, MarkerStyle, ParameterInfo, PeriodicHeader, PowerLineExport, PowerLineExportWriter, PowerLineGateStroke,
    PowerLineStroke, PowerLineStrokeTable, RigInfo, SeatRig, SectionKind, SectionStatus,
};
pub use read::{parse_csv, read_csv, ChannelRequest, GapPolicy, ReadOptions};
pub use recording::{Exclusion, Recording, SourceColumn};
pub use screen::{screen_recording, ScreenReport};
pub use shift::periodic_shift;
pub use signature::{force_angle_curve, ForceAngleCurve, PhaseCurve};
pub use similarity::{similarity, similarity_matrix, NormalisedSignature, Similarity, SimilarityMatrix};
pub use steady::{steady_segments, SteadySegment, SteadySettings};
pub use stroke_metrics::{drive_forces, gate_strokes, match_stroke_times, DriveForce, GateStroke, EXTREMUM_HALF_WINDOW_S, RISE_SHARE};
pub use strokes::{
    drop_slow_strokes, filter_durations, parabolic_vertex_offset, segment_strokes, DropReason, DroppedStroke, Stroke, StrokeSet,
    StrokeSettings,
};
pub use text::{decode_text, TextError};
pub use units::{AngleUnit, ForceUnit, LengthUnit, Units, NEWTONS_PER_KGF};
pub use velocity::velocity_from_acceleration;
