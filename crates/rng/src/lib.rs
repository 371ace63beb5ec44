//! Every random draw in trowel goes through this crate, so a seed means the same thing in the
//! robot crate (excitation search, measurement noise, RRT) and in the simulator (mortar
//! thickness, plant mortar, load-cell noise), and determinism is argued in one place.
//!
//! The generator is PCG64 from `rand_pcg`; distributions come from `rand_distr`. A campaign's
//! brick `i` draws from [`stream`]`(seed, i)`, so its draws depend on nothing but the seed and
//! its index: not on the thread that runs it, nor on how the bricks are partitioned.
#![forbid(unsafe_code)]
#![warn(missing_docs)]

use rand::RngExt;
use rand_distr::{Distribution, StandardNormal};

pub use rand_core::{Rng as RngCore, SeedableRng};

/// The seeded generator: PCG64 (128-bit LCG with XSL-RR output, `rand_pcg::Pcg64`).
pub type Rng = rand_pcg::Pcg64;

/// A generator from `seed`: the same seed gives the same sequence on every machine.
pub fn seeded(seed: u64) -> Rng {
    Rng::seed_from_u64(seed)
}

/// The generator of item `index` (a brick of a campaign) under `seed`. `seed_from_u64`
/// expands its argument through PCG32, so neighbouring indices give unrelated sequences; the
/// golden-ratio stride keeps distinct indices distinct for a given seed.
pub fn stream(seed: u64, index: u64) -> Rng {
    Rng::seed_from_u64(seed.wrapping_add(index.wrapping_mul(0x9E37_79B9_7F4A_7C15)))
}

/// The draws trowel uses, on any generator.
pub trait Draw {
    /// Uniform in [0, 1).
    fn uniform(&mut self) -> f64;
    /// Uniform in [lo, hi) (`lo` when the interval is empty).
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
    /// Standard normal (ziggurat, `rand_distr::StandardNormal`).
    fn gauss(&mut self) -> f64;
}

impl<R: RngCore + ?Sized> Draw for R {
    fn uniform(&mut self) -> f64 {
        self.random::<f64>()
    }
    fn gauss(&mut self) -> f64 {
        StandardNormal.sample(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_seed_reproduces_its_sequence_and_streams_differ() {
        let (mut a, mut b) = (seeded(7), seeded(7));
        let xs: Vec<f64> = (0..5).map(|_| a.uniform()).collect();
        let ys: Vec<f64> = (0..5).map(|_| b.uniform()).collect();
        assert_eq!(xs, ys);
        let (mut s0, mut s1) = (stream(7, 0), stream(7, 1));
        assert_ne!(s0.uniform(), s1.uniform());
    }

    #[test]
    fn draws_have_the_moments_of_their_distributions() {
        // Sample moments of 2·10⁵ draws against the exact ones: mean 1/2 and variance 1/12 for
        // the uniform, 0 and 1 for the normal, within ~5 standard errors.
        let mut r = seeded(11);
        let n = 200_000;
        let u: Vec<f64> = (0..n).map(|_| r.uniform()).collect();
        let g: Vec<f64> = (0..n).map(|_| r.gauss()).collect();
        let mean = |x: &[f64]| x.iter().sum::<f64>() / x.len() as f64;
        let var =
            |x: &[f64], m: f64| x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / x.len() as f64;
        let (mu, mg) = (mean(&u), mean(&g));
        assert!((mu - 0.5).abs() < 5.0 * (1.0 / 12.0f64 / n as f64).sqrt());
        assert!((var(&u, mu) - 1.0 / 12.0).abs() < 1e-3);
        assert!(mg.abs() < 5.0 / (n as f64).sqrt());
        assert!((var(&g, mg) - 1.0).abs() < 0.02);
        assert!(u.iter().all(|x| (0.0..1.0).contains(x)));
        assert_eq!(r.range(2.0, 2.0), 2.0);
    }
}
