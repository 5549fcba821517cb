//! Virtual seat racing's candidates and one line-up of them (docs/model.md
//! §8, "A crew from rowers recorded apart"): the rowers of sessions and of
//! squad files, loaded once, for `rowdyn lineup` and the explorer's
//! line-up panel (`rowdyn serve --candidates`), and a line-up of them
//! evaluated in a target boat.

use std::io::Read;
use std::path::{Path, PathBuf};

use rowdyn_rigging::lineup::{
    evaluate_lineup, CandidateSummary, CommonRate, Excluded, LineupError, LineupEvaluation, LineupOptions, LineupRower, Squad, TargetBoat,
};

use crate::Error;

/// The candidates of `sessions` (every rower of each, taken out of it as
/// [`crate::squad_of_sessions`] takes them) and of the squad files
/// `squads`, every name that occurs twice qualified by its session
/// ([`Squad::with_unique_names`]), with what a user should know about
/// each session's model.
///
/// # Errors
/// As [`crate::squad_of_sessions`]; [`Error::Lineup`] for a squad file
/// that cannot be read (file, line, column); [`Error::Match`] for nothing given.
pub fn squad_of(sessions: &[PathBuf], squads: &[PathBuf]) -> Result<(Squad, Vec<String>), Error> {
    if sessions.is_empty() && squads.is_empty() {
        return Err(Error::Match { path: PathBuf::from("-"), problem: "give sessions or squad files: the candidates".to_owned() });
    }
    let (squad, notes) = if sessions.is_empty() { (Squad { rowers: Vec::new() }, Vec::new()) } else { crate::squad_of_sessions(sessions)? };
    with_squad_files(squad, notes, squads)
}

/// `squad` and the rowers of the squad files `squads`, names made unique.
fn with_squad_files(mut squad: Squad, notes: Vec<String>, squads: &[PathBuf]) -> Result<(Squad, Vec<String>), Error> {
    for path in squads {
        let more = Squad::load(path)?;
        squad.rowers.extend(more.rowers);
    }
    Ok((squad.with_unique_names(), notes))
}

/// Whether `path` is a squad file (RON, `lineup --save-squad`) rather than
/// a session: after white space, `//` comments and `#![...]` attributes it
/// starts with `Squad(`, or with the unnamed `(rowers: [` that
/// `--save-squad` writes and a rower's `session_class:` field (which no
/// session manifest has) within its first 4 KiB.
///
/// # Errors
/// [`Error::Match`] when the file cannot be read.
pub fn is_squad_file(path: &Path) -> Result<bool, Error> {
    let mut head = Vec::with_capacity(4096);
    std::fs::File::open(path)
        .and_then(|f| f.take(4096).read_to_end(&mut head))
        .map_err(|e| Error::Match { path: path.to_owned(), problem: format!("cannot read: {e}") })?;
    let text = String::from_utf8_lossy(&head);
    let rest = skip_preamble(text.trim_start_matches('\u{feff}'));
    if let Some(after) = rest.strip_prefix("Squad") {
        return Ok(after.trim_start().starts_with('('));
    }
    let Some(inside) = rest.strip_prefix('(') else { return Ok(false) };
    let first = skip_preamble(inside);
    Ok(first.strip_prefix("rowers").is_some_and(|r| r.trim_start().starts_with(':')) && text.contains("session_class:"))
}

/// `text` after white space, `//` comments and `#![...]` attributes.
fn skip_preamble(mut text: &str) -> &str {
    loop {
        text = text.trim_start();
        if let Some(comment) = text.strip_prefix("//") {
            text = comment.split_once('\n').map_or("", |(_, after)| after);
        } else if let Some(attribute) = text.strip_prefix("#![") {
            text = attribute.split_once(']').map_or("", |(_, after)| after);
        } else {
            return text;
        }
    }
}

/// A candidate as the line-up panel lists her: her summary, and why she
/// cannot row in the target boat at all, if so (another kind of boat, her
/// data unusable, e.g. no blade law).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PanelCandidate {
    /// Name, session, seat there, side, rate, mass and work per stroke.
    #[serde(flatten)]
    pub summary: CandidateSummary,
    /// Why she cannot row in the target boat; `None` when she can.
    pub unavailable: Option<String>,
}

/// Candidates loaded once for the explorer's line-up panel, the target
/// boat and the options its line-ups are evaluated with.
#[derive(Debug, Clone)]
pub struct SeatRacing {
    squad: Squad,
    boat: TargetBoat,
    options: LineupOptions,
    notes: Vec<String>,
    unavailable: Vec<Excluded>,
}

