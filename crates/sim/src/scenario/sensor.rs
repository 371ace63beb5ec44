//! `[sensor]`: the wrist load cell, its driver, its faults and the controller's checks of it.

use super::check::{range, rule};
use crate::anti_alias::FilterKind;
use crate::config::{FaultKind, SensorConfig, SensorFault};
use crate::plausible::{FORCE_N, RATE_HZ, TIME_S};
use crate::SimError;
use serde::{Deserialize, Serialize};
use trowel_fpc::PressConfig;

/// A sensor fault to inject.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FaultSpec {
    /// `dropout` (readings stop), `spike` (one reading of `magnitude_n`), `nan`, `drift` (bias
    /// grows by `magnitude_n` per second), `stuck`, `saturate` or `offset`.
    pub kind: FaultKind,
    /// When it starts, s after the press starts.
    pub at_s: f64,
    /// How long it lasts, s (dropout and drift).
    #[serde(default)]
    pub duration_s: f64,
    /// Size, N or N/s.
    #[serde(default)]
    pub magnitude_n: f64,
}

/// The load cell (defaults: the cell of Sec. 3.1 at 1 kHz, and the core's safety checks).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SensorSection {
    /// Resolution, N (paper 0.08).
    pub resolution_n: f64,
    /// Noise σ, N (default 0.02).
    pub noise_n: f64,
    /// Bias (removed by zero calibration), N (default 0.3).
    pub bias_n: f64,
    /// Sample rate, Hz (default 1000; the paper's cell runs at 100).
    pub rate_hz: f64,
    /// Transport delay of a reading to the controller, ms (default 0).
    pub delay_ms: f64,
    /// Cut-off of the anti-aliasing low-pass, Hz (default 0: none).
    pub filter_hz: f64,
    /// The kind of that low-pass: `butterworth2` (default, what the controller assumes),
    /// `butterworth4`, `bessel4` or `moving_average`.
    pub filter_kind: FilterKind,
    /// Each sample's transport delay is the delay plus a uniform draw within ± this, ms, in whole
    /// control ticks (default 0; at most `delay_ms`). A reading never overtakes the one before
    /// it, so when samples are closer than the jitter the delivered delays lean late.
    pub delay_jitter_ms: f64,
    /// Range, N; 98 % of it counts as saturated (default 200, assumed).
    pub range_n: f64,
    /// Largest plausible reading before contact, N (default 0.32: four resolutions).
    pub zero_tolerance_n: f64,
    /// How long a load-cell fault must last before the press stops, ms (default 30).
    pub debounce_ms: f64,
    /// Check the cell for no contact, saturation, a bad zero and a lost force (default on).
    pub guard: bool,
    /// Injected faults.
    pub faults: Vec<FaultSpec>,
}

impl Default for SensorSection {
    fn default() -> Self {
        let p = PressConfig::<f64>::paper();
        Self {
            resolution_n: 0.08,
            noise_n: 0.02,
            bias_n: 0.3,
            rate_hz: 1000.0,
            delay_ms: 0.0,
            filter_hz: 0.0,
            filter_kind: FilterKind::Butterworth2,
            delay_jitter_ms: 0.0,
            range_n: p.sensor_range,
            zero_tolerance_n: p.zero_tolerance,
            debounce_ms: p.sensor_debounce * 1e3,
            guard: p.sensor_guard,
            faults: Vec::new(),
        }
    }
}

/// `[sensor]` in SI, validated.
#[derive(Debug, Clone, PartialEq)]
pub struct SensorSi {
    /// The cell and its driver.
    pub config: SensorConfig,
    /// Range, N.
    pub range: f64,
    /// Zero tolerance, N.
    pub zero_tolerance: f64,
    /// Debounce, s.
    pub debounce: f64,
    /// Whether the controller checks the cell.
    pub guard: bool,
}

impl SensorSection {
    /// The section in SI at control rate `control_hz` (the cell cannot sample faster, and its
    /// filter must cut below half of it).
    pub fn to_si(&self, control_hz: f64) -> Result<SensorSi, SimError> {
        let n = " N";
        let rate_hz = range("sensor.rate_hz", self.rate_hz, RATE_HZ, " Hz")?;
        rule(
            "sensor.rate_hz",
            rate_hz,
            rate_hz <= control_hz,
            "must not exceed controller.control_hz",
        )?;
        let delay = range("sensor.delay_ms", self.delay_ms, (0.0, 100.0), " ms")? * 1e-3;
        let filter_hz = range("sensor.filter_hz", self.filter_hz, (0.0, RATE_HZ.1), " Hz")?;
        rule(
            "sensor.filter_hz",
            filter_hz,
            filter_hz < 0.5 * control_hz,
            "the anti-aliasing cut-off must lie below half the control rate (0 for none)",
        )?;
        let faults = self
            .faults
            .iter()
            .map(|f| {
                Ok(SensorFault {
                    kind: f.kind,
                    at: range("sensor.faults.at_s", f.at_s, TIME_S, " s")?,
                    duration: range("sensor.faults.duration_s", f.duration_s, TIME_S, " s")?,
                    magnitude: range("sensor.faults.magnitude_n", f.magnitude_n, (-1e6, 1e6), n)?,
                })
            })
            .collect::<Result<Vec<_>, SimError>>()?;
        Ok(SensorSi {
            config: SensorConfig {
                resolution: range("sensor.resolution_n", self.resolution_n, (0.0, 100.0), n)?,
                noise: range("sensor.noise_n", self.noise_n, (0.0, 100.0), n)?,
                bias: range("sensor.bias_n", self.bias_n, (-1e4, 1e4), n)?,
                rate_hz,
                delay,
                filter_hz: Some(filter_hz).filter(|f| *f > 0.0),
                filter_kind: self.filter_kind,
                delay_jitter: {
                    let j = range(
                        "sensor.delay_jitter_ms",
                        self.delay_jitter_ms,
                        (0.0, 100.0),
                        " ms",
                    )?;
                    rule(
                        "sensor.delay_jitter_ms",
                        j,
                        j <= self.delay_ms,
                        "must not exceed sensor.delay_ms: a reading cannot arrive before it is taken",
                    )?;
                    j * 1e-3
                },
                faults,
            },
            range: range("sensor.range_n", self.range_n, FORCE_N, n)?,
            zero_tolerance: range("sensor.zero_tolerance_n", self.zero_tolerance_n, FORCE_N, n)?,
            debounce: range("sensor.debounce_ms", self.debounce_ms, (0.0, 1e4), " ms")? * 1e-3,
            guard: self.guard,
        })
    }
}
