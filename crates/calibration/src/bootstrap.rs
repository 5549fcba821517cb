//! Bootstrap confidence intervals of the foot-force calibration: resample
//! the kept strokes with replacement, re-average, rebuild the model, re-solve.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use rowdyn_dynamics::CrewModel;
use serde::{Deserialize, Serialize};

use crate::{calibrate_joint, solve, AffineResiduals, BootstrapSummary, Calibration, CalibrationError, CalibrationSettings};

/// Settings of the bootstrap.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct BootstrapSettings {
    /// Number of resamples (default 1000).
    pub resamples: usize,
    /// Seed of the ChaCha8 generator (default 0); resample `b` uses stream `b`,
    /// so the result does not depend on the number of threads.
    pub seed: u64,
    /// Coverage of the percentile intervals (default 0.95: 2.5 % and 97.5 %).
    pub level: f64,
}

impl Default for BootstrapSettings {
    /// 1000 resamples (percentile intervals need hundreds in each tail's
    /// neighbourhood to be stable to a few per cent), seed 0 (reproducible
    /// runs), 95 % intervals (what `rowdyn calibrate` prints).
    fn default() -> Self {
        BootstrapSettings { resamples: 1000, seed: 0, level: 0.95 }
    }
}

impl BootstrapSettings {
    /// The most resamples one bootstrap takes (each keeps its parameter
    /// vector until the intervals are read off): a request beyond it is an
    /// error, not an allocation failure.
    pub const MAX_RESAMPLES: usize = 10_000_000;

    /// The fewest resamples whose percentile interval at `level` has at
    /// least one draw beyond each end, `⌈2 / (1 − level)⌉` (40 at 95 %).
    /// With fewer, the "interval" is the range of a handful of draws and can
    /// exclude its own estimate; the command line refuses them.
    pub fn min_resamples_for_intervals(level: f64) -> usize {
        let tail = (1.0 - level).clamp(1e-6, 1.0);
        (2.0 / tail).ceil() as usize
    }
}

/// The model of `model`'s session re-averaged over `kept` strokes (same `M`,
/// constants, virtual resistance and correction profile).
///
/// # Errors
/// When the resampled strokes cannot be averaged or modelled.
pub fn resampled_model(model: &CrewModel, kept: &[rowdyn_signal::Stroke]) -> Result<CrewModel, CalibrationError> {
    let stroke = model.stroke.with_strokes(&model.crew, kept, Some(model.samples()))?;
    Ok(model.resampled(stroke)?)
}

/// The `q`-quantile of sorted values, linear between order statistics (numpy's default).
pub fn quantile(sorted: &[f64], q: f64) -> f64 {
    match sorted.len() {
        0 => f64::NAN,
        1 => sorted[0],
        n => {
            let h = q.clamp(0.0, 1.0) * (n - 1) as f64;
            let lo = h.floor() as usize;
            let hi = (lo + 1).min(n - 1);
            sorted[lo] + (h - lo as f64) * (sorted[hi] - sorted[lo])
        }
    }
}

