//! The entry points of the profile planner: the reachable range of peak force and the
//! feedforward solve.

use crate::convert::{limits_from_c, mortar_from_c, reach_to_c, travel_from_c};
use crate::errors::{bare, from_profile, TrowelError, TrowelStatus};
use crate::pointers::{finish, read, write};
use crate::types::{TrowelFeedforward, TrowelLimits, TrowelMortar, TrowelReach, TrowelTravel};

#[cfg(feature = "no-panic")]
use no_panic::no_panic;

/// The reachable range of peak force F_R = [F_low, F_high] (Eq. 6, 7, 10) for `travel` under
/// `limits` with the identified `mortar`: h_f is non-decreasing in v_s, so the ends are the
/// slowest and fastest admissible cruise speeds.
///
/// # Safety
/// `mortar`, `limits`, `travel` NULL or valid for reads; `out`, `err` NULL or valid for writes;
/// all aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_reachability(
    mortar: *const TrowelMortar,
    limits: *const TrowelLimits,
    travel: *const TrowelTravel,
    out: *mut TrowelReach,
    err: *mut TrowelError,
) -> TrowelStatus {
    // SAFETY: forwarded contract for every pointer.
    let r = (|| {
        let m = mortar_from_c(&unsafe { read(mortar) }.map_err(bare)?)?;
        let l = limits_from_c(&unsafe { read(limits) }.map_err(bare)?)?;
        let t = travel_from_c(&unsafe { read(travel) }.map_err(bare)?)?;
        let reach = trowel_profile::reachability(&m, &l, &t).map_err(from_profile)?;
        match unsafe { write(out, reach_to_c(&reach)) } {
            TrowelStatus::Ok => Ok(()),
            s => Err(bare(s)),
        }
    })();
    // SAFETY: forwarded contract.
    unsafe { finish(err, r) }
}

/// The feedforward solve, Eq. (11)-(12): the multi-stage trapezoid over `travel` whose F_hat
/// (Eq. 31) equals `f_d`, by a bracketed Anderson-Björck root-find capped at 64 iterations
/// (relative tolerance 1e-11). Fails with the range when `f_d` is not reachable (Eq. 7).
///
/// # Safety
/// `mortar`, `limits`, `travel` NULL or valid for reads; `out`, `err` NULL or valid for writes;
/// all aligned.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub unsafe extern "C" fn trowel_feedforward(
    mortar: *const TrowelMortar,
    limits: *const TrowelLimits,
    travel: *const TrowelTravel,
    f_d: f64,
    out: *mut TrowelFeedforward,
    err: *mut TrowelError,
) -> TrowelStatus {
    // SAFETY: forwarded contract for every pointer.
    let r = (|| {
        let m = mortar_from_c(&unsafe { read(mortar) }.map_err(bare)?)?;
        let l = limits_from_c(&unsafe { read(limits) }.map_err(bare)?)?;
        let t = travel_from_c(&unsafe { read(travel) }.map_err(bare)?)?;
        let ff = trowel_profile::feedforward(&m, &l, &t, f_d).map_err(from_profile)?;
        let c = TrowelFeedforward {
            v_s: ff.profile.v_s(),
            cruise_time: ff.profile.cruise_time(),
            duration: ff.profile.duration(),
            f_hat: ff.f_hat,
            iterations: ff.iterations,
            reach: reach_to_c(&ff.reach),
        };
        match unsafe { write(out, c) } {
            TrowelStatus::Ok => Ok(()),
            s => Err(bare(s)),
        }
    })();
    // SAFETY: forwarded contract.
    unsafe { finish(err, r) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::api::config::{
        trowel_limits_paper, trowel_mortar_paper, trowel_travel_from_contact,
    };

    #[test]
    fn unreachable_force_reports_the_range_of_eq_7() {
        let (mut m, mut l, mut t) = unsafe {
            (
                core::mem::zeroed::<TrowelMortar>(),
                core::mem::zeroed::<TrowelLimits>(),
                core::mem::zeroed::<TrowelTravel>(),
            )
        };
        let mut err = bare(TrowelStatus::Ok);
        unsafe {
            trowel_mortar_paper(&mut m);
            trowel_limits_paper(&mut l);
            assert_eq!(
                trowel_travel_from_contact(2.3e-3, 0.5e-3, &mut t, &mut err),
                TrowelStatus::Ok
            );
        }
        let mut ff = unsafe { core::mem::zeroed::<TrowelFeedforward>() };
        let s = unsafe { trowel_feedforward(&m, &l, &t, 10.0, &mut ff, &mut err) };
        assert_eq!(s, TrowelStatus::Unreachable);
        // Sec. 3.4.2: the paper's settings reach [5.96, 9.73] N.
        assert_eq!(format!("{:.2} {:.2}", err.low, err.high), "5.96 9.73");
    }
}
