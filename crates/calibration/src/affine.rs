//! The residuals of the best model as an exact affine map of the foot-force
//! correction (docs/model.md §6.1).

use rowdyn_dynamics::{CrewModel, FootCorrection, Variant};

use crate::CalibrationError;

/// The residuals of one session as an affine map of `p = [g_1, o_1, …, g_N, o_N]`:
///
/// ```text
/// r_acc(p) = acc_constant    + Σ_k p_k·acc_columns[k]      (M values, m/s²)
/// r_ret(p) = return_constant + Σ_k p_k·return_columns[k]   (N values, m)
/// ```
///
/// with `r_acc = ẍ_meas − ẍ_mod(p)` of the `m_sys` model driven by the
/// `forces` rower motion, and `r_ret,i = u_r,i(t_final; p)`; optionally also
/// each rower's final relative velocity `r_vel,i = u̇_r,i(t_final; p)` (m/s),
/// which a periodic stroke also returns to its start value 0. Offsets are in
/// newtons. [`AffineResiduals::from_model`] builds it exactly by linearity:
/// `constant = f(0)`, `column k = f(e_k) − f(0)`.
#[derive(Debug, Clone, PartialEq)]
pub struct AffineResiduals {
    /// Columns `∂r_acc/∂p_k`, each of `M` values.
    pub acc_columns: Vec<Vec<f64>>,
    /// `r_acc(0)`.
    pub acc_constant: Vec<f64>,
    /// Columns `∂r_ret/∂p_k`, each of `N` values.
    pub return_columns: Vec<Vec<f64>>,
    /// `r_ret(0)`.
    pub return_constant: Vec<f64>,
    /// Columns `∂r_vel/∂p_k`, each of `N` values (empty columns when not known).
    pub velocity_columns: Vec<Vec<f64>>,
    /// `r_vel(0)` (empty when not known).
    pub velocity_constant: Vec<f64>,
}

impl AffineResiduals {
    /// An affine map from its parts, checked for consistent sizes and finite values.
    ///
    /// # Errors
    /// A [`CalibrationError::Dimension`] when the columns and constants do not fit together.
    pub fn new(
        acc_columns: Vec<Vec<f64>>,
        acc_constant: Vec<f64>,
        return_columns: Vec<Vec<f64>>,
        return_constant: Vec<f64>,
    ) -> Result<AffineResiduals, CalibrationError> {
        let velocity_columns = vec![Vec::new(); return_columns.len()];
        let map =
            AffineResiduals { acc_columns, acc_constant, return_columns, return_constant, velocity_columns, velocity_constant: Vec::new() };
        map.check()?;
        Ok(map)
    }

    /// Checks that the sizes fit together and every coefficient is finite
    /// (the fields are public; [`crate::solve`] checks every map it is given).
    ///
    /// # Errors
    /// A [`CalibrationError::Dimension`] when the columns and constants do not fit together.
    pub fn check(&self) -> Result<(), CalibrationError> {
        let dim = |detail: String| Err(CalibrationError::Dimension { detail });
        let (n, m, rowers) = (self.acc_columns.len(), self.acc_constant.len(), self.return_constant.len());
        if n == 0 {
            return dim("no parameters (no acceleration columns)".to_owned());
        }
        if self.return_columns.len() != n {
            return dim(format!("{n} acceleration columns but {} return-error columns", self.return_columns.len()));
        }
        if m == 0 {
            return dim("no acceleration samples".to_owned());
        }
        if let Some(k) = self.acc_columns.iter().position(|c| c.len() != m) {
            return dim(format!("acceleration column {k} has {} rows, expected {m}", self.acc_columns[k].len()));
        }
        if let Some(k) = self.return_columns.iter().position(|c| c.len() != rowers) {
            return dim(format!("return-error column {k} has {} rows, expected {rowers}", self.return_columns[k].len()));
        }
        let velocity_rows = self.velocity_constant.len();
        if velocity_rows != 0 && velocity_rows != rowers {
            return dim(format!("{velocity_rows} velocity rows for {rowers} return-error rows"));
        }
        if self.velocity_columns.len() != n || self.velocity_columns.iter().any(|c| c.len() != velocity_rows) {
            return dim(format!("the velocity columns do not match {n} parameters × {velocity_rows} rows"));
        }
        let all = self
            .acc_columns
            .iter()
            .flatten()
            .chain(&self.acc_constant)
            .chain(self.return_columns.iter().flatten())
            .chain(&self.return_constant)
            .chain(self.velocity_columns.iter().flatten())
            .chain(&self.velocity_constant);
        if all.into_iter().any(|v| !v.is_finite()) {
            return dim("a residual coefficient is not finite".to_owned());
        }
        Ok(())
    }

