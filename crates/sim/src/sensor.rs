//! The wrist load cell along the press axis (Sec. 3.1) as a signal chain: an anti-aliasing
//! low-pass, an ADC sampling at the cell's rate (0.08 N resolution, noise, bias), a transport
//! delay to the controller, injectable faults; and the driver's zero calibration before contact,
//! payload gravity calibration from static poses, and inertial compensation F_c = F_e − F_i
//! (Eq. 14).

use crate::anti_alias::AntiAlias;
use crate::config::{FaultKind, SensorConfig, SensorFault};
use std::collections::VecDeque;
use trowel_rng::{Draw, Rng};

/// The load cell and its driver (watchdog, zero offset).
#[derive(Debug, Clone)]
pub struct LoadCell {
    resolution: f64,
    noise: f64,
    bias: f64,
    period: f64,
    faults: Vec<SensorFault>,
    rng: Rng,
    /// The analog anti-aliasing filter in front of the ADC, discretised at the control period;
    /// it is put at rest on the first input, as a cell that carried its payload before it is read.
    filter: Option<(AntiAlias, bool)>,
    /// ADC samples (value, sample time, the tick it reaches the driver) on their way, one per
    /// sample.
    in_transit: VecDeque<(f64, f64, u64)>,
    delay_reads: usize,
    delay: f64,
    /// The jitter of each sample's delay, in whole reads either way, and in s.
    jitter_reads: i64,
    jitter: f64,
    /// Reads so far, and the tick the last delivered reading reached the driver.
    tick: u64,
    delivered: (f64, f64),
    last_delivery: u64,
    held: f64,
    last_sample_t: f64,
    zero: f64,
    zero_sum: f64,
    zero_count: u32,
}

impl LoadCell {
    /// A cell with `sensor`'s filter, rate, resolution, noise, bias, delay and faults, drawing
    /// its noise from `rng`, read every `dt` seconds (the control period).
    pub fn new(sensor: &SensorConfig, rng: Rng, dt: f64) -> Self {
        let delay_reads = (sensor.delay / dt).round() as usize;
        Self {
            resolution: sensor.resolution,
            noise: sensor.noise,
            bias: sensor.bias,
            period: 1.0 / sensor.rate_hz,
            faults: sensor.faults.clone(),
            rng,
            filter: sensor
                .filter_hz
                .map(|f| (AntiAlias::new(sensor.filter_kind, f, 1.0 / dt), false)),
            in_transit: VecDeque::with_capacity(delay_reads + 1),
            delay_reads,
            delay: delay_reads as f64 * dt,
            jitter_reads: (sensor.delay_jitter / dt).round() as i64,
            jitter: (sensor.delay_jitter / dt).round() * dt,
            tick: 0,
            delivered: (f64::NAN, f64::NEG_INFINITY),
            last_delivery: 0,
            held: f64::NAN,
            last_sample_t: f64::NEG_INFINITY,
            zero: 0.0,
            zero_sum: 0.0,
            zero_count: 0,
        }
    }

    /// The reading the driver has at time `t` of the force `f` (N, compression positive) on
    /// the cell: low-passed, sampled at the cell's rate and held in between, quantised, with
    /// noise and bias, delayed in transit, with faults. A dropout stops new samples; the
    /// driver's watchdog turns a reading older than three periods into NaN, which the
    /// controller treats as a fault. Called once per control tick.
    pub fn read(&mut self, t: f64, f: f64) -> f64 {
        let f = match &mut self.filter {
            Some((filter, started)) => {
                if !*started {
                    filter.settle(f);
                    *started = true;
                }
                filter.step(f)
            }
            None => f,
        };
        let mut drift = 0.0;
        let mut dropped = false;
        for fault in &self.faults {
            let active = fault.active_at(t);
            match fault.kind {
                FaultKind::Dropout if active => dropped = true,
                FaultKind::Drift if t >= fault.at => {
                    drift += fault.magnitude * (t - fault.at).min(fault.duration.max(0.0))
                }
                _ => {}
            }
        }
        if !dropped && t - self.last_sample_t >= self.period - 1e-12 {
            let raw = f + self.bias + drift + self.noise * self.rng.gauss();
            self.held = if self.resolution > 0.0 {
                (raw / self.resolution).round() * self.resolution
            } else {
                raw
            };
            self.last_sample_t = t;
            // Drawn only with a jitter, so a cell without one keeps its noise stream.
            let jitter = if self.jitter_reads > 0 {
                let j = self.jitter_reads as f64;
                self.rng.range(-j - 0.5, j + 0.5).round() as i64
            } else {
                0
            };
            // The sample sets off to the driver, arriving `delay` (± its jitter) from now, never
            // before the sample ahead of it; until it arrives the driver holds the last one.
            let due = (self.tick as i64 + self.delay_reads as i64 + jitter).max(self.tick as i64);
            let due = (due as u64).max(self.last_delivery);
            self.last_delivery = due;
            self.in_transit
                .push_back((self.held, self.last_sample_t, due));
        }
        while let Some(&(value, sampled_at, at)) = self.in_transit.front() {
            if at > self.tick {
                break;
            }
            self.delivered = (value, sampled_at);
            self.in_transit.pop_front();
        }
        self.tick += 1;
        let (held, sampled_at) = self.delivered;
        if t - self.delay - self.jitter - sampled_at > 3.0 * self.period + 1e-12 {
            return f64::NAN;
        }
        let mut out = held;
        for fault in &self.faults {
            let this_tick = t >= fault.at && t < fault.at + 1e-3 + 1e-12;
            let active = fault.active_at(t);
            match fault.kind {
                FaultKind::Spike if this_tick => out = fault.magnitude,
                FaultKind::Nan if this_tick => out = f64::NAN,
                // The driver's output, after its zero: what the controller is handed.
                FaultKind::Stuck if active => out = self.zero + fault.magnitude,
                FaultKind::Saturate if active => out = out.min(self.zero + fault.magnitude),
                FaultKind::Offset if active => out += fault.magnitude,
                _ => {}
            }
        }
        out
    }