impl SeatRacing {
    /// The candidates of `paths` (sessions and squad files, told apart by
    /// [`is_squad_file`]) for a `class` boat. A session whose rowers cannot
    /// be taken out of it (no blade fit, no kept strokes) is listed as
    /// unavailable with the reason instead of stopping the others.
    ///
    /// # Errors
    /// A session or squad file that cannot be read or analysed; an unknown
    /// class; no candidate at all.
    pub fn open(paths: &[PathBuf], class: &str, options: LineupOptions) -> Result<SeatRacing, Error> {
        let boat = TargetBoat::of_class(class)?;
        let limit = options.max_rate_difference_spm;
        let bad = match options.rate {
            CommonRate::Given(r) if !(r > 0.0 && r.is_finite()) => Some(("rate_spm", r, "must be > 0 str/min")),
            _ if !(limit >= 0.0 && limit.is_finite()) => Some(("max_rate_difference_spm", limit, "must be ≥ 0 str/min")),
            _ => None,
        };
        if let Some((field, value, limit)) = bad {
            let context = "the line-up panel".to_owned();
            return Err(LineupError::Invalid { context, field: field.to_owned(), value: value.to_string(), limit: limit.to_owned() }.into());
        }
        let (mut sessions, mut squads) = (Vec::new(), Vec::new());
        for path in paths {
            if is_squad_file(path)? {
                squads.push(path.clone());
            } else {
                sessions.push(path.clone());
            }
        }
        let mut unavailable = Vec::new();
        let mut taken = Squad { rowers: Vec::new() };
        let mut notes = Vec::new();
        for path in &sessions {
            // One session at a time: a session without a blade fit is named, not fatal.
            match crate::squad_of_sessions(std::slice::from_ref(path)) {
                Ok((squad, more)) => {
                    taken.rowers.extend(squad.rowers);
                    notes.extend(more);
                }
                Err(Error::Match { problem, .. }) => unavailable.push(Excluded { name: path.display().to_string(), reason: problem }),
                Err(Error::Rigging(e)) if matches!(*e, rowdyn_rigging::RiggingError::Hydro(_)) => {
                    unavailable.push(Excluded {
                        name: path.display().to_string(),
                        reason: format!("no blade fit, so no rower of it can be simulated forward: {e}"),
                    });
                }
                Err(e) => return Err(e),
            }
        }
        if taken.rowers.is_empty() && squads.is_empty() {
            let why = unavailable.iter().map(|u| format!("{}: {}", u.name, u.reason)).collect::<Vec<_>>().join("; ");
            let path = paths.first().cloned().unwrap_or_default();
            return Err(Error::Match { path, problem: format!("no candidate can be taken out of her session: {why}") });
        }
        let (squad, notes) = with_squad_files(taken, notes, &squads)?;
        Ok(SeatRacing { squad, boat, options, notes, unavailable })
    }

    /// The target boat.
    pub fn boat(&self) -> &TargetBoat {
        &self.boat
    }

    /// The options line-ups are evaluated with (rate, limit, timing).
    pub fn options(&self) -> &LineupOptions {
        &self.options
    }

    /// The candidates, in the order loaded.
    pub fn rowers(&self) -> &[LineupRower] {
        &self.squad.rowers
    }

    /// What a user should know about the candidates' sessions.
    pub fn notes(&self) -> &[String] {
        &self.notes
    }

    /// Sessions whose rowers could not be taken out, and why.
    pub fn unavailable_sessions(&self) -> &[Excluded] {
        &self.unavailable
    }

    /// Every candidate with why she cannot row in the target boat, if so.
    pub fn candidates(&self) -> Vec<PanelCandidate> {
        let sculling = self.boat.class.sculling;
        self.squad
            .rowers
            .iter()
            .map(|r| {
                let kind = ((r.oars == 2) != sculling).then(|| {
                    let kind = if r.oars == 2 { "sculling" } else { "sweep" };
                    format!("a {kind} rower cannot row in a {}", self.boat.class.name())
                });
                PanelCandidate { summary: CandidateSummary::of(r), unavailable: kind.or_else(|| r.validate().err().map(|e| e.to_string())) }
            })
            .collect()
    }

    /// The line-up `seats` (candidate names, bow first) evaluated as
    /// [`evaluate_lineup`] does, at `rate_spm` (default: the options', by
    /// default the stroke seat's) and with the measured timing if
    /// `keep_timing` (default: the options').
    ///
    /// # Errors
    /// [`LineupError::Invalid`] for a request that
    /// names no line-up (not one name per seat, an unknown name, one twice)
    /// or a rate that is not one.
    pub fn evaluate(&self, seats: &[String], rate_spm: Option<f64>, keep_timing: Option<bool>) -> Result<LineupEvaluation, LineupError> {
        let options = LineupOptions {
            rate: rate_spm.map_or(self.options.rate, CommonRate::Given),
            keep_timing: keep_timing.unwrap_or(self.options.keep_timing),
            ..self.options.clone()
        };
        evaluate_lineup(&self.squad.rowers, &self.boat, seats, &options)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn squad_files_are_told_from_sessions_by_their_first_word() {
        let dir = std::env::temp_dir().join(format!("rowdyn-squad-word-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("dir");
        let cases = [
            ("a.ron", "// saved\n  \n// by lineup\nSquad (rowers: [])", true),
            ("b.ron", "\u{feff}Squad(rowers: [])", true),
            ("c.ron", "Session(name: \"Squad\")", false),
            ("saved.ron", "(\n    rowers: [\n        (\n            name: \"bow\",\n            session_class: \"2-\",", true),
            ("manifest.ron", "// twin\n#![enable(implicit_some)]\nSession(\n    name: \"m2-_36\",", false),
            ("unnamed.ron", "(rowers: [(seat: 1, name: \"bow\")], name: \"x\")", false),
            ("d.csv", "time,Squad\n", false),
            ("e.ron", "SquadX(rowers: [])", false),
        ];
        for (name, text, squad) in cases {
            let path = dir.join(name);
            std::fs::write(&path, text).expect("write");
            assert_eq!(is_squad_file(&path).expect("reads"), squad, "{name}");
        }
        assert!(is_squad_file(&dir.join("missing.ron")).is_err());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
