//! Locating a drive's end inside a step: the finish or the oar turning,
//! found on actual partial steps so the located state is the integrator's own.

use super::audit::DriveEndKind;
use super::recovery::Phase;
use super::state::{share, Sim, CREW, PER};
use super::step::Stepper;

/// Drive positions below this never end a drive by the oar turning (the
/// oar is at rest at the catch itself).
const TURN_GUARD: f64 = 0.05;

/// A drive's end inside a step: the rower, the step fraction `σ` at which
/// it falls, whether her handle reached the finish or her oar turned, and
/// whether the state at `σ` (the integrator's partial step) is in the
/// caller's `located` buffer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct EndInStep {
    pub(super) rower: usize,
    pub(super) sigma: f64,
    pub(super) kind: DriveEndKind,
    pub(super) state_located: bool,
}

/// A rower whose drive ends within the step, before it is located.
#[derive(Debug, Clone, Copy)]
enum Candidate {
    /// Her oar already at rest (or turned) at the step's start: `σ = 0`.
    AtStart(usize),
    /// `g` crosses zero within the step: `g0`, `g1` at its ends, and the
    /// first guess of `σ` where there is one.
    Crossing { rower: usize, kind: DriveEndKind, g: (f64, f64), guess: Option<f64> },
}

/// A rower whose first guess of `σ` lies further than this (a share of the
/// step) past the earliest guess is not located: her drive cannot end
/// first. The cubic Hermite guess is off by about 1e-6 of a step at the
/// finish (an RK4 step's angle is smooth to its fourth derivative); and
/// every rower left out is checked on the located state (`SKIP_CHECK_RAD`).
const GUESS_MARGIN: f64 = 1e-3;

/// A rower left out must be at least this far (rad) before her finish in
/// the located state; else every rower is located, as without the guesses.
const SKIP_CHECK_RAD: f64 = 1e-12;

/// The earliest drive's end within the step of size `h` from `(t, y)` to
/// `next`, its state in `located` when [`EndInStep::state_located`]
/// (`trial` is scratch; both as long as `y`). The same answer as locating
/// every rower whose drive ends within the step and taking the earliest
/// (the first rower on a tie), which it falls back to when in doubt; but
/// in an eight several drives end within one step, and each of them was
/// located anew at every step cut short by an earlier one: only the rowers
/// whose guess is near the earliest are located.
pub(super) fn drive_end_in_step(
    stepper: &mut Stepper,
    sim: &Sim,
    (t, h): (f64, f64),
    y: &[f64],
    next: &[f64],
    (located, trial): (&mut Vec<f64>, &mut Vec<f64>),
) -> Option<EndInStep> {
    let candidates = candidates(sim, y, next, h);
    if candidates.is_empty() {
        return None;
    }
    let mut buffers = (located, trial);
    let guess_of = |c: &Candidate| match c {
        Candidate::Crossing { guess, .. } => *guess,
        Candidate::AtStart(_) => None,
    };
    let earliest_guess = candidates.iter().filter_map(guess_of).fold(f64::INFINITY, f64::min);
    let at_start = candidates.iter().any(|c| matches!(c, Candidate::AtStart(_)));
    if at_start || !earliest_guess.is_finite() {
        return earliest(stepper, sim, (t, h), y, &candidates, &mut buffers);
    }
    let (near, far): (Vec<Candidate>, Vec<Candidate>) =
        candidates.iter().partition(|c| guess_of(c).is_none_or(|g| g <= earliest_guess + GUESS_MARGIN));
    let event = earliest(stepper, sim, (t, h), y, &near, &mut buffers)?;
    let before_finish = |c: &Candidate| match *c {
        Candidate::Crossing { rower, kind: DriveEndKind::Finish, .. } => {
            buffers.0[CREW + PER * rower] - sim.prep[rower].angle_finish < -SKIP_CHECK_RAD
        }
        _ => false,
    };
    if far.is_empty() || (event.state_located && far.iter().all(before_finish)) {
        return Some(event);
    }
    earliest(stepper, sim, (t, h), y, &candidates, &mut buffers)
}

