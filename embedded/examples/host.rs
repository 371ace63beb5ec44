//! The host side of `scripts/firmware.sh`: the f32 reference and the one JSON object.
//!
//! It exists so that the firmware's numbers are checked against an independent execution, not
//! against numbers copied into a test: it runs the firmware library's measurement programme
//! (the same press, class capture and hostile draws) on x86_64 with the same portable `libm`,
//! reads the report the firmware printed under QEMU, compares the presses bit for bit, reads
//! the flash use from the ELF images, and prints one JSON object. With `--check` it also fails
//! (exit 1, one line per failure on stderr) when the firmware and the host disagree or a goal
//! is missed.
//!
//! `cargo run --release --example host --target <host triple> -- --report FW.txt --elf FW.elf
//!  [--elf-press PRESS.elf] [--icount-shift N] [--check]`

use std::collections::BTreeMap;
use std::process::ExitCode;
use trowel_firmware::measure::{Measure, HOSTILE_INPUTS};
use trowel_firmware::press::{F_D_N, THICKNESS_MM};
use trowel_firmware::report::StrategyReport;
use trowel_firmware::{fig9_strategies, Class, NoCounter, MAX_STRATEGIES};

/// The board's core clock, Hz (STM32F405 at its rated maximum, as QEMU's netduinoplus2 sets it).
const F_CPU_HZ: f64 = 168e6;
/// Goals of the issue.
const GOAL_WORST_INSTRUCTIONS: u32 = 1500;
const GOAL_SLOWEST_OVER_MEDIAN: f64 = 2.0;
const GOAL_FLASH_BYTES: u64 = 32 * 1024;
const GOAL_STACK_BYTES: u64 = 2 * 1024;

/// The firmware's report, `key value` per line.
struct FirmwareReport(BTreeMap<String, String>);

impl FirmwareReport {
    fn parse(text: &str) -> Result<Self, String> {
        let mut lines = text.lines();
        match lines.next() {
            Some(h) if h == trowel_firmware::report::HEADER => {}
            other => return Err(format!("not a firmware report (first line {other:?})")),
        }
        let mut map = BTreeMap::new();
        let mut complete = false;
        for line in lines {
            if line == trowel_firmware::report::FOOTER {
                complete = true;
                break;
            }
            if let Some(what) = line.strip_prefix("error ") {
                return Err(format!("the firmware failed: {what}"));
            }
            let (k, v) = line
                .split_once(' ')
                .ok_or_else(|| format!("malformed report line {line:?}"))?;
            map.insert(k.to_string(), v.to_string());
        }
        if !complete {
            return Err("the firmware report is truncated (no `end ok` line)".into());
        }
        Ok(Self(map))
    }

    fn get(&self, key: &str) -> Result<&str, String> {
        self.0
            .get(key)
            .map(String::as_str)
            .ok_or_else(|| format!("the firmware report lacks `{key}`"))
    }

    fn uint(&self, key: &str) -> Result<u64, String> {
        self.get(key)?.parse().map_err(|e| format!("`{key}`: {e}"))
    }

    fn float(&self, key: &str) -> Result<f32, String> {
        let v = self.get(key)?;
        let hex = v
            .strip_prefix("0x")
            .ok_or_else(|| format!("`{key}` is not hex bits"))?;
        u32::from_str_radix(hex, 16)
            .map(f32::from_bits)
            .map_err(|e| format!("`{key}`: {e}"))
    }

    fn opt_uint(&self, key: &str) -> Option<u64> {
        self.uint(key).ok()
    }
}

/// Flash a firmware image occupies: the sections programmed into flash, bytes.
#[derive(Debug, Default)]
struct Flash {
    vector_table: u64,
    text: u64,
    rodata: u64,
    data: u64,
}

impl Flash {
    /// `.text + .rodata`, the figure the issue asks for.
    fn text_rodata(&self) -> u64 {
        self.text + self.rodata
    }
    /// Everything programmed: vector table, code, constants and `.data`'s initial values.
    fn total(&self) -> u64 {
        self.vector_table + self.text + self.rodata + self.data
    }
}

