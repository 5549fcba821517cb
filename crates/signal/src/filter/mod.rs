//! Butterworth design and zero-phase filtering, matching scipy (docs/model.md §2.2).
//!
//! The design follows `scipy.signal.butter(order, cutoff, btype, fs=fs,
//! output='ba')` step by step — analog prototype (`buttap`), pre-warping,
//! `lp2lp_zpk` / `lp2hp_zpk`, `bilinear_zpk`, `zpk2tf` — and performs the
//! complex arithmetic in the same order as numpy does, so the coefficients
//! agree with scipy's to the last bit or so. Filtering is direct form II
//! transposed with the operation order of scipy's C loop (`lfilter`), and
//! [`Butterworth::filtfilt`] reproduces `scipy.signal.filtfilt` with its
//! defaults (odd extension of `3·max(len(a), len(b))` samples, steady-state
//! start values from `lfilter_zi`).
//!
//! A caveat that is scipy's too: the transfer-function (`b`, `a`) form is
//! numerically ill-conditioned for high orders at cut-offs far below Nyquist
//! (e.g. order ≥ 5 at 1 % of the sample rate). There two correct
//! implementations — scipy on two machines — already disagree well above
//! 1e-9. The rowdyn defaults (order 4, 3–5 Hz at 50 Hz) are far from that.
//!
//! The complex arithmetic and polynomial products in numpy's operation
//! order are in `complex.rs`.

mod complex;
mod direct_form;

use rayon::prelude::*;

use crate::SignalError;

use complex::{bilinear, poly_complex, poly_real, product, Complex};
use direct_form::Normalized;

/// Low-pass or high-pass.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum FilterKind {
    /// Keep frequencies below the cut-off.
    LowPass,
    /// Keep frequencies above the cut-off.
    HighPass,
}

/// A digital Butterworth filter in transfer-function form, as `scipy.signal.butter(..., output='ba')`.
///
/// `b` and `a` are public so that other IIR filters can use the filtering
/// methods too; those methods check the coefficients (non-empty, finite,
/// `a[0] ≠ 0`) and, like scipy, normalise them by `a[0]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Butterworth {
    /// Numerator coefficients.
    pub b: Vec<f64>,
    /// Denominator coefficients (`a[0] = 1`).
    pub a: Vec<f64>,
}

/// Highest filter order [`Butterworth::design`] accepts.
pub const MAX_ORDER: usize = 20;

