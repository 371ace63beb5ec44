//! The load cell's anti-aliasing filter as it really is, which need not be what the controller
//! is told (`sensor.filter_kind`): a second- or fourth-order Butterworth, a fourth-order Bessel,
//! or a moving average, each with its −3 dB point at the cut-off. The controller always assumes
//! its datasheet's second-order Butterworth ([`trowel_fpc::filter::Butterworth2`]).

use serde::{Deserialize, Serialize};
use std::collections::VecDeque;
use std::f64::consts::PI;

/// The kind of the real anti-aliasing filter (`sensor.filter_kind`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FilterKind {
    /// Second-order Butterworth: what the controller assumes.
    #[default]
    Butterworth2,
    /// Fourth-order Butterworth: two sections, Q 0.5412 and 1.3066, both at the cut-off.
    Butterworth4,
    /// Fourth-order Bessel normalised to −3 dB at the cut-off: sections at 1.4192 and 1.5912
    /// times it, Q 0.5219 and 0.8055 (the standard active-filter tables).
    Bessel4,
    /// The mean of the last N samples, N = round(0.443 f_s / f_c): the −3 dB point of an
    /// N-point average is 0.443 f_s / N.
    MovingAverage,
}

impl FilterKind {
    /// The name a scenario file uses.
    pub fn name(self) -> &'static str {
        match self {
            FilterKind::Butterworth2 => "butterworth2",
            FilterKind::Butterworth4 => "butterworth4",
            FilterKind::Bessel4 => "bessel4",
            FilterKind::MovingAverage => "moving_average",
        }
    }
}

/// A second-order low-pass section with natural frequency `f0` and quality `q`, discretised by
/// the bilinear transform pre-warped at `f0` (transposed direct form II).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Section {
    b: [f64; 3],
    a: [f64; 2],
    z: [f64; 2],
}

impl Section {
    fn new(f0: f64, q: f64, rate_hz: f64) -> Self {
        let k = (PI * f0 / rate_hz).tan();
        let norm = 1.0 / (1.0 + k / q + k * k);
        let b0 = k * k * norm;
        Self {
            b: [b0, 2.0 * b0, b0],
            a: [2.0 * (k * k - 1.0) * norm, (1.0 - k / q + k * k) * norm],
            z: [0.0; 2],
        }
    }

    fn settle(&mut self, x: f64) {
        self.z = [x * (1.0 - self.b[0]), x * (self.b[2] - self.a[1])];
    }

    fn step(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.z[0];
        self.z[0] = self.b[1] * x - self.a[0] * y + self.z[1];
        self.z[1] = self.b[2] * x - self.a[1] * y;
        y
    }
}

/// A running anti-aliasing filter.
#[derive(Debug, Clone, PartialEq)]
pub struct AntiAlias(Inner);

#[derive(Debug, Clone, PartialEq)]
enum Inner {
    /// One or two second-order sections in cascade.
    Sections(Vec<Section>),
    /// An N-point moving average: the last N inputs and their sum.
    MovingAverage {
        window: VecDeque<f64>,
        n: usize,
        sum: f64,
    },
}

impl AntiAlias {
    /// A `kind` filter with its −3 dB point at `cutoff_hz`, stepped at `rate_hz` (the caller
    /// validated 0 < cutoff < rate / 2).
    pub fn new(kind: FilterKind, cutoff_hz: f64, rate_hz: f64) -> Self {
        let s = |fsf: f64, q: f64| Section::new(fsf * cutoff_hz, q, rate_hz);
        AntiAlias(match kind {
            FilterKind::Butterworth2 => {
                Inner::Sections(vec![s(1.0, std::f64::consts::FRAC_1_SQRT_2)])
            }
            FilterKind::Butterworth4 => Inner::Sections(vec![s(1.0, 0.5412), s(1.0, 1.3066)]),
            FilterKind::Bessel4 => Inner::Sections(vec![s(1.4192, 0.5219), s(1.5912, 0.8055)]),
            FilterKind::MovingAverage => {
                let n = moving_average_length(cutoff_hz, rate_hz);
                Inner::MovingAverage {
                    window: VecDeque::with_capacity(n),
                    n,
                    sum: 0.0,
                }
            }
        })
    }

