//! The smallest firmware that runs the controller: what a product image would hold.
//!
//! It exists for two figures the measurement firmware (`src/main.rs`) cannot give honestly,
//! because its counters, hostile draws and report writer are most of its flash: the flash of
//! the control path (three strategies, four with the `adaptive` feature; validated parameters,
//! reachability, the feedforward solve, the axis plant and a 1 kHz loop, plus the runtime) and
//! a second no-panic, no-alloc link of exactly that path. It presses Fig. 9 with every
//! strategy and exits QEMU with success only if each press ends at rest in Done.
#![no_std]
#![no_main]
// The only unsafe: the undefined symbol the panic handler calls.
#![allow(unsafe_code)]
#![warn(missing_docs)]

use core::panic::PanicInfo;
use cortex_m_rt::entry;
use cortex_m_semihosting::debug;
use trowel_firmware::press::press;
use trowel_firmware::{fig9_strategies, StrategyVisitor};
use trowel_fpc::{PressStrategy, Stage};

extern "C" {
    /// Deliberately undefined: referenced only from the panic handler.
    fn trowel_panic_is_reachable() -> !;
}

#[panic_handler]
fn panic(_: &PanicInfo) -> ! {
    // Only reached if the optimiser kept a panic path; the undefined symbol then fails the link.
    unsafe { trowel_panic_is_reachable() }
}

/// Presses with every strategy and remembers whether all of them finished.
struct AllDone(bool);

impl StrategyVisitor for AllDone {
    fn visit<S: PressStrategy<f32>>(&mut self, _: &'static str, strategy: &S) {
        let s = press(strategy);
        self.0 &= s.stage == Stage::Done && s.v_final == 0.0 && s.fault.is_none();
    }
}

/// Reset lands here: press, then exit with the outcome.
#[entry]
fn main() -> ! {
    let mut done = AllDone(true);
    let ok = fig9_strategies(&mut done).is_ok() && done.0;
    debug::exit(if ok {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    loop {
        core::hint::spin_loop();
    }
}