impl Butterworth {
    /// Designs an `order`-th order filter with cut-off `cutoff_hz` at `sample_rate_hz`.
    ///
    /// Gives what `scipy.signal.butter(order, cutoff_hz, btype,
    /// fs=sample_rate_hz)` gives. Any order ≥ 1 is accepted; the cut-off
    /// must lie strictly between 0 and the Nyquist frequency.
    ///
    /// ```
    /// use rowdyn_signal::{Butterworth, FilterKind};
    /// let f = Butterworth::design(4, 5.0, 50.0, FilterKind::LowPass)?;
    /// assert_eq!(f.b.len(), 5);
    /// assert_eq!(f.a.len(), 5);
    /// # Ok::<(), rowdyn_signal::SignalError>(())
    /// ```
    ///
    /// # Errors
    /// [`SignalError::InvalidSetting`] for order 0 or a cut-off outside (0, Nyquist).
    pub fn design(order: usize, cutoff_hz: f64, sample_rate_hz: f64, kind: FilterKind) -> Result<Butterworth, SignalError> {
        if order == 0 {
            return Err(invalid("filter order", "0", "the order must be at least 1"));
        }
        // Transfer-function form loses all precision long before this; the
        // cap keeps a typo in a settings file from hanging the design.
        if order > MAX_ORDER {
            return Err(invalid("filter order", order, "the order must be at most 20 (b/a form is ill-conditioned beyond)"));
        }
        if !sample_rate_hz.is_finite() || sample_rate_hz <= 0.0 {
            return Err(invalid("sample rate (Hz)", sample_rate_hz, "the sample rate must be a finite number > 0"));
        }
        let nyquist = sample_rate_hz / 2.0;
        if !cutoff_hz.is_finite() || cutoff_hz <= 0.0 || cutoff_hz >= nyquist {
            return Err(invalid(
                "filter cut-off (Hz)",
                cutoff_hz,
                &format!(
                    "the cut-off must be finite, > 0 and < the Nyquist frequency \
                     {nyquist} Hz (sample rate {sample_rate_hz} Hz)"
                ),
            ));
        }

        // iirfilter: Wn = Wn / (fs/2); pre-warp with the internal fs = 2.
        let wn = cutoff_hz / (sample_rate_hz / 2.0);
        let fs = 2.0_f64;
        let warped = 2.0 * fs * (std::f64::consts::PI * wn / fs).tan();
        if !warped.is_finite() || warped <= 0.0 {
            return Err(invalid("filter cut-off (Hz)", cutoff_hz, "the cut-off is too close to 0 or to the Nyquist frequency"));
        }

        // buttap: no zeros, poles -exp(iπm/(2N)) for m = -N+1, -N+3, …, N-1, k = 1.
        let poles: Vec<Complex> = (0..order)
            .map(|i| {
                let m = -(order as f64) + 1.0 + 2.0 * i as f64;
                // numpy: (1j·π·m) / (2N), a complex division by a real number.
                let theta = Complex::new(0.0, std::f64::consts::PI * m).div(Complex::real(2.0 * order as f64));
                theta.exp_imag().neg()
            })
            .collect();

        // lp2lp_zpk / lp2hp_zpk, then bilinear_zpk with fs2 = 2·fs.
        let fs2 = 2.0 * fs;
        let (zeros_z, poles_z, gain_z) = match kind {
            FilterKind::LowPass => {
                let p_lp: Vec<Complex> = poles.iter().map(|p| Complex::real(warped).mul(*p)).collect();
                let k_lp = warped.powf(order as f64);
                let p_z: Vec<Complex> = p_lp.iter().map(|p| bilinear(fs2, *p)).collect();
                // prod(fs2 - z) over no zeros is 1.
                let den = product(p_lp.iter().map(|p| Complex::real(fs2).sub(*p)));
                let k_z = k_lp * Complex::real(1.0).div(den).re;
                // The N zeros at infinity move to z = -1.
                (vec![-1.0; order], p_z, k_z)
            }
            FilterKind::HighPass => {
                let p_hp: Vec<Complex> = poles.iter().map(|p| Complex::real(warped).div(*p)).collect();
                // k · real(prod(-z) / prod(-p)) with no prototype zeros.
                let k_hp = Complex::real(1.0).div(product(poles.iter().map(|p| p.neg()))).re;
                // The N zeros at the origin map to z = (fs2 + 0)/(fs2 - 0) = 1.
                let p_z: Vec<Complex> = p_hp.iter().map(|p| bilinear(fs2, *p)).collect();
                let mut num = 1.0;
                for _ in 0..order {
                    num *= fs2;
                }
                let den = product(p_hp.iter().map(|p| Complex::real(fs2).sub(*p)));
                let k_z = k_hp * Complex::real(num).div(den).re;
                (vec![1.0; order], p_z, k_z)
            }
        };

        // zpk2tf: b = k·poly(z), a = real(poly(p)).
        let b: Vec<f64> = poly_real(&zeros_z).into_iter().map(|c| gain_z * c).collect();
        let a: Vec<f64> = poly_complex(&poles_z).into_iter().map(|c| c.re).collect();
        if b.iter().chain(&a).any(|c| !c.is_finite()) {
            return Err(invalid("filter order", order, "the transfer-function coefficients overflow at this order"));
        }
        Ok(Butterworth { b, a })
    }

    /// Zero-phase filtering as `scipy.signal.filtfilt(b, a, x)` with its defaults.
    ///
    /// Odd extension of `padlen = 3·max(len(a), len(b))` samples at each end,
    /// a forward pass started at `lfilter_zi·x_ext[0]`, a backward pass
    /// started at `lfilter_zi·y[last]`, then the extension is cut off again.
    /// Errors: [`SignalError::TooShort`] when `x.len() <= padlen` (scipy
    /// raises too), [`SignalError::InvalidSetting`] for a non-finite sample
    /// or unusable coefficients.
    ///
    /// ```
    /// use rowdyn_signal::{Butterworth, FilterKind};
    /// let f = Butterworth::design(4, 5.0, 50.0, FilterKind::LowPass)?;
    /// let y = f.filtfilt(&[2.5; 40])?;
    /// assert!(y.iter().all(|v| (v - 2.5).abs() < 1e-12));
    /// # Ok::<(), rowdyn_signal::SignalError>(())
    /// ```
    ///
    /// # Errors
    /// [`SignalError::TooShort`] when the signal is not longer than the padding (3·order+3 samples).
    pub fn filtfilt(&self, x: &[f64]) -> Result<Vec<f64>, SignalError> {
        self.filtfilt_with_padlen(x, self.default_padlen())
    }

