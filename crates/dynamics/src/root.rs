//! The root nearest zero of a function of one input's shift, as the
//! cause searches of the crew-return check and the blade-law bounds ask:
//! which move of one input alone closes the gap (docs/model.md §9, "Bounds
//! that stop an answer").

/// The root of `f` nearest 0 within `±limit`, searched outward from 0 in
/// `steps` equal steps each way and placed by linear interpolation between
/// the bracketing steps; a step where `f` has no value (`None`, or a value
/// that is not finite) ends the search that way.
///
/// ```
/// let root = rowdyn_dynamics::nearest_root(|x| Some(x * x - 0.25), 1.0, 100).expect("a root");
/// assert!((root.abs() - 0.5).abs() < 1e-3);
/// assert_eq!(rowdyn_dynamics::nearest_root(|x| Some(1.0 + x * x), 1.0, 100), None);
/// ```
pub fn nearest_root(f: impl Fn(f64) -> Option<f64>, limit: f64, steps: usize) -> Option<f64> {
    let f0 = f(0.0)?;
    let mut best: Option<f64> = None;
    for sign in [-1.0, 1.0] {
        let (mut x0, mut y0) = (0.0, f0);
        for i in 1..=steps {
            let x = sign * limit * i as f64 / steps as f64;
            let Some(y) = f(x).filter(|y| y.is_finite()) else { break };
            if y.signum() != y0.signum() {
                let root = x0 + (x - x0) * y0 / (y0 - y);
                if best.is_none_or(|b: f64| root.abs() < b.abs()) {
                    best = Some(root);
                }
                break;
            }
            (x0, y0) = (x, y);
        }
    }
    best
}