/// Reads the section sizes of a 32-bit little-endian ELF (what `size -A` prints).
fn flash_of(path: &str) -> Result<Flash, String> {
    let elf = std::fs::read(path).map_err(|e| format!("{path}: {e}"))?;
    let u16_at = |o: usize| -> Option<u64> {
        Some(u16::from_le_bytes(elf.get(o..o + 2)?.try_into().ok()?) as u64)
    };
    let u32_at = |o: usize| -> Option<u64> {
        Some(u32::from_le_bytes(elf.get(o..o + 4)?.try_into().ok()?) as u64)
    };
    let bad = || format!("{path}: not a 32-bit little-endian ELF");
    if elf.get(0..6) != Some(&[0x7f, b'E', b'L', b'F', 1, 1][..]) {
        return Err(bad());
    }
    let shoff = u32_at(0x20).ok_or_else(bad)? as usize;
    let shentsize = u16_at(0x2e).ok_or_else(bad)? as usize;
    let shnum = u16_at(0x30).ok_or_else(bad)? as usize;
    let shstrndx = u16_at(0x32).ok_or_else(bad)? as usize;
    let header = |i: usize| shoff + i * shentsize;
    let strtab = u32_at(header(shstrndx) + 16).ok_or_else(bad)? as usize;
    let mut flash = Flash::default();
    for i in 0..shnum {
        let h = header(i);
        let name_off = strtab + u32_at(h).ok_or_else(bad)? as usize;
        let name: String = elf
            .get(name_off..)
            .ok_or_else(bad)?
            .iter()
            .take_while(|&&b| b != 0)
            .map(|&b| b as char)
            .collect();
        let size = u32_at(h + 20).ok_or_else(bad)?;
        match name.as_str() {
            ".vector_table" => flash.vector_table = size,
            ".text" => flash.text = size,
            ".rodata" => flash.rodata = size,
            ".data" => flash.data = size,
            _ => {}
        }
    }
    Ok(flash)
}

/// The host's own run of the measurement programme (counts are zero; presses are real).
fn host_reference() -> Result<Vec<StrategyReport>, String> {
    let mut m = Measure::new(&NoCounter, HOSTILE_INPUTS);
    fig9_strategies(&mut m).map_err(|e| format!("press parameters rejected: {e}"))?;
    Ok(m.report.strategies.iter().flatten().copied().collect())
}

fn press_json(f_max: f32, position_error: f32, ticks: u64) -> String {
    format!(
        "{{\"f_max_n\": {}, \"position_error_mm\": {}, \"ticks\": {ticks}, \"f_max_bits\": \"0x{:08x}\", \"position_error_bits\": \"0x{:08x}\"}}",
        f_max,
        position_error as f64 * 1e3,
        f_max.to_bits(),
        position_error.to_bits()
    )
}

fn median(v: &mut [u64]) -> f64 {
    v.sort_unstable();
    let n = v.len();
    if n == 0 {
        f64::NAN
    } else if n % 2 == 1 {
        v[n / 2] as f64
    } else {
        (v[n / 2 - 1] + v[n / 2]) as f64 / 2.0
    }
}

/// Flash wait states of an STM32F4 at 168 MHz and 3.3 V (RM0090, Table 10).
const FLASH_WAIT_STATES: f64 = 5.0;
/// Bytes the flash interface fetches per access (one 128-bit line).
const FLASH_LINE_BYTES: f64 = 16.0;
/// Average Thumb-2 instruction size of the step's code, bytes: 3.4, from `llvm-objdump` of
/// the control image's step, guard, reachability and libm functions (the FPU instructions
/// are all 32-bit).
const BYTES_PER_INSTRUCTION: f64 = 3.4;

/// Cycles and µs at 168 MHz for `n` instructions under the two bounds of the cost model in
/// embedded/README.md: zero-wait (ART accelerator hits; one cycle per instruction, the
/// Cortex-M4's rate for ALU and single-precision FPU ops) and no-ART (every 16-byte line
/// fetched from flash stalls 5 wait states, nothing prefetched).
fn cycles_json(n: u64) -> String {
    let low = n as f64;
    let high = low * (1.0 + FLASH_WAIT_STATES * BYTES_PER_INSTRUCTION / FLASH_LINE_BYTES);
    format!(
        "{{\"cycles_zero_wait\": {low:.0}, \"cycles_no_art\": {high:.0}, \"us_zero_wait\": {:.3}, \"us_no_art\": {:.3}}}",
        low / F_CPU_HZ * 1e6,
        high / F_CPU_HZ * 1e6
    )
}

/// The name of the adaptive strategy in the report.
const ADAPTIVE: &str = "adaptive";
/// The classes of a regulating controller's tick, in report order (the feedback controller has
/// all six; a press without one of them reports the others).
const CONTROLLER_CLASSES: [&str; 6] = [
    "approach",
    "activation",
    "case1",
    "case2",
    "landing",
    "fault",
];

