//! Links the control core into a bare-metal Cortex-M4F image (`thumbv7em-none-eabihf`).
//!
//! Two facts follow from this binary linking at all:
//! * no allocation: the target has no global allocator, so any use of `alloc` fails to link;
//! * no reachable panic: the panic handler calls a symbol that exists nowhere, so the link
//!   fails if any panic path survives optimisation in the code below.
//!
//! Inputs pass through `black_box`, so the optimiser cannot prove branches away.
#![no_std]
#![no_main]

use core::hint::black_box;
use core::panic::PanicInfo;
use trowel_fpc::{
    Feedback, FeedforwardPlayback, Measurement, PressConfig, PressParams, PressStrategy,
};
use trowel_mortar::{plant::MortarPlant, plant::Rate, Identified};
use trowel_profile::{feedforward, reachability, PressLimits, Travel};

extern "C" {
    /// Deliberately undefined: referenced only from the panic handler.
    fn trowel_panic_is_reachable() -> !;
}

#[panic_handler]
fn panic(_: &PanicInfo) -> ! {
    // Only reached if the optimiser kept a panic path; the undefined symbol then fails the link.
    #[allow(unsafe_code)]
    unsafe {
        trowel_panic_is_reachable()
    }
}

/// Parks the core: what firmware does when its configuration is invalid.
fn halt() -> ! {
    loop {
        core::hint::spin_loop();
    }
}

/// One control tick per loop iteration with opaque inputs: the whole hot path is linked.
#[no_mangle]
pub extern "C" fn _start() -> ! {
    let mortar = Identified::<f32>::paper();
    let cfg = black_box(PressConfig::<f32>::paper());
    let Ok(params) = PressParams::new(cfg) else {
        halt()
    };
    let fb = Feedback::new(params, mortar);
    let thickness = black_box(2.3e-3f32);
    let ff = FeedforwardPlayback::new(params, &mortar, thickness, 0.5e-3).ok();
    let mut plant = Rate::new(mortar);
    let mut state = fb.initial_state();
    let mut ff_state = fb.initial_state();
    loop {
        let m = Measurement {
            x: black_box(-1e-3f32),
            f_c: black_box(1.0f32),
            dt: black_box(1e-3f32),
        };
        black_box(fb.step(&mut state, &m));
        if let Some(ff) = &ff {
            black_box(ff.step(&mut ff_state, &m));
        }
        black_box(plant.step(black_box(1e-3), black_box(1e-3), 1e-3));
        let travel = Travel {
            p_start: 0.0,
            distance: black_box(1.8e-3f32),
            f_start: 0.0,
        };
        black_box(reachability(&mortar, &PressLimits::paper(), &travel).ok());
        black_box(feedforward(&mortar, &PressLimits::paper(), &travel, black_box(8.0)).ok());
    }
}
