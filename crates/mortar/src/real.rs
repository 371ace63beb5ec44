//! The float abstraction shared by the no_std crates.

use core::fmt::{Debug, Display};
use num_traits::Float;

/// A float type the control core runs on: `f32` on a Cortex-M4F, `f64` on a PC.
///
/// `lit` converts an `f64` literal without a fallible `NumCast`, so hot paths hold no `unwrap`.
pub trait Real: Float + Debug + Display + Default + Send + Sync + 'static {
    /// Converts an `f64` constant to this type (rounding to nearest for `f32`).
    fn lit(x: f64) -> Self;
    /// Widens to `f64` for reporting.
    fn to_f64_lossless(self) -> f64;
    /// tan(x) for 0 ≤ x < π/2, the bilinear transform's pre-warp. `f64` takes libm's `tan`;
    /// `f32` takes [`tan_first_quadrant_f32`], because libm's `tanf` computes in `f64`, which
    /// an FPv4-SP core (Cortex-M4F) emulates in about 8 KiB of flash.
    fn tan_first_quadrant(self) -> Self;
    /// √x correctly rounded, as IEEE 754 and libm's `sqrt`/`sqrtf` give it, so bit-equal to
    /// `Float::sqrt`; on an Arm core with a hardware FPU one VSQRT instead of libm's software
    /// `sqrtf` (61 instructions on the Cortex-M4F). The control core calls this, not `sqrt`.
    #[allow(clippy::disallowed_methods)]
    fn square_root(self) -> Self {
        Float::sqrt(self)
    }
    /// The octave of a positive normal `self`: (k, m) with self = 2^k m and 1 ≤ m < 2, read
    /// from the exponent and significand bits, exactly (a power of two scales without rounding).
    /// For a table lookup by octave with no chain of compares: on the Cortex-M4F each compare
    /// of floats is three or four instructions. Provided from `integer_decode`; `f32` and `f64`
    /// read their bits.
    fn octave(self) -> (i32, Self) {
        octave_by_decode(self)
    }
    /// The octave k of a positive normal `self` ([`Self::octave`]) and whether its significand
    /// is at least √2 (its upper half-octave). `f32` and `f64` read both from the bits, the
    /// half by an integer compare of the significand's bits with √2's: the same verdict as the
    /// compare of floats, without moving the significand back to the FPU first.
    fn half_octave(self) -> (i32, bool) {
        let (k, significand) = self.octave();
        (k, significand >= Self::lit(core::f64::consts::SQRT_2))
    }
    /// max(self, `floor`) as IEEE 754 maxNum and `Float::max` give it (a NaN yields the other
    /// operand; of +0 and −0 it returns `floor`), by compares and a select: on the Cortex-M4F
    /// `fmaxf` is a 25-instruction call.
    #[inline(always)]
    fn at_least(self, floor: Self) -> Self {
        if self > floor || floor.is_nan() {
            self
        } else {
            floor
        }
    }
    /// min(self, `ceiling`) as IEEE 754 minNum and `Float::min` give it (a NaN yields the other
    /// operand; of +0 and −0 it returns `ceiling`), by compares and a select: on the Cortex-M4F
    /// `fminf` is a library call too.
    #[inline(always)]
    fn at_most(self, ceiling: Self) -> Self {
        if self < ceiling || ceiling.is_nan() {
            self
        } else {
            ceiling
        }
    }
}

/// [`Real::octave`] of any `Float`, from `integer_decode`: the significand's top bit gives k, and
/// the scaling by 2^−k is exact.
fn octave_by_decode<T: Float>(x: T) -> (i32, T) {
    let (mantissa, exponent, _) = x.integer_decode();
    let k = i32::from(exponent) + 63 - mantissa.leading_zeros() as i32;
    (k, x * (T::one() + T::one()).powi(-k))
}

/// √x by the FPU's VSQRT.F32 (FPv4-SP and every VFP have it; an `eabihf` target has an FPU).
/// Stable Rust has no f32 square root in `core`, and names the VFP registers only as clobbers
/// while the `vfp2` feature is unstable: so the value goes in and out through a core register.
#[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
#[allow(unsafe_code)]
#[inline(always)]
fn vsqrt_f32(x: f32) -> f32 {
    let bits: u32;
    // SAFETY: the asm reads its input register, writes its output register and s0 (declared
    // clobbered) and may set FPSCR's exception flags (flags are not declared preserved); it
    // touches no memory and no stack.
    unsafe {
        core::arch::asm!(
            "vmov s0, {x}",
            "vsqrt.f32 s0, s0",
            "vmov {y}, s0",
            x = in(reg) x.to_bits(),
            y = lateout(reg) bits,
            out("s0") _,
            options(pure, nomem, nostack),
        );
    }
    f32::from_bits(bits)
}