    /// The pad length [`Butterworth::filtfilt`] uses: `3·max(len(a), len(b))`.
    pub fn default_padlen(&self) -> usize {
        3 * self.a.len().max(self.b.len())
    }

    /// [`Butterworth::filtfilt`] with an odd extension of `padlen` samples
    /// instead of the default (`scipy.signal.filtfilt(b, a, x, padlen=padlen)`).
    ///
    /// `padlen = 0` filters without extension. `x` must be longer than `padlen`.
    ///
    /// # Errors
    /// [`SignalError::TooShort`] when the signal is not longer than `padlen`.
    pub fn filtfilt_with_padlen(&self, x: &[f64], padlen: usize) -> Result<Vec<f64>, SignalError> {
        let mut extended = Extended::of(x, padlen)?;
        let coefs = Normalized::new(self)?;
        let zi = coefs.steady_state()?;
        filter_alone(&coefs, &zi, &mut extended.samples);
        extended.finish(self)
    }

    /// [`Butterworth::filtfilt`] of several signals, bit-identical to
    /// filtering each on its own and failing as that would (the first
    /// signal's error in order), but two signals of one length at a time
    /// (see `direct_form.rs`), the pairs shared out over the cores when
    /// there is enough work: the pipeline filters every channel of a
    /// recording, all of one length.
    ///
    /// # Errors
    /// As [`Butterworth::filtfilt`], for the first signal that fails.
    pub fn filtfilt_many(&self, signals: &[&[f64]]) -> Result<Vec<Vec<f64>>, SignalError> {
        let padlen = self.default_padlen();
        let mut extended = Vec::with_capacity(signals.len());
        // The first failing check in the order filtering one by one meets
        // them: a signal's own checks, the coefficients at the first signal,
        // then (below) each earlier signal's output.
        let mut failed = None;
        let mut coefs = None;
        for x in signals {
            match Extended::of(x, padlen) {
                Ok(e) => extended.push(e),
                Err(e) => {
                    failed = Some(e);
                    break;
                }
            }
            if coefs.is_none() {
                let normalized = Normalized::new(self)?;
                let zi = normalized.steady_state()?;
                coefs = Some((normalized, zi));
            }
        }
        let parallel = extended.iter().map(|e| e.samples.len()).sum::<usize>() >= PARALLEL_SAMPLES;
        if let Some((coefs, zi)) = &coefs {
            let filter_two = |two: &mut [Extended]| match two {
                [a, b] if a.samples.len() == b.samples.len() => filter_pair(coefs, zi, &mut a.samples, &mut b.samples),
                _ => two.iter_mut().for_each(|e| filter_alone(coefs, zi, &mut e.samples)),
            };
            if parallel {
                extended.par_chunks_mut(2).for_each(filter_two);
            } else {
                extended.chunks_mut(2).for_each(filter_two);
            }
        }
        // Collected in order, so that the first unstable output is the one reported.
        let out: Vec<Result<Vec<f64>, SignalError>> = if parallel {
            extended.into_par_iter().map(|e| e.finish(self)).collect()
        } else {
            extended.into_iter().map(|e| e.finish(self)).collect()
        };
        let out = out.into_iter().collect::<Result<Vec<_>, _>>()?;
        match failed {
            Some(e) => Err(e),
            None => Ok(out),
        }
    }

    /// One causal pass, as `scipy.signal.lfilter(b, a, x, zi=zi)`.
    ///
    /// Direct form II transposed. `zi` is the initial state
    /// (`max(len(a), len(b)) − 1` values; `None` means zeros). Returns the
    /// output and the final state `zf`. Like scipy, it does not check the
    /// samples: a NaN or infinity propagates into the output.
    ///
    /// # Errors
    /// When the filter's leading denominator coefficient is 0, or `zi` has the wrong length.
    pub fn lfilter(&self, x: &[f64], zi: Option<&[f64]>) -> Result<(Vec<f64>, Vec<f64>), SignalError> {
        let coefs = Normalized::new(self)?;
        let mut state = vec![0.0; coefs.state_len()];
        if let Some(zi) = zi {
            if zi.len() != state.len() {
                return Err(invalid(
                    "lfilter initial state length",
                    zi.len(),
                    &format!("the state must have max(len(a), len(b)) - 1 = {} values", state.len()),
                ));
            }
            state.copy_from_slice(zi);
        }
        let mut y = x.to_vec();
        coefs.run(y.iter_mut(), &mut state);
        Ok((y, state))
    }

