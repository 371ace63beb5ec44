//! F_hat: the rate-form estimate of the peak force over a profile (Eq. 5, 18, 31).
//!
//! F_hat = ∫ ∂g/∂p · v dt. Eq. (5) also carries ∂g/∂v · A; the paper drops it (Eq. 30)
//! because the identification ignores velocity changes, and so do we: kept, it would telescope
//! to g(p_end, 0) − g(p_0, v_0) and make the peak force independent of the profile, which is
//! not what wet mortar shows.

use crate::{Phase, Real, TrapezoidProfile};
use trowel_mortar::MortarModel;

/// Number of Gauss-Legendre nodes per phase for models without a closed form.
pub const GL_ORDER: usize = 16;

/// Positive half of the 16-point Gauss-Legendre rule on [-1, 1]: (node, weight).
const GL16: [(f64, f64); 8] = [
    (0.095_012_509_837_637_44, 0.189_450_610_455_068_47),
    (0.281_603_550_779_258_9, 0.182_603_415_044_923_6),
    (0.458_016_777_657_227_37, 0.169_156_519_395_002_56),
    (0.617_876_244_402_643_8, 0.149_595_988_816_576_82),
    (0.755_404_408_355_003, 0.124_628_971_255_533_95),
    (0.865_631_202_387_831_8, 0.095_158_511_682_492_9),
    (0.944_575_023_073_232_6, 0.062_253_523_938_647_776),
    (0.989_400_934_991_649_9, 0.027_152_459_411_754_058),
];

/// F_hat increment over one phase: the model's closed form where it has one, else
/// 16-point Gauss-Legendre in time.
#[inline]
pub fn f_hat_phase<T: Real, M: MortarModel<T>>(model: &M, phase: &Phase<T>) -> T {
    if let Some(closed) =
        model.rate_integral_closed_form(phase.p0, phase.v0, phase.accel, phase.duration)
    {
        return closed;
    }
    let half = phase.duration / T::lit(2.0);
    let mut sum = T::zero();
    for &(x, w) in GL16.iter() {
        for sign in [-1.0, 1.0] {
            let s = phase.sample(half * (T::one() + T::lit(sign * x)));
            sum = sum + T::lit(w) * model.dfdp(s.p, s.v) * s.v;
        }
    }
    sum * half
}

/// F_hat over a whole trapezoid from its start, Eq. (31): the peak force the rate-form mortar
/// reaches when the brick follows `profile` from first contact.
#[inline]
pub fn f_hat<T: Real, M: MortarModel<T>>(model: &M, profile: &TrapezoidProfile<T>) -> T {
    let mut sum = T::zero();
    for phase in profile.phases().iter() {
        sum = sum + f_hat_phase(model, phase);
    }
    sum
}
