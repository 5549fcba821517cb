//! The energy audit of a rigging configuration (MODEL.md §8), in every mode.
//!
//! Per stroke (J): `W_handle` (the rowers' work on the handles), `W_slip`
//! (lost at the blades), `W_prop` (the blades' propulsive work), `W_drag`
//! (hull drag), `W_crew` (exchanged by the rowers' motion with the hull) and
//! the closure residual `W_handle − W_slip − W_drag − W_crew`, which a
//! periodic solution keeps at the solver's tolerance.
//!
//! The §7 modes have no slip law: their blade force is whatever the lever
//! demands. Their `W_slip` is the kinematic `∫n·F_blade'·v_n'` with
//! `v_n' = l_out*'·θ̇' − v'·cos θ'`, their closure says how far the kept
//! drag or force leaves the stroke from an energy balance, and the
//! *implied* slip `W_handle − W_drag − W_crew` is what the water must have
//! taken: negative, the configuration creates energy. The blade-law ratio
//! `RMS_drive(C2·shape(v_n')) / RMS_drive(F_blade')` over the drive samples
//! where `F_blade'` exceeds 10 % of its peak compares the force the lever
//! demands with what the water gives at that blade speed, by the law fitted
//! on the baseline: ≈ 1 when consistent, below 1 when the lever asks more.

use rowdyn_dynamics::Blade;
use serde::Serialize;

use crate::RowerOutcome;

/// The energy audit of one stroke (J), MODEL.md §8.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EnergyAudit {
    /// `W_handle = Σ∫F_handle,v·l_in*·θ̇ dt` (J).
    pub w_handle_j: f64,
    /// `W_slip = Σ∫F_blade·v_n dt` (J).
    pub w_slip_j: f64,
    /// `W_prop = Σ∫F_blade·cos θ·v_b dt` (J).
    pub w_prop_j: f64,
    /// `W_drag` (J): `∫C1·|v_b|³ dt` (or the kept drag's `∫F_drag·v_b dt`), air drag included.
    pub w_drag_j: f64,
    /// `W_crew = Σ∫m_r*·ü_r·v_b dt` (J).
    pub w_crew_j: f64,
    /// `W_handle − W_slip − W_drag − W_crew` (J).
    pub closure_j: f64,
    /// `W_handle − W_drag − W_crew` (J): the slip the balance implies.
    pub implied_slip_j: f64,
    /// The implied slip is negative: the configuration creates energy.
    pub creates_energy: bool,
    /// `RMS_drive(C2·shape(v_n')) / RMS_drive(F_blade')` (MODEL.md §8);
    /// `None` when the baseline's blade law could not be fitted.
    pub blade_law_ratio: Option<f64>,
}

impl EnergyAudit {
    /// The closure as a share of `W_handle`.
    pub fn closure_share(&self) -> f64 {
        if self.w_handle_j != 0.0 {
            self.closure_j / self.w_handle_j
        } else {
            0.0
        }
    }

    /// From the five works: closure, implied slip and the flag follow.
    pub fn from_works(
        w_handle_j: f64,
        w_slip_j: f64,
        w_prop_j: f64,
        w_drag_j: f64,
        w_crew_j: f64,
        blade_law_ratio: Option<f64>,
    ) -> EnergyAudit {
        let implied_slip_j = w_handle_j - w_drag_j - w_crew_j;
        EnergyAudit {
            w_handle_j,
            w_slip_j,
            w_prop_j,
            w_drag_j,
            w_crew_j,
            closure_j: implied_slip_j - w_slip_j,
            implied_slip_j,
            creates_energy: implied_slip_j < 0.0,
            blade_law_ratio,
        }
    }
}

/// What the §7 audit reads of the baseline.
pub(crate) struct AuditInputs<'a> {
    pub dt: f64,
    /// Kept hull drag (N) (not used with `periodic_drag`).
    pub drag_n: &'a [f64],
    /// Kept rower air drag (N).
    pub air_n: &'a [f64],
    /// `Σ m_r*·ü_r` (N).
    pub crew_n: &'a [f64],
    pub drag_c1: f64,
    /// Drag from the predicted speed (`PeriodicDrag`).
    pub periodic_drag: bool,
    /// The blades fitted on the baseline, one per rower.
    pub blades: Option<Vec<Blade>>,
}

