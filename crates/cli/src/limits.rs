//! Bounded work: upper limits on what one command may be asked to do, so
//! that a typo (`--bootstrap 1000000000`) is a clear error instead of an
//! allocation failure, a panic or a machine thrashing for an hour.
//!
//! The limits are global flags of the `rowdyn` binary (`--max-resamples`,
//! `--max-threads`, `--max-samples`); a sweep's grid size has its own cap in
//! the sweep file (`max_configurations`).

use std::sync::OnceLock;

/// The limits in force for this run: the facade's, the same in every front end.
pub use rowdyn::limits::WorkLimits;

static LIMITS: OnceLock<WorkLimits> = OnceLock::new();

/// Sets the limits of this run (once, from the command line).
pub fn set(limits: WorkLimits) {
    let _ = LIMITS.set(limits);
}

/// The limits of this run (the defaults unless [`set`]).
pub fn get() -> WorkLimits {
    LIMITS.get().copied().unwrap_or_default()
}

/// Checks a resample count against the limit and the minimum for an
/// interval (0 means none).
///
/// # Errors
///
/// Above the limit (exit 1), or below the minimum of a percentile interval.
pub fn check_resamples(flag: &str, resamples: usize) -> anyhow::Result<()> {
    let limit = get().max_resamples;
    if resamples > limit {
        anyhow::bail!("{flag} {resamples}: more than the limit of {limit} resamples (raise it with --max-resamples N)");
    }
    let min = rowdyn::calibration::BootstrapSettings::min_resamples_for_intervals(0.95);
    if resamples > 0 && resamples < min {
        return Err(crate::output::UsageError(format!(
            "{flag} {resamples}: a 95 % percentile interval needs at least {min} resamples (one draw beyond each end); give 0 for none"
        ))
        .into());
    }
    Ok(())
}

/// The thread count for `--threads` (default: all cores), checked against the limit.
///
/// # Errors
///
/// Zero, or above the limit.
pub fn threads(requested: Option<usize>) -> anyhow::Result<usize> {
    let limit = get().max_threads;
    match requested {
        None => Ok(std::thread::available_parallelism().map_or(1, usize::from).min(limit).max(1)),
        Some(0) => Err(crate::output::UsageError("--threads 0: give at least 1 (or leave it out for all cores)".to_owned()).into()),
        Some(n) if n > limit => anyhow::bail!(
            "--threads {n}: more than the limit of {limit} threads on this {}-core machine (raise it with --max-threads N)",
            std::thread::available_parallelism().map_or(1, usize::from)
        ),
        Some(n) => Ok(n),
    }
}