/// What the report gives for a regulating controller (feedback or adaptive): instructions per
/// class, their median and slowest, the hostile worst case, and cycles at 168 MHz.
struct Controller {
    counts: Vec<(&'static str, u64)>,
    median: f64,
    slowest_class: &'static str,
    ratio: f64,
    worst: u64,
    inputs: u64,
    /// `"class": [draws, max]` per class of the hostile search.
    draws: Vec<String>,
    /// `"class": {cycles}` per class, then `"worst"`.
    cycles: Vec<String>,
}

/// Reads the figures of controller `n` from the firmware report. With `all_classes` every one
/// of [`CONTROLLER_CLASSES`] must be there (the feedback press meets them all); otherwise the
/// classes the press met are reported.
fn controller(fw: &FirmwareReport, n: &str, all_classes: bool) -> Result<Controller, String> {
    let mut counts = Vec::new();
    for c in CONTROLLER_CLASSES {
        let key = format!("{n}.class.{c}");
        match fw.opt_uint(&key) {
            Some(k) => counts.push((c, k)),
            None if all_classes => return Err(format!("the firmware report lacks `{key}`")),
            None => {}
        }
    }
    let mut values: Vec<u64> = counts.iter().map(|&(_, k)| k).collect();
    let median = median(&mut values);
    let (slowest_class, slowest) = counts
        .iter()
        .copied()
        .max_by_key(|&(_, k)| k)
        .ok_or("no classes")?;
    let worst = fw.uint(&format!("{n}.hostile.worst"))?;
    let draws = Class::ALL
        .iter()
        .map(|c| {
            format!(
                "\"{}\": [{}, {}]",
                c.name(),
                fw.uint(&format!("{n}.hostile.draws.{}", c.name()))
                    .unwrap_or(0),
                fw.uint(&format!("{n}.hostile.max.{}", c.name()))
                    .unwrap_or(0)
            )
        })
        .collect();
    let cycles = counts
        .iter()
        .map(|(c, k)| format!("\"{c}\": {}", cycles_json(*k)))
        .chain(std::iter::once(format!(
            "\"worst\": {}",
            cycles_json(worst)
        )))
        .collect();
    Ok(Controller {
        median,
        slowest_class,
        ratio: slowest as f64 / median,
        worst,
        inputs: fw.uint(&format!("{n}.hostile.inputs"))?,
        draws,
        cycles,
        counts,
    })
}

/// The `"adaptive"` section: the press on the firmware and the host (bit for bit), the
/// instructions per class and the hostile worst case with their cycles at 168 MHz, and the
/// stack. Bit identity is already checked with every strategy; the worst case is held to the
/// feedback controller's goal, which is reported here and not enforced (embedded/README.md).
fn adaptive_json(
    fw: &FirmwareReport,
    h: &StrategyReport,
    failures: &mut Vec<String>,
) -> Result<String, String> {
    let n = ADAPTIVE;
    let f_max = fw.float(&format!("{n}.press.f_max"))?;
    let err = fw.float(&format!("{n}.press.position_error"))?;
    let ticks = fw.uint(&format!("{n}.press.ticks"))?;
    let identical = f_max.to_bits() == h.press.f_max.to_bits()
        && err.to_bits() == h.press.position_error.to_bits()
        && ticks == u64::from(h.press.ticks);
    let c = controller(fw, n, false)?;
    if c.inputs != u64::from(HOSTILE_INPUTS) {
        failures.push(format!(
            "{n} hostile: {} inputs drawn, expected {HOSTILE_INPUTS}",
            c.inputs
        ));
    }
    let classes: Vec<String> = c
        .counts
        .iter()
        .map(|(c, k)| format!("\"{c}\": {k}"))
        .collect();
    let stack = |k: &str| fw.uint(&format!("{n}.stack.{k}"));
    Ok(format!(
        "{{\"firmware\": {}, \"host_f32\": {}, \"bit_identical\": {identical}, \
\"instructions\": {{{}}}, \"instructions_median\": {}, \"instructions_slowest\": \"{}\", \"slowest_over_median\": {:.3}, \
\"instructions_worst\": {}, \"worst_within_goal\": {}, \"hostile\": {{\"inputs\": {}, \"seed\": {}, \"worst_from\": \"{}\", \"worst_to\": \"{}\", \"draws_and_max_per_class\": {{{}}}}}, \
\"cycles_168mhz\": {{{}}}, \"stack\": {{\"press\": {}, \"hostile\": {}, \"painted\": {}}}}}",
        press_json(f_max, err, ticks),
        press_json(h.press.f_max, h.press.position_error, h.press.ticks.into()),
        classes.join(", "),
        c.median,
        c.slowest_class,
        c.ratio,
        c.worst,
        c.worst <= u64::from(GOAL_WORST_INSTRUCTIONS),
        c.inputs,
        fw.uint(&format!("{n}.hostile.seed"))?,
        fw.get(&format!("{n}.hostile.worst_before"))?,
        fw.get(&format!("{n}.hostile.worst_after"))?,
        c.draws.join(", "),
        c.cycles.join(", "),
        stack("press")?,
        stack("hostile")?,
        stack("painted")?,
    ))
}

struct Args {
    report: String,
    elf: String,
    elf_press: Option<String>,
    shift: u32,
    check: bool,
}

fn parse_args() -> Result<Args, String> {
    let mut it = std::env::args().skip(1);
    let (mut report, mut elf, mut elf_press, mut shift, mut check) = (None, None, None, 10, false);
    while let Some(a) = it.next() {
        let mut value = || it.next().ok_or_else(|| format!("{a} needs a value"));
        match a.as_str() {
            "--report" => report = Some(value()?),
            "--elf" => elf = Some(value()?),
            "--elf-press" => elf_press = Some(value()?),
            "--icount-shift" => {
                shift = value()?
                    .parse()
                    .map_err(|e| format!("--icount-shift: {e}"))?
            }
            "--check" => check = true,
            _ => return Err(format!("unknown argument {a}")),
        }
    }
    Ok(Args {
        report: report.ok_or("--report FILE is required")?,
        elf: elf.ok_or("--elf FILE is required")?,
        elf_press,
        shift,
        check,
    })
}

fn run() -> Result<bool, String> {
    let args = parse_args()?;
    let text =
        std::fs::read_to_string(&args.report).map_err(|e| format!("{}: {e}", args.report))?;
    let fw = FirmwareReport::parse(&text)?;
    let host = host_reference()?;
    let mut failures: Vec<String> = Vec::new();

    // The presses, firmware against host, bit for bit.
    let mut strategies = Vec::new();
    let mut all_identical = true;
    for h in &host {
        let n = h.press.name;
        let (f_max, err) = (
            fw.float(&format!("{n}.press.f_max"))?,
            fw.float(&format!("{n}.press.position_error"))?,
        );
        let ticks = fw.uint(&format!("{n}.press.ticks"))?;
        let identical = f_max.to_bits() == h.press.f_max.to_bits()
            && err.to_bits() == h.press.position_error.to_bits()
            && ticks == u64::from(h.press.ticks);
        all_identical &= identical;
        if !identical {
            failures.push(format!(
                "{n}: firmware (F_max {f_max}, error {err}, {ticks} ticks) differs from the host f32 run (F_max {}, error {}, {} ticks)",
                h.press.f_max, h.press.position_error, h.press.ticks
            ));
        }
        if fw.get(&format!("{n}.press.stage"))? != "done" {
            failures.push(format!("{n}: the firmware press did not end in Done"));
        }
        if fw.uint(&format!("{n}.press.probe_agrees"))? != 1 {
            failures.push(format!("{n}: the probed press differs from the plain one"));
        }
        let classes: Vec<String> = Class::ALL
            .iter()
            .filter_map(|c| {
                fw.opt_uint(&format!("{n}.class.{}", c.name()))
                    .map(|k| format!("\"{}\": {k}", c.name()))
            })
            .collect();
        strategies.push(format!(
            "\"{n}\": {{\"firmware\": {}, \"host_f32\": {}, \"bit_identical\": {identical}, \"tick_max\": {}, \"tick_mean\": {:.1}, \"instructions\": {{{}}}, \"instructions_worst\": {}, \"stack_bytes\": {}}}",
            press_json(f_max, err, ticks),
            press_json(h.press.f_max, h.press.position_error, h.press.ticks.into()),
            fw.uint(&format!("{n}.press.tick_max"))?,
            fw.uint(&format!("{n}.press.tick_total"))? as f64 / ticks.max(1) as f64,
            classes.join(", "),
            fw.uint(&format!("{n}.hostile.worst"))?,
            fw.uint(&format!("{n}.stack.press"))?.max(fw.uint(&format!("{n}.stack.hostile"))?),
        ));
    }

    // The safety cases: the firmware's commands equal the host's (digest), every guarantee
    // held on the board, and each case ended in its fault.
    let mut host_safety = [trowel_firmware::safety::SafetyRecord::default(); MAX_STRATEGIES];
    trowel_firmware::safety::run(&mut host_safety)
        .map_err(|e| format!("safety parameters rejected: {e}"))?;
    let mut safety = Vec::new();
    for (h, hs) in host.iter().zip(host_safety.iter()) {
        let n = h.press.name;
        let digest = fw.uint(&format!("{n}.safety.digest"))?;
        let broken = fw.uint(&format!("{n}.safety.broken"))?;
        let ticks = fw.uint(&format!("{n}.safety.ticks"))?;
        let identical = digest == hs.digest && ticks == u64::from(hs.ticks);
        if !identical {
            failures.push(format!(
                "{n} safety: firmware commands (digest {digest:#x}, {ticks} ticks) differ from the host's ({:#x}, {} ticks)",
                hs.digest, hs.ticks
            ));
        }
        if broken != 0 || hs.broken != 0 {
            failures.push(format!(
                "{n} safety: {broken} guarantees broken on the firmware, {} on the host",
                hs.broken
            ));
        }
        let mut cases = Vec::new();
        for (case, want) in trowel_firmware::safety::CASES
            .iter()
            .zip(trowel_firmware::safety::EXPECTED)
        {
            let got = fw.uint(&format!("{n}.safety.{case}"))?;
            if got != u64::from(want) {
                failures.push(format!(
                    "{n} safety: {case} ended in fault {got}, expected {want}"
                ));
            }
            cases.push(format!("\"{case}\": {got}"));
        }
        safety.push(format!(
            "\"{n}\": {{\"bit_identical\": {identical}, \"broken\": {broken}, \"ticks\": {ticks}, \"digest\": \"{digest:#018x}\", \"fault_codes\": {{{}}}}}",
            cases.join(", ")
        ));
    }

    // The feedback controller: the figures.
    let fb = "feedback";
    let f_max = fw.float(&format!("{fb}.press.f_max"))?;
    let err = fw.float(&format!("{fb}.press.position_error"))?;
    let ticks = fw.uint(&format!("{fb}.press.ticks"))?;
    let h = host
        .iter()
        .find(|s| s.press.name == fb)
        .ok_or("the host ran no feedback press")?;
    let Controller {
        counts,
        median: med,
        slowest_class,
        ratio,
        worst,
        inputs,
        draws,
        cycles,
    } = controller(&fw, fb, true)?;
    let stack = ["press", "hostile"]
        .iter()
        .map(|k| fw.uint(&format!("{fb}.stack.{k}")))
        .collect::<Result<Vec<_>, _>>()?;
    // The adaptive controller, when the firmware ran it: the same figures in one section.
    let adaptive = match host.iter().find(|s| s.press.name == ADAPTIVE) {
        Some(h) => adaptive_json(&fw, h, &mut failures)?,
        None => "null".to_string(),
    };
    let stack_max = host
        .iter()
        .map(|s| {
            let n = s.press.name;
            Ok(fw
                .uint(&format!("{n}.stack.press"))?
                .max(fw.uint(&format!("{n}.stack.hostile"))?))
        })
        .collect::<Result<Vec<u64>, String>>()?
        .into_iter()
        .max()
        .unwrap_or(0);
    let flash = flash_of(&args.elf)?;
    let press_flash = args.elf_press.as_deref().map(flash_of).transpose()?;
    let kernels = ["tanh", "sqrt", "max", "div"]
        .iter()
        .map(|k| Ok(format!("\"{k}\": {}", fw.uint(&format!("kernel.{k}"))?)))
        .collect::<Result<Vec<_>, String>>()?;
    let cal_ticks = fw.uint("calibration.ticks_per_1024")?;
    let expected_ticks = 1024.0 * F_CPU_HZ * f64::from(1u32 << args.shift) * 1e-9;
    let nop_check = fw.uint("calibration.nop_check")?;

    // Goals and consistency.
    if nop_check != 256 {
        failures.push(format!("calibration: 256 nops counted as {nop_check}"));
    }
    if (cal_ticks as f64 - expected_ticks).abs() > 2.0 {
        failures.push(format!(
            "calibration: 1024 instructions took {cal_ticks} SysTick ticks, expected {expected_ticks:.1} (168 MHz, -icount shift={})",
            args.shift
        ));
    }
    if inputs != u64::from(HOSTILE_INPUTS) {
        failures.push(format!(
            "hostile: {inputs} inputs drawn, expected {HOSTILE_INPUTS}"
        ));
    }
    if worst > u64::from(GOAL_WORST_INSTRUCTIONS) {
        failures.push(format!(
            "goal: worst feedback step {worst} instructions > {GOAL_WORST_INSTRUCTIONS}"
        ));
    }
    let flash_goal_bytes = press_flash.as_ref().unwrap_or(&flash).text_rodata();
    if flash_goal_bytes >= GOAL_FLASH_BYTES {
        failures.push(format!(
            "goal: flash {flash_goal_bytes} bytes >= {GOAL_FLASH_BYTES}"
        ));
    }
    if stack_max >= GOAL_STACK_BYTES {
        failures.push(format!(
            "goal: stack {stack_max} bytes >= {GOAL_STACK_BYTES}"
        ));
    }
    // The 2x goal is reported, not enforced: see embedded/README.md (activation).
    let ratio_ok = ratio <= GOAL_SLOWEST_OVER_MEDIAN;

    let class_json: Vec<String> = counts
        .iter()
        .map(|(c, k)| format!("\"{c}\": {k}"))
        .collect();
    let flash_json = |f: &Flash| {
        format!(
            "{{\"text\": {}, \"rodata\": {}, \"vector_table\": {}, \"data\": {}, \"text_rodata\": {}, \"programmed\": {}}}",
            f.text,
            f.rodata,
            f.vector_table,
            f.data,
            f.text_rodata(),
            f.total()
        )
    };
    println!(
        "{{\"board\": \"netduinoplus2 (STM32F405RG, Cortex-M4F, 168 MHz) under qemu-system-arm -icount shift={shift}\", \
\"press\": {{\"strategy\": \"feedback\", \"f_d_n\": {F_D_N}, \"thickness_mm\": {THICKNESS_MM}, \"float\": \"f32\", \"control_hz\": 1000}}, \
\"firmware\": {}, \"host_f32\": {}, \"bit_identical\": {all_identical}, \
\"instructions\": {{{}}}, \"instructions_median\": {med}, \"instructions_slowest\": \"{slowest_class}\", \"slowest_over_median\": {ratio:.3}, \"slowest_within_2x\": {ratio_ok}, \
\"instructions_worst\": {worst}, \"hostile\": {{\"inputs\": {inputs}, \"seed\": {}, \"worst_from\": \"{}\", \"worst_to\": \"{}\", \"draws_and_max_per_class\": {{{}}}}}, \
\"cycles_168mhz\": {{{}}}, \"kernels_instructions\": {{{}}}, \
\"flash_bytes\": {}, \"flash\": {{\"control_image\": {}, \"measurement_image\": {}}}, \
\"stack_bytes\": {stack_max}, \"stack\": {{\"feedback_press\": {}, \"feedback_hostile\": {}, \"painted\": {}}}, \
\"strategies\": {{{}}}, \"adaptive\": {adaptive}, \"safety\": {{{}}}, \
\"calibration\": {{\"ticks_per_1024_instructions\": {cal_ticks}, \"expected\": {expected_ticks:.1}, \"nop_check_256\": {nop_check}}}, \
\"checks_failed\": {}}}",
        press_json(f_max, err, ticks),
        press_json(h.press.f_max, h.press.position_error, h.press.ticks.into()),
        class_json.join(", "),
        fw.uint(&format!("{fb}.hostile.seed"))?,
        fw.get(&format!("{fb}.hostile.worst_before"))?,
        fw.get(&format!("{fb}.hostile.worst_after"))?,
        draws.join(", "),
        cycles.join(", "),
        kernels.join(", "),
        flash_goal_bytes,
        press_flash
            .as_ref()
            .map(flash_json)
            .unwrap_or_else(|| "null".into()),
        flash_json(&flash),
        stack[0],
        stack[1],
        fw.uint(&format!("{fb}.stack.painted"))?,
        strategies.join(", "),
        safety.join(", "),
        failures.len(),
        shift = args.shift,
    );
    for f in &failures {
        eprintln!("check failed: {f}");
    }
    Ok(!args.check || failures.is_empty())
}

fn main() -> ExitCode {
    match run() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
