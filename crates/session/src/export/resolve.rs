//! Resolving an export session: each value from the manifest, else the
//! file, else the class default (the module table of [`super`]), with its
//! source; the steps run in the order a reader checks a boat — class, hull
//! and oars, rowers, piece, constants — so the first problem is reported.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use rowdyn_dynamics::{Boat, BoatClass, Crew, CrewLimits, ModelConstants, ModelOverrides, Oar, Provenance, Rigging, Rower, Seat, Side};
use rowdyn_signal::{BoatRig, CrewInfo, CrewMember, CrewPosition, ExportPiece, Plausibility, PowerLineExport, ReadOptions, SeatRig};

use super::parameters::length_parameter;
use super::{piece_constants, sourced, ExportOptions, ExportSources, RowerSources, Source, Sourced};
use crate::assumed::{model_assumptions, number, PerSeat};
use crate::checks::{channel_requests, check_constants, check_sample_rate, check_window, units};
use crate::defaults::{class_defaults, why, ClassDefaults, DEFAULT_COX_KG};
use crate::error::invalid;
use crate::file::{
    ExportBoat as RawExportBoat, ExportRigging as RawExportRigging, ExportRower as RawExportRower, ExportSession as RawExportSession,
};
use crate::{Assumed, DataFormat, Manifest, SessionError};

/// The manifest's value, else the file's, else the default.
fn pick(manifest: Option<f64>, file: Option<f64>, default: f64) -> Sourced<f64> {
    match (manifest, file) {
        (Some(v), _) => sourced(v, Source::Manifest),
        (None, Some(v)) => sourced(v, Source::File),
        (None, None) => sourced(default, Source::Default),
    }
}

/// What the export and its manifest are resolved from, and the notes on
/// what was decided along the way.
struct Resolver<'a> {
    /// The manifest, else the export: names the values the manifest can give.
    context: String,
    /// The export: names the values only the file gives.
    file: String,
    raw: Option<&'a RawExportSession>,
    export: &'a PowerLineExport,
    notes: Vec<String>,
}

/// The boat class and what the file said about it.
struct ClassChoice {
    class: BoatClass,
    /// The class as text, e.g. `4x`.
    text: String,
    source: Source,
    /// Crew Info's cox weight (kg), if it lists one.
    file_cox_kg: Option<f64>,
    /// Neither the manifest nor the file says whether a cox is aboard, and
    /// the class has a coxed and a coxless form: coxless was assumed.
    coxed_assumed: bool,
}

/// The hull's and the oars' values and the per-seat lengths of Parameter Info.
struct Hull {
    boat_mass_kg: Sourced<f64>,
    boat_length_m: Sourced<f64>,
    cox_kg: Sourced<f64>,
    oar_mass_kg: Sourced<f64>,
    handle_center_m: Sourced<f64>,
    blade_center_m: Sourced<f64>,
    /// The crew's oar length: the manifest's, else the file's first seat, else the default.
    oar_length_m: Sourced<f64>,
    oar_lengths_m: Option<Vec<f64>>,
    inboards_m: Option<Vec<f64>>,
    spans_m: Option<Vec<f64>>,
}

/// The piece analysed and the window of the recording.
struct PieceChoice<'a> {
    piece: Option<&'a ExportPiece>,
    window_s: Option<Sourced<(f64, f64)>>,
}

