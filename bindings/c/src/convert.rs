//! Conversions between the C structs and the core's types: inputs into validated core values
//! (their errors as `TrowelError`), results into C structs (NaN where a value does not apply).

use crate::errors::{from_model, from_profile, TrowelError};
use crate::types::{
    TrowelAdaptiveConfig, TrowelFault, TrowelLimits, TrowelMortar, TrowelOutput, TrowelPressConfig,
    TrowelReach, TrowelStage, TrowelTravel, TrowelVerdict,
};
use trowel_fpc::{AdaptiveConfig, Case, Fault, Output, PressConfig, Signal, Stage, Unreachable};
use trowel_mortar::Identified;
use trowel_profile::{PressLimits, Travel};

/// The core's press configuration from C's, field for field (`PressParams::new` validates it).
pub(crate) fn config_from_c(c: &TrowelPressConfig) -> PressConfig<f64> {
    PressConfig {
        x_d: c.x_d,
        f_d: c.f_d,
        v0: c.v0,
        v_min: c.v_min,
        v_max: c.v_max,
        a_m: c.a_m,
        a_r: c.a_r,
        k_f: c.k_f,
        f_activation: c.f_activation,
        v_creep: c.v_creep,
        f_abort: c.f_abort,
        dt: c.dt,
        overshoot_guard: c.overshoot_guard,
        x_start: c.x_start,
        x_contact: c.x_contact,
        contact_margin: c.contact_margin,
        tracking_tolerance: c.tracking_tolerance,
        tracking_guard: c.tracking_guard,
        sensor_range: c.sensor_range,
        f_zero: c.f_zero,
        zero_tolerance: c.zero_tolerance,
        sensor_debounce: c.sensor_debounce,
        sensor_guard: c.sensor_guard,
    }
}

/// C's press configuration from the core's, field for field.
pub(crate) fn config_to_c(c: &PressConfig<f64>) -> TrowelPressConfig {
    TrowelPressConfig {
        x_d: c.x_d,
        f_d: c.f_d,
        v0: c.v0,
        v_min: c.v_min,
        v_max: c.v_max,
        a_m: c.a_m,
        a_r: c.a_r,
        k_f: c.k_f,
        f_activation: c.f_activation,
        v_creep: c.v_creep,
        f_abort: c.f_abort,
        dt: c.dt,
        overshoot_guard: c.overshoot_guard,
        x_start: c.x_start,
        x_contact: c.x_contact,
        contact_margin: c.contact_margin,
        tracking_tolerance: c.tracking_tolerance,
        tracking_guard: c.tracking_guard,
        sensor_range: c.sensor_range,
        f_zero: c.f_zero,
        zero_tolerance: c.zero_tolerance,
        sensor_debounce: c.sensor_debounce,
        sensor_guard: c.sensor_guard,
    }
}

/// The core's adaptive configuration from C's, field for field.
pub(crate) fn adaptive_from_c(c: &TrowelAdaptiveConfig) -> AdaptiveConfig<f64> {
    AdaptiveConfig {
        memory: c.memory,
        prior_spread: c.prior_spread,
        bound: c.bound,
        relaxation_time: c.relaxation_time,
        relaxation_equilibrium: c.relaxation_equilibrium,
        k_f: c.k_f,
        noise: c.noise,
        outlier_gate: c.outlier_gate,
        min_excitation: c.min_excitation,
        sensor_delay: c.sensor_delay,
        sensor_filter_hz: c.sensor_filter_hz,
        sensor_rate_hz: c.sensor_rate_hz,
        settle: c.settle,
        debounce: c.debounce,
        stiffening: c.stiffening,
        stiffening_spread: c.stiffening_spread,
        stiffening_exponent: c.stiffening_exponent,
        stiffening_origin: c.stiffening_origin,
        stiffening_correlation: c.stiffening_correlation,
    }
}

/// C's adaptive configuration from the core's, field for field.
pub(crate) fn adaptive_to_c(c: &AdaptiveConfig<f64>) -> TrowelAdaptiveConfig {
    TrowelAdaptiveConfig {
        memory: c.memory,
        prior_spread: c.prior_spread,
        bound: c.bound,
        relaxation_time: c.relaxation_time,
        relaxation_equilibrium: c.relaxation_equilibrium,
        k_f: c.k_f,
        noise: c.noise,
        outlier_gate: c.outlier_gate,
        min_excitation: c.min_excitation,
        sensor_delay: c.sensor_delay,
        sensor_filter_hz: c.sensor_filter_hz,
        sensor_rate_hz: c.sensor_rate_hz,
        settle: c.settle,
        debounce: c.debounce,
        stiffening: c.stiffening,
        stiffening_spread: c.stiffening_spread,
        stiffening_exponent: c.stiffening_exponent,
        stiffening_origin: c.stiffening_origin,
        stiffening_correlation: c.stiffening_correlation,
    }
}

/// The identified mortar model, validated.
pub(crate) fn mortar_from_c(m: &TrowelMortar) -> Result<Identified<f64>, TrowelError> {
    Identified::new(m.a, m.b).map_err(from_model)
}

