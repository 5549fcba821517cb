//! Bounded work: upper limits on what one command may be asked to do, so
//! that a typo (`--bootstrap 1000000000`) is a clear error instead of an
//! allocation failure, a panic or a machine thrashing for an hour.
//!
//! The limits are global flags of the `rowdyn` binary (`--max-resamples`,
//! `--max-threads`, `--max-samples`); a sweep's grid size has its own cap in
//! the sweep file (`max_configurations`).

use std::sync::OnceLock;

/// The limits in force for this run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct WorkLimits {
    /// Most bootstrap resamples (`calibrate --bootstrap`, `report --resamples`).
    pub max_resamples: usize,
    /// Most worker threads (`sweep --threads`).
    pub max_threads: usize,
    /// Most samples a synthetic twin may record (rate × duration, over all pieces).
    pub max_samples: u64,
}

impl WorkLimits {
    /// Default cap on resamples: 10⁵ (about half a minute for a double on two cores).
    pub const DEFAULT_MAX_RESAMPLES: usize = 100_000;
    /// Default cap on samples of a twin: 5 M (a day at 50 Hz; ~1 GB of channels).
    pub const DEFAULT_MAX_SAMPLES: u64 = 5_000_000;

    /// The default thread cap: four per core, at least 16 (more never helps
    /// CPU-bound work; far more only thrashes).
    pub fn default_max_threads() -> usize {
        std::thread::available_parallelism().map_or(4, usize::from).saturating_mul(4).max(16)
    }
}

impl Default for WorkLimits {
    fn default() -> Self {
        WorkLimits {
            max_resamples: Self::DEFAULT_MAX_RESAMPLES,
            max_threads: Self::default_max_threads(),
            max_samples: Self::DEFAULT_MAX_SAMPLES,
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