    /// Steady-state initial state of the step response, as `scipy.signal.lfilter_zi(b, a)`.
    ///
    /// Solves `(I − Aᵀ)·zi = B` with `A` the companion matrix of `a` and
    /// `B = b[1:] − a[1:]·b[0]` (after normalising by `a[0]`), by Gaussian
    /// elimination with partial pivoting. Filtering a constant `c` from
    /// state `zi·c` returns `c·(b(1)/a(1))` from the first sample on.
    ///
    /// # Errors
    /// When the filter's leading denominator coefficient is 0.
    pub fn lfilter_zi(&self) -> Result<Vec<f64>, SignalError> {
        Normalized::new(self)?.steady_state()
    }
}

/// Which filter the pipeline applies (docs/model.md §2.2 defaults: order 4, 5 Hz).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FilterSettings {
    /// Filter order.
    pub order: usize,
    /// Cut-off frequency in Hz.
    pub cutoff_hz: f64,
}

impl Default for FilterSettings {
    /// 4th order, 5 Hz (docs/model.md §2.2, the thesis' filter): a 50 Hz logger's
    /// stroke content lies below ~3 Hz, its sensor noise above.
    fn default() -> Self {
        FilterSettings { order: 4, cutoff_hz: 5.0 }
    }
}

impl FilterSettings {
    /// The low-pass Butterworth filter these settings describe at `sample_rate_hz`.
    ///
    /// # Errors
    /// As [`Butterworth::design`].
    pub fn lowpass(&self, sample_rate_hz: f64) -> Result<Butterworth, SignalError> {
        Butterworth::design(self.order, self.cutoff_hz, sample_rate_hz, FilterKind::LowPass)
    }
}

fn invalid(name: &str, value: impl std::fmt::Display, limit: &str) -> SignalError {
    SignalError::InvalidSetting { name: name.to_string(), value: value.to_string(), limit: limit.to_string() }
}

fn check_finite_signal(x: &[f64]) -> Result<(), SignalError> {
    if all_finite(x) {
        return Ok(());
    }
    match x.iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(invalid(&format!("filter input sample {i}"), x[i], "samples to be filtered must be finite (no NaN or infinity)")),
    }
}

/// Whether every value is finite. Blocks without an early exit inside let
/// the compiler test several values per instruction; `position` tests one.
fn all_finite(x: &[f64]) -> bool {
    x.chunks(64).all(|block| block.iter().fold(true, |ok, v| ok & v.is_finite()))
}

/// The largest `|v|` of finite values, in four independent running maxima
/// that the compiler keeps in vector lanes. Exact: a maximum is one of the
/// values, whatever the order it is taken in.
fn max_abs(x: &[f64]) -> f64 {
    let mut lanes = [0.0_f64; 4];
    let mut blocks = x.chunks_exact(4);
    for block in &mut blocks {
        for (m, v) in lanes.iter_mut().zip(block) {
            let a = v.abs();
            *m = if a > *m { a } else { *m };
        }
    }
    let tail = blocks.remainder().iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    lanes.iter().fold(tail, |m, v| m.max(*v))
}

/// [`Butterworth::filtfilt_many`] shares the pairs out over the cores from
/// this many samples in all (a 40 s quad's 33 channels hold 67 000): below
/// it, waking a second thread costs more than the half it saves.
const PARALLEL_SAMPLES: usize = 32 * 1024;

/// A signal scaled and padded for [`Butterworth::filtfilt_with_padlen`].
struct Extended {
    /// The odd extension: `padlen` samples, the (scaled) signal, `padlen` samples.
    samples: Vec<f64>,
    /// The signal's length.
    n: usize,
    padlen: usize,
    /// Powers of two `(down, up)` the signal was scaled by.
    scale: Option<(f64, f64)>,
}

impl Extended {
    /// Checks `x` (longer than `padlen`, finite), scales it and pads it as scipy's `odd_ext`.
    fn of(x: &[f64], padlen: usize) -> Result<Extended, SignalError> {
        if x.len() <= padlen {
            return Err(SignalError::TooShort {
                operation: format!("zero-phase filtering (filtfilt, padlen {padlen})"),
                len: x.len(),
                needed: padlen,
            });
        }
        check_finite_signal(x)?;
        // Exact power-of-two scaling keeps huge or tiny signals away from
        // overflow and subnormals; the filter is linear and every operation
        // scales exactly, so the result is bit-identical otherwise.
        let scale = power_of_two_scale(x);
        let n = x.len();
        let mut ext = Vec::with_capacity(n + 2 * padlen);
        match scale {
            None => ext.extend_from_slice(x),
            Some((down, _)) => ext.extend(x.iter().map(|v| v * down)),
        }
        if padlen > 0 {
            // scipy odd_ext: 2·x[0] − x[padlen..0], x, 2·x[-1] − x[-2..-(padlen+2)].
            // Built in place: the signal is shifted right, then both ends filled.
            let first = ext[0];
            let last = ext[n - 1];
            ext.resize(n + 2 * padlen, 0.0);
            ext.copy_within(0..n, padlen);
            for i in 0..padlen {
                ext[i] = 2.0 * first - ext[2 * padlen - i];
                ext[padlen + n + i] = 2.0 * last - ext[padlen + n - 2 - i];
            }
        }
        Ok(Extended { samples: ext, n, padlen, scale })
    }

