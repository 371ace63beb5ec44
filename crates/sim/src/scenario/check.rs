//! The two checks every section applies: a value inside its plausible range, and a rule
//! between values. Errors name the key as a scenario file writes it (`sensor.rate_hz`).

use crate::SimError;

/// `value` if it is finite and in [low, high], else the key's plausible range as the error.
pub(crate) fn range(
    field: &'static str,
    value: f64,
    (low, high): (f64, f64),
    unit: &'static str,
) -> Result<f64, SimError> {
    if value.is_finite() && value >= low && value <= high {
        Ok(value)
    } else {
        Err(SimError::Implausible {
            field,
            value,
            low,
            high,
            unit,
        })
    }
}

/// Ok when `ok`, else the rule `why` that `field` = `value` breaks.
pub(crate) fn rule(
    field: &'static str,
    value: f64,
    ok: bool,
    why: &'static str,
) -> Result<(), SimError> {
    if ok {
        Ok(())
    } else {
        Err(SimError::Scenario { field, value, why })
    }
}

/// mm (and mm/s, mm/s²) per m.
pub(crate) const MM: f64 = 1e-3;
/// N/mm per N/m.
pub(crate) const PER_MM: f64 = 1e3;
/// N·s/mm² per N·s/m².
pub(crate) const PER_MM2: f64 = 1e6;
