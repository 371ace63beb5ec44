//! Cycles and µs at 168 MHz for a count of instructions, under the two bounds of the cost model
//! in embedded/README.md.

/// The board's core clock, Hz (STM32F405 at its rated maximum, as QEMU's netduinoplus2 sets it).
pub const F_CPU_HZ: f64 = 168e6;
/// Flash wait states of an STM32F4 at 168 MHz and 3.3 V (RM0090, Table 10).
const FLASH_WAIT_STATES: f64 = 5.0;
/// Bytes the flash interface fetches per access (one 128-bit line).
const FLASH_LINE_BYTES: f64 = 16.0;
/// Average Thumb-2 instruction size of the step's code, bytes: 3.4, from `llvm-objdump` of
/// the control image's step, guard, reachability and libm functions (the FPU instructions
/// are all 32-bit).
const BYTES_PER_INSTRUCTION: f64 = 3.4;

/// Cycles of `n` instructions: zero-wait (ART accelerator hits; one cycle per instruction, the
/// Cortex-M4's rate for ALU and single-precision FPU ops) and no-ART (every 16-byte line
/// fetched from flash stalls 5 wait states, nothing prefetched).
pub fn cycles(n: u64) -> (f64, f64) {
    let low = n as f64;
    let high = low * (1.0 + FLASH_WAIT_STATES * BYTES_PER_INSTRUCTION / FLASH_LINE_BYTES);
    (low, high)
}

/// µs that `cycles` take at [`F_CPU_HZ`].
pub fn micros(cycles: f64) -> f64 {
    cycles / F_CPU_HZ * 1e6
}

/// SysTick ticks that 1024 instructions take under `-icount shift=shift`: 2^shift ns each.
pub fn ticks_per_1024(shift: u32) -> f64 {
    1024.0 * F_CPU_HZ * f64::from(1u32 << shift) * 1e-9
}