pub(super) fn resolve(
    data_path: &Path,
    manifest_path: Option<&Path>,
    mut raw: Option<RawExportSession>,
    export: PowerLineExport,
    options: &ExportOptions,
) -> Result<(Manifest, PowerLineExport, ExportSources), SessionError> {
    let context = manifest_path.unwrap_or(data_path).display().to_string();
    if let Some(raw) = &raw {
        if raw.format != DataFormat::PowerLineExport {
            return Err(invalid(context, "format", format!("{:?}", raw.format), "an export manifest says `format: PowerLineExport`"));
        }
    }
    let raw_model = raw.as_mut().and_then(|r| r.model.take());
    let mut r = Resolver { context, file: data_path.display().to_string(), raw: raw.as_ref(), export: &export, notes: Vec::new() };

    let class = r.class()?;
    let coxed_assumed = class.coxed_assumed;
    let defaults = class_defaults(class.class);
    let hull = r.hull(&class, &defaults);
    let (rowers, rower_sources) = r.rowers(class.class, &hull, &defaults)?;
    let crew = Crew {
        boat: Boat {
            class: class.class,
            mass_kg: hull.boat_mass_kg.value,
            length_m: hull.boat_length_m.value,
            width_m: r.raw_boat().and_then(|b| b.width_m),
            cox_kg: hull.cox_kg.value,
        },
        oar: Oar {
            mass_kg: hull.oar_mass_kg.value,
            length_m: hull.oar_length_m.value,
            handle_center_m: hull.handle_center_m.value,
            blade_center_m: hull.blade_center_m.value,
        },
        rowers,
    };
    crew.validate(&r.context)?;

    let PieceChoice { piece, window_s } = r.piece(options)?;
    let model: ModelOverrides = raw_model.map(ModelOverrides::from).unwrap_or_default();
    let constants = r.constants(&model, &crew, piece)?;
    let v_avg = sourced(
        constants.v_avg,
        match constants.v_avg_source {
            Provenance::File => Source::File,
            Provenance::Manifest => Source::Manifest,
            _ => Source::Default,
        },
    );

    let sample_rate_hz = r.raw.and_then(|r| r.sample_rate_hz);
    check_sample_rate(&r.context, sample_rate_hz)?;
    let read_options = ReadOptions {
        units: units(r.raw.and_then(|r| r.units.as_ref())),
        columns: BTreeMap::new(),
        channels: channel_requests(&crew),
        sample_rate_hz,
        window_s: window_s.as_ref().map(|w| w.value),
        gaps: r.raw.and_then(|r| r.gaps).unwrap_or_default(),
    };
    let piece = if options.whole_recording { None } else { piece };
    let name = r.raw.and_then(|r| r.name.clone()).unwrap_or_else(|| session_name(data_path, piece));
    let sources = ExportSources {
        manifest: manifest_path.map(Path::to_owned),
        class: sourced(class.text, class.source),
        boat_mass_kg: hull.boat_mass_kg,
        boat_length_m: hull.boat_length_m,
        cox_kg: hull.cox_kg,
        oar_mass_kg: hull.oar_mass_kg,
        oar_handle_center_m: hull.handle_center_m,
        oar_blade_center_m: hull.blade_center_m,
        rowers: rower_sources,
        piece: piece.map(|p| p.number),
        window_s,
        v_avg_mps: v_avg,
        notes: r.notes,
    };
    let assumed = export_assumptions(&sources, crew.boat.class, coxed_assumed, &model, &constants);
    // The same plausibility checks as a full manifest's, at their defaults.
    CrewLimits::default().check(&crew, &constants, &data_path.display().to_string())?;
    let manifest = Manifest {
        name,
        manifest_path: manifest_path.unwrap_or(data_path).to_owned(),
        data_path: data_path.to_owned(),
        format: DataFormat::PowerLineExport,
        crew,
        model,
        constants,
        read_options,
        limits: Plausibility::default(),
        crew_limits: CrewLimits::default(),
        // The caller's policy; an export has no `bad_data:` of its own.
        bad_data: options.bad_data.unwrap_or_default(),
        // The export's own piece gives `v_avg` (above), not a manifest's.
        piece: None,
        assumed,
        notes: Vec::new(),
    };
    Ok((manifest, export, sources))
}