    /// Adds the final-velocity map `r_vel(p) = velocity_constant + Σ_k p_k·velocity_columns[k]`
    /// (one value per rower, like the return errors).
    ///
    /// # Errors
    /// A [`CalibrationError::Dimension`] when the velocity map does not fit the others.
    pub fn with_velocity(
        mut self,
        velocity_columns: Vec<Vec<f64>>,
        velocity_constant: Vec<f64>,
    ) -> Result<AffineResiduals, CalibrationError> {
        if velocity_constant.len() != self.rowers() {
            return Err(CalibrationError::Dimension {
                detail: format!("{} velocity rows for {} return-error rows", velocity_constant.len(), self.rowers()),
            });
        }
        self.velocity_columns = velocity_columns;
        self.velocity_constant = velocity_constant;
        self.check()?;
        Ok(self)
    }

    /// Whether the final-velocity map is known.
    pub fn has_velocity(&self) -> bool {
        self.velocity_constant.len() == self.rowers() && self.rowers() > 0
    }

    /// Builds the map of `model`'s best model (`m_sys` with `forces` rower
    /// motion) in `variant`, by evaluating the model at `p = 0` and at every
    /// unit vector. Every rower needs a foot-stretcher force.
    ///
    /// # Errors
    /// [`CalibrationError::MissingFootForce`] naming the channel, or the model's own error.
    pub fn from_model(model: &CrewModel, variant: Variant, session: &str) -> Result<AffineResiduals, CalibrationError> {
        check_live_channels(model, session)?;
        if let Some(r) = model.rowers.iter().find(|r| r.foot_n.is_none()) {
            return Err(CalibrationError::MissingFootForce {
                session: session.to_owned(),
                channel: rowdyn_signal::Channel::foot_force(r.seat),
            });
        }
        let n = 2 * model.rowers.len();
        let measured = model.measured_boat_accel();
        type Values = (Vec<f64>, Vec<f64>, Vec<f64>);
        let eval = |p: &[f64]| -> Result<Values, CalibrationError> {
            let e = model.evaluate(&FootCorrection::from_parameters(&model.crew, p)?, variant)?;
            let acc = measured.iter().zip(&e.boat_accel).map(|(m, x)| m - x).collect();
            let ret = e.motions.iter().map(|m| m.return_error_m()).collect();
            let vel = e.motions.iter().map(|m| m.velocity_mps.last().copied().unwrap_or(0.0)).collect();
            Ok((acc, ret, vel))
        };
        let difference = |a: &[f64], b: &[f64]| -> Vec<f64> { a.iter().zip(b).map(|(x, y)| x - y).collect() };
        let mut p = vec![0.0; n];
        let (acc0, ret0, vel0) = eval(&p)?;
        let mut acc_columns = Vec::with_capacity(n);
        let mut return_columns = Vec::with_capacity(n);
        let mut velocity_columns = Vec::with_capacity(n);
        for k in 0..n {
            p[k] = 1.0;
            let (acc, ret, vel) = eval(&p)?;
            p[k] = 0.0;
            acc_columns.push(difference(&acc, &acc0));
            return_columns.push(difference(&ret, &ret0));
            velocity_columns.push(difference(&vel, &vel0));
        }
        AffineResiduals::new(acc_columns, acc0, return_columns, ret0).and_then(|m| m.with_velocity(velocity_columns, vel0)).map_err(|e| {
            match e {
                CalibrationError::Dimension { detail } => {
                    CalibrationError::NonFinite { session: session.to_owned(), what: format!("model residual ({detail})") }
                }
                other => other,
            }
        })
    }

