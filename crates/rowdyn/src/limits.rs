//! Bounded work: upper limits on what one call may be asked to do, so that
//! a typo (`bootstrap=1000000000`, `threads=100000`) is a clear error
//! instead of an allocation failure, a panic or a machine thrashing for an
//! hour. Every front end applies the same caps: the command line as its
//! global flags (`--max-resamples`, `--max-threads`, `--max-samples`,
//! docs/cli.md), the Python package as `rowdyn.set_limits`; a sweep's grid
//! size has its own cap in the sweep file (`max_configurations`).

/// The limits in force for a run.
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
    /// Default cap on a sweep table held in memory (the Python package's
    /// columns; the command line streams its CSV): 4 GiB, about 3·10⁷ rows
    /// of a double with every column.
    pub const DEFAULT_MAX_TABLE_BYTES: u64 = 4 << 30;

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
