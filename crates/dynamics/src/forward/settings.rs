//! Settings of the forward simulation and of its periodic solve.

use serde::Serialize;

/// Settings of the forward simulation and of its periodic solve.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ForwardSettings {
    /// The floor under the handle force at the catch as a share of its peak (trap 1).
    pub catch_floor_share: f64,
    /// The floor fades out linearly by this drive position.
    pub catch_floor_until: f64,
    /// A drive that ends by the oar turning before this share of the handle
    /// travel has stalled: the configuration is infeasible.
    pub min_drive_share: f64,
    /// Share of the period before each catch that is the baseline's own
    /// approach to the catch (the recovery's fixed tail).
    pub tail_share: f64,
    /// The recovery's stretched part must last at least this share of the
    /// period; a longer drive is infeasible (its drive never reaches the finish in time).
    pub min_recovery_share: f64,
    /// RK4 step limit `h·λ_stiff` in the drive (`λ_stiff` the blade's damping
    /// rate of the oar, `2·C2·v_n·l_out*²/I` for Pope). RK4 is stable up to
    /// 2.78; each step takes the oars' damping at its start, within one to
    /// four times a conservative step from the peak pull's slip.
    pub stiffness_step: f64,
    /// The largest step while some rower is in her drive or before her catch (s).
    pub max_step_s: f64,
    /// The time integrator.
    pub integrator: Integrator,
    /// The drive's step with [`Integrator::Ros2`] (s).
    pub rosenbrock_step_s: f64,
    /// Steps over the part of the stroke where every rower is out of the
    /// water (in her recovery or its tail): the crew coasts, and the boat's
    /// equation is integrated in its momentum form, whose forcing is smooth
    /// (35 steps of about 30 ms move the mean speed by less than 3e-7 m/s
    /// from 800 steps on the shipped crews), and at least ten over the
    /// first 0.15 s after each drive's end (where her acceleration turns
    /// from the drive's to the profile's).
    pub recovery_steps: usize,
    /// The largest step while the crew coasts (s).
    pub coast_max_step_s: f64,
    /// `|v(T) − v(0)|` accepted as periodic (m/s).
    pub tolerance_mps: f64,
    /// `|W − W_target|/W_target` accepted (and, with a speed target,
    /// `|v̄ − v̄_target|/v̄_target`).
    pub tolerance_relative: f64,
    /// Newton/Broyden iterations allowed.
    pub max_iterations: usize,
    /// When no Newton step can lower the residuals any more, a state within
    /// this `|v(T) − v(0)|` (m/s) is accepted as periodic: below about
    /// 1e-6 m/s the discrete stroke (its located drive ends, its
    /// state-dependent RK4 steps) is rough, and at 20 str/min the solve
    /// stalled there, a millionth of a m/s from the answer.
    pub rough_tolerance_mps: f64,
    /// The same for the relative work and speed residuals.
    pub rough_tolerance_relative: f64,
    /// Whether a finish inside a step is located by Newton's trials after
    /// the cubic Hermite guess (the angle's rate in the step fraction is
    /// `h·θ̇`, known in every trial state) instead of the regula falsi's,
    /// within the same bracket and to the same tolerance: about one partial
    /// step less at each finish (2.6 % of an eight's configuration). On in the
    /// rigging model's `Hydrodynamic` solves (thousands a sweep); off by
    /// default, so that the speed matching and the twins keep their trial
    /// strokes (a declined match reports its last failed trial, which the
    /// other locator's digits move).
    pub finish_by_newton: bool,
}

impl Default for ForwardSettings {
    fn default() -> Self {
        ForwardSettings {
            catch_floor_share: 0.05,
            catch_floor_until: 0.1,
            min_drive_share: 0.8,
            tail_share: 0.15,
            min_recovery_share: 0.1,
            stiffness_step: 2.0,
            max_step_s: 0.01,
            integrator: Integrator::Rk4,
            rosenbrock_step_s: 0.0025,
            recovery_steps: 35,
            coast_max_step_s: 0.03,
            tolerance_mps: 1e-9,
            tolerance_relative: 1e-9,
            max_iterations: 40,
            rough_tolerance_mps: 1e-5,
            rough_tolerance_relative: 1e-6,
            finish_by_newton: false,
        }
    }
}

/// The time integrator of the forward simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub enum Integrator {
    /// Classical RK4 (4th order), the drive's step bounded by the oar's
    /// stiffness (`h·λ_stiff ≤ ForwardSettings::stiffness_step`): the
    /// fastest for the closure the audit asks (1e-4) on sculling and sweep crews.
    #[default]
    Rk4,
    /// ROS2, a linearly implicit Rosenbrock–W method (2nd order, two
    /// evaluations per step) with the water's damping of each oar as its
    /// `W`: stable at any step, so the drive takes
    /// [`ForwardSettings::rosenbrock_step_s`].
    Ros2,
    /// ROS34PW2 (Rang & Angermann 2005), a Rosenbrock–W method of order 3
    /// (four evaluations per step) with the same `W`: for stiffer blades.
    Ros34pw2,
}
