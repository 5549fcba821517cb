//! Checks every command makes before its work starts: outputs that would
//! overwrite an input of the run, output folders that cannot be one.

use std::path::{Path, PathBuf};

use rowdyn::signal::BadDataPolicy;
use rowdyn::Session;

/// The bad-data policy `--drop-bad-strokes` asks for (none: the manifest's).
pub fn bad_data(drop_bad_strokes: bool) -> Option<BadDataPolicy> {
    drop_bad_strokes.then_some(BadDataPolicy::DropStrokes)
}

/// `--slip-threshold-n`: a force above 0 N.
///
/// # Errors
/// Not a number, or not a finite force above 0 (a usage error, exit 2).
pub fn slip_threshold(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(force_n) if force_n.is_finite() && force_n > 0.0 => Ok(force_n),
        Ok(force_n) => Err(format!("{force_n} is not a gate force above 0 N")),
        Err(e) => Err(format!("`{text}` is not a number of newtons: {e}")),
    }
}

/// The coach's table's settings of `--slip-threshold-n` (none: the class default).
pub fn coach(slip_threshold_n: Option<f64>) -> rowdyn::dynamics::CoachSettings {
    rowdyn::dynamics::CoachSettings { slip_threshold_n }
}

/// Refuses any `(flag, output)` that names one of the session's inputs.
///
/// # Errors
///
/// A usage error (exit 2) naming the flag and the input.
pub fn outputs_are_not_inputs(session: &Session, outputs: &[(&str, Option<&Path>)]) -> anyhow::Result<()> {
    outputs_are_not(&session.inputs(), outputs)
}

/// Refuses any `(flag, output)` that names one of `inputs`, or two outputs that are the same file.
///
/// # Errors
///
/// A usage error (exit 2).
pub fn outputs_are_not(inputs: &[PathBuf], outputs: &[(&str, Option<&Path>)]) -> anyhow::Result<()> {
    // Every later file output of the run is checked against them too.
    crate::output::protect_inputs(inputs);
    for (flag, output) in outputs {
        if let Some(output) = output {
            crate::output::refuse_inputs(output, flag, inputs)?;
        }
    }
    let given: Vec<(&str, &Path)> = outputs.iter().filter_map(|(f, o)| o.map(|o| (*f, o))).filter(|(_, o)| o.as_os_str() != "-").collect();
    for (k, (fa, a)) in given.iter().enumerate() {
        for (fb, b) in &given[k + 1..] {
            if a == b || crate::output::same_file(a, b) {
                return Err(crate::output::UsageError(format!("{fa} and {fb} name the same file {}", a.display())).into());
            }
        }
    }
    Ok(())
}

/// One stream per standard output: at most one of `outputs` may be `-`,
/// and none when the command's text result (`text`, what it is) goes there
/// too.
///
/// # Errors
///
/// A usage error (exit 2) naming the flags.
pub fn one_standard_output(outputs: &[(&str, Option<&Path>)], text: Option<&str>) -> anyhow::Result<()> {
    let dashes: Vec<&str> = outputs.iter().filter(|(_, o)| o.is_some_and(|o| o.as_os_str() == "-")).map(|(f, _)| *f).collect();
    let message = match (dashes.as_slice(), text) {
        ([a, b, ..], _) => format!("{a} - and {b} - would both write to standard output: give one of them a FILE"),
        ([a], Some(what)) => {
            format!("{a} - would mix with {what} on standard output: give {a} a FILE, or write the rest to a file (--json FILE)")
        }
        _ => return Ok(()),
    };
    Err(crate::output::UsageError(message).into())
}

/// The inputs of the sessions at `paths` before they are opened (their
/// manifests and data files): [`outputs_are_not`] before any work.
pub fn session_inputs(paths: &[PathBuf]) -> Vec<PathBuf> {
    paths.iter().flat_map(|p| Session::inputs_of(p)).collect()
}

/// A `--plots`/`--out` folder must be creatable: not an existing file, and
/// not `-` (a folder of files cannot be standard output).
///
/// # Errors
///
/// The path exists and is not a folder.
pub fn plots_folder(dir: Option<&Path>) -> anyhow::Result<()> {
    if let Some(dir) = dir {
        if dir.as_os_str() == "-" {
            return Err(crate::output::UsageError(
                "`-` (standard output) names no folder: this output is a folder of files; give a folder's path".to_owned(),
            )
            .into());
        }
        if dir.exists() && !dir.is_dir() {
            return Err(crate::output::UsageError(format!("{}: exists and is not a folder", dir.display())).into());
        }
    }
    Ok(())
}
