//! What the JSON says, section by section, built from the figures: the shape the scripts read.

use crate::checks::{GOAL_SLOWEST_OVER_MEDIAN, GOAL_WORST_INSTRUCTIONS};
use crate::cost;
use crate::elf::Flash;
use crate::figures::{Controller, Pair};
use crate::json::{Fixed, Map};
use serde::Serialize;
use trowel_firmware::hostile::Worst;
use trowel_firmware::press::{PressRecord, F_D_N, THICKNESS_MM};
use trowel_firmware::report::{Kernels, StackUse};
use trowel_firmware::safety::{fault_code, CASES};
use trowel_firmware::Class;

/// The whole object: the feedback controller's figures at the top level, then every strategy,
/// the adaptive controller, the safety cases and the timer calibration.
#[derive(Serialize)]
pub struct Output {
    /// The board and QEMU's settings.
    pub board: String,
    /// The press.
    pub press: Setup,
    /// The feedback press on the firmware.
    pub firmware: Press,
    /// The same press on the host.
    pub host_f32: Press,
    /// Whether every strategy's press agrees bit for bit.
    pub bit_identical: bool,
    /// The feedback controller's instructions per class, and how they spread.
    #[serde(flatten)]
    pub spread: Spread,
    /// Whether the slowest class is within [`GOAL_SLOWEST_OVER_MEDIAN`] of the median.
    pub slowest_within_2x: bool,
    /// The hostile worst case, instructions.
    pub instructions_worst: u32,
    /// The hostile search.
    pub hostile: Hostile,
    /// Cycles per class and of the worst case.
    pub cycles_168mhz: Map<Cycles>,
    /// Instructions of each float kernel.
    pub kernels_instructions: KernelCounts,
    /// The flash the goal is about, bytes.
    pub flash_bytes: u64,
    /// Both images' flash.
    pub flash: Images,
    /// The deepest stack of any strategy, bytes.
    pub stack_bytes: u32,
    /// The feedback controller's stack.
    pub stack: FeedbackStack,
    /// Every strategy.
    pub strategies: Map<Strategy>,
    /// The adaptive controller, `null` when the firmware did not run it.
    pub adaptive: Option<Adaptive>,
    /// The safety cases per strategy.
    pub safety: Map<Safety>,
    /// The timer calibration.
    pub calibration: Calibration,
    /// How many checks failed.
    pub checks_failed: usize,
}

/// The press of the top-level figures.
#[derive(Serialize)]
pub struct Setup {
    strategy: &'static str,
    f_d_n: f64,
    thickness_mm: f64,
    float: &'static str,
    control_hz: u32,
}

impl Setup {
    /// The feedback press of Fig. 9, in f32 at 1 kHz.
    pub fn feedback() -> Self {
        Self {
            strategy: "feedback",
            f_d_n: F_D_N,
            thickness_mm: THICKNESS_MM,
            float: "f32",
            control_hz: 1000,
        }
    }
}

/// One press's result, as numbers and as their bits.
#[derive(Serialize)]
pub struct Press {
    f_max_n: f32,
    position_error_mm: f64,
    ticks: u32,
    f_max_bits: String,
    position_error_bits: String,
}

impl From<&PressRecord> for Press {
    fn from(p: &PressRecord) -> Self {
        Self {
            f_max_n: p.f_max,
            position_error_mm: p.position_error as f64 * 1e3,
            ticks: p.ticks,
            f_max_bits: format!("0x{:08x}", p.f_max.to_bits()),
            position_error_bits: format!("0x{:08x}", p.position_error.to_bits()),
        }
    }
}

/// A regulating controller's instructions per class, their median and the slowest.
#[derive(Serialize)]
pub struct Spread {
    instructions: Map<u32>,
    instructions_median: f64,
    instructions_slowest: &'static str,
    slowest_over_median: Fixed<3>,
}

