//! Jacobians of functions of a chain state `(q, qd, qdd)`, by dual numbers
//! (exact up to round-off) and by central differences (an independent
//! route), both through the generic reference.

use nalgebra::{DMatrix, RealField};
use num_dual::Dual64;

/// A function of the state, generic over the scalar so that it can run on
/// `f64` and on dual numbers.
pub trait StateFn {
    /// The outputs at `(q, qd, qdd)`.
    fn eval<T: RealField + Copy>(&self, q: &[T], qd: &[T], qdd: &[T]) -> Vec<T>;
}

fn split<T: Copy>(x: &[T]) -> (&[T], &[T], &[T]) {
    let n = x.len() / 3;
    (&x[..n], &x[n..2 * n], &x[2 * n..])
}

/// `∂f/∂[q, qd, qdd]` by forward-mode dual numbers, one column per seeded
/// variable.
pub fn dual_jacobian(f: &impl StateFn, q: &[f64], qd: &[f64], qdd: &[f64]) -> DMatrix<f64> {
    let x: Vec<f64> = [q, qd, qdd].concat();
    let columns: Vec<Vec<f64>> = (0..x.len())
        .map(|j| {
            let xd: Vec<Dual64> = x
                .iter()
                .enumerate()
                .map(|(i, &v)| Dual64::new(v, if i == j { 1.0 } else { 0.0 }))
                .collect();
            let (q, qd, qdd) = split(&xd);
            f.eval(q, qd, qdd).iter().map(|d| d.eps).collect()
        })
        .collect();
    DMatrix::from_fn(columns[0].len(), x.len(), |i, j| columns[j][i])
}

/// `∂f/∂[q, qd, qdd]` by central differences with step `h`.
pub fn central_difference(
    f: &impl StateFn,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
    h: f64,
) -> DMatrix<f64> {
    let x: Vec<f64> = [q, qd, qdd].concat();
    let at = |j: usize, step: f64| {
        let mut y = x.clone();
        y[j] += step;
        let (q, qd, qdd) = split(&y);
        f.eval(q, qd, qdd)
    };
    let columns: Vec<Vec<f64>> = (0..x.len())
        .map(|j| {
            let (plus, minus) = (at(j, h), at(j, -h));
            plus.iter()
                .zip(&minus)
                .map(|(p, m)| (p - m) / (2.0 * h))
                .collect()
        })
        .collect();
    DMatrix::from_fn(columns[0].len(), x.len(), |i, j| columns[j][i])
}

/// The cueing outputs `[f, ω]` of a reference model, at the CRP or (with
/// `at_mrp`) at the MRP.
#[derive(Clone, Copy, Debug)]
pub struct Cueing {
    /// The chain.
    pub kind: super::ChainKind,
    /// The model.
    pub model: super::Model,
    /// CRP offset, m.
    pub r: [f64; 3],
    /// Gravity, m/s².
    pub g: f64,
    /// `[f_mrp, ω]` instead of `[f_crp, ω]`.
    pub at_mrp: bool,
}

impl StateFn for Cueing {
    fn eval<T: RealField + Copy>(&self, q: &[T], qd: &[T], qdd: &[T]) -> Vec<T> {
        let real = super::real::<T>;
        let r = nalgebra::Vector3::new(real(self.r[0]), real(self.r[1]), real(self.r[2]));
        let out = super::model(self.kind, self.model, q, qd, qdd, r, real(self.g));
        let f = if self.at_mrp { out.f_mrp } else { out.f_crp };
        f.iter().chain(out.omega.iter()).copied().collect()
    }
}