/// `∫ f·v dt` over the closed period by the trapezoid rule: `f` periodic
/// (`M` samples, `f_M = f_0`), `v` with `M + 1` samples.
fn work(f: impl Fn(usize) -> f64, v: &[f64], dt: f64) -> f64 {
    let m = v.len() - 1;
    let mut sum = 0.5 * (f(0) * v[0] + f(0) * v[m]);
    for (k, vk) in v.iter().enumerate().take(m).skip(1) {
        sum += f(k) * vk;
    }
    sum * dt
}

/// The audit of a §7 configuration: its rowers' outcomes and the predicted
/// boat velocity (`M + 1` samples). `W_crew` is the crew's motion as rowed,
/// a moved stroke's body term included.
pub(crate) fn section7(inputs: &AuditInputs, rowers: &[&RowerOutcome], velocity: &[f64]) -> EnergyAudit {
    let dt = inputs.dt;
    let m = velocity.len() - 1;
    let w_handle: f64 = rowers.iter().map(|r| r.work_j).sum();
    let mut w_prop = 0.0;
    let mut w_blade = 0.0;
    for r in rowers {
        w_prop += work(|k| r.blade_x_n[k], velocity, dt);
        // ∫n·F_blade'·l_out*'·θ̇' dt: periodic in both factors.
        let n = r.oars as f64;
        w_blade += dt * (0..m).map(|k| n * r.blade_n[k] * r.blade_speed_mps[k]).sum::<f64>();
    }
    let mut w_drag = work(|k| inputs.air_n[k], velocity, dt);
    w_drag += if inputs.periodic_drag {
        let c1 = inputs.drag_c1;
        dt * (0.5 * (c1 * velocity[0].abs().powi(3) + c1 * velocity[m].abs().powi(3))
            + (1..m).map(|k| c1 * velocity[k].abs().powi(3)).sum::<f64>())
    } else {
        work(|k| inputs.drag_n[k], velocity, dt)
    };
    // `Σ m_r*·ü_r` as rowed: a rower whose stroke is moved in time (a catch
    // shift) carries `body_shift_x_n = m_r*·ü_r − m_r*·ü_r'` (empty otherwise).
    let moved: Vec<&[f64]> = rowers.iter().map(|r| r.body_shift_x_n.as_slice()).filter(|b| !b.is_empty()).collect();
    let w_crew = if moved.is_empty() {
        work(|k| inputs.crew_n[k], velocity, dt)
    } else {
        work(|k| inputs.crew_n[k] - moved.iter().map(|b| b.get(k).copied().unwrap_or(0.0)).sum::<f64>(), velocity, dt)
    };
    let ratio = inputs.blades.as_ref().map(|blades| blade_law_ratio(blades, rowers, velocity));
    EnergyAudit::from_works(w_handle, w_blade - w_prop, w_prop, w_drag, w_crew, ratio.filter(|r| r.is_finite()))
}

/// `∫C1·|v|³ dt + ∫F_air·v dt` over the closed period (J): the drag work the
/// predicted `velocity` (`M + 1` samples) needs, whatever drag the mode kept.
pub(crate) fn drag_work_at_speed(inputs: &AuditInputs, velocity: &[f64]) -> f64 {
    let m = velocity.len() - 1;
    let c1 = inputs.drag_c1;
    let hull = inputs.dt
        * (0.5 * (c1 * velocity[0].abs().powi(3) + c1 * velocity[m].abs().powi(3))
            + (1..m).map(|k| c1 * velocity[k].abs().powi(3)).sum::<f64>());
    hull + work(|k| inputs.air_n[k], velocity, inputs.dt)
}

/// `RMS(C2·shape(v_n')) / RMS(F_blade')` over every rower's drive samples
/// where her `F_blade'` exceeds 10 % of its peak.
fn blade_law_ratio(blades: &[Blade], rowers: &[&RowerOutcome], velocity: &[f64]) -> f64 {
    let (mut law, mut lever) = (0.0, 0.0);
    for (r, blade) in rowers.iter().zip(blades) {
        let peak = r.blade_n.iter().copied().fold(0.0, f64::max);
        for (k, (&f, &v)) in r.blade_n.iter().zip(velocity).enumerate() {
            if f > 0.1 * peak {
                let (sin, cos) = r.angle_rad[k].sin_cos();
                let water = blade.force_n(r.blade_speed_mps[k] - v * cos, -v * sin);
                law += water * water;
                lever += f * f;
            }
        }
    }
    if lever > 0.0 {
        (law / lever).sqrt()
    } else {
        f64::NAN
    }
}
