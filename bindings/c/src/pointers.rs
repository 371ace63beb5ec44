//! The caller's pointers to plain structs: reading an input, writing an output, and writing the
//! details of a failure. A NULL input or output is refused with `TROWEL_STATUS_NULL_ARGUMENT`;
//! a NULL error pointer means the caller wants the code only.

use crate::errors::{TrowelError, TrowelStatus};

/// A plain input struct, or `NullArgument`.
///
/// # Safety
/// `p` is null or valid for reads and aligned.
pub(crate) unsafe fn read<T: Copy>(p: *const T) -> Result<T, TrowelStatus> {
    if p.is_null() {
        Err(TrowelStatus::NullArgument)
    } else {
        // SAFETY: non-null, valid and aligned (caller).
        Ok(unsafe { p.read() })
    }
}

/// Writes a plain output struct, or returns `NullArgument`.
///
/// # Safety
/// `p` is null or valid for writes and aligned.
pub(crate) unsafe fn write<T>(p: *mut T, value: T) -> TrowelStatus {
    if p.is_null() {
        TrowelStatus::NullArgument
    } else {
        // SAFETY: non-null, valid and aligned (caller).
        unsafe { p.write(value) };
        TrowelStatus::Ok
    }
}

/// Returns `e`'s status after writing `e` to `err` (if `err` is not NULL).
///
/// # Safety
/// `err` is null or valid for writes and aligned.
unsafe fn fail(err: *mut TrowelError, e: TrowelError) -> TrowelStatus {
    // SAFETY: forwarded contract; a NULL `err` just means the caller wants the code only.
    unsafe { write(err, e) };
    e.status
}

/// Ends a call: `Ok` or the error's status, with the details written to `err`.
///
/// # Safety
/// `err` is null or valid for writes and aligned.
pub(crate) unsafe fn finish(err: *mut TrowelError, r: Result<(), TrowelError>) -> TrowelStatus {
    match r {
        Ok(()) => TrowelStatus::Ok,
        // SAFETY: forwarded contract.
        Err(e) => unsafe { fail(err, e) },
    }
}
