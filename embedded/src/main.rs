//! The control core running as firmware on a Cortex-M4F: QEMU's `netduinoplus2` board
//! (STM32F405, 168 MHz), started by cortex-m-rt, talking through semihosting.
//!
//! It exists so that the core's claims for a microcontroller are measured on one, not argued:
//! it presses Fig. 9 (F_d = 8 N, 2.5 mm) in f32 in a 1 kHz loop, counts the instructions of
//! every `step` with SysTick under QEMU's `-icount` (virtual time = executed instructions, so
//! the counts are deterministic), paints the stack to find the loop's high-water mark, and
//! prints a report that `examples/host/` compares with the same code run on the host.
//!
//! It also keeps the guarantee the old link-only check gave, now for a running image:
//! * no allocation: the target has no global allocator, so any use of `alloc` fails to link;
//! * no reachable panic: the panic handler calls a symbol that exists nowhere, so the link
//!   fails if any panic path survives optimisation anywhere in the image — the control core,
//!   the measurement code, the report writer, cortex-m-rt and semihosting alike. Inputs pass
//!   through `black_box` (see `press.rs`), so the optimiser cannot prove branches away.
#![no_std]
#![no_main]
// Unsafe is confined to what a board needs: inline `nop` blocks for the timer calibration,
// and volatile reads and writes of the stack region for painting.
#![allow(unsafe_code)]
#![warn(missing_docs)]

use core::ffi::c_void;
use core::hint::black_box;
use core::panic::PanicInfo;
use core::ptr::{addr_of, read_volatile, write_volatile};
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m::peripheral::SYST;
use cortex_m_rt::entry;
use cortex_m_semihosting::{debug, hio};
use trowel_firmware::measure::{kernels, Board, Measure, HOSTILE_INPUTS};
use trowel_firmware::report::{error, Calibration};
use trowel_firmware::{fig9_strategies, Counter, Sink};

extern "C" {
    /// Deliberately undefined: referenced only from the panic handler.
    fn trowel_panic_is_reachable() -> !;
    /// The lowest address the stack may grow to (end of .bss), from cortex-m-rt's `link.x`.
    static _stack_end: u32;
}

#[panic_handler]
fn panic(_: &PanicInfo) -> ! {
    // Only reached if the optimiser kept a panic path; the undefined symbol then fails the link.
    unsafe { trowel_panic_is_reachable() }
}

/// SysTick's current-value register (SYST_CVR), a 24-bit down-counter.
const SYST_CVR: u32 = 0xe000_e018;
/// SysTick's 24 bits.
const SYST_MASK: u32 = 0x00ff_ffff;

/// Timer ticks across one call of `f(ctx)`: both reads of SysTick and the call sit in one asm
/// block, so the compiler cannot move a single instruction into or out of the window. What it
/// holds is the `blx`, the callee, its return, and one of the two loads.
#[inline(never)]
fn window(f: extern "C" fn(*mut c_void), ctx: *mut c_void) -> u32 {
    let (t0, t1): (u32, u32);
    // SAFETY: reads a read-only timer register and calls an `extern "C"` function with its
    // own context pointer; r4 and r5 are callee-saved, so they survive the call.
    unsafe {
        core::arch::asm!(
            "ldr r4, [r5]",
            "blx r3",
            "ldr r1, [r5]",
            inlateout("r0") ctx => _,
            inlateout("r3") f => _,
            lateout("r1") t1,
            in("r5") SYST_CVR,
            out("r4") t0,
            clobber_abi("C"),
        );
    }
    t0.wrapping_sub(t1) & SYST_MASK
}

/// Calls the closure behind `ctx`: the counted function of [`Counter::count`].
extern "C" fn trampoline<F: FnMut()>(ctx: *mut c_void) {
    // SAFETY: `ctx` is the `&mut F` that `count` passed to `window` for this very call.
    let f = unsafe { &mut *(ctx as *mut F) };
    f();
}

/// Nothing but the return: the window's own cost.
extern "C" fn empty(_: *mut c_void) {}

/// 1024 `nop`s and the return: the window's cost plus exactly 1024 instructions.
extern "C" fn nops_1024(_: *mut c_void) {
    // SAFETY: `nop` touches neither memory nor registers.
    unsafe { core::arch::asm!(".rept 1024", "nop", ".endr", options(nomem, nostack)) }
}

/// 256 `nop`s and the return, counted as a check of the calibration.
extern "C" fn nops_256(_: *mut c_void) {
    // SAFETY: as for `nops_1024`.
    unsafe { core::arch::asm!(".rept 256", "nop", ".endr", options(nomem, nostack)) }
}

/// SysTick as an instruction counter. Under `-icount shift=N` QEMU advances its virtual clock
/// by 2^N ns per instruction, so SysTick at 168 MHz ticks 0.168 × 2^N times per instruction;
/// that ratio is measured on 1024 `nop`s rather than assumed, and checked on 256.
struct SysTickBoard {
    calibration: Calibration,
    /// Ticks of a window around a closure that does nothing (subtracted from every count).
    closure_overhead: u32,
}