/// tan(x) for 0 ≤ x < π/2 in `f32` arithmetic alone, within a few ulp. x above π/4 is reflected:
/// tan x = 1 / tan(π/2 − x), the subtraction exact by Sterbenz's lemma and π/2 carried in two
/// parts. sin and cos on [0, π/4] are their Taylor series to z⁹ and z¹⁰; the next terms are below
/// 2e-9.
pub fn tan_first_quadrant_f32(x: f32) -> f32 {
    const PIO2_HI: f32 = 1.570_796_4;
    // π/2 − PIO2_HI, so that a cut-off just under Nyquist keeps its relative accuracy.
    const PIO2_LO: f32 = -4.371_139e-8;
    let reflect = x > core::f32::consts::FRAC_PI_4;
    let z = if reflect { (PIO2_HI - x) + PIO2_LO } else { x };
    let z2 = z * z;
    // Horner in z²: sin z = z (1 − z²/3! + … + z⁸/9!), cos z = 1 − z²/2! + … − z¹⁰/10!.
    let sin = z * (1.0 - z2 / 6.0 * (1.0 - z2 / 20.0 * (1.0 - z2 / 42.0 * (1.0 - z2 / 72.0))));
    let cos = 1.0
        - z2 / 2.0 * (1.0 - z2 / 12.0 * (1.0 - z2 / 30.0 * (1.0 - z2 / 56.0 * (1.0 - z2 / 90.0))));
    if reflect {
        cos / sin
    } else {
        sin / cos
    }
}

impl Real for f32 {
    #[inline(always)]
    fn lit(x: f64) -> Self {
        x as f32
    }
    #[inline(always)]
    fn to_f64_lossless(self) -> f64 {
        self as f64
    }
    #[inline]
    fn tan_first_quadrant(self) -> Self {
        tan_first_quadrant_f32(self)
    }
    #[inline(always)]
    fn octave(self) -> (i32, Self) {
        let bits = self.to_bits();
        let k = ((bits >> 23) & 0xff) as i32 - 127;
        (k, f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000))
    }
    #[inline(always)]
    fn half_octave(self) -> (i32, bool) {
        let bits = self.to_bits();
        let k = ((bits >> 23) & 0xff) as i32 - 127;
        let sqrt_2 = core::f32::consts::SQRT_2.to_bits() & 0x007f_ffff;
        (k, bits & 0x007f_ffff >= sqrt_2)
    }
    #[inline(always)]
    fn square_root(self) -> Self {
        #[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
        return vsqrt_f32(self);
        // libm's root is correctly rounded: the same bits as VSQRT's.
        #[cfg(not(all(target_arch = "arm", target_abi = "eabihf")))]
        #[allow(clippy::disallowed_methods)]
        return Float::sqrt(self);
    }
}