    /// Number of parameters `2N`.
    pub fn parameters(&self) -> usize {
        self.acc_columns.len()
    }

    /// Number of rowers `N` (return-error rows).
    pub fn rowers(&self) -> usize {
        self.return_constant.len()
    }

    /// Samples per stroke `M` (acceleration rows).
    pub fn samples(&self) -> usize {
        self.acc_constant.len()
    }

    fn apply(constant: &[f64], columns: &[Vec<f64>], p: &[f64]) -> Vec<f64> {
        let mut out = constant.to_vec();
        for (column, pk) in columns.iter().zip(p) {
            for (o, c) in out.iter_mut().zip(column) {
                *o += pk * c;
            }
        }
        out
    }

    /// `r_acc(p)` (m/s²).
    pub fn acc_residual(&self, p: &[f64]) -> Vec<f64> {
        Self::apply(&self.acc_constant, &self.acc_columns, p)
    }

    /// `r_ret(p)` (m).
    pub fn return_residual(&self, p: &[f64]) -> Vec<f64> {
        Self::apply(&self.return_constant, &self.return_columns, p)
    }

    /// `r_vel(p)` (m/s), empty when the velocity map is not known.
    pub fn velocity_residual(&self, p: &[f64]) -> Vec<f64> {
        if self.has_velocity() {
            Self::apply(&self.velocity_constant, &self.velocity_columns, p)
        } else {
            Vec::new()
        }
    }

    /// Sum of squared boat-acceleration residuals at `p`.
    pub fn acc_sum_of_squares(&self, p: &[f64]) -> f64 {
        self.acc_residual(p).iter().map(|r| r * r).sum()
    }

    /// `RMSE(r_acc(p))` (6.1) (m/s²).
    pub fn rmse(&self, p: &[f64]) -> f64 {
        (self.acc_sum_of_squares(p) / self.samples() as f64).sqrt()
    }

    /// The thesis objective (4.21) of this session, `RMSE(r_acc) + Σ_i |r_ret,i|`.
    pub fn thesis_objective(&self, p: &[f64]) -> f64 {
        self.rmse(p) + self.return_residual(p).iter().map(|r| r.abs()).sum::<f64>()
    }

    /// The weighted least-squares objective `‖W r(p)‖²` of this session,
    /// acceleration rows weighted `w_acc` and return rows `w_ret`.
    pub fn weighted_sum_of_squares(&self, p: &[f64], w_acc: f64, w_ret: f64) -> f64 {
        w_acc * w_acc * self.acc_sum_of_squares(p) + w_ret * w_ret * self.return_residual(p).iter().map(|r| r * r).sum::<f64>()
    }
}

/// The dead channels the calibration cannot do without: the boat's
/// acceleration and every rower's foot force.
fn check_live_channels(model: &CrewModel, session: &str) -> Result<(), CalibrationError> {
    let dead = &model.stroke.filtered.dead_channels;
    if let Some(reason) = dead.get(&rowdyn_signal::Channel::BOAT_ACCEL) {
        return Err(CalibrationError::Unidentifiable {
            session: session.to_owned(),
            parameter: "the foot-force correction".to_owned(),
            reason: format!("channel `boat_accel` is dead ({reason}); the correction is fitted to the boat's acceleration"),
        });
    }
    for (rower, crew_rower) in model.rowers.iter().zip(&model.crew.rowers) {
        let channel = rowdyn_signal::Channel::foot_force(rower.seat);
        if let Some(reason) = dead.get(&channel) {
            return Err(CalibrationError::Unidentifiable {
                session: session.to_owned(),
                parameter: format!("the gain and offset of {}", crew_rower.label()),
                reason: format!("channel `{channel}` is dead ({reason}); a gain of a force that is not measured is not identifiable"),
            });
        }
    }
    Ok(())
}