impl SysTickBoard {
    fn start(syst: &mut SYST) -> Self {
        syst.disable_interrupt();
        syst.set_clock_source(SystClkSource::Core);
        syst.set_reload(SYST_MASK);
        syst.clear_current();
        syst.enable_counter();
        let null = core::ptr::null_mut();
        let overhead = window(empty, null);
        let mut board = Self {
            calibration: Calibration {
                overhead_ticks: overhead,
                ticks_per_1024: window(nops_1024, null).wrapping_sub(overhead),
                nop_check: 0,
            },
            closure_overhead: 0,
        };
        board.calibration.nop_check =
            board.instructions(window(nops_256, null).saturating_sub(overhead));
        board.closure_overhead = board.raw(&mut || {});
        board
    }

    /// Rounds a tick count to instructions with the calibration.
    fn instructions(&self, ticks: u32) -> u32 {
        let per = u64::from(self.calibration.ticks_per_1024);
        (u64::from(ticks) * 1024 + per / 2)
            .checked_div(per)
            .unwrap_or(0) as u32
    }

    /// Ticks of a window around `f`.
    fn raw<F: FnMut()>(&self, f: &mut F) -> u32 {
        window(trampoline::<F>, f as *mut F as *mut c_void)
    }
}

impl Counter for SysTickBoard {
    fn count<F: FnMut()>(&self, f: &mut F) -> u32 {
        self.instructions(self.raw(f).saturating_sub(self.closure_overhead))
    }
}

/// The stack pattern (cortex-m-rt's `paint-stack` value).
const PAINT: u32 = 0xcccc_cccc;
/// Bytes left unpainted below the painter's own stack pointer.
const PAINT_MARGIN: usize = 64;

/// Paints from the stack's lowest address to just below the current stack pointer; returns the
/// painted range. A leaf function: nothing of its own lives below its stack pointer.
#[inline(never)]
fn paint() -> (usize, usize) {
    let bottom = addr_of!(_stack_end) as usize;
    let top = (cortex_m::register::msp::read() as usize).saturating_sub(PAINT_MARGIN) & !3;
    let mut p = bottom;
    while p < top {
        unsafe { write_volatile(p as *mut u32, PAINT) };
        p += 4;
    }
    (bottom, top)
}

/// The lowest address in `[bottom, top)` whose paint was scrubbed off (`top` if none was).
fn high_water(bottom: usize, top: usize) -> usize {
    let mut p = bottom;
    while p < top && unsafe { read_volatile(p as *const u32) } == PAINT {
        p += 4;
    }
    p
}

/// Calls `f` one frame down, so that everything `f` puts on the stack lies below the stack
/// pointer read by [`Board::stack_of`].
#[inline(never)]
fn below<R>(f: impl FnOnce() -> R) -> R {
    black_box(f())
}

impl Board for SysTickBoard {
    fn stack_of<R>(&self, f: impl FnOnce() -> R) -> (R, u32, u32) {
        let (bottom, top) = paint();
        let sp = cortex_m::register::msp::read() as usize;
        let r = below(f);
        let low = high_water(bottom, top);
        (
            r,
            sp.saturating_sub(low) as u32,
            top.saturating_sub(bottom) as u32,
        )
    }
}

/// Semihosting's standard output.
struct Semihost(hio::HostStream);

impl Sink for Semihost {
    fn write(&mut self, bytes: &[u8]) {
        // A lost write shows on the host as a report without its last line.
        let _ = self.0.write_all(bytes);
    }
}

/// Measures every strategy and prints the report; false if the press could not be set up.
fn run() -> bool {
    let Ok(stdout) = hio::hstdout() else {
        return false;
    };
    let mut out = Semihost(stdout);
    let Some(mut peripherals) = cortex_m::Peripherals::take() else {
        error(&mut out, "peripherals already taken");
        return false;
    };
    let board = SysTickBoard::start(&mut peripherals.SYST);
    let mut measure = Measure::new(&board, black_box(HOSTILE_INPUTS));
    if fig9_strategies(&mut measure).is_err() {
        error(&mut out, "the Fig. 9 press parameters were rejected");
        return false;
    }
    if trowel_firmware::safety::run(&mut measure.report.safety).is_err() {
        error(&mut out, "the safety cases' parameters were rejected");
        return false;
    }
    measure.report.calibration = board.calibration;
    measure.report.kernels = kernels(&board);
    measure.report.encode(&mut out);
    true
}

/// Reset lands here (cortex-m-rt has enabled the FPU): measure, report, and exit QEMU with
/// the outcome as its exit status.
#[entry]
fn main() -> ! {
    let ok = run();
    debug::exit(if ok {
        debug::EXIT_SUCCESS
    } else {
        debug::EXIT_FAILURE
    });
    loop {
        core::hint::spin_loop();
    }
}
