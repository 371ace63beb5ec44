//! The caller-allocated opaque storage: its sizes (`TROWEL_*_WORDS`), the tag that tells filled
//! storage from anything else, and storing into and loading from it. The compile-time
//! assertion `Opaque::FITS` checks that each Rust type fits its storage and is aligned.

use crate::errors::TrowelStatus;
use crate::strategy::{Controller, ControllerState};
use core::mem::{align_of, size_of};
use trowel_fpc::PressParams;

// For the doc links only: the entry points that fill the storage.
#[cfg(doc)]
use crate::{trowel_controller_initial_state, trowel_params_new};

/// Size of [`TrowelParams`] in 64-bit words.
pub const TROWEL_PARAMS_WORDS: usize = 32;
/// Size of [`TrowelController`] in 64-bit words.
pub const TROWEL_CONTROLLER_WORDS: usize = 128;
/// Size of [`TrowelState`] in 64-bit words (the adaptive strategy's estimator included).
pub const TROWEL_STATE_WORDS: usize = 160;

/// Validated press parameters, opaque (caller-allocated; fill with [`trowel_params_new`]).
#[repr(C)]
pub struct TrowelParams {
    /// Storage only: never read or written from C.
    pub opaque: [u64; TROWEL_PARAMS_WORDS],
}

/// A press strategy with its parameters, opaque (caller-allocated; fill with one of the
/// `trowel_controller_*` constructors).
#[repr(C)]
pub struct TrowelController {
    /// Storage only: never read or written from C.
    pub opaque: [u64; TROWEL_CONTROLLER_WORDS],
}

/// The small state a controller advances each tick, opaque (caller-allocated; fill with
/// [`trowel_controller_initial_state`]). Plain data: copying the bytes copies the state.
#[repr(C)]
pub struct TrowelState {
    /// Storage only: never read or written from C.
    pub opaque: [u64; TROWEL_STATE_WORDS],
}

/// A tagged value in opaque storage: the tag tells filled storage of this kind from anything
/// else.
#[repr(C)]
#[derive(Clone, Copy)]
struct Slot<T> {
    tag: u64,
    value: T,
}

/// Opaque storage of one Rust type: its tag, and the compile-time proof that it fits.
pub(crate) trait Opaque: Sized {
    type Value: Copy;
    const TAG: u64;
    const FITS: () = assert!(
        size_of::<Slot<Self::Value>>() <= size_of::<Self>()
            && align_of::<Slot<Self::Value>>() <= align_of::<Self>(),
        "an opaque TROWEL_*_WORDS constant is too small for its Rust type"
    );
}

impl Opaque for TrowelParams {
    type Value = PressParams<f64>;
    const TAG: u64 = 0x7472_6f77_5041_5231; // "trowPAR1"
}

impl Opaque for TrowelController {
    type Value = Controller;
    // 2: the adaptive estimator's stiffening (2026-12-18) changed the controller's layout; 3:
    // its power shape (2026-12-22); 4: the b_e–q prior correlation (2026-12-22).
    const TAG: u64 = 0x7472_6f77_4354_4c34; // "trowCTL4"
}

impl Opaque for TrowelState {
    type Value = ControllerState;
    // 2: the adaptive estimator's fifth parameter (2026-12-18) changed the state's layout; 3:
    // the adaptive state keeps its speed at activation for the verdict (2026-12-18); 4: the
    // estimator keeps the power shape's weight and regressor (2026-12-22).
    const TAG: u64 = 0x7472_6f77_5354_4134; // "trowSTA4"
}

/// Writes `value` into the caller's storage `out` (which may hold anything before).
///
/// # Safety
/// `out` is null or valid for writes of `O` and aligned.
pub(crate) unsafe fn store<O: Opaque>(out: *mut O, value: O::Value) -> TrowelStatus {
    #[allow(clippy::let_unit_value)]
    let () = O::FITS;
    if out.is_null() {
        return TrowelStatus::NullArgument;
    }
    // SAFETY: non-null, valid and aligned for `O` (caller), and `O` holds a `Slot` (FITS).
    unsafe { (out as *mut Slot<O::Value>).write(Slot { tag: O::TAG, value }) };
    TrowelStatus::Ok
}

/// The value a constructor stored in `p`, if it did.
///
/// # Safety
/// `p` is null or valid for reads of `O` and aligned.
pub(crate) unsafe fn load<'a, O: Opaque>(p: *const O) -> Result<&'a O::Value, TrowelStatus> {
    #[allow(clippy::let_unit_value)]
    let () = O::FITS;
    if p.is_null() {
        return Err(TrowelStatus::NullArgument);
    }
    // SAFETY: readable and aligned (caller); the tag is a plain u64 at offset 0.
    if unsafe { (p as *const u64).read() } != O::TAG {
        return Err(TrowelStatus::Uninitialized);
    }
    // SAFETY: the tag says a constructor wrote a `Slot<O::Value>` here.
    Ok(unsafe { &(*(p as *const Slot<O::Value>)).value })
}

/// Like [`load`], for a value the call advances in place.
///
/// # Safety
/// `p` is null or valid for reads and writes of `O` and aligned.
pub(crate) unsafe fn load_mut<'a, O: Opaque>(p: *mut O) -> Result<&'a mut O::Value, TrowelStatus> {
    // SAFETY: as `load`, and the caller hands us exclusive access for the call.
    unsafe { load::<O>(p) }?;
    Ok(unsafe { &mut (*(p as *mut Slot<O::Value>)).value })
}
