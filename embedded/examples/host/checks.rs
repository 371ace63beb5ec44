//! What `--check` fails on: the firmware and the host disagree, or a goal of the issue is
//! missed. One line per failure, in the order the JSON's sections come.

use crate::cost;
use crate::elf::Flash;
use crate::figures::{Controller, Pair};
use trowel_firmware::measure::HOSTILE_INPUTS;
use trowel_firmware::measure::SQUARE_ROOT_INPUTS;
use trowel_firmware::report::{Calibration, Kernels};
use trowel_firmware::safety::{fault_code, CASES, EXPECTED};
use trowel_fpc::Stage;

/// Most instructions any step may take: the worst hostile input and the dearest press tick of
/// every strategy.
pub const GOAL_WORST_INSTRUCTIONS: u32 = 1500;
/// The slowest class over the median: reported against this, not enforced (embedded/README.md,
/// activation).
pub const GOAL_SLOWEST_OVER_MEDIAN: f64 = 2.0;
/// Flash of the control image (`.text + .rodata`) must stay below this, bytes.
const GOAL_FLASH_BYTES: u64 = 32 * 1024;
/// Stack of every press and hostile loop must stay below this, bytes.
const GOAL_STACK_BYTES: u64 = 2 * 1024;

/// Everything the checks look at.
pub struct Run<'a> {
    /// Every strategy, firmware beside host.
    pub pairs: &'a [Pair<'a>],
    /// The feedback controller's figures.
    pub feedback: &'a Controller<'a>,
    /// The adaptive controller's, when the firmware ran it.
    pub adaptive: Option<&'a Controller<'a>>,
    /// The firmware's timer calibration.
    pub calibration: &'a Calibration,
    /// The firmware's kernel counts and its square-root comparison.
    pub kernels: &'a Kernels,
    /// QEMU's `-icount shift`.
    pub shift: u32,
    /// The flash the goal is about (the control image's, else the measurement image's).
    pub flash: &'a Flash,
    /// The deepest stack of any strategy on the firmware, bytes.
    pub stack_bytes: u32,
}

/// The failed checks, one line each.
pub fn failures(run: &Run) -> Vec<String> {
    let mut failures = Vec::new();
    for p in run.pairs {
        presses(p, &mut failures);
    }
    for p in run.pairs {
        safety(p, &mut failures);
    }
    hostile("feedback", run.feedback, &mut failures);
    if let Some(a) = run.adaptive {
        hostile("adaptive", a, &mut failures);
    }
    let differs = run.kernels.square_root_differs;
    if differs != 0 {
        failures.push(format!(
            "square root: VSQRT differs from libm's sqrtf on {differs} of {SQUARE_ROOT_INPUTS} inputs"
        ));
    }
    let c = run.calibration;
    if c.nop_check != 256 {
        failures.push(format!("calibration: 256 nops counted as {}", c.nop_check));
    }
    let expected_ticks = cost::ticks_per_1024(run.shift);
    if (f64::from(c.ticks_per_1024) - expected_ticks).abs() > 2.0 {
        failures.push(format!(
            "calibration: 1024 instructions took {} SysTick ticks, expected {expected_ticks:.1} (168 MHz, -icount shift={})",
            c.ticks_per_1024, run.shift
        ));
    }
    let flash = run.flash.text_rodata();
    if flash >= GOAL_FLASH_BYTES {
        failures.push(format!("goal: flash {flash} bytes >= {GOAL_FLASH_BYTES}"));
    }
    let stack = run.stack_bytes;
    if u64::from(stack) >= GOAL_STACK_BYTES {
        failures.push(format!("goal: stack {stack} bytes >= {GOAL_STACK_BYTES}"));
    }
    failures
}

/// The press, firmware against host, bit for bit; it ended in Done; the probe did not change it.
/// The hostile search of controller `name`: all its inputs drawn, and its worst within the goal.
fn hostile(name: &str, c: &Controller, failures: &mut Vec<String>) {
    let (inputs, worst) = (c.hostile.inputs, c.hostile.instructions);
    if inputs != HOSTILE_INPUTS {
        failures.push(format!(
            "{name} hostile: {inputs} inputs drawn, expected {HOSTILE_INPUTS}"
        ));
    }
    if worst > GOAL_WORST_INSTRUCTIONS {
        failures.push(format!(
            "goal: worst {name} step {worst} instructions > {GOAL_WORST_INSTRUCTIONS}"
        ));
    }
}

fn presses(p: &Pair, failures: &mut Vec<String>) {
    let (n, f, h) = (p.name, &p.fw.press, &p.host.press);
    if !p.identical() {
        failures.push(format!(
            "{n}: firmware (F_max {}, error {}, {} ticks) differs from the host f32 run (F_max {}, error {}, {} ticks)",
            f.f_max, f.position_error, f.ticks, h.f_max, h.position_error, h.ticks
        ));
    }
    if f.stage != Stage::Done {
        failures.push(format!("{n}: the firmware press did not end in Done"));
    }
    if !p.fw.probe_agrees {
        failures.push(format!("{n}: the probed press differs from the plain one"));
    }
    // Every tick of the press, not only the first of each class: a later update that holds a
    // bound and predicts two shaped phases is dearer than any class's first tick.
    if f.tick_max > GOAL_WORST_INSTRUCTIONS {
        failures.push(format!(
            "goal: {n}'s dearest press tick {} instructions > {GOAL_WORST_INSTRUCTIONS}",
            f.tick_max
        ));
    }
}

/// The safety cases: the firmware's commands are the host's (digest), every guarantee held on
/// both, and each case ended in its fault.
fn safety(p: &Pair, failures: &mut Vec<String>) {
    let (n, f, h) = (p.name, p.fw_safety, p.host_safety);
    if !p.safety_identical() {
        failures.push(format!(
            "{n} safety: firmware commands (digest {:#x}, {} ticks) differ from the host's ({:#x}, {} ticks)",
            f.digest, f.ticks, h.digest, h.ticks
        ));
    }
    if f.broken != 0 || h.broken != 0 {
        failures.push(format!(
            "{n} safety: {} guarantees broken on the firmware, {} on the host",
            f.broken, h.broken
        ));
    }
    for ((case, want), got) in CASES.iter().zip(EXPECTED).zip(f.faults) {
        let got = fault_code(got);
        if got != want {
            failures.push(format!(
                "{n} safety: {case} ended in fault {got}, expected {want}"
            ));
        }
    }
}