/// Every rower in her drive whose drive ends within the step, in seat order.
fn candidates(sim: &Sim, y: &[f64], next: &[f64], h: f64) -> Vec<Candidate> {
    let mut out = Vec::new();
    for i in 0..sim.prep.len() {
        if sim.phases[i] != Phase::Drive {
            continue;
        }
        let o = CREW + PER * i;
        let p = &sim.prep[i];
        let (angle0, omega0) = (y[o], y[o + 1]);
        let (angle1, omega1) = (next[o], next[o + 1]);
        // Her oar already at rest (or turned) at the step's start, past
        // the catch: another rower's drive end at the same instant cut
        // the last step there (identical rowers in time), so hers was
        // never seen crossing zero. Her drive ends now.
        if omega0 <= 0.0 && share(p, angle0) >= TURN_GUARD {
            out.push(Candidate::AtStart(i));
            continue;
        }
        let (kind, g) = if angle1 >= p.angle_finish {
            (DriveEndKind::Finish, (angle0 - p.angle_finish, angle1 - p.angle_finish))
        } else if omega1 <= 0.0 && omega0 > 0.0 && share(p, angle1) >= TURN_GUARD {
            (DriveEndKind::OarTurned, (omega0, omega1))
        } else {
            continue;
        };
        // At the finish the angle's rates at both ends of the step are
        // known (θ̇), so its cubic Hermite interpolant gives the first guess.
        let slopes = (kind == DriveEndKind::Finish).then_some((omega0 * h, omega1 * h));
        let guess = slopes.and_then(|(d0, d1)| hermite_root(g.0, g.1, d0, d1));
        out.push(Candidate::Crossing { rower: i, kind, g, guess });
    }
    out
}

/// The earliest of `candidates`, each located (the first on a tie, a drive
/// ending at the step's start before any located one), its state in
/// `buffers.0` when located.
fn earliest(
    stepper: &mut Stepper,
    sim: &Sim,
    (t, h): (f64, f64),
    y: &[f64],
    candidates: &[Candidate],
    (located, trial): &mut (&mut Vec<f64>, &mut Vec<f64>),
) -> Option<EndInStep> {
    let mut event: Option<EndInStep> = None;
    for c in candidates {
        match *c {
            Candidate::AtStart(rower) => {
                if event.is_none_or(|e| e.sigma > 0.0) {
                    event = Some(EndInStep { rower, sigma: 0.0, kind: DriveEndKind::OarTurned, state_located: false });
                }
            }
            Candidate::Crossing { rower, kind, g, guess } => {
                let o = CREW + PER * rower;
                let target = sim.prep[rower].angle_finish;
                let g_of = |state: &[f64]| match kind {
                    DriveEndKind::Finish => state[o] - target,
                    DriveEndKind::OarTurned => state[o + 1],
                };
                // At the finish `g` is the angle, whose rate in σ is `h·θ̇`.
                let slope_of = |state: &[f64]| h * state[o + 1];
                let newton = sim.finish_by_newton && kind == DriveEndKind::Finish;
                let slope = newton.then_some(&slope_of as &dyn Fn(&[f64]) -> f64);
                let (sigma, evaluated) = locate(stepper, sim, (t, h), y, (g, guess, slope), &g_of, trial);
                if event.is_none_or(|e| sigma < e.sigma) {
                    if evaluated {
                        std::mem::swap(*located, *trial);
                    }
                    event = Some(EndInStep { rower, sigma, kind, state_located: evaluated });
                }
            }
        }
    }
    event
}

/// The root in `(0, 1)` of the cubic Hermite interpolant with values
/// `g0`, `g1` (of opposite signs) and slopes `d0`, `d1` at 0 and 1, by
/// Newton's method from the secant's root; `None` if it leaves the interval
/// or does not settle.
fn hermite_root(g0: f64, g1: f64, d0: f64, d1: f64) -> Option<f64> {
    let p = |x: f64| {
        let (x2, x3) = (x * x, x * x * x);
        let value = (2.0 * x3 - 3.0 * x2 + 1.0) * g0 + (x3 - 2.0 * x2 + x) * d0 + (-2.0 * x3 + 3.0 * x2) * g1 + (x3 - x2) * d1;
        let slope = (6.0 * x2 - 6.0 * x) * g0 + (3.0 * x2 - 4.0 * x + 1.0) * d0 + (6.0 * x - 6.0 * x2) * g1 + (3.0 * x2 - 2.0 * x) * d1;
        (value, slope)
    };
    let mut x = g0 / (g0 - g1);
    for _ in 0..8 {
        let (value, slope) = p(x);
        if !(slope != 0.0 && slope.is_finite()) {
            return None;
        }
        let next = x - value / slope;
        if !(next > 0.0 && next < 1.0) {
            return None;
        }
        if (next - x).abs() < 1e-15 {
            return Some(next);
        }
        x = next;
    }
    Some(x)
}

