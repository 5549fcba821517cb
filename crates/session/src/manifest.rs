//! A full session manifest, checked: the crew, its rigging, the model
//! constants and how to read the data file (docs/formats.md, "Manifest").
//! [`file::Session`] is the manifest as written; [`Manifest`] is what it
//! resolves to, every default filled in and every value checked.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use rowdyn_dynamics::{Boat, BoatClass, Crew, CrewLimits, ModelConstants, ModelOverrides, Oar, Rigging, Rower, Seat};
use rowdyn_signal::{BadDataPolicy, Channel, ChannelKind, ChannelRequest, Plausibility, PowerLineOptions, ReadOptions};

use crate::assumed::{model_assumptions, number};
use crate::checks::{channel_requests, check_constants, check_sample_rate, check_window, powerline_options, units};
use crate::error::invalid;
use crate::file::{self, DataFormat};
use crate::{parse_ron, Assumed, SessionError};

/// A parsed and checked manifest, before its data file is read.
#[derive(Debug, Clone)]
pub struct Manifest {
    /// The session's name.
    pub name: String,
    /// The manifest's path.
    pub manifest_path: PathBuf,
    /// The data file, resolved against the manifest's folder.
    pub data_path: PathBuf,
    /// The data file's layout.
    pub format: DataFormat,
    /// The crew, rowers ordered by seat from the bow, checked.
    pub crew: Crew,
    /// The `Model(...)` block as written (omitted fields `None`).
    pub model: ModelOverrides,
    /// Model constants, defaults resolved and checked.
    pub constants: ModelConstants,
    /// How to read the data file: units, column map, the channels this crew
    /// needs, sample rate, window and gap policy.
    pub read_options: ReadOptions,
    /// The piece's distance over the window, if given (`v_avg` from it once
    /// the recording is read).
    pub piece: Option<file::Piece>,
    /// Plausible ranges of the data (`limits:`), checked after reading.
    pub limits: Plausibility,
    /// Plausible crew constants (`crew_limits:`), checked at loading and,
    /// for the energy, on the model.
    pub crew_limits: CrewLimits,
    /// What to do with implausible samples and time-axis holes (`bad_data:`).
    pub bad_data: BadDataPolicy,
    /// The values nobody gave: class defaults of an export, model defaults
    /// of any manifest (`C1` from the class formula, …), each once.
    pub assumed: Vec<Assumed>,
    /// What reading the manifest (or the export in its place) decided that
    /// a user should know, one sentence each.
    pub notes: Vec<String>,
}

impl Manifest {
    /// How to read the data file as a PowerLine export: column names come
    /// from the export; the crew says which side each sweep rower's
    /// unprefixed gate is on, and whether a single's sensor number stands
    /// for seat 1.
    pub fn powerline_options(&self) -> PowerLineOptions {
        powerline_options(&self.crew, &self.read_options)
    }

    /// Parses and checks the text of a manifest; `path` names it in messages
    /// and anchors its relative `data` path.
    ///
    /// # Errors
    /// RON syntax or layout errors with line and column; impossible values named with field and rower.
    pub fn parse(path: &Path, text: &str) -> Result<Manifest, SessionError> {
        // `ron_options` accepts optional fields bare (`width_m: 0.40`) or
        // wrapped (`window_s: Some((12.0, 52.0))`): docs/formats.md uses both.
        let raw: file::Session = parse_ron(path, text)?;
        raw.build(path)
    }
}

