//! The portable half of the firmware: everything the Cortex-M4F image runs except the board.
//!
//! It exists so that the host reference (`examples/host/`) runs the *same* code as the
//! firmware — the same generic press, the same class capture, the same hostile draws — compiled
//! for x86_64 with the same portable `libm`, and any difference between the two is the target's
//! and not the program's. `src/main.rs` adds only what a board has: the vector table, SysTick
//! as an instruction counter under QEMU's `-icount`, stack painting and semihosting output.
//!
//! No allocation, no `core::fmt` (its float formatting keeps panic paths alive), no indexing
//! that the optimiser cannot prove in bounds: the firmware links against an undefined panic
//! symbol, so any surviving panic path fails the build. (The report's reader, which only the
//! host calls, formats its error messages; no image links it.)
#![no_std]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod classes;
pub mod count;
pub mod hostile;
pub mod measure;
pub mod press;
pub mod report;
pub mod safety;

pub use classes::{Class, Probe};
pub use count::{Counter, NoCounter};
pub use measure::{Board, Measure};
pub use press::{fig9_strategies, PressRecord, StrategyVisitor, MAX_STRATEGIES};
pub use report::{Report, Sink};