    /// Puts the filter at rest on a constant input `x`.
    pub fn settle(&mut self, x: f64) {
        match &mut self.0 {
            Inner::Sections(sections) => sections.iter_mut().for_each(|s| s.settle(x)),
            Inner::MovingAverage { window, n, sum } => {
                window.clear();
                window.extend(std::iter::repeat_n(x, *n));
                *sum = x * *n as f64;
            }
        }
    }

    /// One step: the output for input `x`.
    pub fn step(&mut self, x: f64) -> f64 {
        match &mut self.0 {
            Inner::Sections(sections) => sections.iter_mut().fold(x, |y, s| s.step(y)),
            Inner::MovingAverage { window, n, sum } => {
                if window.len() == *n {
                    *sum -= window.pop_front().unwrap_or(0.0);
                }
                window.push_back(x);
                *sum += x;
                *sum / window.len() as f64
            }
        }
    }
}

/// N of the moving average whose −3 dB point is nearest `cutoff_hz` at `rate_hz`, at least 1.
pub fn moving_average_length(cutoff_hz: f64, rate_hz: f64) -> usize {
    ((0.443 * rate_hz / cutoff_hz).round() as usize).max(1)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The steady-state amplitude of the response to a unit sine at `f_hz`, stepped at 10 kHz.
    fn gain(kind: FilterKind, cutoff: f64, f_hz: f64) -> f64 {
        let rate = 10_000.0;
        let mut filter = AntiAlias::new(kind, cutoff, rate);
        let n = (40.0 * rate / f_hz) as usize;
        let mut peak: f64 = 0.0;
        for k in 0..n {
            let y = filter.step((2.0 * PI * f_hz * k as f64 / rate).sin());
            if k > n / 2 {
                peak = peak.max(y.abs());
            }
        }
        peak
    }

    #[test]
    fn every_kind_passes_dc_and_is_3_db_down_at_its_cut_off() {
        for kind in [
            FilterKind::Butterworth2,
            FilterKind::Butterworth4,
            FilterKind::Bessel4,
            FilterKind::MovingAverage,
        ] {
            assert!((gain(kind, 50.0, 0.5) - 1.0).abs() < 2e-3, "{kind:?} at DC");
            // −3 dB by definition: 1/√2 at the cut-off (the moving average to its rounding of N).
            let g = gain(kind, 50.0, 50.0);
            assert!(
                (g - std::f64::consts::FRAC_1_SQRT_2).abs() < 0.01,
                "{kind:?}: {g}"
            );
        }
        // Fourth order: |H| = 1/√(1 + (f/fc)^8) = 1/√257 an octave above for the Butterworth,
        // against 1/√17 for the second order.
        assert!((gain(FilterKind::Butterworth4, 50.0, 100.0) - 257f64.sqrt().recip()).abs() < 2e-3);
        assert!((gain(FilterKind::Butterworth2, 50.0, 100.0) - 17f64.sqrt().recip()).abs() < 2e-3);
    }

    #[test]
    fn the_bessel_delays_a_slow_ramp_by_its_group_delay() {
        // A fourth-order Bessel normalised to −3 dB at ω_c delays low frequencies by
        // 2.1139 / ω_c (its delay-normalised form has its −3 dB point at 2.1139); a ramp comes
        // out shifted by exactly that delay.
        let (rate, fc) = (10_000.0, 20.0);
        let mut filter = AntiAlias::new(FilterKind::Bessel4, fc, rate);
        filter.settle(0.0);
        let n = 20_000;
        let mut y = 0.0;
        for k in 0..n {
            y = filter.step(k as f64 / rate);
        }
        let lag = (n - 1) as f64 / rate - y;
        let expected = 2.1139 / (2.0 * PI * fc);
        assert!(
            (lag - expected).abs() < 0.01 * expected,
            "{lag} vs {expected}"
        );
        // The moving average delays a ramp by (N − 1) / 2 samples.
        let mut ma = AntiAlias::new(FilterKind::MovingAverage, 50.0, 1000.0);
        let n_ma = moving_average_length(50.0, 1000.0);
        assert_eq!(n_ma, 9);
        ma.settle(0.0);
        let mut y = 0.0;
        for k in 0..100 {
            y = ma.step(k as f64);
        }
        assert!((99.0 - y - (n_ma as f64 - 1.0) / 2.0).abs() < 1e-9);
    }
}
