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

/// A `--plots`/`--out` folder must be creatable: not an existing file.
///
/// # Errors
///
/// The path exists and is not a folder.
pub fn plots_folder(dir: Option<&Path>) -> anyhow::Result<()> {
    if let Some(dir) = dir {
        if dir.exists() && !dir.is_dir() {
            return Err(crate::output::UsageError(format!("{}: exists and is not a folder", dir.display())).into());
        }
    }
    Ok(())
}
