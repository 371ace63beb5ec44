//! The entry points that build a controller of each strategy, give its initial state and step it.

use crate::convert::{adaptive_from_c, mortar_from_c, output_to_c, verdict_to_c};
use crate::errors::{bare, from_param, TrowelError, TrowelStatus};
use crate::pointers::{finish, read, write};
use crate::storage::{load, load_mut, store, TrowelController, TrowelParams, TrowelState};
use crate::strategy::Controller;
use crate::types::{
    TrowelAdaptiveConfig, TrowelMeasurement, TrowelMortar, TrowelOutput, TrowelVerdict,
};
use trowel_fpc::{
    Adaptive, ConstantVelocity, Feedback, FeedforwardPlayback, Measurement, PressStrategy,
};

#[cfg(feature = "no-panic")]
use no_panic::no_panic;

/// Stores `c` in the opaque `out`, or reports why it cannot.
///
/// # Safety
/// `out` and `err` are NULL or valid for writes and aligned.
unsafe fn store_controller(
    r: Result<Controller, TrowelError>,
    out: *mut TrowelController,
    err: *mut TrowelError,
) -> TrowelStatus {
    let r = r.and_then(|c| match unsafe { store(out, c) } {
        TrowelStatus::Ok => Ok(()),
        s => Err(bare(s)),
    });
    // SAFETY: forwarded contract.
    unsafe { finish(err, r) }
}

/// The adaptive controller: the regulator of Table 1 on an online estimate of the mortar under
/// this brick, started from `mortar` (the identified prior) and told of its load cell by
/// `cfg`. Its state ([`trowel_controller_initial_state`]) carries the estimator.
///
/// # Safety
/// `params`, `mortar` and `cfg` are NULL or valid for reads; `out` and `err` NULL or valid for
/// writes; all aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_controller_adaptive(
    params: *const TrowelParams,
    mortar: *const TrowelMortar,
    cfg: *const TrowelAdaptiveConfig,
    out: *mut TrowelController,
    err: *mut TrowelError,
) -> TrowelStatus {
    // SAFETY: forwarded contract for every pointer.
    let r = unsafe { load(params) }.map_err(bare).and_then(|p| {
        let m = mortar_from_c(&unsafe { read(mortar) }.map_err(bare)?)?;
        let c = adaptive_from_c(&unsafe { read(cfg) }.map_err(bare)?);
        Adaptive::new(*p, m, c)
            .map(Controller::Adaptive)
            .map_err(from_param)
    });
    // SAFETY: forwarded contract.
    unsafe { store_controller(r, out, err) }
}

/// The force-position feedback controller (Sec. 2.3, Table 1, Eq. 13-22): approach at v0;
/// above the activation force, every tick estimates F_hat (Eq. 18) over Case 1 (cruise, brake
/// at A_r) or Case 2 (brake at A_0, Eq. 21) and regulates with the tanh law.
///
/// # Safety
/// `params` and `mortar` are NULL or valid for reads; `out` and `err` NULL or valid for writes;
/// all aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_controller_feedback(
    params: *const TrowelParams,
    mortar: *const TrowelMortar,
    out: *mut TrowelController,
    err: *mut TrowelError,
) -> TrowelStatus {
    // SAFETY: forwarded contract for every pointer.
    let r = unsafe { load(params) }.map_err(bare).and_then(|p| {
        let m = mortar_from_c(&unsafe { read(mortar) }.map_err(bare)?)?;
        Ok(Controller::Feedback(Feedback::new(*p, m)))
    });
    // SAFETY: forwarded contract.
    unsafe { store_controller(r, out, err) }
}

