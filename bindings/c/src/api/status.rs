//! The entry point that names a status code, for logs.

use crate::errors::TrowelStatus;
use core::ffi::c_char;

#[cfg(feature = "no-panic")]
use no_panic::no_panic;

/// A static, NUL-terminated name for `status` (e.g. `"unreachable"`), for logs.
#[no_mangle]
#[cfg_attr(feature = "no-panic", no_panic)]
pub extern "C" fn trowel_status_name(status: TrowelStatus) -> *const c_char {
    let s: &'static core::ffi::CStr = match status {
        TrowelStatus::Ok => c"ok",
        TrowelStatus::NullArgument => c"null argument",
        TrowelStatus::Uninitialized => c"uninitialized storage",
        TrowelStatus::NonFinite => c"not finite",
        TrowelStatus::NonPositive => c"not positive",
        TrowelStatus::Negative => c"negative",
        TrowelStatus::MustBeBelow => c"must be below",
        TrowelStatus::VminNotBelowVmax => c"v_min not below v_max",
        TrowelStatus::V0AboveVmax => c"v0 above v_max",
        TrowelStatus::CannotStop => c"cannot stop within the travel",
        TrowelStatus::Unreachable => c"unreachable",
        TrowelStatus::NotConverged => c"not converged",
        TrowelStatus::OutOfRange => c"out of range",
    };
    s.as_ptr()
}
