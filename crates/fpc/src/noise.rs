//! The load cell's noise, measured by the adaptive strategy itself while the brick approaches
//! the wall, so a datasheet value that is too low does not make the estimator trust its
//! readings more than they deserve. Before contact a reading is the cell's offset plus its
//! noise; the second difference of consecutive samples, r_k − 2 r_{k−1} + r_{k−2}, removes the
//! offset and any linear drift (the first, nearly linear rise of the contact force before the
//! activation threshold), and for white noise of variance σ² its variance is 6σ².

use crate::Real;

/// Second differences gathered before the measured variance is used.
pub const MIN_SAMPLES: u16 = 16;

/// The noise of the approach's samples, gathered one sample at a time.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct NoiseMeter<T> {
    /// The two samples before this one: r_{k−1}, r_{k−2}.
    last: [T; 2],
    /// Σ (second difference)², N².
    sum_sq: T,
    /// Samples seen and second differences summed.
    seen: u16,
    count: u16,
    /// Control ticks since the last sample.
    since: u16,
    /// The measured variance within its floor and cap, N², kept current at every sample so
    /// the activation tick, the dearest, only reads it; 0 until [`MIN_SAMPLES`] are in.
    assumed: T,
}

impl<T: Real> NoiseMeter<T> {
    /// Nothing seen.
    pub fn new() -> Self {
        Self {
            last: [T::zero(); 2],
            sum_sq: T::zero(),
            seen: 0,
            count: 0,
            since: 0,
            assumed: T::zero(),
        }
    }

    /// One control tick of the approach with the reading `f_c` (N): every `sample_ticks`-th
    /// tick is a sample (the reading is held in between). Non-finite readings are skipped.
    /// `floor` and `cap` (N²) bound the variance [`Self::assumed`] reports.
    pub fn tick(&mut self, f_c: T, sample_ticks: u16, floor: T, cap: T) {
        self.since = self.since.saturating_add(1);
        if self.since < sample_ticks || !f_c.is_finite() || self.count == u16::MAX {
            return;
        }
        self.since = 0;
        let [r1, r2] = self.last;
        if self.seen >= 2 {
            let d = f_c - T::lit(2.0) * r1 + r2;
            self.sum_sq = self.sum_sq + d * d;
            self.count += 1;
            if let Some(v) = self.variance() {
                // Compare and select: `max` and `min` are calls on the Cortex-M4F.
                self.assumed = if v < floor {
                    floor
                } else if v > cap {
                    cap
                } else {
                    v
                };
            }
        }
        self.seen = self.seen.saturating_add(1);
        self.last = [f_c, r1];
    }

    /// The measured variance of a reading, N² (Σ d² / 6n), once [`MIN_SAMPLES`] second
    /// differences are in.
    pub fn variance(&self) -> Option<T> {
        (self.count >= MIN_SAMPLES)
            .then(|| self.sum_sq / (T::lit(6.0) * T::lit(f64::from(self.count))))
    }
}

impl<T: Real> NoiseMeter<T> {
    /// The variance a press assumes, N²: the measured one within its floor and cap, or
    /// `told` before [`MIN_SAMPLES`] are in.
    pub fn assumed(&self, told: T) -> T {
        // A compare and select: `max` costs a call on the Cortex-M4F.
        if self.assumed > told {
            self.assumed
        } else {
            told
        }
    }
}

impl<T: Real> Default for NoiseMeter<T> {
    fn default() -> Self {
        Self::new()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic uniform stream on [−1, 1) (a 64-bit LCG): white, variance 1/3.
    fn uniform(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (*state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }

    #[test]
    fn white_noise_on_an_offset_and_a_ramp_gives_its_variance() {
        // 0.05·√3·U[−1, 1) has σ² = 0.0025 N²; the 0.4 N offset and the 3 N/s ramp must not count.
        let mut meter = NoiseMeter::<f64>::new();
        let mut rng = 7;
        let ticks = 10u16;
        let mut held = 0.0;
        for k in 0..400_000u32 {
            // A 100 Hz cell read at 1 kHz: a new sample every tenth tick, held in between.
            if k % u32::from(ticks) == 0 {
                let t = f64::from(k) * 1e-3;
                held = 0.4 + 3.0 * t + 0.05 * 3f64.sqrt() * uniform(&mut rng);
            }
            meter.tick(held, ticks, 0.0, 1.0);
        }
        let v = meter.variance().unwrap();
        assert!(
            (v / 0.0025 - 1.0).abs() < 0.05,
            "variance {v}, expected 0.0025"
        );
    }

    #[test]
    fn too_few_samples_give_nothing() {
        let mut meter = NoiseMeter::<f32>::new();
        for _ in 0..(MIN_SAMPLES + 1) {
            meter.tick(0.1, 1, 0.01, 1.0);
        }
        assert_eq!(meter.variance(), None);
        assert_eq!(meter.assumed(0.02), 0.02);
        meter.tick(0.1, 1, 0.01, 1.0);
        assert_eq!(meter.variance(), Some(0.0));
        // Measured 0, held at its floor; the told value still rules when larger.
        assert_eq!(meter.assumed(0.001), 0.01);
        assert_eq!(meter.assumed(0.02), 0.02);
    }

    #[test]
    fn a_spike_in_the_approach_is_capped() {
        let mut meter = NoiseMeter::<f64>::new();
        for k in 0..40 {
            meter.tick(if k == 20 { 50.0 } else { 0.0 }, 1, 0.0025, 0.04);
        }
        assert!(meter.variance().unwrap() > 1.0);
        assert_eq!(meter.assumed(0.0025), 0.04);
    }
}