/// Feedforward playback (Sec. 2.2, Eq. 11-12): approaches at v0 to the nominal contact point
/// x_0 = x_d − (thickness − gap), then plays the trapezoid solved for F_d over `mortar`.
/// Fails with the reachable range (`TROWEL_STATUS_UNREACHABLE`) when F_d is outside it.
///
/// # Safety
/// `params` and `mortar` are NULL or valid for reads; `out` and `err` NULL or valid for writes;
/// all aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_controller_feedforward(
    params: *const TrowelParams,
    mortar: *const TrowelMortar,
    thickness: f64,
    gap: f64,
    out: *mut TrowelController,
    err: *mut TrowelError,
) -> TrowelStatus {
    // SAFETY: forwarded contract for every pointer.
    let r = unsafe { load(params) }.map_err(bare).and_then(|p| {
        let m = mortar_from_c(&unsafe { read(mortar) }.map_err(bare)?)?;
        FeedforwardPlayback::new(*p, &m, thickness, gap)
            .map(Controller::Feedforward)
            .map_err(from_param)
    });
    // SAFETY: forwarded contract.
    unsafe { store_controller(r, out, err) }
}

/// Constant-velocity pressing at `v_press` m/s in (0, v_max] (the paper's 1 mm/s baseline),
/// braking at the last moment at A_0 = −v²/(2Δx), Eq. (21), to stop at x_d.
///
/// # Safety
/// `params` is NULL or valid for reads; `out` and `err` NULL or valid for writes; all aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_controller_constant(
    params: *const TrowelParams,
    v_press: f64,
    out: *mut TrowelController,
    err: *mut TrowelError,
) -> TrowelStatus {
    // SAFETY: forwarded contract for every pointer.
    let r = unsafe { load(params) }.map_err(bare).and_then(|p| {
        ConstantVelocity::new(*p, v_press)
            .map(Controller::Constant)
            .map_err(from_param)
    });
    // SAFETY: forwarded contract.
    unsafe { store_controller(r, out, err) }
}

/// Writes the state before the first tick (at rest, nothing commanded, not in contact) to
/// `out`: the state of the strategy `ctrl` was built as.
///
/// # Safety
/// `ctrl` is NULL or valid for reads; `out` NULL or valid for writes; both aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_controller_initial_state(
    ctrl: *const TrowelController,
    out: *mut TrowelState,
) -> TrowelStatus {
    // SAFETY: forwarded contract for both pointers.
    match unsafe { load(ctrl) } {
        Ok(c) => unsafe { store(out, c.initial_state()) },
        Err(s) => s,
    }
}

/// One control tick, O(1), no allocation, no panic: reads `m` (Eq. 14), advances `state` and
/// writes the reshaped reference x̃, v_r, A_n (Eq. 15, 16, 22) with F_hat (Eq. 18) and x_b
/// (Eq. 20) to `out`. NaN or infinite readings, a bad δt or an over-force are not errors: the
/// press brakes to a safe stop and `out->fault` says why.
///
/// # Safety
/// `ctrl` and `m` are NULL or valid for reads, `state` NULL or valid for reads and writes,
/// `out` NULL or valid for writes; all aligned, `state` not aliased during the call.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_controller_step(
    ctrl: *const TrowelController,
    state: *mut TrowelState,
    m: *const TrowelMeasurement,
    out: *mut TrowelOutput,
) -> TrowelStatus {
    if out.is_null() {
        return TrowelStatus::NullArgument;
    }
    // SAFETY: forwarded contract for every pointer.
    let (c, s, m) = match unsafe { (load(ctrl), load_mut(state), read(m)) } {
        (Ok(c), Ok(s), Ok(m)) => (c, s, m),
        (Err(e), _, _) | (_, Err(e), _) | (_, _, Err(e)) => return e,
    };
    let o = c.try_step(
        s,
        &Measurement {
            x: m.x,
            f_c: m.f_c,
            dt: m.dt,
        },
    );
    match o {
        // SAFETY: non-null (checked), valid and aligned (caller).
        Some(o) => unsafe { write(out, output_to_c(&o)) },
        None => TrowelStatus::Uninitialized,
    }
}

