//! The entry points that fill configurations with the paper's settings and validate them.

use crate::convert::{adaptive_to_c, config_from_c, config_to_c};
use crate::errors::{bare, from_param, from_profile, TrowelError, TrowelStatus};
use crate::pointers::{finish, read, write};
use crate::storage::{store, TrowelParams};
use crate::types::{
    TrowelAdaptiveConfig, TrowelLimits, TrowelMortar, TrowelPressConfig, TrowelTravel,
};
use trowel_fpc::{AdaptiveConfig, PressConfig, PressParams};
use trowel_mortar::Identified;
use trowel_profile::{PressLimits, Travel};

#[cfg(feature = "no-panic")]
use no_panic::no_panic;

/// Writes the paper's simulation settings (Sec. 3.4.2: F_d 8 N, v0 1 mm/s, v_min 0.2 mm/s,
/// v_max 8 mm/s, A_m 100 mm/s², A_r 80 mm/s², k_f 1 N, activation 0.5 N, δt 1 ms) to `out`.
///
/// # Safety
/// `out` is NULL or valid for writes and aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_press_config_paper(out: *mut TrowelPressConfig) -> TrowelStatus {
    // SAFETY: forwarded contract.
    unsafe { write(out, config_to_c(&PressConfig::paper())) }
}

/// Writes the paper's experiment settings (Sec. 3.5: A_m 20 mm/s², A_r 10 mm/s², k_f 2 N) to
/// `out`.
///
/// # Safety
/// `out` is NULL or valid for writes and aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_press_config_paper_experiment(
    out: *mut TrowelPressConfig,
) -> TrowelStatus {
    // SAFETY: forwarded contract.
    unsafe { write(out, config_to_c(&PressConfig::paper_experiment())) }
}

/// Writes the paper's identified mortar, Eq. (28): a = 3.05e5 N·s/m², b = 3.25e3 N/m.
///
/// # Safety
/// `out` is NULL or valid for writes and aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_mortar_paper(out: *mut TrowelMortar) -> TrowelStatus {
    let m = Identified::<f64>::PAPER;
    // SAFETY: forwarded contract.
    unsafe { write(out, TrowelMortar { a: m.a(), b: m.b() }) }
}

/// Writes the paper's profile limits (Sec. 3.4.2: v0 1 mm/s, v_min 0.2 mm/s, v_max 8 mm/s,
/// A_m 100 mm/s²) to `out`.
///
/// # Safety
/// `out` is NULL or valid for writes and aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_limits_paper(out: *mut TrowelLimits) -> TrowelStatus {
    let l = PressLimits::<f64>::paper();
    // SAFETY: forwarded contract.
    unsafe {
        write(
            out,
            TrowelLimits {
                v0: l.v0,
                v_min: l.v_min,
                v_max: l.v_max,
                a_m: l.a_m,
            },
        )
    }
}

/// The travel from first contact with `thickness` m of mortar down to a joint `gap` m:
/// distance = thickness − gap. Fails unless thickness > 0 and 0 <= gap < thickness.
///
/// # Safety
/// `out` and `err` are NULL or valid for writes and aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_travel_from_contact(
    thickness: f64,
    gap: f64,
    out: *mut TrowelTravel,
    err: *mut TrowelError,
) -> TrowelStatus {
    let r = Travel::from_contact(thickness, gap)
        .map_err(from_profile)
        .and_then(|t| {
            let t = TrowelTravel {
                p_start: t.p_start,
                distance: t.distance,
                f_start: t.f_start,
            };
            // SAFETY: forwarded contract.
            match unsafe { write(out, t) } {
                TrowelStatus::Ok => Ok(()),
                s => Err(bare(s)),
            }
        });
    // SAFETY: forwarded contract.
    unsafe { finish(err, r) }
}

/// Validates `cfg` once (positive speeds, accelerations, forces and period; v_creep <= v_min <
/// v_max; v0 <= v_max; A_r <= A_m; f_activation < F_d < f_abort; v_creep <= A_m δt) into the
/// opaque `out`. On failure `err` (if not NULL) names the field and its value.
///
/// # Safety
/// `cfg` is NULL or valid for reads; `out` and `err` are NULL or valid for writes; all aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_params_new(
    cfg: *const TrowelPressConfig,
    out: *mut TrowelParams,
    err: *mut TrowelError,
) -> TrowelStatus {
    // SAFETY: forwarded contract for every pointer.
    let r = unsafe { read(cfg) }.map_err(bare).and_then(|c| {
        let p = PressParams::new(config_from_c(&c)).map_err(from_param)?;
        match unsafe { store(out, p) } {
            TrowelStatus::Ok => Ok(()),
            s => Err(bare(s)),
        }
    });
    // SAFETY: forwarded contract.
    unsafe { finish(err, r) }
}

/// Writes the adaptive strategy's defaults for a load cell read every control period `dt` (s)
/// with no filter or delay to `out`.
///
/// # Safety
/// `out` is NULL or valid for writes and aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_adaptive_config_for_period(
    dt: f64,
    out: *mut TrowelAdaptiveConfig,
) -> TrowelStatus {
    let v = adaptive_to_c(&AdaptiveConfig::for_period(dt));
    // SAFETY: forwarded contract.
    unsafe { write(out, v) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::storage::TROWEL_PARAMS_WORDS;

    fn field_name(e: &TrowelError) -> String {
        e.field
            .iter()
            .take_while(|&&c| c != 0)
            .map(|&c| c as u8 as char)
            .collect()
    }

    #[test]
    fn a_bad_config_names_its_field_and_value() {
        let mut cfg = unsafe { core::mem::zeroed::<TrowelPressConfig>() };
        unsafe { trowel_press_config_paper(&mut cfg) };
        cfg.a_r = 0.2; // above A_m = 0.1
        let mut params = TrowelParams {
            opaque: [0; TROWEL_PARAMS_WORDS],
        };
        let mut err = bare(TrowelStatus::Ok);
        let s = unsafe { trowel_params_new(&cfg, &mut params, &mut err) };
        assert_eq!(s, TrowelStatus::MustBeBelow);
        assert_eq!(err.status, s);
        assert_eq!(field_name(&err), "a_r < a_m");
        assert_eq!((err.value, err.limit), (0.2, 0.1));
    }
}