impl From<&Controller<'_>> for Spread {
    fn from(c: &Controller) -> Self {
        Self {
            instructions: Map(c.counts.clone()),
            instructions_median: c.median,
            instructions_slowest: c.slowest_class,
            slowest_over_median: Fixed(c.ratio),
        }
    }
}

/// The hostile search: where its worst input went, and draws and most instructions per class.
#[derive(Serialize)]
pub struct Hostile {
    inputs: u32,
    seed: u64,
    worst_from: &'static str,
    worst_to: &'static str,
    draws_and_max_per_class: Map<[u32; 2]>,
}

impl From<&Worst> for Hostile {
    fn from(w: &Worst) -> Self {
        let per_class = w.per_class.iter().zip(&w.max_per_class);
        Self {
            inputs: w.inputs,
            seed: w.seed,
            worst_from: w.before.name(),
            worst_to: w.after.name(),
            draws_and_max_per_class: Class::ALL
                .iter()
                .zip(per_class)
                .map(|(c, (k, mx))| (c.name(), [*k, *mx]))
                .collect(),
        }
    }
}

/// Instructions at 168 MHz under the cost model's two bounds.
#[derive(Serialize)]
pub struct Cycles {
    cycles_zero_wait: Fixed<0>,
    cycles_no_art: Fixed<0>,
    us_zero_wait: Fixed<3>,
    us_no_art: Fixed<3>,
}

impl Cycles {
    fn of(instructions: u32) -> Self {
        let (low, high) = cost::cycles(instructions.into());
        Self {
            cycles_zero_wait: Fixed(low),
            cycles_no_art: Fixed(high),
            us_zero_wait: Fixed(cost::micros(low)),
            us_no_art: Fixed(cost::micros(high)),
        }
    }

    /// Per class of `c` (its first tick), then `"worst"` (of the hostile inputs) and `"press"`
    /// (the dearest tick of its press, which a later tick of a class may be).
    pub fn per_class(c: &Controller) -> Map<Self> {
        let worst = ("worst", Self::of(c.hostile.instructions));
        let press = ("press", Self::of(c.press.tick_max));
        c.counts
            .iter()
            .map(|&(class, k)| (class, Self::of(k)))
            .chain([worst, press])
            .collect()
    }
}

/// The float kernels' instructions.
#[derive(Serialize)]
pub struct KernelCounts {
    tanh: u32,
    sqrt: u32,
    square_root: u32,
    max: u32,
    div: u32,
}

impl From<&Kernels> for KernelCounts {
    fn from(k: &Kernels) -> Self {
        Self {
            tanh: k.tanh,
            sqrt: k.sqrt,
            square_root: k.square_root,
            max: k.max,
            div: k.div,
        }
    }
}

/// The flash of the control image (when given) and of the measurement image.
#[derive(Serialize)]
pub struct Images {
    /// `trowel-press`.
    pub control_image: Option<Sections>,
    /// `trowel-firmware`.
    pub measurement_image: Sections,
}

/// One image's flash sections, bytes.
#[derive(Serialize)]
pub struct Sections {
    text: u64,
    rodata: u64,
    vector_table: u64,
    data: u64,
    text_rodata: u64,
    programmed: u64,
}

impl From<&Flash> for Sections {
    fn from(f: &Flash) -> Self {
        Self {
            text: f.text,
            rodata: f.rodata,
            vector_table: f.vector_table,
            data: f.data,
            text_rodata: f.text_rodata(),
            programmed: f.total(),
        }
    }
}

/// The feedback controller's stack high-water marks, bytes.
#[derive(Serialize)]
pub struct FeedbackStack {
    feedback_press: u32,
    feedback_hostile: u32,
    painted: u32,
}

impl From<&StackUse> for FeedbackStack {
    fn from(s: &StackUse) -> Self {
        Self {
            feedback_press: s.press,
            feedback_hostile: s.hostile,
            painted: s.painted,
        }
    }
}