    /// Adds one no-contact reading to the zero calibration.
    pub fn calibrate_zero(&mut self, reading: f64) {
        if reading.is_finite() {
            self.zero_sum += reading;
            self.zero_count += 1;
            self.zero = self.zero_sum / self.zero_count as f64;
        }
    }

    /// The compensated contact force F_c = reading − zero − m a (Eq. 14), with `payload_mass`
    /// (kg) below the cell accelerating at `accel` (m/s²) along the press axis.
    pub fn contact_force(&self, reading: f64, payload_mass: f64, accel: f64) -> f64 {
        reading - self.zero - payload_mass * accel
    }
}

/// Payload calibration from static poses, as integrators do for wrist sensors: readings
/// r_i = −m g_i + c at poses where gravity has component g_i (m/s²) along the cell axis; returns
/// (m, c) by least squares. Needs two poses with different g_i.
pub fn calibrate_payload(poses: &[(f64, f64)]) -> Option<(f64, f64)> {
    let n = poses.len() as f64;
    if poses.len() < 2 {
        return None;
    }
    let (sg, sr) = poses
        .iter()
        .fold((0.0, 0.0), |(a, b), (g, r)| (a + g, b + r));
    let (mg, mr) = (sg / n, sr / n);
    let (sgg, sgr) = poses.iter().fold((0.0, 0.0), |(a, b), (g, r)| {
        (a + (g - mg).powi(2), b + (g - mg) * (r - mr))
    });
    if sgg <= 1e-12 {
        return None;
    }
    let slope = sgr / sgg;
    Some((-slope, mr - slope * mg))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper() -> SensorConfig {
        crate::scenario::Scenario::default()
            .to_si()
            .unwrap()
            .sensor()
            .clone()
    }

    fn quiet(s: SensorConfig) -> LoadCell {
        LoadCell::new(
            &SensorConfig {
                noise: 0.0,
                bias: 0.0,
                ..s
            },
            trowel_rng::seeded(1),
            1e-3,
        )
    }

    #[test]
    fn the_delay_is_a_shift_by_whole_ticks() {
        // The filter itself is tested with trowel_fpc::filter; here the transport delay.
        let mut cell = quiet(SensorConfig {
            delay: 2e-3,
            resolution: 0.0,
            ..paper()
        });
        let reads: Vec<f64> = (0..5)
            .map(|k| cell.read(k as f64 * 1e-3, k as f64))
            .collect();
        assert!(
            reads[0].is_nan() && reads[1].is_nan(),
            "nothing has arrived yet"
        );
        assert_eq!(&reads[2..], &[0.0, 1.0, 2.0], "two ticks late");
    }

    #[test]
    fn a_jittered_delay_stays_within_its_bounds_and_never_reorders() {
        // 3 ms ± 2 ms on a ramp read each tick: every reading is a sample from 1 to 5 ticks
        // before, the readings never go back (no reordering), and every lag in between occurs.
        let mut cell = quiet(SensorConfig {
            delay: 3e-3,
            delay_jitter: 2e-3,
            resolution: 0.0,
            ..paper()
        });
        let mut last = f64::NEG_INFINITY;
        let mut lags = std::collections::BTreeSet::new();
        for k in 0..2000 {
            let r = cell.read(k as f64 * 1e-3, k as f64);
            if r.is_nan() {
                assert!(k < 5, "tick {k}");
                continue;
            }
            let lag = k as f64 - r;
            assert!(
                (0.0..=5.0).contains(&lag) && r >= last,
                "tick {k}: {r} after {last}"
            );
            last = r;
            lags.insert(lag as u32);
        }
        // Every lag the jitter allows occurs, and no other.
        assert_eq!(lags.into_iter().collect::<Vec<_>>(), vec![1, 2, 3, 4, 5]);
        // A 100 Hz cell's samples are 10 ticks apart, so none holds another back: the delay
        // each one arrives with is uniform on 1-5 ticks, 1/5 each (within 4 σ of 2000 draws).
        let mut cell = quiet(SensorConfig {
            rate_hz: 100.0,
            delay: 3e-3,
            delay_jitter: 2e-3,
            resolution: 0.0,
            ..paper()
        });
        let (mut counts, mut last) = ([0usize; 6], f64::NAN);
        let samples = 2000;
        for k in 0..samples * 10 {
            let r = cell.read(k as f64 * 1e-3, k as f64);
            if r.is_finite() && r != last {
                counts[k - r as usize] += 1;
                last = r;
            }
        }
        let sigma = (samples as f64 * 0.2 * 0.8).sqrt();
        for lag in 1..=5 {
            let expected = samples as f64 / 5.0;
            assert!(
                (counts[lag] as f64 - expected).abs() < 4.0 * sigma,
                "{counts:?}"
            );
        }
    }

    #[test]
    fn readings_are_quantised_to_the_resolution() {
        let mut cell = quiet(paper());
        assert_eq!(cell.read(0.0, 1.23), 0.08 * 15.0);
        assert!((cell.read(0.001, 8.0) - 8.0).abs() < 1e-12);
    }

    #[test]
    fn a_100_hz_cell_holds_between_samples_and_the_watchdog_catches_a_dropout() {
        let mut cell = quiet(SensorConfig {
            rate_hz: 100.0,
            resolution: 0.0,
            ..paper()
        });
        assert_eq!(cell.read(0.0, 1.0), 1.0);
        assert_eq!(
            cell.read(0.005, 2.0),
            1.0,
            "held until the next 10 ms sample"
        );
        assert_eq!(cell.read(0.010, 3.0), 3.0);
        let dropout = SensorFault {
            kind: FaultKind::Dropout,
            at: 0.1,
            duration: 0.1,
            magnitude: 0.0,
        };
        let mut cell = quiet(SensorConfig {
            faults: vec![dropout],
            resolution: 0.0,
            ..paper()
        });
        assert_eq!(cell.read(0.099, 1.0), 1.0);
        assert!(
            cell.read(0.102, 1.0).is_finite(),
            "stale but within three periods"
        );
        assert!(
            cell.read(0.104, 1.0).is_nan(),
            "older than three periods: the watchdog reports it"
        );
    }

    #[test]
    fn zero_calibration_and_inertial_compensation_recover_the_contact_force() {
        let mut cell = LoadCell::new(
            &SensorConfig {
                noise: 0.0,
                resolution: 0.0,
                bias: 0.7,
                ..paper()
            },
            trowel_rng::seeded(2),
            1e-3,
        );
        let m = 0.56;
        for k in 0..10 {
            let r = cell.read(k as f64 * 1e-3, -m * 9.81);
            cell.calibrate_zero(r);
        }
        // In contact, accelerating at 0.05 m/s²: F_cell = F + m (a − g) (Eq. 14).
        let r = cell.read(0.02, 5.0 + m * (0.05 - 9.81));
        assert!((cell.contact_force(r, m, 0.05) - 5.0).abs() < 1e-12);
    }

    #[test]
    fn payload_calibration_recovers_mass_and_bias() {
        let (m, c) = (0.5634, 0.21);
        let poses: Vec<(f64, f64)> = [-9.81, -7.0, 0.0, 4.0, 9.81]
            .iter()
            .map(|&g| (g, -m * g + c))
            .collect();
        let (mf, cf) = calibrate_payload(&poses).unwrap();
        assert!((mf - m).abs() < 1e-12 && (cf - c).abs() < 1e-12);
        assert!(
            calibrate_payload(&[(9.81, 1.0), (9.81, 1.1)]).is_none(),
            "one orientation cannot separate mass from bias"
        );
    }
}