impl file::Session {
    /// Checks the manifest as written and resolves its defaults; `path` names
    /// it in messages and anchors its relative `data` path.
    ///
    /// # Errors
    /// An impossible crew, rigging or model value, named with its field and rower.
    pub fn build(self, path: &Path) -> Result<Manifest, SessionError> {
        let context = path.display().to_string();
        let class = BoatClass::parse(&self.boat.class, &context)?;
        let boat = self.boat.build(class, &context)?;
        let oar = file::Oar::resolve(self.oar.as_ref(), Oar::default());
        let mut rowers = Vec::with_capacity(self.rowers.len());
        for raw in self.rowers {
            rowers.push(raw.build(&context, class.sculling)?);
        }
        rowers.sort_by_key(|r| r.seat);
        let crew = Crew { boat, oar, rowers };
        crew.validate(&context)?;

        let model: ModelOverrides = self.model.map(ModelOverrides::from).unwrap_or_default();
        let constants = ModelConstants::resolve(&model, &crew);
        check_constants(&context, &model, &constants)?;
        let mut assumed = file::Oar::assumed(self.oar.as_ref());
        assumed.extend(model_assumptions(&model, &constants, crew.rowers.len()));
        // Plausible, not only possible: `mass_kg: 59000` is grams.
        let crew_limits = self.crew_limits.unwrap_or_default();
        crew_limits.check(&crew, &constants, &context)?;
        let limits = self.limits.unwrap_or_default();
        limits.validate()?;

        check_sample_rate(&context, self.sample_rate_hz)?;
        check_window(&context, self.window_s)?;
        if self.data.as_os_str().is_empty() {
            return Err(invalid(context, "data", "\"\"", "must name the data file"));
        }
        let data_path = path.parent().unwrap_or(Path::new("")).join(&self.data);

        let channels = channel_requests(&crew);
        let columns = column_map(&context, &crew, &channels, self.columns.unwrap_or_default())?;
        let read_options = ReadOptions {
            units: units(self.units.as_ref()),
            columns,
            channels,
            sample_rate_hz: self.sample_rate_hz,
            window_s: self.window_s,
            gaps: self.gaps.unwrap_or_default(),
        };
        if let Some(piece) = &self.piece {
            piece.check(&context, &model)?;
        }
        Ok(Manifest {
            piece: self.piece,
            name: self.name,
            manifest_path: path.to_owned(),
            data_path,
            format: self.format.unwrap_or_default(),
            crew,
            model,
            constants,
            read_options,
            limits,
            crew_limits,
            bad_data: self.bad_data.unwrap_or_default(),
            assumed,
            notes: Vec::new(),
        })
    }
}

impl file::Boat {
    /// The hull of `class`: a coxed class must say what its cox weighs, a
    /// coxless one carries none.
    fn build(&self, class: BoatClass, context: &str) -> Result<Boat, SessionError> {
        if class.coxed && self.cox_kg.is_none() {
            return Err(invalid(
                format!("{context}: boat"),
                "cox_kg",
                "missing",
                format!("a `{}` carries a cox, who moves with the hull: give cox_kg (0.0 for an outing without one)", self.class.trim()),
            ));
        }
        let cox_kg = self.cox_kg.unwrap_or(0.0);
        if !class.coxed && cox_kg > 0.0 {
            return Err(invalid(
                format!("{context}: boat"),
                "cox_kg",
                format!("{cox_kg}"),
                format!("a `{}` carries no cox", self.class.trim()),
            ));
        }
        Ok(Boat { class, mass_kg: self.mass_kg, length_m: self.length_m, width_m: self.width_m, cox_kg })
    }
}

impl file::Oar {
    /// The oars as written, omitted fields (or the whole block) taken from `default`.
    pub(crate) fn resolve(written: Option<&file::Oar>, default: Oar) -> Oar {
        match written {
            None => default,
            Some(o) => Oar {
                mass_kg: o.mass_kg.unwrap_or(default.mass_kg),
                length_m: o.length_m.unwrap_or(default.length_m),
                handle_center_m: o.handle_center_m.unwrap_or(default.handle_center_m),
                blade_center_m: o.blade_center_m.unwrap_or(default.blade_center_m),
            },
        }
    }
}

impl file::Oar {
    /// The oar values a manifest left out, at docs/model.md's defaults (a
    /// sculling double's sculls, whatever the boat).
    fn assumed(written: Option<&file::Oar>) -> Vec<Assumed> {
        let default = Oar::default();
        let given = |f: fn(&file::Oar) -> Option<f64>| written.and_then(f).is_some();
        [
            ("mass_kg", given(|o| o.mass_kg), default.mass_kg),
            ("length_m", given(|o| o.length_m), default.length_m),
            ("handle_center_m", given(|o| o.handle_center_m), default.handle_center_m),
            ("blade_center_m", given(|o| o.blade_center_m), default.blade_center_m),
        ]
        .into_iter()
        .filter(|(_, given, _)| !given)
        .map(|(field, _, value)| Assumed::new(format!("oar.{field}"), number(value), "docs/model.md default (a sculling double's sculls)"))
        .collect()
    }
}