/// One strategy: its press on both sides, its per-tick and per-class counts, and its stack.
#[derive(Serialize)]
pub struct Strategy {
    firmware: Press,
    host_f32: Press,
    bit_identical: bool,
    tick_max: u32,
    tick_mean: Fixed<1>,
    instructions: Map<u32>,
    instructions_worst: u32,
    stack_bytes: u32,
}

impl Strategy {
    /// The section of `p`.
    pub fn of(p: &Pair) -> Result<Self, String> {
        let f = &p.fw.press;
        let classes = Class::ALL.iter().zip(&p.fw.classes);
        Ok(Self {
            firmware: f.into(),
            host_f32: (&p.host.press).into(),
            bit_identical: p.identical(),
            tick_max: f.tick_max,
            tick_mean: Fixed(f64::from(f.tick_total) / f64::from(f.ticks.max(1))),
            instructions: classes
                .filter_map(|(c, k)| Some((c.name(), (*k)?)))
                .collect(),
            instructions_worst: p.hostile()?.instructions,
            stack_bytes: p.stack_bytes(),
        })
    }
}

/// The adaptive controller: the press on both sides, its spread and hostile worst case with
/// their cycles, and its stack. Its worst case is held to the feedback controller's goal,
/// which is reported here and not enforced (embedded/README.md).
#[derive(Serialize)]
pub struct Adaptive {
    firmware: Press,
    host_f32: Press,
    bit_identical: bool,
    #[serde(flatten)]
    spread: Spread,
    instructions_worst: u32,
    worst_within_goal: bool,
    hostile: Hostile,
    cycles_168mhz: Map<Cycles>,
    stack: Stack,
}

/// A controller's stack high-water marks, bytes.
#[derive(Serialize)]
struct Stack {
    press: u32,
    hostile: u32,
    painted: u32,
}

impl Adaptive {
    /// The section of `p`, whose figures are `c`.
    pub fn of(p: &Pair, c: &Controller) -> Self {
        let s = &p.fw.stack;
        Self {
            firmware: c.press.into(),
            host_f32: (&p.host.press).into(),
            bit_identical: p.identical(),
            spread: c.into(),
            instructions_worst: c.hostile.instructions,
            worst_within_goal: c.hostile.instructions <= GOAL_WORST_INSTRUCTIONS,
            hostile: c.hostile.into(),
            cycles_168mhz: Cycles::per_class(c),
            stack: Stack {
                press: s.press,
                hostile: s.hostile,
                painted: s.painted,
            },
        }
    }
}

/// One strategy's safety cases on the firmware.
#[derive(Serialize)]
pub struct Safety {
    bit_identical: bool,
    broken: u32,
    ticks: u32,
    digest: String,
    fault_codes: Map<u32>,
}

impl From<&Pair<'_>> for Safety {
    fn from(p: &Pair) -> Self {
        let s = p.fw_safety;
        Self {
            bit_identical: p.safety_identical(),
            broken: s.broken,
            ticks: s.ticks,
            digest: format!("{:#018x}", s.digest),
            fault_codes: CASES
                .iter()
                .zip(s.faults)
                .map(|(case, f)| (*case, fault_code(f)))
                .collect(),
        }
    }
}

/// SysTick against the instruction count.
#[derive(Serialize)]
pub struct Calibration {
    ticks_per_1024_instructions: u32,
    expected: Fixed<1>,
    nop_check_256: u32,
}

impl Calibration {
    /// The firmware's calibration `c` beside what `-icount shift=shift` should give.
    pub fn of(c: &trowel_firmware::report::Calibration, shift: u32) -> Self {
        Self {
            ticks_per_1024_instructions: c.ticks_per_1024,
            expected: Fixed(cost::ticks_per_1024(shift)),
            nop_check_256: c.nop_check,
        }
    }
}

/// Whether the slowest class of `c` is within the 2x goal (reported, not enforced: see
/// embedded/README.md, activation).
pub fn within_2x(c: &Controller) -> bool {
    c.ratio <= GOAL_SLOWEST_OVER_MEDIAN
}
