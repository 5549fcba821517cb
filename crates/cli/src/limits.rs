//! Bounded work: upper limits on what one command may be asked to do, so
//! that a typo (`--bootstrap 1000000000`) is a clear error instead of an
//! allocation failure, a panic or a machine thrashing for an hour.
//!
//! Each limit is a flag of the commands it bounds ([`ResampleCap`] of
//! `calibrate` and `report`, [`ThreadCap`] of `sweep`, [`SampleCap`] of
//! `synth`), so that no help page lists a cap its command never reaches; the
//! binary also takes all three before the command's name, as it always has
//! (`rowdyn --max-resamples N calibrate …`), and the command's own flag wins.
//! A sweep's grid size has its own cap in the sweep file (`max_configurations`).

use std::sync::OnceLock;

/// The limits in force for this run: the facade's, the same in every front end.
pub use rowdyn::limits::WorkLimits;

/// `--max-resamples N`, of the commands that bootstrap.
#[derive(Debug, Clone, Copy, Default, clap::Args)]
#[command(next_help_heading = "Work limits")]
pub struct ResampleCap {
    /// Most bootstrap resamples this command may be asked for [default: 100000].
    #[arg(long, value_name = "N")]
    pub max_resamples: Option<usize>,
}

/// `--max-threads N`, of the commands that take `--threads`.
#[derive(Debug, Clone, Copy, Default, clap::Args)]
#[command(next_help_heading = "Work limits")]
pub struct ThreadCap {
    /// Most worker threads [default: 4 per core, at least 16].
    #[arg(long, value_name = "N")]
    pub max_threads: Option<usize>,
}

/// `--max-samples N`, of the commands that simulate a twin.
#[derive(Debug, Clone, Copy, Default, clap::Args)]
#[command(next_help_heading = "Work limits")]
pub struct SampleCap {
    /// Most samples a synthetic twin may record [default: 5000000].
    #[arg(long, value_name = "N")]
    pub max_samples: Option<u64>,
}

/// The caps as given on one command line: before the command's name (any
/// of the three, hidden from the help pages: the old, documented place) and
/// after it (the command's own); unset ones take their defaults.
#[derive(Debug, Clone, Copy, Default)]
pub struct GivenCaps {
    /// `--max-resamples`.
    pub resamples: Option<usize>,
    /// `--max-threads`.
    pub threads: Option<usize>,
    /// `--max-samples`.
    pub samples: Option<u64>,
}

impl GivenCaps {
    /// `self` (the command's own flags) where given, else `before` (the
    /// flags before the command's name), else the defaults.
    pub fn over(self, before: GivenCaps) -> WorkLimits {
        WorkLimits {
            max_resamples: self.resamples.or(before.resamples).unwrap_or(WorkLimits::DEFAULT_MAX_RESAMPLES),
            max_threads: self.threads.or(before.threads).unwrap_or_else(WorkLimits::default_max_threads),
            max_samples: self.samples.or(before.samples).unwrap_or(WorkLimits::DEFAULT_MAX_SAMPLES),
        }
    }
}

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