/// The step fraction `σ ∈ (0, 1]` at which `g` of the RK4 state crosses
/// zero (Illinois regula falsi on actual partial steps, so the located
/// state is exactly an RK4 state), from `g` at both ends of the step and,
/// when known, the root of its cubic Hermite interpolant as the first
/// trial (which leaves the iteration a step or two instead of about six).
/// When `slope` gives `dg/dσ` of a trial's state (at the finish, `h·θ̇`,
/// with [`super::ForwardSettings::finish_by_newton`]), the next trial is
/// Newton's from it, inside the bracket: the Hermite
/// guess is off by about 1e-6 of a step, and Newton's trial from it meets
/// the tolerance where the regula falsi, its far end a whole step away,
/// took two or three more partial steps. Also whether `out` holds the
/// partial step at `σ` (the last trial).
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
fn locate(
    rk: &mut Stepper,
    sim: &Sim,
    (t, h): (f64, f64),
    y: &[f64],
    ((g0, g1), first_guess, slope): ((f64, f64), Option<f64>, Option<&dyn Fn(&[f64]) -> f64>),
    g: &dyn Fn(&[f64]) -> f64,
    out: &mut [f64],
) -> (f64, bool) {
    let (mut lo, mut glo, mut hi, mut ghi) = (0.0, g0, 1.0, g1);
    if g0 == 0.0 {
        return (0.0, false);
    }
    let mut side = 0i8;
    let mut next = first_guess;
    // k1 = f(t, y) is still in rk.k1 from the full step.
    for _ in 0..80 {
        let denom = ghi - glo;
        let falsi = if denom != 0.0 { (lo * ghi - hi * glo) / denom } else { 0.5 * (lo + hi) };
        let mut c = match next.take() {
            Some(x) if x > lo && x < hi => x,
            _ => falsi,
        };
        if !(c > lo && c < hi) {
            c = 0.5 * (lo + hi);
        }
        rk.step(sim, t, y, c * h, out);
        let gc = g(out);
        if gc == 0.0 || (hi - lo) < 1e-15 || gc.abs() < 1e-14 {
            return (c, true);
        }
        if (gc > 0.0) == (ghi > 0.0) {
            hi = c;
            ghi = gc;
            if side == 1 {
                glo *= 0.5;
            }
            side = 1;
        } else {
            lo = c;
            glo = gc;
            if side == -1 {
                ghi *= 0.5;
            }
            side = -1;
        }
        next = slope.map(|d| c - gc / d(out)).filter(|x| x.is_finite());
    }
    (0.5 * (lo + hi), false)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hermite_root_is_exact_for_a_cubic_and_gives_no_guess_from_no_numbers() {
        // g(x) = (x − 0.3)(x + 1)(x + 2): g(0) = −0.6, g(1) = 4.2, g′(0) = 1.1, g′(1) = 9.5.
        let root = hermite_root(-0.6, 4.2, 1.1, 9.5).unwrap();
        assert!((root - 0.3).abs() < 1e-14, "{root}");
        // A straight line: the secant's root.
        assert!((hermite_root(-1.0, 3.0, 4.0, 4.0).unwrap() - 0.25).abs() < 1e-15);
        // Symmetric slopes: the middle, whatever their size.
        assert!((hermite_root(-1.0, 1.0, -50.0, -50.0).unwrap() - 0.5).abs() < 1e-15);
        // Slopes that are no numbers give no guess (the caller's regula falsi goes on alone).
        assert_eq!(hermite_root(-1.0, 1.0, f64::NAN, 0.0), None);
    }
}