/// Whether F_d was out of reach (Eq. 7, 10), asked after the press, outside the control loop:
/// the adaptive strategy judges again by the law its press identified, once it landed; every
/// other strategy gives its activation report. Writes the verdict to `out`.
///
/// # Safety
/// `ctrl` and `state` are NULL or valid for reads, `out` NULL or valid for writes; all aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_controller_verdict(
    ctrl: *const TrowelController,
    state: *const TrowelState,
    out: *mut TrowelVerdict,
) -> TrowelStatus {
    if out.is_null() {
        return TrowelStatus::NullArgument;
    }
    // SAFETY: forwarded contract for both pointers.
    let (c, s) = match unsafe { (load(ctrl), load(state)) } {
        (Ok(c), Ok(s)) => (c, s),
        (Err(e), _) | (_, Err(e)) => return e,
    };
    match c.try_verdict(s) {
        // SAFETY: non-null (checked), valid and aligned (caller).
        Some(v) => unsafe { write(out, verdict_to_c(v)) },
        None => TrowelStatus::Uninitialized,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::api::config::{
        trowel_adaptive_config_for_period, trowel_mortar_paper, trowel_params_new,
        trowel_press_config_paper,
    };
    use crate::storage::{TROWEL_CONTROLLER_WORDS, TROWEL_PARAMS_WORDS, TROWEL_STATE_WORDS};
    use crate::types::TrowelPressConfig;
    use core::ptr::{null, null_mut};

    /// The paper's settings aiming at `f_d` (N), through the ABI: the configuration, the
    /// paper's mortar, a feedback and an adaptive controller, and a feedback state.
    struct Cell {
        cfg: TrowelPressConfig,
        mortar: TrowelMortar,
        fb: TrowelController,
        ad: TrowelController,
        state: TrowelState,
    }

    fn cell(f_d: f64) -> Cell {
        let mut c = Cell {
            cfg: unsafe { core::mem::zeroed::<TrowelPressConfig>() },
            mortar: unsafe { core::mem::zeroed::<TrowelMortar>() },
            fb: TrowelController {
                opaque: [0; TROWEL_CONTROLLER_WORDS],
            },
            ad: TrowelController {
                opaque: [0; TROWEL_CONTROLLER_WORDS],
            },
            state: TrowelState {
                opaque: [0; TROWEL_STATE_WORDS],
            },
        };
        let mut params = TrowelParams {
            opaque: [0; TROWEL_PARAMS_WORDS],
        };
        let mut adaptive = unsafe { core::mem::zeroed::<TrowelAdaptiveConfig>() };
        unsafe {
            trowel_press_config_paper(&mut c.cfg);
            c.cfg.f_d = f_d;
            trowel_mortar_paper(&mut c.mortar);
            trowel_adaptive_config_for_period(c.cfg.dt, &mut adaptive);
            assert_eq!(
                trowel_params_new(&c.cfg, &mut params, null_mut()),
                TrowelStatus::Ok
            );
            assert_eq!(
                trowel_controller_feedback(&params, &c.mortar, &mut c.fb, null_mut()),
                TrowelStatus::Ok
            );
            assert_eq!(
                trowel_controller_adaptive(&params, &c.mortar, &adaptive, &mut c.ad, null_mut()),
                TrowelStatus::Ok
            );
            assert_eq!(
                trowel_controller_initial_state(&c.fb, &mut c.state),
                TrowelStatus::Ok
            );
        }
        c
    }

    #[test]
    fn null_and_unfilled_storage_are_refused_not_read() {
        let params = TrowelParams {
            opaque: [0; TROWEL_PARAMS_WORDS],
        };
        let mortar = TrowelMortar {
            a: 3.05e5,
            b: 3.25e3,
        };
        let mut ctrl = TrowelController {
            opaque: [0; TROWEL_CONTROLLER_WORDS],
        };
        let s = unsafe { trowel_controller_feedback(&params, &mortar, &mut ctrl, null_mut()) };
        assert_eq!(s, TrowelStatus::Uninitialized);
        let s = unsafe { trowel_controller_feedback(null(), &mortar, &mut ctrl, null_mut()) };
        assert_eq!(s, TrowelStatus::NullArgument);
        let mut state = TrowelState {
            opaque: [0; TROWEL_STATE_WORDS],
        };
        let m = TrowelMeasurement {
            x: 0.0,
            f_c: 0.0,
            dt: 1e-3,
        };
        let mut out = unsafe { core::mem::zeroed::<TrowelOutput>() };
        let s = unsafe { trowel_controller_step(&ctrl, &mut state, &m, &mut out) };
        assert_eq!(s, TrowelStatus::Uninitialized);
    }

    #[test]
    fn the_adaptive_verdict_after_a_press_is_the_cores() {
        // 5 N on a mortar 40 % softer than the prior: out of the prior's range at activation,
        // reached, and judged reachable after the press, through the ABI as in the core.
        let Cell {
            cfg,
            mortar,
            ad,
            mut state,
            ..
        } = cell(5.0);
        assert_eq!(
            unsafe { trowel_controller_initial_state(&ad, &mut state) },
            TrowelStatus::Ok
        );
        let (a, b) = (0.6 * mortar.a, 0.6 * mortar.b);
        let x_contact = cfg.x_d - 1.8e-3;
        let (mut x, mut f, mut reported) = (x_contact - 0.2e-3, 0.0, false);
        let mut out = unsafe { core::mem::zeroed::<TrowelOutput>() };
        for _ in 0..30_000 {
            let m = TrowelMeasurement {
                x,
                f_c: f,
                dt: cfg.dt,
            };
            assert_eq!(
                unsafe { trowel_controller_step(&ad, &mut state, &m, &mut out) },
                TrowelStatus::Ok
            );
            reported |= out.unreachable;
            let p0 = (x - x_contact).max(0.0);
            x = out.x_ref;
            f += (a * out.v_ref + b) * ((x - x_contact).max(0.0) - p0);
            if out.stage == crate::types::TrowelStage::Done && out.v_ref == 0.0 {
                break;
            }
        }
        assert!(reported && out.stage == crate::types::TrowelStage::Done);
        let mut verdict = unsafe { core::mem::zeroed::<TrowelVerdict>() };
        let s = unsafe { trowel_controller_verdict(&ad, &state, &mut verdict) };
        assert_eq!(s, TrowelStatus::Ok);
        assert!(!verdict.unreachable && verdict.low.is_nan(), "{verdict:?}");
        let (c, st) = unsafe { (load(&ad).unwrap(), load(&state).unwrap()) };
        assert_eq!(c.try_verdict(st), Some(None));
    }

    #[test]
    fn a_state_of_another_strategy_is_refused() {
        let Cell {
            fb, ad, mut state, ..
        } = cell(8.0);
        let m = TrowelMeasurement {
            x: -2e-3,
            f_c: 0.0,
            dt: 1e-3,
        };
        let mut out = unsafe { core::mem::zeroed::<TrowelOutput>() };
        let s = unsafe { trowel_controller_step(&ad, &mut state, &m, &mut out) };
        assert_eq!(s, TrowelStatus::Uninitialized);
        let s = unsafe { trowel_controller_step(&fb, &mut state, &m, &mut out) };
        assert_eq!(s, TrowelStatus::Ok);
        let mut verdict = unsafe { core::mem::zeroed::<TrowelVerdict>() };
        let s = unsafe { trowel_controller_verdict(&ad, &state, &mut verdict) };
        assert_eq!(s, TrowelStatus::Uninitialized);
        let s = unsafe { trowel_controller_verdict(&fb, &state, &mut verdict) };
        assert_eq!(s, TrowelStatus::Ok);
        // Not yet activated: nothing reported.
        assert!(!verdict.unreachable && verdict.low.is_nan() && verdict.high.is_nan());
        let s = unsafe { trowel_controller_verdict(&fb, &state, null_mut()) };
        assert_eq!(s, TrowelStatus::NullArgument);
    }
}
