//! The interface the MPC needs from a kinematic chain.

/// Box limits of every DoF of a chain, in SI units (m, rad and their rates).
///
/// All vectors have one entry per DoF, in the chain's DoF order, and satisfy
/// `min < 0 < max` for positions' neutral point inside the range.
#[derive(Clone, Debug, PartialEq)]
pub struct Limits {
    /// Lower position limits.
    pub q_min: Vec<f64>,
    /// Upper position limits.
    pub q_max: Vec<f64>,
    /// Lower velocity limits.
    pub qd_min: Vec<f64>,
    /// Upper velocity limits.
    pub qd_max: Vec<f64>,
    /// Lower acceleration limits.
    pub qdd_min: Vec<f64>,
    /// Upper acceleration limits.
    pub qdd_max: Vec<f64>,
}

/// A kinematic chain seen from the MPC: outputs `y = [f_crp (3), omega (3)]`
/// in the cabin body frame and their sparse Jacobian with respect to
/// `[q, qd, qdd]` (3·dof columns: positions, then velocities, then
/// accelerations).
///
/// Implementations must not allocate or panic in `eval` and
/// `eval_with_jacobian`; slice arguments have exactly `dof()` entries.
pub trait Chain {
    /// Number of degrees of freedom.
    fn dof(&self) -> usize;
    /// DoF names in chain order (e.g. `x_h`, `phi`, `psi_d`).
    fn dof_names(&self) -> &[&str];
    /// Workspace limits.
    fn limits(&self) -> &Limits;
    /// Row index (0..6) of every structurally nonzero Jacobian entry, in the
    /// order of the values written by [`Chain::eval_with_jacobian`].
    fn jacobian_rows(&self) -> &[usize];
    /// Column index (0..3·dof) of every structurally nonzero Jacobian entry.
    fn jacobian_cols(&self) -> &[usize];
    /// Evaluates `y = [f_crp, omega]`.
    fn eval(&self, q: &[f64], qd: &[f64], qdd: &[f64], y: &mut [f64; 6]);
    /// Evaluates `y` and the nonzero Jacobian values (`jac.len()` equals
    /// `jacobian_rows().len()`).
    fn eval_with_jacobian(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        y: &mut [f64; 6],
        jac: &mut [f64],
    );
    /// The same chain with its outputs taken at the motion reference point
    /// (MRP, CRP offset `r = 0`), or `None` (the default) if the chain does
    /// not offer it. Used by `Mode::Mrp`, which plans on the MRP outputs and
    /// so ignores the CRP offset; the returned chain must have the same DoF,
    /// names and limits.
    fn mrp(&self) -> Option<&dyn Chain> {
        None
    }
}

/// A shared reference to a chain is a chain, so one chain value can drive
/// both a controller and a simulated plant.
impl<T: Chain + ?Sized> Chain for &T {
    fn dof(&self) -> usize {
        (**self).dof()
    }
    fn dof_names(&self) -> &[&str] {
        (**self).dof_names()
    }
    fn limits(&self) -> &Limits {
        (**self).limits()
    }
    fn jacobian_rows(&self) -> &[usize] {
        (**self).jacobian_rows()
    }
    fn jacobian_cols(&self) -> &[usize] {
        (**self).jacobian_cols()
    }
    fn eval(&self, q: &[f64], qd: &[f64], qdd: &[f64], y: &mut [f64; 6]) {
        (**self).eval(q, qd, qdd, y)
    }
    fn eval_with_jacobian(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        y: &mut [f64; 6],
        jac: &mut [f64],
    ) {
        (**self).eval_with_jacobian(q, qd, qdd, y, jac)
    }
    fn mrp(&self) -> Option<&dyn Chain> {
        (**self).mrp()
    }
}