impl Real for f64 {
    #[inline(always)]
    fn lit(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn to_f64_lossless(self) -> f64 {
        self
    }
    #[inline]
    fn tan_first_quadrant(self) -> Self {
        self.tan()
    }
    #[inline(always)]
    fn octave(self) -> (i32, Self) {
        let bits = self.to_bits();
        let k = ((bits >> 52) & 0x7ff) as i32 - 1023;
        (
            k,
            f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000),
        )
    }
    #[inline(always)]
    fn half_octave(self) -> (i32, bool) {
        let bits = self.to_bits();
        let k = ((bits >> 52) & 0x7ff) as i32 - 1023;
        let sqrt_2 = core::f64::consts::SQRT_2.to_bits() & 0x000f_ffff_ffff_ffff;
        (k, bits & 0x000f_ffff_ffff_ffff >= sqrt_2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_octave_is_the_binary_logarithms_floor_and_scales_exactly() {
        // Against log2's floor, away from the powers of two where a rounded log2 may land on
        // either side, and at the powers themselves, where 2^k is exact.
        // From 1e-30 to 1e13, through the (1, 256) the power shape's weight reads.
        for i in 0..7600 {
            let x = 1e-30_f64 * 1.0131_f64.powi(i);
            let (k, m) = x.octave();
            assert!((1.0..2.0).contains(&m), "{x}: {m}");
            assert_eq!(m * 2f64.powi(k), x, "{x}");
            let log = x.log2();
            if (log - log.round()).abs() > 1e-9 {
                assert_eq!(k, log.floor() as i32, "{x}");
            }
            let x32 = x as f32;
            if x32.is_normal() {
                let (k32, m32) = x32.octave();
                assert!((1.0..2.0).contains(&m32), "{x32}: {m32}");
                assert_eq!(m32 * 2f32.powi(k32), x32, "{x32}");
            }
        }
        for k in -60..60 {
            assert_eq!(2f64.powi(k).octave(), (k, 1.0));
            assert_eq!(2f32.powi(k).octave(), (k, 1.0));
        }
        // The provided method, which a `Real` other than f32 and f64 would take, agrees.
        for x in [
            1.0,
            1.5,
            3.0,
            255.9,
            1e-300,
            7.25e300,
            core::f64::consts::SQRT_2,
        ] {
            assert_eq!(octave_by_decode(x), x.octave(), "{x}");
            if (x as f32).is_normal() {
                assert_eq!(octave_by_decode(x as f32), (x as f32).octave(), "{x}");
            }
        }
    }

    #[test]
    fn the_half_octave_is_the_octave_and_the_significands_compare_with_root_two() {
        // Against the octave's significand compared with √2 as floats, over the same sweep and
        // at the neighbours of 2^k √2 on either side, where the verdict turns.
        fn by_floats<T: Real>(x: T) -> (i32, bool) {
            let (k, m) = x.octave();
            (k, m >= T::lit(core::f64::consts::SQRT_2))
        }
        for i in 0..7600 {
            let x = 1e-30_f64 * 1.0131_f64.powi(i);
            assert_eq!(x.half_octave(), by_floats(x), "{x}");
            if (x as f32).is_normal() {
                assert_eq!((x as f32).half_octave(), by_floats(x as f32), "{x}");
            }
        }
        // Below 2^k √2 the lower half of octave k, from it on the upper.
        fn at_edge<T: Real>(k: i32, [below, edge, above]: [T; 3]) {
            for x in [below, edge, above] {
                assert_eq!(x.half_octave(), by_floats(x), "{x}");
            }
            assert_eq!(edge.half_octave(), (k, true));
            assert_eq!(below.half_octave(), (k, false));
        }
        for k in -60..60 {
            let edge = core::f64::consts::SQRT_2 * 2f64.powi(k);
            let bits = edge.to_bits();
            at_edge(
                k,
                [f64::from_bits(bits - 1), edge, f64::from_bits(bits + 1)],
            );
            let edge = core::f32::consts::SQRT_2 * 2f32.powi(k);
            let bits = edge.to_bits();
            at_edge(
                k,
                [f32::from_bits(bits - 1), edge, f32::from_bits(bits + 1)],
            );
        }
    }

    #[test]
    fn the_f32_tangent_is_within_a_few_ulp_of_the_f64_one() {
        // Against libm's f64 tan of the same f32 argument, over the whole first quadrant and
        // close to both of its ends (a cut-off near 0 and one just under Nyquist).
        let mut worst: f64 = 0.0;
        let mut check = |x: f32| {
            let exact = (x as f64).tan();
            let got = tan_first_quadrant_f32(x) as f64;
            worst = worst.max(((got - exact) / exact).abs());
        };
        for k in 1..20_000 {
            check(k as f32 * (core::f32::consts::FRAC_PI_2 / 20_000.0));
        }
        for k in 1..200 {
            check(k as f32 * 1e-6);
            check(core::f32::consts::FRAC_PI_2 - k as f32 * 1e-6);
        }
        // 4 ulp of f32 is 4.8e-7 relative: sin cut one term early (at z⁷) is 6e-7 off, and π/2
        // in one part is 5 % off just under Nyquist.
        assert!(
            worst < 4.0 * f32::EPSILON as f64,
            "worst relative error {worst:e}"
        );
        assert_eq!(tan_first_quadrant_f32(0.0), 0.0);
        assert_eq!(0.3f64.tan_first_quadrant(), 0.3f64.tan());
    }

    #[test]
    #[allow(clippy::disallowed_methods)]
    fn at_least_and_at_most_are_max_and_min_to_the_bit() {
        // Against core's max and min (IEEE maxNum and minNum) on every pair of the special
        // values and a spread of ordinary ones, in both types. Two zeros of opposite sign are
        // left out: maxNum may return either.
        fn check<T: Real>(values: &[T]) {
            for &x in values {
                for &y in values {
                    if x == T::zero() && y == T::zero() {
                        continue;
                    }
                    let (hi, lo) = (Float::max(x, y), Float::min(x, y));
                    let (got_hi, got_lo) = (x.at_least(y), x.at_most(y));
                    assert!(
                        got_hi == hi || (got_hi.is_nan() && hi.is_nan()),
                        "at_least({x}, {y}) = {got_hi}, max {hi}"
                    );
                    assert!(
                        got_lo == lo || (got_lo.is_nan() && lo.is_nan()),
                        "at_most({x}, {y}) = {got_lo}, min {lo}"
                    );
                }
            }
        }
        let values = [
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            5e-324,
            0.0,
            -0.0,
            1.0,
            -1.0,
            1e-6,
            2.5e-3,
            8.0,
            -8.0,
        ];
        check(&values);
        check(&values.map(|v| v as f32));
    }
}