/// One resample: every session's kept strokes drawn with replacement.
fn one_resample(
    sessions: &[(&str, &CrewModel)],
    settings: &CalibrationSettings,
    seed: u64,
    b: usize,
) -> Result<Vec<f64>, CalibrationError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(b as u64);
    let maps = sessions
        .iter()
        .map(|(name, model)| {
            let kept = &model.stroke.strokes.kept;
            if kept.is_empty() {
                return Err(CalibrationError::InvalidSetting {
                    name: format!("strokes of session `{name}`"),
                    value: "0 kept".to_owned(),
                    limit: "the bootstrap needs at least one kept stroke".to_owned(),
                });
            }
            let drawn: Vec<rowdyn_signal::Stroke> = (0..kept.len()).map(|_| kept[rng.random_range(0..kept.len())]).collect();
            AffineResiduals::from_model(&resampled_model(model, &drawn)?, settings.variant, name)
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(solve(&maps, settings)?.parameters)
}

/// Calibrates on all strokes (the estimate) and adds bootstrap percentile
/// intervals to every gain and offset.
///
/// Each resample draws every session's kept strokes with replacement (as
/// many as it has), re-averages the filtered recording over them, rebuilds
/// the model and re-solves the same program. Resamples run in parallel with
/// rayon. Resamples whose program fails are counted in
/// [`BootstrapSummary::failed`] and left out; if all fail, that is an error.
///
/// # Errors
/// Invalid settings, a failed estimate, or [`CalibrationError::BootstrapFailed`] when every resample fails.
pub fn bootstrap(
    sessions: &[(&str, &CrewModel)],
    settings: &CalibrationSettings,
    boot: &BootstrapSettings,
) -> Result<Calibration, CalibrationError> {
    bootstrap_with_progress(sessions, settings, boot, &|_| {})
}

/// As [`bootstrap`], calling `progress(done)` with the number of resamples
/// solved so far, from the worker threads, at most about a hundred times
/// (for a progress bar; the calls do not change the result).
///
/// # Errors
///
/// As [`bootstrap`]; also more than [`BootstrapSettings::MAX_RESAMPLES`].
pub fn bootstrap_with_progress(
    sessions: &[(&str, &CrewModel)],
    settings: &CalibrationSettings,
    boot: &BootstrapSettings,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Calibration, CalibrationError> {
    bootstrap_until(sessions, settings, boot, progress, &std::sync::atomic::AtomicBool::new(false))
}

/// As [`bootstrap_with_progress`], stopping as soon as another thread sets
/// `stop` (every worker checks it before each resample): an interrupt
/// (Ctrl-C in a notebook) ends a long bootstrap within a resample's time.
///
/// # Errors
///
/// As [`bootstrap_with_progress`], and [`CalibrationError::Stopped`] when
/// `stop` was set before the last resample (no partial intervals).
pub fn bootstrap_until(
    sessions: &[(&str, &CrewModel)],
    settings: &CalibrationSettings,
    boot: &BootstrapSettings,
    progress: &(dyn Fn(usize) + Sync),
    stop: &std::sync::atomic::AtomicBool,
) -> Result<Calibration, CalibrationError> {
    if boot.resamples > BootstrapSettings::MAX_RESAMPLES {
        return Err(CalibrationError::InvalidSetting {
            name: "bootstrap.resamples".to_owned(),
            value: boot.resamples.to_string(),
            limit: format!("must be at most {}", BootstrapSettings::MAX_RESAMPLES),
        });
    }
    if boot.resamples < 2 {
        return Err(CalibrationError::InvalidSetting {
            name: "bootstrap.resamples".to_owned(),
            value: boot.resamples.to_string(),
            limit: "must be at least 2".to_owned(),
        });
    }
    if !(boot.level > 0.0 && boot.level < 1.0) {
        return Err(CalibrationError::InvalidSetting {
            name: "bootstrap.level".to_owned(),
            value: format!("{}", boot.level),
            limit: "must lie in (0, 1)".to_owned(),
        });
    }
    let mut estimate = calibrate_joint(sessions, settings)?;
    if sessions.len() == 1 {
        estimate.sessions = None;
    }
    let started = std::time::Instant::now();
    faer::set_global_parallelism(faer::Par::Seq);
    let done = std::sync::atomic::AtomicUsize::new(0);
    let every = (boot.resamples / 100).max(1);
    let results: Vec<Option<Result<Vec<f64>, CalibrationError>>> = (0..boot.resamples)
        .into_par_iter()
        .map(|b| {
            if stop.load(std::sync::atomic::Ordering::Relaxed) {
                return None;
            }
            let result = one_resample(sessions, settings, boot.seed, b);
            let finished = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
            if finished.is_multiple_of(every) || finished == boot.resamples {
                progress(finished);
            }
            Some(result)
        })
        .collect();
    let solved = results.iter().filter(|r| r.is_some()).count();
    if solved < boot.resamples {
        return Err(CalibrationError::Stopped { done: solved, resamples: boot.resamples });
    }
    let results = results.into_iter().flatten();
    let seconds = started.elapsed().as_secs_f64();
    let mut first_failure = None;
    let mut draws = Vec::with_capacity(solved);
    for r in results {
        match r {
            Ok(p) => draws.push(p),
            Err(e) => {
                if first_failure.is_none() {
                    first_failure = Some(e.to_string());
                }
            }
        }
    }
    if draws.is_empty() {
        return Err(CalibrationError::BootstrapFailed { resamples: boot.resamples, first: first_failure.unwrap_or_default() });
    }
    let tail = (1.0 - boot.level) / 2.0;
    let n = estimate.rowers.len();
    let mut outside = Vec::new();
    let mut std_of = vec![0.0; 2 * n];
    for (k, sd) in std_of.iter_mut().enumerate() {
        let mut column: Vec<f64> = draws.iter().map(|p| p[k]).collect();
        column.sort_by(f64::total_cmp);
        let interval = [quantile(&column, tail), quantile(&column, 1.0 - tail)];
        let mean = column.iter().sum::<f64>() / column.len() as f64;
        *sd = (column.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (column.len().max(2) - 1) as f64).sqrt();
        let rower = &mut estimate.rowers[k / 2];
        let value = if k.is_multiple_of(2) { rower.gain } else { rower.offset_n };
        if value < interval[0] || value > interval[1] {
            outside.push(format!("{} of seat {}", if k.is_multiple_of(2) { "gain" } else { "offset_n" }, rower.seat));
        }
        if k.is_multiple_of(2) {
            rower.gain_ci = Some(interval);
        } else {
            rower.offset_n_ci = Some(interval);
        }
    }
    estimate.bootstrap = Some(BootstrapSummary {
        resamples: boot.resamples,
        failed: boot.resamples - draws.len(),
        first_failure,
        seed: boot.seed,
        level: boot.level,
        gain_std: std_of.iter().step_by(2).copied().collect(),
        offset_n_std: std_of.iter().skip(1).step_by(2).copied().collect(),
        seconds,
        method: "percentile",
        estimate_outside_interval: outside,
    });
    Ok(estimate)
}