    /// The filtered signal: the extension cut off, scaled back, checked finite.
    fn finish(self, filter: &Butterworth) -> Result<Vec<f64>, SignalError> {
        let Extended { samples: mut ext, n, padlen, scale } = self;
        ext.copy_within(padlen..padlen + n, 0);
        ext.truncate(n);
        if let Some((_, up)) = scale {
            // Saturate: a signal at the very top of the f64 range may round
            // (or ring) a hair above f64::MAX when scaled back.
            ext.iter_mut().for_each(|v| {
                let s = *v;
                *v = s * up;
                if s.is_finite() && v.is_infinite() {
                    *v = f64::MAX.copysign(s);
                }
            });
        }
        if let Some(i) = (!all_finite(&ext)).then(|| ext.iter().position(|v| !v.is_finite())).flatten() {
            return Err(invalid(
                "filter coefficients",
                format!("b = {:?}, a = {:?}", filter.b, filter.a),
                &format!(
                    "the filtered signal is not finite at sample {i}: the filter is unstable \
                     (in transfer-function form it is too ill-conditioned for this order and cut-off)"
                ),
            ));
        }
        Ok(ext)
    }
}

/// The forward and the backward pass of filtfilt over two extended signals of one length at once.
fn filter_pair(coefs: &Normalized, zi: &[f64], a: &mut [f64], b: &mut [f64]) {
    let mut lanes: Vec<[f64; 2]> = a.iter().zip(b.iter()).map(|(x, y)| [*x, *y]).collect();
    let start = |s: [f64; 2]| -> Vec<[f64; 2]> { zi.iter().map(|z| [z * s[0], z * s[1]]).collect() };
    let mut state = start(lanes[0]);
    coefs.run_pair(lanes.iter_mut(), &mut state);
    let mut state = start(lanes[lanes.len() - 1]);
    coefs.run_pair(lanes.iter_mut().rev(), &mut state);
    for ((x, y), l) in a.iter_mut().zip(b.iter_mut()).zip(&lanes) {
        (*x, *y) = (l[0], l[1]);
    }
}

/// Both passes of filtfilt over one extended signal.
fn filter_alone(coefs: &Normalized, zi: &[f64], x: &mut [f64]) {
    let mut state: Vec<f64> = zi.iter().map(|z| z * x[0]).collect();
    coefs.run(x.iter_mut(), &mut state);
    let last = x[x.len() - 1];
    state.iter_mut().zip(zi).for_each(|(s, z)| *s = z * last);
    coefs.run(x.iter_mut().rev(), &mut state);
}

/// `Some((down, up))` powers of two with `down·up = 1` when the signal's
/// magnitude is outside `[2^-900, 2^900]` (`x` finite).
fn power_of_two_scale(x: &[f64]) -> Option<(f64, f64)> {
    let max = max_abs(x);
    if max == 0.0 || (2f64.powi(-900)..=2f64.powi(900)).contains(&max) {
        return None;
    }
    // Bring max to [1, 2): max = 2^e·f.
    let e = max.log2().floor() as i32;
    let down = 2f64.powi(-e.clamp(-1000, 1000));
    let up = 2f64.powi(e.clamp(-1000, 1000));
    Some((down, up))
}

#[cfg(test)]
#[allow(clippy::unwrap_used)] // a failed unwrap is a failed test
mod tests {
    use super::*;

    fn gain_at(f: &Butterworth, freq_hz: f64, fs: f64) -> f64 {
        let w = 2.0 * std::f64::consts::PI * freq_hz / fs;
        let eval = |c: &[f64]| {
            let (mut re, mut im) = (0.0, 0.0);
            for (k, v) in c.iter().enumerate() {
                re += v * (-(k as f64) * w).cos();
                im += v * (-(k as f64) * w).sin();
            }
            Complex::new(re, im)
        };
        let h = eval(&f.b).div(eval(&f.a));
        (h.re * h.re + h.im * h.im).sqrt()
    }