/// What the export and its manifest left to the class table and the model's
/// defaults, each once (docs/cli.md, `assumed`).
fn export_assumptions(
    s: &ExportSources,
    class: BoatClass,
    coxed_assumed: bool,
    model: &ModelOverrides,
    constants: &ModelConstants,
) -> Vec<Assumed> {
    let mut out = Vec::new();
    if coxed_assumed {
        out.push(Assumed::new("boat.class", class.name(), "neither Boat Info nor Crew Info says whether a cox is aboard: none assumed"));
    }
    let mut crew_wide = |field: &str, value: &Sourced<f64>, why: &str| {
        if value.source == Source::Default {
            out.push(Assumed::new(field, number(value.value), why));
        }
    };
    crew_wide("boat.mass_kg", &s.boat_mass_kg, why::BOAT_MASS);
    crew_wide("boat.length_m", &s.boat_length_m, why::BOAT_LENGTH);
    if class.coxed {
        crew_wide("boat.cox_kg", &s.cox_kg, why::COX);
    }
    crew_wide("oar.mass_kg", &s.oar_mass_kg, why::OAR);
    let oar_lengths_default = !s.rowers.is_empty() && s.rowers.iter().all(|r| r.oar_length_m.source == Source::Default);
    if let (true, Some(first)) = (oar_lengths_default, s.rowers.first()) {
        crew_wide("oar.length_m", &first.oar_length_m, why::OAR);
    }
    crew_wide("oar.handle_center_m", &s.oar_handle_center_m, why::OAR);
    crew_wide("oar.blade_center_m", &s.oar_blade_center_m, why::OAR);
    let span_key = if class.sculling { "span_m" } else { "spread_m" };
    let mut per_seat = PerSeat::default();
    for r in &s.rowers {
        let seat = r.seat.number();
        let mut push = |field: &str, value: &Sourced<f64>| {
            if value.source == Source::Default {
                per_seat.push(field, seat, number(value.value), why::RIGGING);
            }
        };
        push("inboard_m", &r.inboard_m);
        push(span_key, &r.span_m);
        if !oar_lengths_default && r.oar_length_m.source == Source::Default {
            per_seat.push("oar_length_m", seat, number(r.oar_length_m.value), why::OAR);
        }
    }
    per_seat.finish(s.rowers.len(), &mut out);
    out.extend(model_assumptions(model, constants, s.rowers.len()));
    out
}

/// The export's stem and the piece: `race · piece 2: 500 m`.
fn session_name(data_path: &Path, piece: Option<&ExportPiece>) -> String {
    let stem = data_path.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "export".to_owned());
    match piece {
        Some(p) if !p.label.is_empty() => format!("{stem} · piece {}: {}", p.number, p.label),
        Some(p) => format!("{stem} · piece {}", p.number),
        None => stem,
    }
}

