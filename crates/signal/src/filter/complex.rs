//! The complex arithmetic and the polynomial products of the Butterworth
//! design, with numpy's formulas and in numpy's operation order, so that the
//! coefficients agree with scipy's to the last bit or so.

/// Bilinear transform of one pole: `(fs2 + p) / (fs2 − p)`.
pub(super) fn bilinear(fs2: f64, p: Complex) -> Complex {
    Complex::real(fs2).add(p).div(Complex::real(fs2).sub(p))
}

/// `numpy.prod` of complex numbers: a left-to-right product.
pub(super) fn product(values: impl Iterator<Item = Complex>) -> Complex {
    values.fold(Complex::real(1.0), |acc, v| acc.mul(v))
}

/// `numpy.poly` of real roots: repeated convolution with `[1, −r]`.
///
/// Each new coefficient is `c[n−1]·(−r) + c[n]·1`, summed in that order as
/// numpy's `correlate` (via BLAS `ddot`) does.
pub(super) fn poly_real(roots: &[f64]) -> Vec<f64> {
    let mut c = Vec::with_capacity(roots.len() + 1);
    c.push(1.0);
    for &r in roots {
        let mut next = vec![0.0; c.len() + 1];
        for (n, out) in next.iter_mut().enumerate() {
            let mut acc = 0.0;
            if n >= 1 {
                acc += c[n - 1] * -r;
            }
            if n < c.len() {
                acc += c[n];
            }
            *out = acc;
        }
        c = next;
    }
    c
}

/// `numpy.poly` of complex roots: repeated convolution with `[1, −r]`.
///
/// numpy's `correlate` sums the products through BLAS `zdotu`, which keeps
/// four real accumulators (`Σxr·yr`, `Σxi·yi`, `Σxr·yi`, `Σxi·yr`) and
/// combines them at the end; the same order is used here.
pub(super) fn poly_complex(roots: &[Complex]) -> Vec<Complex> {
    let mut c = Vec::with_capacity(roots.len() + 1);
    c.push(Complex::real(1.0));
    for &r in roots {
        let v = r.neg();
        let mut next = vec![Complex::real(0.0); c.len() + 1];
        for (n, out) in next.iter_mut().enumerate() {
            // Terms in correlate's order: c[n−1]·(−r), then c[n]·1.
            let mut terms: [(Complex, Complex); 2] = [(Complex::real(0.0), Complex::real(0.0)); 2];
            let mut count = 0;
            if n >= 1 {
                terms[count] = (c[n - 1], v);
                count += 1;
            }
            if n < c.len() {
                terms[count] = (c[n], Complex::real(1.0));
                count += 1;
            }
            let mut d = [0.0_f64; 4];
            for (x, y) in &terms[..count] {
                d[0] += x.re * y.re;
                d[1] += x.im * y.im;
                d[2] += x.re * y.im;
                d[3] += x.im * y.re;
            }
            *out = Complex::new(d[0] - d[1], d[2] + d[3]);
        }
        c = next;
    }
    c
}

/// The few complex operations the design needs, with numpy's formulas.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Complex {
    pub(super) re: f64,
    pub(super) im: f64,
}

impl Complex {
    pub(super) fn new(re: f64, im: f64) -> Complex {
        Complex { re, im }
    }

    pub(super) fn real(re: f64) -> Complex {
        Complex { re, im: 0.0 }
    }

    pub(super) fn add(self, o: Complex) -> Complex {
        Complex::new(self.re + o.re, self.im + o.im)
    }

    pub(super) fn sub(self, o: Complex) -> Complex {
        Complex::new(self.re - o.re, self.im - o.im)
    }

    pub(super) fn neg(self) -> Complex {
        Complex::new(-self.re, -self.im)
    }

    pub(super) fn mul(self, o: Complex) -> Complex {
        Complex::new(self.re * o.re - self.im * o.im, self.re * o.im + self.im * o.re)
    }

    /// Smith's algorithm, as numpy's complex division loop.
    pub(super) fn div(self, o: Complex) -> Complex {
        let (ar, ai, br, bi) = (self.re, self.im, o.re, o.im);
        if br.abs() >= bi.abs() {
            if br == 0.0 && bi == 0.0 {
                return Complex::new(ar / br.abs(), ai / br.abs());
            }
            let rat = bi / br;
            let scl = 1.0 / (br + bi * rat);
            Complex::new((ar + ai * rat) * scl, (ai - ar * rat) * scl)
        } else {
            let rat = br / bi;
            let scl = 1.0 / (bi + br * rat);
            Complex::new((ar * rat + ai) * scl, (ai * rat - ar) * scl)
        }
    }

    /// `exp(self)` for a number with zero real part: `cos(im) + i·sin(im)`.
    pub(super) fn exp_imag(self) -> Complex {
        let e = self.re.exp();
        let (s, c) = self.im.sin_cos();
        Complex::new(e * c, e * s)
    }
}
