//! Online statistics of a campaign cell in constant memory: Welford's variance and a
//! log-bucket quantile sketch. Presses are folded one at a time in brick order, so a seed's
//! result does not depend on the thread count, the wave size or the chunking.
//!
//! The sketch is written here rather than taken from a crate because it must be serde-able,
//! bounded by construction (a fixed bucket range, not a growing map), and exactly mergeable:
//! its state is integer counts, so merging two chunks gives the same sketch in any order.

use serde::{Deserialize, Serialize};

/// Welford's online mean and variance (Welford 1962; Knuth, TAOCP vol. 2, 4.2.2).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Welford {
    n: u64,
    mean: f64,
    m2: f64,
}

impl Welford {
    /// Adds one sample.
    pub fn push(&mut self, x: f64) {
        self.n += 1;
        let d = x - self.mean;
        self.mean += d / self.n as f64;
        self.m2 += d * (x - self.mean);
    }

    /// Samples so far.
    pub fn count(&self) -> u64 {
        self.n
    }

    /// The sample standard deviation (n − 1 in the denominator); 0 below two samples.
    pub fn std(&self) -> f64 {
        if self.n > 1 {
            (self.m2 / (self.n - 1) as f64).sqrt()
        } else {
            0.0
        }
    }
}

/// Relative accuracy of the quantile sketch: a reported quantile is within 0.5 % of a sample
/// of the right rank.
pub const SKETCH_RELATIVE_ACCURACY: f64 = 0.005;
/// The smallest and largest value the sketch resolves, in the samples' unit (N for forces);
/// values outside are counted at the ends and reported as the exact minimum or maximum.
const SKETCH_MIN: f64 = 1e-3;
const SKETCH_MAX: f64 = 1e4;

/// A DDSketch-style quantile sketch (Masson, Rim and Lee, VLDB 2019): bucket k holds the
/// samples in (γ^(k−1), γ^k] with γ = (1 + α)/(1 − α), so the bucket's midpoint 2γ^k/(γ + 1)
/// is within α of every sample in it. About 1 600 buckets cover 1 mN to 10 kN.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct QuantileSketch {
    counts: Vec<u64>,
    below: u64,
    n: u64,
    min: f64,
    max: f64,
}

impl Default for QuantileSketch {
    fn default() -> Self {
        Self::new()
    }
}

impl QuantileSketch {
    fn gamma() -> f64 {
        (1.0 + SKETCH_RELATIVE_ACCURACY) / (1.0 - SKETCH_RELATIVE_ACCURACY)
    }

    fn bucket(x: f64) -> usize {
        ((x / SKETCH_MIN).ln() / Self::gamma().ln()).ceil().max(0.0) as usize
    }

    /// An empty sketch; its buckets are allocated once, here.
    pub fn new() -> Self {
        Self {
            counts: vec![0; Self::bucket(SKETCH_MAX) + 1],
            below: 0,
            n: 0,
            min: f64::INFINITY,
            max: f64::NEG_INFINITY,
        }
    }

    /// Adds one sample (a NaN is ignored).
    pub fn push(&mut self, x: f64) {
        if x.is_nan() {
            return;
        }
        self.n += 1;
        self.min = self.min.min(x);
        self.max = self.max.max(x);
        if x < SKETCH_MIN {
            self.below += 1;
        } else {
            let k = Self::bucket(x.min(SKETCH_MAX)).min(self.counts.len() - 1);
            self.counts[k] += 1;
        }
    }

    /// Adds every sample of `other`: the same sketch as if they had been pushed here.
    pub fn merge(&mut self, other: &QuantileSketch) {
        for (c, o) in self.counts.iter_mut().zip(&other.counts) {
            *c += o;
        }
        self.below += other.below;
        self.n += other.n;
        self.min = self.min.min(other.min);
        self.max = self.max.max(other.max);
    }

    /// The q-quantile (q in [0, 1]) of the lower-rank convention: the sample of rank
    /// ⌊q (n − 1)⌋, within the sketch's relative accuracy, clamped to the exact [min, max];
    /// NaN for an empty sketch.
    pub fn quantile(&self, q: f64) -> f64 {
        if self.n == 0 {
            return f64::NAN;
        }
        let rank = (q.clamp(0.0, 1.0) * (self.n - 1) as f64).floor() as u64;
        if rank < self.below {
            return self.min;
        }
        let gamma = Self::gamma();
        let mut seen = self.below;
        for (k, &c) in self.counts.iter().enumerate() {
            seen += c;
            if seen > rank {
                let mid = SKETCH_MIN * 2.0 * gamma.powi(k as i32) / (gamma + 1.0);
                return mid.clamp(self.min, self.max);
            }
        }
        self.max
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn welford_matches_the_two_pass_formula() {
        let xs: Vec<f64> = (0..1000)
            .map(|k| 8.0 + ((k * 7919) % 1000) as f64 * 1e-3)
            .collect();
        let mut w = Welford::default();
        xs.iter().for_each(|&x| w.push(x));
        let mean = xs.iter().sum::<f64>() / xs.len() as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (xs.len() - 1) as f64;
        assert!((w.std() - var.sqrt()).abs() < 1e-12);
        assert_eq!(w.count(), 1000);
    }

    #[test]
    fn quantiles_are_within_the_relative_accuracy_of_the_exact_ones() {
        // A skewed set: exact order statistics by sorting are the reference.
        let mut xs: Vec<f64> = (1..=5000)
            .map(|k| 2.0 + (k as f64 * 0.618_033_988_75).fract().powi(3) * 10.0)
            .collect();
        let mut s = QuantileSketch::new();
        xs.iter().for_each(|&x| s.push(x));
        xs.sort_by(f64::total_cmp);
        for q in [0.0, 0.5, 0.95, 0.99, 1.0] {
            let exact = xs[(q * (xs.len() - 1) as f64).floor() as usize];
            let got = s.quantile(q);
            assert!(
                (got - exact).abs() <= SKETCH_RELATIVE_ACCURACY * exact * 1.0001,
                "q {q}: {got} against {exact}"
            );
        }
    }

    #[test]
    fn merging_is_the_same_as_pushing_in_any_order() {
        let xs: Vec<f64> = (0..3000)
            .map(|k| 5.0 + (k as f64 * 0.37).sin() * 3.0)
            .collect();
        let mut whole = QuantileSketch::new();
        xs.iter().for_each(|&x| whole.push(x));
        let (mut a, mut b) = (QuantileSketch::new(), QuantileSketch::new());
        xs[..1234].iter().for_each(|&x| a.push(x));
        xs[1234..].iter().for_each(|&x| b.push(x));
        let mut ba = b.clone();
        ba.merge(&a);
        a.merge(&b);
        assert_eq!(a, whole);
        assert_eq!(ba, whole);
    }
}
