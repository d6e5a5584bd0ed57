//! The scalars of the factorisation: the public sealed [`Scalar`] (`f64`, `c64`) and what the
//! kernels need of it ([`FactorScalar`]), with the per-type solve hook.

use faer::sparse::linalg::cholesky::supernodal::SymbolicSupernodalCholesky;
use faer::traits::ComplexField;
use faer::{MatMut, c64};

use super::*;

/// The scalars of the sparse Cholesky solvers: `f64` (real symmetric matrices) and [`c64`]
/// (complex Hermitian ones). Sealed: implemented for these two only.
pub trait Scalar: FactorScalar {}

impl Scalar for f64 {}
impl Scalar for c64 {}

/// What the factorisation needs of a [`Scalar`] (crate-internal: the trait lives in a private
/// module, so it seals [`Scalar`]).
pub trait FactorScalar: ComplexField + Copy + Send + Sync + 'static + private::Sealed {
    /// Zero.
    const ZERO: Self;
    /// Updates of at least this many multiply-adds (rows × columns × inner) go to faer's
    /// matrix product: its SIMD kernels win earlier for complex numbers, whose plain loops
    /// vectorise poorly.
    const DENSE_UPDATE: usize;
    /// The real part.
    fn re(self) -> f64;
    /// A real number.
    fn from_re(x: f64) -> Self;
    /// The complex conjugate.
    fn conj(self) -> Self;
    /// Times a real number.
    fn scale(self, s: f64) -> Self;
    /// `self + x·a`, with fused multiply-adds when `FMA`.
    fn mul_acc<const FMA: bool>(self, x: Self, a: Self) -> Self;
    /// `self − x`.
    fn minus(self, x: Self) -> Self;
    /// `self + x`.
    fn plus(self, x: Self) -> Self;
    /// The squared modulus.
    fn abs2(self) -> f64;
    /// Whether both parts are finite.
    fn is_finite(self) -> bool;
}

#[allow(private_interfaces)]
mod private {
    use super::{MatMut, SweepPlan, SymbolicSupernodalCholesky};

    /// Seals [`super::FactorScalar`] and carries what differs by scalar type.
    pub trait Sealed: Sized {
        /// Solves with a factor of this scalar type: real factors take the tuned, tree-parallel
        /// sweeps of `supernodal`, complex ones the plain sweeps here.
        fn solve_factor(
            sym: &SymbolicSupernodalCholesky<u32>,
            perm: Option<(&[u32], &[u32])>,
            plan: &SweepPlan,
            values: &[Self],
            rhs: MatMut<'_, Self>,
        );
    }

    impl Sealed for f64 {
        fn solve_factor(
            sym: &SymbolicSupernodalCholesky<u32>,
            perm: Option<(&[u32], &[u32])>,
            plan: &SweepPlan,
            values: &[Self],
            rhs: MatMut<'_, Self>,
        ) {
            crate::solver::cholesky::sweeps_real::solve(sym, perm, values, plan, rhs);
        }
    }

    impl Sealed for faer::c64 {
        fn solve_factor(
            sym: &SymbolicSupernodalCholesky<u32>,
            perm: Option<(&[u32], &[u32])>,
            plan: &SweepPlan,
            values: &[Self],
            rhs: MatMut<'_, Self>,
        ) {
            crate::solver::cholesky::sweeps::generic_solve(sym, values, plan, perm, rhs);
        }
    }
}

#[inline(always)]
pub(super) fn fma<const FMA: bool>(x: f64, a: f64, c: f64) -> f64 {
    if FMA { x.mul_add(a, c) } else { x * a + c }
}

impl FactorScalar for f64 {
    const ZERO: Self = 0.0;
    const DENSE_UPDATE: usize = 2048;
    #[inline(always)]
    fn re(self) -> f64 {
        self
    }
    #[inline(always)]
    fn from_re(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn conj(self) -> Self {
        self
    }
    #[inline(always)]
    fn scale(self, s: f64) -> Self {
        self * s
    }
    #[inline(always)]
    fn mul_acc<const FMA: bool>(self, x: Self, a: Self) -> Self {
        fma::<FMA>(x, a, self)
    }
    #[inline(always)]
    fn minus(self, x: Self) -> Self {
        self - x
    }
    #[inline(always)]
    fn plus(self, x: Self) -> Self {
        self + x
    }
    #[inline(always)]
    fn abs2(self) -> f64 {
        self * self
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
}

impl FactorScalar for c64 {
    const ZERO: Self = c64 { re: 0.0, im: 0.0 };
    const DENSE_UPDATE: usize = 256;
    #[inline(always)]
    fn re(self) -> f64 {
        self.re
    }
    #[inline(always)]
    fn from_re(x: f64) -> Self {
        c64 { re: x, im: 0.0 }
    }
    #[inline(always)]
    fn conj(self) -> Self {
        c64 { re: self.re, im: -self.im }
    }
    #[inline(always)]
    fn scale(self, s: f64) -> Self {
        c64 { re: self.re * s, im: self.im * s }
    }
    #[inline(always)]
    fn mul_acc<const FMA: bool>(self, x: Self, a: Self) -> Self {
        c64 {
            re: fma::<FMA>(-x.im, a.im, fma::<FMA>(x.re, a.re, self.re)),
            im: fma::<FMA>(x.im, a.re, fma::<FMA>(x.re, a.im, self.im)),
        }
    }
    #[inline(always)]
    fn minus(self, x: Self) -> Self {
        c64 { re: self.re - x.re, im: self.im - x.im }
    }
    #[inline(always)]
    fn plus(self, x: Self) -> Self {
        c64 { re: self.re + x.re, im: self.im + x.im }
    }
    #[inline(always)]
    fn abs2(self) -> f64 {
        self.re * self.re + self.im * self.im
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        self.re.is_finite() && self.im.is_finite()
    }
}