    fn setting_name(e: SignalError) -> String {
        match e {
            SignalError::InvalidSetting { name, value, limit } => {
                assert!(!value.is_empty() && !limit.is_empty());
                name
            }
            other => panic!("expected InvalidSetting, got {other:?}"),
        }
    }

    #[test]
    fn filter_constant_returns_itself() {
        // High orders at low cut-offs are excluded: there the (b, a) form's DC
        // gain b(1)/a(1) is itself off by ~1e-12 (scipy's too).
        let designs = (1..=8).map(|o| (o, 12.0)).chain((1..=7).map(|o| (o, 5.0))).chain((1..=5).map(|o| (o, 3.0)));
        for (order, cut) in designs {
            {
                let f = Butterworth::design(order, cut, 50.0, FilterKind::LowPass).unwrap();
                for c in [0.0, 1.0, -3.25, 1234.5678] {
                    let x = vec![c; 100];
                    let y = f.filtfilt(&x).unwrap();
                    assert_eq!(y.len(), x.len());
                    for v in &y {
                        assert!((v - c).abs() <= 1e-12 * c.abs().max(1.0), "order {order}: {v} vs {c}");
                    }
                }
            }
        }
    }

    #[test]
    fn filter_lowpass_gain_dc_and_cutoff() {
        let f = Butterworth::design(4, 5.0, 50.0, FilterKind::LowPass).unwrap();
        assert!((gain_at(&f, 0.0, 50.0) - 1.0).abs() < 1e-12);
        assert!((gain_at(&f, 5.0, 50.0) - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12);
        assert!(gain_at(&f, 24.9, 50.0) < 1e-6);
        let sum_b: f64 = f.b.iter().sum();
        let sum_a: f64 = f.a.iter().sum();
        assert!((sum_b / sum_a - 1.0).abs() < 1e-12);
    }

    #[test]
    fn filter_highpass_gain_dc_and_cutoff() {
        for order in 1..=8 {
            let f = Butterworth::design(order, 3.0, 50.0, FilterKind::HighPass).unwrap();
            // Exactly 0 in exact arithmetic; the rounded b sums to ~1e-16·k,
            // divided by the small a(1) (scipy: 1.7e-11 at order 8).
            assert!(gain_at(&f, 0.0, 50.0) < 1e-10, "order {order}");
            assert!((gain_at(&f, 3.0, 50.0) - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-10);
            assert!((gain_at(&f, 25.0, 50.0) - 1.0).abs() < 1e-12);
            let y = f.filtfilt(&[7.0; 60]).unwrap();
            assert!(y.iter().all(|v| v.abs() < 1e-9), "order {order}: {y:?}");
        }
    }

    #[test]
    fn filter_known_coefficients() {
        // scipy.signal.butter(2, 5, fs=50): a closed form to compare with.
        let f = Butterworth::design(2, 5.0, 50.0, FilterKind::LowPass).unwrap();
        let k = (std::f64::consts::PI * 5.0 / 50.0).tan();
        let norm = 1.0 + std::f64::consts::SQRT_2 * k + k * k;
        let b0 = k * k / norm;
        let want_b = [b0, 2.0 * b0, b0];
        let want_a = [1.0, 2.0 * (k * k - 1.0) / norm, (1.0 - std::f64::consts::SQRT_2 * k + k * k) / norm];
        for (g, w) in f.b.iter().zip(&want_b).chain(f.a.iter().zip(&want_a)) {
            assert!((g - w).abs() < 1e-15, "{g} vs {w}");
        }
    }

    #[test]
    fn filter_design_errors() {
        let lp = FilterKind::LowPass;
        assert_eq!(setting_name(Butterworth::design(0, 5.0, 50.0, lp).unwrap_err()), "filter order");
        for cut in [0.0, -1.0, 25.0, 30.0, f64::NAN, f64::INFINITY] {
            let e = Butterworth::design(4, cut, 50.0, lp).unwrap_err();
            assert_eq!(setting_name(e), "filter cut-off (Hz)", "cut-off {cut}");
        }
        for fs in [0.0, -50.0, f64::NAN, f64::INFINITY] {
            let e = Butterworth::design(4, 5.0, fs, FilterKind::HighPass).unwrap_err();
            assert_eq!(setting_name(e), "sample rate (Hz)", "fs {fs}");
        }
        let msg = Butterworth::design(4, 30.0, 50.0, lp).unwrap_err().to_string();
        assert!(msg.contains("30") && msg.contains("25"), "{msg}");
        assert!(FilterSettings::default().lowpass(50.0).is_ok());
        assert!(FilterSettings { order: 4, cutoff_hz: 5.0 }.lowpass(8.0).is_err());
    }

    #[test]
    fn filter_filtfilt_errors() {
        let f = Butterworth::design(4, 5.0, 50.0, FilterKind::LowPass).unwrap();
        assert_eq!(f.default_padlen(), 15);
        match f.filtfilt(&[1.0; 15]).unwrap_err() {
            SignalError::TooShort { len: 15, needed: 15, .. } => {}
            other => panic!("{other:?}"),
        }
        assert_eq!(f.filtfilt(&[1.0; 16]).unwrap().len(), 16);
        assert!(matches!(f.filtfilt_with_padlen(&[], 0), Err(SignalError::TooShort { .. })));
        assert_eq!(f.filtfilt_with_padlen(&[1.0, 2.0], 0).unwrap().len(), 2);
        assert_eq!(f.filtfilt_with_padlen(&[1.0, 2.0], 1).unwrap().len(), 2);
        let mut x = vec![1.0; 40];
        x[17] = f64::NAN;
        let name = setting_name(f.filtfilt(&x).unwrap_err());
        assert!(name.contains("17"), "{name}");
        x[17] = f64::NEG_INFINITY;
        assert!(f.filtfilt(&x).is_err());
        let bad = Butterworth { b: vec![1.0], a: vec![0.0, 1.0] };
        assert!(bad.filtfilt(&[1.0; 10]).is_err());
        let empty = Butterworth { b: vec![], a: vec![1.0] };
        assert!(empty.lfilter(&[1.0], None).is_err());
        // A pole at z = 1 (an integrator) has no steady state.
        let integrator = Butterworth { b: vec![1.0, 0.0], a: vec![1.0, -1.0] };
        assert!(integrator.lfilter_zi().is_err());
    }

    #[test]
    fn filter_lfilter_and_zi() {
        let f = Butterworth::design(3, 4.0, 50.0, FilterKind::LowPass).unwrap();
        let zi = f.lfilter_zi().unwrap();
        assert_eq!(zi.len(), 3);
        // Starting at zi·c, a constant c stays c (unit DC gain).
        let c = 2.0;
        let start: Vec<f64> = zi.iter().map(|z| z * c).collect();
        let (y, zf) = f.lfilter(&[c; 20], Some(&start)).unwrap();
        assert!(y.iter().all(|v| (v - c).abs() < 1e-13));
        for (a, b) in zf.iter().zip(&start) {
            assert!((a - b).abs() < 1e-13);
        }
        // Splitting a signal in two passes carries the state over exactly.
        let x: Vec<f64> = (0..50).map(|i| ((i * 37 % 11) as f64).sin()).collect();
        let (whole, _) = f.lfilter(&x, None).unwrap();
        let (first, z) = f.lfilter(&x[..20], None).unwrap();
        let (second, _) = f.lfilter(&x[20..], Some(&z)).unwrap();
        let joined: Vec<f64> = first.into_iter().chain(second).collect();
        assert_eq!(whole.len(), joined.len());
        assert!(whole.iter().zip(&joined).all(|(a, b)| a.to_bits() == b.to_bits()));
        assert!(f.lfilter(&x, Some(&[0.0; 2])).is_err());
        // Unnormalised coefficients are normalised by a[0].
        let scaled = Butterworth { b: f.b.iter().map(|v| v * 4.0).collect(), a: f.a.iter().map(|v| v * 4.0).collect() };
        let (ys, _) = scaled.lfilter(&x, None).unwrap();
        assert!(ys.iter().zip(&whole).all(|(a, b)| (a - b).abs() < 1e-14));
        // A high order uses the general loop.
        let g = Butterworth::design(14, 10.0, 50.0, FilterKind::LowPass).unwrap();
        let y = g.filtfilt(&vec![1.5; 200]).unwrap();
        assert!(y.iter().all(|v| (v - 1.5).abs() < 1e-9));
    }

    #[test]
    fn filtering_many_is_filtering_each() {
        let wave = |n: usize, k: usize| -> Vec<f64> { (0..n).map(|i| ((i * (7 + k)) as f64 * 0.013).sin() * (k as f64 + 0.5)).collect() };
        for (order, kind) in [(1, FilterKind::LowPass), (4, FilterKind::LowPass), (6, FilterKind::HighPass), (9, FilterKind::LowPass)] {
            let f = Butterworth::design(order, 5.0, 50.0, kind).unwrap();
            // Pairs of one length, a length of its own, a huge and a tiny signal.
            let mut signals: Vec<Vec<f64>> = (0..5).map(|k| wave(300, k)).collect();
            signals.push(wave(257, 9));
            signals.push(wave(300, 3).iter().map(|v| v * 1e300).collect());
            signals.push(wave(300, 4).iter().map(|v| v * 1e-300).collect());
            let views: Vec<&[f64]> = signals.iter().map(Vec::as_slice).collect();
            let many = f.filtfilt_many(&views).unwrap();
            for (x, y) in signals.iter().zip(&many) {
                let one = f.filtfilt(x).unwrap();
                assert!(one.iter().zip(y).all(|(a, b)| a.to_bits() == b.to_bits()), "order {order}");
            }
        }
        // Enough samples to share out over the cores, and an odd count.
        let f = Butterworth::design(4, 5.0, 50.0, FilterKind::LowPass).unwrap();
        let signals: Vec<Vec<f64>> = (0..9).map(|k| wave(4_000, k)).collect();
        let views: Vec<&[f64]> = signals.iter().map(Vec::as_slice).collect();
        assert!(views.iter().map(|v| v.len()).sum::<usize>() >= PARALLEL_SAMPLES);
        for (x, y) in signals.iter().zip(f.filtfilt_many(&views).unwrap()) {
            assert_eq!(f.filtfilt(x).unwrap(), y);
        }
        // A high order takes the general two-lane loop.
        let g = Butterworth::design(12, 10.0, 50.0, FilterKind::LowPass).unwrap();
        let (a, b) = (wave(400, 1), wave(400, 2));
        let many = g.filtfilt_many(&[&a, &b]).unwrap();
        assert_eq!(many[0], g.filtfilt(&a).unwrap());
        assert_eq!(many[1], g.filtfilt(&b).unwrap());
        assert!(g.filtfilt_many(&[]).unwrap().is_empty());
    }

    #[test]
    fn block_checks_agree_with_one_value_at_a_time() {
        for n in [0, 1, 3, 4, 5, 63, 64, 65, 130] {
            let x: Vec<f64> = (0..n).map(|k| ((k * 37 % 19) as f64 - 9.0) * 10f64.powi(k as i32 % 7 - 3)).collect();
            assert_eq!(max_abs(&x).to_bits(), x.iter().fold(0.0_f64, |m, v| m.max(v.abs())).to_bits(), "n = {n}");
            assert!(all_finite(&x));
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                for at in [0usize, n / 2, n.saturating_sub(1)].into_iter().filter(|&k| k < n) {
                    let mut y = x.clone();
                    y[at] = bad;
                    assert!(!all_finite(&y), "n = {n}, at {at}");
                }
            }
        }
    }

    #[test]
    fn filtering_many_fails_as_filtering_each() {
        let f = Butterworth::design(4, 5.0, 50.0, FilterKind::LowPass).unwrap();
        let good = vec![1.0; 40];
        let mut bad = vec![1.0; 40];
        bad[3] = f64::NAN;
        let short = vec![1.0; 10];
        // The first failing signal's error, as one by one.
        let e = f.filtfilt_many(&[&good, &bad, &short]).unwrap_err();
        assert_eq!(e.to_string(), f.filtfilt(&bad).unwrap_err().to_string());
        let e = f.filtfilt_many(&[&good, &short, &bad]).unwrap_err();
        assert_eq!(e.to_string(), f.filtfilt(&short).unwrap_err().to_string());
        let broken = Butterworth { b: vec![1.0], a: vec![0.0, 1.0] };
        let e = broken.filtfilt_many(&[&good, &short]).unwrap_err();
        assert_eq!(e.to_string(), broken.filtfilt(&good).unwrap_err().to_string());
        let e = broken.filtfilt_many(&[&short, &good]).unwrap_err();
        assert_eq!(e.to_string(), broken.filtfilt(&short).unwrap_err().to_string());
    }

    #[test]
    fn filter_huge_and_tiny_constants() {
        let f = Butterworth::design(4, 5.0, 50.0, FilterKind::LowPass).unwrap();
        for c in [f64::MAX, -f64::MAX, 1e300, 1e-300, f64::MIN_POSITIVE, 5e-324] {
            let y = f.filtfilt(&[c; 30]).unwrap();
            for v in &y {
                assert!((v - c).abs() <= 1e-12 * c.abs(), "{v} vs {c}");
            }
        }
    }
}