impl file::Piece {
    /// A piece gives the mean speed in place of `model.v_avg`, never beside it.
    fn check(&self, context: &str, model: &ModelOverrides) -> Result<(), SessionError> {
        if model.v_avg.is_some() {
            return Err(invalid(
                context,
                "piece",
                format!("(distance_m: {})", self.distance_m),
                "give the mean speed once: `model.v_avg` or `piece: (distance_m: …)`, not both",
            ));
        }
        if !self.distance_m.is_finite() || self.distance_m <= 0.0 {
            return Err(invalid(
                format!("{context}: piece"),
                "distance_m",
                format!("{}", self.distance_m),
                "must be a finite distance > 0 m",
            ));
        }
        Ok(())
    }
}

impl file::Rower {
    pub(crate) fn build(self, context: &str, sculling: bool) -> Result<Rower, SessionError> {
        let name = self.name.unwrap_or_else(|| format!("seat {}", self.seat));
        let who = format!("{context}: rower {} ({name})", self.seat);
        let seat = Seat::new(self.seat).ok_or_else(|| {
            invalid(context, "seat", self.seat.to_string(), format!("seats must be numbered 1..N from the bow, each once ({who})"))
        })?;
        let r = self.rigging;
        let span_m = span_or_spread(&who, sculling, r.span_m, r.spread_m)?;
        if let Some(l) = r.oar_length_m {
            if !l.is_finite() || l <= 0.0 {
                return Err(invalid(who, "oar_length_m", format!("{l}"), "must be a finite number > 0"));
            }
        }
        Ok(Rower {
            seat,
            name,
            mass_kg: self.mass_kg,
            side: self.side,
            rigging: Rigging {
                inboard_m: r.inboard_m,
                span_m,
                foot_stretcher_m: r.foot_stretcher_m.unwrap_or(0.0),
                oar_length_m: r.oar_length_m,
            },
        })
    }
}

/// Span for sculling (pin to pin), spread for sweep (pin to centre line):
/// exactly the one that fits the boat.
fn span_or_spread(who: &str, sculling: bool, span_m: Option<f64>, spread_m: Option<f64>) -> Result<f64, SessionError> {
    match (sculling, span_m, spread_m) {
        (true, Some(span), None) => Ok(span),
        (false, None, Some(spread)) => Ok(spread),
        (_, Some(span), Some(spread)) => Err(invalid(
            who,
            "span_m",
            format!("{span} and spread_m = {spread}"),
            "give one: span_m (sculling, pin to pin) or spread_m (sweep, pin to centre line)",
        )),
        (true, None, Some(spread)) => {
            Err(invalid(who, "spread_m", format!("{spread}"), "a sculler's rigging gives span_m (pin to pin), not spread_m"))
        }
        (false, Some(span), None) => {
            Err(invalid(who, "span_m", format!("{span}"), "a sweep rower's rigging gives spread_m (pin to centre line), not span_m"))
        }
        (true, None, None) => Err(invalid(who, "span_m", "missing", "a sculler's rigging needs span_m (pin to pin)")),
        (false, None, None) => Err(invalid(who, "spread_m", "missing", "a sweep rower's rigging needs spread_m (pin to centre line)")),
    }
}

/// Every key of `columns` must be a canonical channel of this crew, so that
/// a misspelt key is an error instead of a silently unused mapping.
fn column_map(
    context: &str,
    crew: &Crew,
    channels: &[ChannelRequest],
    columns: BTreeMap<String, String>,
) -> Result<BTreeMap<Channel, String>, SessionError> {
    let mut known: BTreeSet<Channel> = channels.iter().map(|c| c.channel).collect();
    known.insert(Channel::TIME);
    known.insert(Channel::BOAT_DISTANCE);
    for rower in &crew.rowers {
        known.extend(rower.gate_channels(ChannelKind::GateAngleVelocity));
    }
    let mut map = BTreeMap::new();
    for (key, header) in columns {
        match key.parse::<Channel>() {
            Ok(channel) if known.contains(&channel) => {
                map.insert(channel, header);
            }
            _ => return Err(unknown_column(context, &key, &header)),
        }
    }
    Ok(map)
}

fn unknown_column(context: &str, key: &str, header: &str) -> SessionError {
    invalid(
        format!("{context}: columns"),
        key,
        format!("\"{header}\""),
        "not a channel of this crew: keys are canonical names (docs/formats.md, \"CSV\") such as \
         `time`, `boat_accel`, `r1_port_gate_fx`, `r1_foot_fx`, with seats 1..N from the bow \
         and `port`/`stbd` matching the rowers' sides",
    )
}
