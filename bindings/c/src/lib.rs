//! The C ABI of the press controller (Zhou et al. 2025), for existing C and C++ real-time loops
//! such as a ros2_control hardware interface or a vendor's controller.
//!
//! It exists because those loops cannot call Rust generics: this crate fixes the float type to
//! `double` and the mortar model to the identified one (Eq. 28), and is otherwise only
//! conversion and delegation to `trowel-fpc` and `trowel-profile`. The rules it keeps:
//! * **Caller-allocated, opaque state.** Parameters, controllers and controller state live in
//!   storage the caller owns, sized by the `TROWEL_*_WORDS` constants of `trowel.h`; a
//!   compile-time assertion (`storage.rs`) checks that each Rust type fits and is aligned.
//!   Each slot carries a tag, so storage that no constructor filled is refused with
//!   `TROWEL_STATUS_UNINITIALIZED` rather than read.
//! * **No allocation.** Nothing here or in the core allocates.
//! * **No panic across the boundary.** Every entry point checks its pointers (null gives
//!   `TROWEL_STATUS_NULL_ARGUMENT`) and maps every core error to a status code; the code has
//!   no indexing, no unwrap and no arithmetic that can trap. The guarantee is checked at link
//!   time: with the `no-panic` feature, an optimised build wraps every entry point in
//!   `no_panic`, whose guard references an undefined symbol unless the optimiser proves the
//!   function cannot unwind (`scripts/test-firmware.sh` links the C example against that
//!   build). The same core code links panic-free on the Cortex-M4F firmware.
//! * **SI units**: m, m/s, m/s², N, s.
//!
//! Pointers must be valid and aligned for their type (C's own rules); that is the caller's
//! side of the contract and the reason the functions are `unsafe extern "C"`.
// FFI is pointer work; every unsafe block in the crate dereferences a pointer the caller handed in.
#![allow(unsafe_code)]
#![warn(missing_docs)]

mod api;
mod convert;
mod pointers;
mod storage;
mod strategy;
mod types;

// cbindgen writes the header's constants and functions in the order it reads them, and it
// reads these modules in the order they are declared: `errors` after `storage` keeps
// TROWEL_FIELD_LEN after the TROWEL_*_WORDS sizes, as the committed header has them.
mod errors;

pub use api::*;
pub use errors::{TrowelError, TrowelStatus, TROWEL_FIELD_LEN};
pub use storage::{
    TrowelController, TrowelParams, TrowelState, TROWEL_CONTROLLER_WORDS, TROWEL_PARAMS_WORDS,
    TROWEL_STATE_WORDS,
};
pub use types::*;