impl<'a> Resolver<'a> {
    fn raw_boat(&self) -> Option<&'a RawExportBoat> {
        self.raw.and_then(|r| r.boat.as_ref())
    }

    fn crew_info(&self) -> Option<&'a CrewInfo> {
        self.export.crew.as_ref()
    }

    /// Seats, sweep or sculling, cox: the manifest's class, else Boat Info,
    /// Rig Info and the Periodic channels.
    fn class(&self) -> Result<ClassChoice, SessionError> {
        let export = self.export;
        let manifest_class = match self.raw_boat().and_then(|b| b.class.as_deref()) {
            Some(class) => Some(BoatClass::parse(class, &self.context)?),
            None => None,
        };
        let file_rowers = export
            .boat
            .as_ref()
            .and_then(|b| b.seats)
            .or_else(|| (!export.periodic_header.seats.is_empty()).then_some(export.periodic_header.seats.len()));
        let (rowers, rowers_source) = match (manifest_class, file_rowers) {
            (Some(c), _) => (c.rowers, Source::Manifest),
            (None, Some(n)) => (n, Source::File),
            (None, None) => return Err(invalid(
                &self.file,
                "Boat Info",
                "missing",
                "neither Boat Info nor the Periodic channels say how many rowers there are: give `boat: Boat(class: \"4x\")` in a manifest",
            )),
        };
        let rig_sculling = export.rig.as_ref().and_then(|r| {
            let rigs: BTreeSet<bool> = r.seats.values().map(|s| *s == SeatRig::Scull).collect();
            (rigs.len() == 1).then(|| rigs.contains(&true))
        });
        let file_sculling = export
            .boat
            .as_ref()
            .and_then(|b| b.rig)
            .map(|r| r == BoatRig::Scull)
            .or(rig_sculling)
            .or_else(|| (!export.periodic_header.seats.is_empty()).then_some(!export.periodic_header.sculling_seats.is_empty()));
        let sculling = match (manifest_class, file_sculling) {
            (Some(c), _) => c.sculling,
            (None, Some(s)) => s,
            (None, None) => {
                return Err(invalid(
                    &self.file,
                    "Boat Info",
                    "no rig type",
                    "say sweep or sculling: give `boat: Boat(class: …)` in a manifest",
                ))
            }
        };
        let file_cox_kg = self.crew_info().and_then(|c| c.cox()).and_then(|c| c.weight_kg);
        let file_coxed = export.boat.as_ref().and_then(|b| b.coxed).or_else(|| file_cox_kg.map(|_| true));
        // An eight of sweep oars is always coxed; a pair, a four and a quad may be either.
        let eight = !sculling && rowers == 8;
        let coxed = match (manifest_class, file_coxed) {
            (Some(c), _) => c.coxed,
            (None, Some(c)) => c || eight,
            (None, None) => eight,
        };
        let coxed_assumed = manifest_class.is_none() && file_coxed.is_none() && matches!((sculling, rowers), (false, 2 | 4) | (true, 4));
        let suffix = match (sculling, coxed) {
            (true, false) => "x",
            (true, true) => "x+",
            (false, false) => "-",
            (false, true) => "+",
        };
        let text = format!("{rowers}{suffix}");
        let class = BoatClass::parse(&text, &self.context)?;
        let source = if manifest_class.is_some() { Source::Manifest } else { rowers_source };
        Ok(ClassChoice { class, text, source, file_cox_kg, coxed_assumed })
    }

    /// The hull, the cox and the oars; the per-seat lengths of Parameter Info.
    fn hull(&mut self, choice: &ClassChoice, defaults: &ClassDefaults) -> Hull {
        let class = choice.class;
        let raw_boat = self.raw_boat();
        let boat_mass_kg = pick(raw_boat.and_then(|b| b.mass_kg), None, defaults.boat_mass_kg);
        let boat_length_m = pick(raw_boat.and_then(|b| b.length_m), None, defaults.boat_length_m);
        let cox_kg = if class.coxed {
            pick(raw_boat.and_then(|b| b.cox_kg), choice.file_cox_kg, DEFAULT_COX_KG)
        } else {
            pick(raw_boat.and_then(|b| b.cox_kg), None, 0.0)
        };
        if !class.coxed && choice.file_cox_kg.is_some() {
            self.notes.push("Crew Info lists a cox, but the boat is coxless: the cox is not used".to_owned());
        }
        let raw_oar = self.raw.and_then(|r| r.oar.as_ref());
        let parameters = self.export.parameters.as_ref();
        let seats = class.rowers;
        let oar_lengths_m = length_parameter(parameters, &["oarlength", "oar", "oarlen"], seats, (2.0, 4.5), &mut self.notes);
        let inboards_m = length_parameter(parameters, &["inboard"], seats, (0.6, 1.4), &mut self.notes);
        let spans_m = if class.sculling {
            length_parameter(parameters, &["span"], seats, (1.3, 1.9), &mut self.notes)
        } else {
            length_parameter(parameters, &["spread"], seats, (0.6, 1.1), &mut self.notes)
        };
        Hull {
            boat_mass_kg,
            boat_length_m,
            cox_kg,
            oar_mass_kg: pick(raw_oar.and_then(|o| o.mass_kg), None, defaults.oar.mass_kg),
            handle_center_m: pick(raw_oar.and_then(|o| o.handle_center_m), None, defaults.oar.handle_center_m),
            blade_center_m: pick(raw_oar.and_then(|o| o.blade_center_m), None, defaults.oar.blade_center_m),
            oar_length_m: pick(raw_oar.and_then(|o| o.length_m), oar_lengths_m.as_ref().map(|v| v[0]), defaults.oar.length_m),
            oar_lengths_m,
            inboards_m,
            spans_m,
        }
    }

    /// Every seat of the boat, bow first: the rowers and where each value came from.
    fn rowers(&mut self, class: BoatClass, hull: &Hull, defaults: &ClassDefaults) -> Result<(Vec<Rower>, Vec<RowerSources>), SessionError> {
        let rowers = class.rowers;
        if let Some(info) = self.crew_info() {
            if let Some(extra) = info.rowers().iter().find(|m| matches!(m.position, CrewPosition::Seat(s) if s.number() > rowers)) {
                self.notes.push(format!(
                    "Crew Info lists {} (line {}) but the boat has {rowers} seats: not used",
                    describe(extra),
                    extra.line
                ));
            }
        }
        let raw_rowers: BTreeMap<usize, &RawExportRower> =
            self.raw.and_then(|r| r.rowers.as_ref()).map(|rs| rs.iter().map(|r| (r.seat, r)).collect()).unwrap_or_default();
        if let Some(seat) = raw_rowers.keys().find(|s| **s == 0 || **s > rowers) {
            return Err(invalid(format!("{}: rowers", self.context), "seat", seat.to_string(), format!("the boat has seats 1..={rowers}")));
        }
        let mut crew_rowers = Vec::with_capacity(rowers);
        let mut rower_sources = Vec::with_capacity(rowers);
        for number in 1..=rowers {
            let Some(seat) = Seat::new(number) else {
                continue;
            };
            let sources = self.rower(seat, raw_rowers.get(&number).copied(), class.sculling, hull, defaults)?;
            let crew_oar_length_m = hull.oar_length_m.value;
            crew_rowers.push(Rower {
                seat,
                name: sources.name.value.clone(),
                mass_kg: sources.mass_kg.value,
                side: sources.side.as_ref().map(|s| s.value),
                rigging: Rigging {
                    inboard_m: sources.inboard_m.value,
                    span_m: sources.span_m.value,
                    foot_stretcher_m: sources.foot_stretcher_m.value,
                    oar_length_m: ((sources.oar_length_m.value - crew_oar_length_m).abs() > 0.0).then_some(sources.oar_length_m.value),
                },
            });
            rower_sources.push(sources);
        }
        Ok((crew_rowers, rower_sources))
    }

    /// One seat's values: the manifest's `Rower(...)` (`m`), else Crew Info
    /// and Rig Info, else the defaults.
    fn rower(
        &self,
        seat: Seat,
        m: Option<&RawExportRower>,
        sculling: bool,
        hull: &Hull,
        defaults: &ClassDefaults,
    ) -> Result<RowerSources, SessionError> {
        let member = self.crew_info().and_then(|c| c.seat(seat));
        let name = match (m.and_then(|r| r.name.clone()), member.map(|x| x.name.clone()).filter(|n| !n.is_empty())) {
            (Some(n), _) => sourced(n, Source::Manifest),
            (None, Some(n)) => sourced(n, Source::File),
            (None, None) => sourced(format!("seat {seat}"), Source::Default),
        };
        let mass_kg = match (m.and_then(|r| r.mass_kg), member.and_then(|x| x.weight_kg)) {
            (Some(v), _) => sourced(v, Source::Manifest),
            (None, Some(v)) => sourced(v, Source::File),
            (None, None) => return Err(self.missing_mass(seat, member)),
        };
        let side = if sculling { None } else { Some(self.side(seat, m.and_then(|r| r.side))?) };
        let rigging = m.and_then(|r| r.rigging.as_ref());
        let index = seat.number() - 1;
        let inboard_m = pick(rigging.and_then(|r| r.inboard_m), hull.inboards_m.as_ref().map(|v| v[index]), defaults.inboard_m);
        let manifest_span = if sculling { rigging.and_then(|r| r.span_m) } else { rigging.and_then(|r| r.spread_m) };
        if let Some(r) = rigging {
            self.check_span_key(seat, r, sculling)?;
        }
        let span_m = pick(manifest_span, hull.spans_m.as_ref().map(|v| v[index]), defaults.span_m);
        let oar_length_m = match (rigging.and_then(|r| r.oar_length_m), hull.oar_lengths_m.as_ref().map(|v| v[index])) {
            (Some(v), _) => sourced(v, Source::Manifest),
            (None, Some(v)) if hull.oar_length_m.source != Source::Manifest => sourced(v, Source::File),
            _ => hull.oar_length_m.clone(),
        };
        let foot_stretcher_m = pick(rigging.and_then(|r| r.foot_stretcher_m), None, 0.0);
        let spread_m = side.is_some().then(|| span_m.clone());
        Ok(RowerSources { seat, name, mass_kg, side, inboard_m, span_m, spread_m, oar_length_m, foot_stretcher_m })
    }

    /// A rower's mass is in neither the manifest nor Crew Info: say which
    /// part of the file lacks it and what to add to the manifest.
    fn missing_mass(&self, seat: Seat, member: Option<&CrewMember>) -> SessionError {
        let crew_info = self.crew_info();
        let why = match (crew_info, member) {
            (None, _) => match self.export.require_crew() {
                Err(e) => e.to_string(),
                Ok(_) => "no Crew Info".to_owned(),
            },
            (Some(_), None) => format!("Crew Info (line {}) has no row for seat {seat}", crew_info.map_or(0, |c| c.line)),
            (Some(_), Some(x)) => format!("Crew Info has no weight for seat {seat} (line {}, column {})", x.line, x.weight_column),
        };
        invalid(
            format!("{}: rower {seat}", self.context),
            "mass_kg",
            "missing",
            format!("{why}; give it in a manifest: `rowers: [Rower(seat: {seat}, mass_kg: …)]`"),
        )
    }

    /// A sweep rower's side: the manifest's, else Rig Info's.
    fn side(&self, seat: Seat, manifest: Option<Side>) -> Result<Sourced<Side>, SessionError> {
        let file_side = self.export.rig.as_ref().and_then(|r| r.seats.get(&seat)).and_then(|r| match r {
            SeatRig::Port => Some(Side::Port),
            SeatRig::Stbd => Some(Side::Starboard),
            SeatRig::Scull => None,
        });
        match (manifest, file_side) {
            (Some(s), _) => Ok(sourced(s, Source::Manifest)),
            (None, Some(s)) => Ok(sourced(s, Source::File)),
            (None, None) => {
                let why = match &self.export.rig {
                    None => "the export has no (readable) Rig Info".to_owned(),
                    Some(r) => format!("Rig Info (line {}) gives no Port or Stbd for seat {seat}", r.line),
                };
                Err(invalid(
                    format!("{}: rower {seat}", self.context),
                    "side",
                    "missing",
                    format!("{why}; give it in a manifest: `rowers: [Rower(seat: {seat}, side: Port)]`"),
                ))
            }
        }
    }

    /// A sculler's rigging gives a span, a sweep rower's a spread, never the other.
    fn check_span_key(&self, seat: Seat, rigging: &RawExportRigging, sculling: bool) -> Result<(), SessionError> {
        let (given, wrong) = if sculling { (rigging.spread_m, "spread_m") } else { (rigging.span_m, "span_m") };
        if given.is_none() {
            return Ok(());
        }
        Err(invalid(
            format!("{}: rower {seat}", self.context),
            wrong,
            format!("{given:?}"),
            if sculling {
                "a sculler's rigging gives span_m (pin to pin)"
            } else {
                "a sweep rower's rigging gives spread_m (pin to centre line)"
            },
        ))
    }

    /// The piece analysed (asked for, else the longest) and the window:
    /// the manifest's `window_s`, else the piece's, none for the whole recording.
    fn piece(&mut self, options: &ExportOptions) -> Result<PieceChoice<'a>, SessionError> {
        let export = self.export;
        let manifest_window = self.raw.and_then(|r| r.window_s);
        check_window(&self.context, manifest_window)?;
        let asked = options.piece.or_else(|| self.raw.and_then(|r| r.piece));
        let piece: Option<&ExportPiece> = match asked {
            Some(n) => Some(export.piece(n)?),
            None => {
                // The longest; the first of equally long ones.
                let longest = export.pieces.iter().fold(None::<&ExportPiece>, |best, p| match best {
                    Some(b) if b.elapsed_s() >= p.elapsed_s() => Some(b),
                    _ => Some(p),
                });
                if let (Some(p), true) = (longest, export.pieces.len() > 1) {
                    if !options.whole_recording {
                        self.notes.push(format!(
                            "piece {} of {} (the longest) analysed; choose another with --piece N, or all with --segments",
                            p.number,
                            export.pieces.len()
                        ));
                    }
                }
                longest
            }
        };
        let window_s = match (options.whole_recording, manifest_window, piece) {
            (true, _, _) => None,
            (false, Some(w), _) => Some(sourced(w, Source::Manifest)),
            (false, None, Some(p)) => Some(sourced(p.window_s(), Source::File)),
            (false, None, None) => None,
        };
        Ok(PieceChoice { piece, window_s })
    }

    /// The model constants, `v_avg` from the piece unless the manifest gives it.
    fn constants(&mut self, model: &ModelOverrides, crew: &Crew, piece: Option<&ExportPiece>) -> Result<ModelConstants, SessionError> {
        let mut constants = ModelConstants::resolve(model, crew);
        if let Some(p) = piece {
            constants = piece_constants(model, &constants, p);
            if model.v_avg.is_none() && p.mean_speed_mps().is_none() {
                self.notes.push(format!("piece {} (line {}) has no Distance: v_avg is not taken from the file", p.number, p.line));
            }
        }
        check_constants(&self.context, model, &constants)?;
        Ok(constants)
    }
}

fn describe(member: &CrewMember) -> String {
    match member.position {
        CrewPosition::Seat(s) => format!("seat {s} ({})", member.name),
        _ => member.name.clone(),
    }
}
