//! Crew technique: every stroke on its own, synchrony, which rowers fit
//! together, and technique what-ifs through the rigging model.

use std::path::{Path, PathBuf};

use rowdyn_dynamics::{
    closest_lineups, BoatClass, Candidate, CrewModel, CrewSignatures, FootCorrection, LineUps, StrokeByStroke, Synchrony,
};
use rowdyn_rigging::{technique_what_ifs, Mode, RiggingModel, RiggingOptions, TechniqueWhatIfs};

use crate::Error;

/// Every kept stroke of `model` evaluated on its own (`rowdyn strokes`),
/// with the foot-force `correction` (identity: as `analyze`).
///
/// # Errors
/// [`Error::Dynamics`] for a correction of another crew.
pub fn stroke_by_stroke(model: &CrewModel, correction: &FootCorrection) -> Result<StrokeByStroke, Error> {
    Ok(StrokeByStroke::run(model, correction)?)
}

/// The technique what-ifs of `model` in `mode` with the foot-force
/// `correction`: each rower put in time with the stroke seat (the opposite of
/// her mean catch offset, [`Synchrony`]), the whole crew in time, and each
/// rower rowing the crew's mean shape at her own work.
///
/// # Errors
/// [`Error::Rigging`] when the rigging model cannot be built (its own rigging invalid, …).
pub fn technique(model: &CrewModel, correction: &FootCorrection, mode: Mode) -> Result<TechniqueWhatIfs, Error> {
    let rigging = RiggingModel::with_options(model, correction, RiggingOptions { mode, ..RiggingOptions::default() })?;
    let sync = Synchrony::of(&model.stroke, &model.crew);
    let offsets: Vec<_> = sync.seats.iter().filter_map(|s| Some((s.seat, s.catch_ms?.mean))).collect();
    Ok(technique_what_ifs(&rigging, &offsets)?)
}

/// The closest line-ups of every rower of the sessions at `paths`
/// (`rowdyn match`): each session is loaded and averaged with the default
/// signal chain, each rower's signature taken ([`CrewSignatures`]), and the
/// `top` line-ups of `class` (default: the sessions' own class) listed.
///
/// # Errors
/// [`Error::Load`] / [`Error::Analyse`] naming a session; [`Error::Match`]
/// when the sessions are of different boat classes or seat counts, a
/// target class of the other kind (sculling/sweep) or fewer sessions than one.
pub fn match_sessions(paths: &[PathBuf], class: Option<&str>, top: usize) -> Result<LineUps, Error> {
    let first = paths.first().ok_or_else(|| Error::Match { path: PathBuf::from("-"), problem: "no session given".to_owned() })?;
    let mut candidates = Vec::new();
    let mut session_class: Option<(BoatClass, &Path)> = None;
    for path in paths {
        let session = crate::Session::open(path, &crate::OpenOptions::default())?;
        let own = session.crew().boat.class;
        if let Some((c, other)) = session_class {
            if c != own {
                return Err(Error::Match {
                    path: path.clone(),
                    problem: format!(
                        "a {} ({} rowers) cannot be matched with {}'s {} ({} rowers): `match` compares sessions of one boat class and seat count",
                        own.name(),
                        own.rowers,
                        other.display(),
                        c.name(),
                        c.rowers
                    ),
                });
            }
        } else {
            session_class = Some((own, path));
        }
        let model = session.model()?;
        let signatures = CrewSignatures::of(&model.stroke, &model.crew)
            .map_err(|source| Error::Analyse { path: path.clone(), source: Box::new(source) })?;
        for (rower, signature) in session.crew().rowers.iter().zip(signatures.rowers) {
            candidates.push(Candidate {
                session: session.name().to_owned(),
                seat: rower.seat,
                name: rower.name.clone(),
                side: rower.side,
                signature: signature.normalised,
            });
        }
    }
    let (own, _) = session_class.ok_or_else(|| Error::Match { path: first.clone(), problem: "no session given".to_owned() })?;
    let target = match class {
        None => own,
        Some(name) => {
            let target =
                BoatClass::parse(name, "match --class").map_err(|e| Error::Match { path: first.clone(), problem: e.to_string() })?;
            if target.sculling != own.sculling {
                return Err(Error::Match {
                    path: first.clone(),
                    problem: format!("the sessions are {} rowers; a {} needs {} rowers", kind(own), target.name(), kind(target)),
                });
            }
            target
        }
    };
    closest_lineups(candidates, target, &target.name(), top).map_err(|e| Error::Match { path: first.clone(), problem: e.to_string() })
}

fn kind(class: BoatClass) -> &'static str {
    if class.sculling {
        "sculling"
    } else {
        "sweep"
    }
}

/// Every rower of every session at `paths`, taken out of it for virtual
/// seat racing (`rowdyn lineup`, docs/model.md §8 "A crew from rowers
/// recorded apart"), with what a user should know about each session's
/// rigging model (its calibration, its blade law's warnings). Each session
/// is opened as `analyze` opens it, calibrated when it has foot sensors
/// (a gate-only crew gets the `crew` rower motion) and modelled in mode
/// `Hydrodynamic`.
///
/// # Errors
/// [`Error::Load`] / [`Error::Analyse`] / [`Error::Calibrate`] naming a
/// session; [`Error::Match`] when a session's rowers cannot be taken out
/// (no blade fit, no kept strokes) or no session is given.
pub fn squad_of_sessions(paths: &[PathBuf]) -> Result<(rowdyn_rigging::lineup::Squad, Vec<String>), Error> {
    if paths.is_empty() {
        return Err(Error::Match { path: PathBuf::from("-"), problem: "no session given".to_owned() });
    }
    let mut rowers = Vec::new();
    let mut notes = Vec::new();
    for path in paths {
        let session = crate::Session::open(path, &crate::OpenOptions::default())?;
        let prepared = session.prepare_rigging(RiggingOptions { mode: Mode::Hydrodynamic, ..RiggingOptions::default() }, true)?;
        notes.extend(prepared.notes.iter().cloned());
        let taken = rowdyn_rigging::lineup::LineupRower::from_session(session.model()?, &prepared.rigging, session.name())
            .map_err(|e| Error::Match { path: path.clone(), problem: e.to_string() })?;
        rowers.extend(taken);
    }
    Ok((rowdyn_rigging::lineup::Squad { rowers }, notes))
}
