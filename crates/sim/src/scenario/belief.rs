//! `[controller] sensor_*`: what the controller is told about its load cell, apart from what the
//! cell is (`[sensor]`). Each value defaults to the cell's own, so a scenario that names none
//! tells the controller the truth; a datasheet's tolerance is set by naming it.

use super::check::{range, rule};
use super::controller::ControllerSection;
use super::sensor::SensorSi;
use crate::config::SensorBelief;
use crate::plausible::RATE_HZ;
use crate::SimError;

impl ControllerSection {
    /// The controller's belief about the cell `sensor`, validated like the cell's own keys.
    pub fn belief(&self, sensor: &SensorSi, control_hz: f64) -> Result<SensorBelief, SimError> {
        let truth = &sensor.config;
        let delay = match self.sensor_delay_ms {
            Some(ms) => range("controller.sensor_delay_ms", ms, (0.0, 100.0), " ms")? * 1e-3,
            None => truth.delay,
        };
        let rate_hz = match self.sensor_rate_hz {
            Some(hz) => {
                let hz = range("controller.sensor_rate_hz", hz, RATE_HZ, " Hz")?;
                rule(
                    "controller.sensor_rate_hz",
                    hz,
                    hz <= control_hz,
                    "must not exceed controller.control_hz",
                )?;
                hz
            }
            None => truth.rate_hz,
        };
        let filter_hz = match self.sensor_filter_hz {
            Some(hz) => {
                let hz = range("controller.sensor_filter_hz", hz, (0.0, RATE_HZ.1), " Hz")?;
                rule(
                    "controller.sensor_filter_hz",
                    hz,
                    hz < 0.5 * control_hz,
                    "the believed cut-off must lie below half the control rate (0 for none)",
                )?;
                Some(hz).filter(|f| *f > 0.0)
            }
            None => truth.filter_hz,
        };
        let noise = match self.sensor_noise_n {
            Some(n) => range("controller.sensor_noise_n", n, (0.0, 100.0), " N")?,
            None => truth.effective_noise(),
        };
        Ok(SensorBelief {
            delay,
            filter_hz,
            rate_hz,
            noise,
        })
    }
}