/// The profile limits, validated.
pub(crate) fn limits_from_c(l: &TrowelLimits) -> Result<PressLimits<f64>, TrowelError> {
    PressLimits::new(l.v0, l.v_min, l.v_max, l.a_m).map_err(from_profile)
}

/// The travel of a press from mid-press, validated.
pub(crate) fn travel_from_c(t: &TrowelTravel) -> Result<Travel<f64>, TrowelError> {
    Travel::mid_press(t.p_start, t.distance, t.f_start).map_err(from_profile)
}

/// C's stage of the core's.
pub(crate) fn stage_to_c(s: Stage) -> TrowelStage {
    match s {
        Stage::Approach => TrowelStage::Approach,
        Stage::Playback => TrowelStage::Playback,
        Stage::Regulating(Case::Case1) => TrowelStage::Case1,
        Stage::Regulating(Case::Case2) => TrowelStage::Case2,
        Stage::Done => TrowelStage::Done,
        Stage::SafeStop => TrowelStage::SafeStop,
    }
}

/// C's verdict of the core's: the range, NaN when F_d was in reach.
pub(crate) fn verdict_to_c(v: Option<Unreachable<f64>>) -> TrowelVerdict {
    TrowelVerdict {
        unreachable: v.is_some(),
        low: v.map_or(f64::NAN, |u| u.low),
        high: v.map_or(f64::NAN, |u| u.high),
    }
}

/// C's tick output of the core's: the fault as its kind and two numbers, NaN for what does
/// not apply.
pub(crate) fn output_to_c(o: &Output<f64>) -> TrowelOutput {
    let (fault, fault_value, fault_limit) = match o.fault {
        None => (TrowelFault::None, f64::NAN, f64::NAN),
        Some(Fault::NonFinite(Signal::Position)) => (TrowelFault::NonFiniteX, f64::NAN, f64::NAN),
        Some(Fault::NonFinite(Signal::Force)) => (TrowelFault::NonFiniteForce, f64::NAN, f64::NAN),
        Some(Fault::BadDt(dt)) => (TrowelFault::BadDt, dt, f64::NAN),
        Some(Fault::OverForce { force, limit }) => (TrowelFault::OverForce, force, limit),
        Some(Fault::TrackingError { measured, expected }) => {
            (TrowelFault::TrackingError, measured, expected)
        }
        Some(Fault::NoContact { depth }) => (TrowelFault::NoContact, depth, f64::NAN),
        Some(Fault::SensorSaturated { force, limit }) => {
            (TrowelFault::SensorSaturated, force, limit)
        }
        Some(Fault::BadZero { force, zero }) => (TrowelFault::BadZero, force, zero),
        Some(Fault::ForceLost { force, peak }) => (TrowelFault::ForceLost, force, peak),
    };
    TrowelOutput {
        x_ref: o.command.x_ref,
        v_ref: o.command.v_ref,
        a_ref: o.command.a_ref,
        stage: stage_to_c(o.stage),
        f_hat: o.f_hat.unwrap_or(f64::NAN),
        x_b: o.x_b.unwrap_or(f64::NAN),
        delta_x: o.delta_x,
        fault,
        fault_value,
        fault_limit,
        unreachable: o.unreachable.is_some(),
        unreachable_low: o.unreachable.map_or(f64::NAN, |u| u.low),
        unreachable_high: o.unreachable.map_or(f64::NAN, |u| u.high),
    }
}

/// C's reachable range of the core's.
pub(crate) fn reach_to_c(r: &trowel_profile::Reach<f64>) -> TrowelReach {
    TrowelReach {
        low: r.low,
        high: r.high,
        v_s_low: r.v_s_low,
        v_s_high: r.v_s_high,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fault_and_stage_numbers_are_the_cores() {
        // C sees `TrowelFault` and `TrowelStage`; the firmware's report and the Rust reference
        // of the C test print `Fault::code` and `Stage::code`: the same numbers.
        let faults = [
            Fault::NonFinite(Signal::Position),
            Fault::NonFinite(Signal::Force),
            Fault::BadDt(0.0),
            Fault::OverForce {
                force: 0.0,
                limit: 0.0,
            },
            Fault::TrackingError {
                measured: 0.0,
                expected: 0.0,
            },
            Fault::NoContact { depth: 0.0 },
            Fault::SensorSaturated {
                force: 0.0,
                limit: 0.0,
            },
            Fault::BadZero {
                force: 0.0,
                zero: 0.0,
            },
            Fault::ForceLost {
                force: 0.0,
                peak: 0.0,
            },
        ];
        for f in faults {
            let o = Output {
                command: Default::default(),
                stage: Stage::SafeStop,
                f_hat: None,
                x_b: None,
                delta_x: 0.0,
                fault: Some(f),
                unreachable: None,
            };
            assert_eq!(output_to_c(&o).fault as u8, f.code(), "{f:?}");
        }
        for stage in Stage::ALL {
            assert_eq!(stage_to_c(stage) as u8, stage.code(), "{stage:?}");
        }
    }
}
