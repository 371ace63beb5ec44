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

mod args;
mod checks;
mod cost;
mod elf;
mod figures;
mod json;
mod output;
mod reference;

use std::process::ExitCode;
use trowel_firmware::Report;

/// The name of the controller whose figures are the JSON's top level.
const FEEDBACK: &str = "feedback";
/// The name of the adaptive controller, which has a section of its own.
const ADAPTIVE: &str = "adaptive";

fn run() -> Result<bool, String> {
    let args = args::parse(std::env::args().skip(1))?;
    let text =
        std::fs::read_to_string(&args.report).map_err(|e| format!("{}: {e}", args.report))?;
    let fw = Report::decode(&text).map_err(|e| e.to_string())?;
    let host = reference::run()?;
    let pairs = figures::pairs(&fw, &host)?;

    let fb = pairs
        .iter()
        .find(|p| p.name == FEEDBACK)
        .ok_or("the host ran no feedback press")?;
    let feedback = figures::controller(fb, true)?;
    let adaptive_pair = pairs.iter().find(|p| p.name == ADAPTIVE);
    let adaptive = adaptive_pair
        .map(|p| figures::controller(p, false))
        .transpose()?;
    let stack_bytes = pairs.iter().map(|p| p.stack_bytes()).max().unwrap_or(0);
    let flash = elf::flash_of(&args.elf)?;
    let press_flash = args.elf_press.as_deref().map(elf::flash_of).transpose()?;
    let goal_flash = press_flash.as_ref().unwrap_or(&flash);

    let failures = checks::failures(&checks::Run {
        pairs: &pairs,
        feedback: &feedback,
        adaptive: adaptive.as_ref(),
        calibration: &fw.calibration,
        kernels: &fw.kernels,
        shift: args.shift,
        flash: goal_flash,
        stack_bytes,
    });
    let strategies = pairs.iter().map(|p| Ok((p.name, output::Strategy::of(p)?)));
    json::print(&output::Output {
        board: format!(
            "netduinoplus2 (STM32F405RG, Cortex-M4F, 168 MHz) under qemu-system-arm -icount shift={}",
            args.shift
        ),
        press: output::Setup::feedback(),
        firmware: feedback.press.into(),
        host_f32: (&fb.host.press).into(),
        bit_identical: pairs.iter().all(|p| p.identical()),
        spread: (&feedback).into(),
        slowest_within_2x: output::within_2x(&feedback),
        instructions_worst: feedback.hostile.instructions,
        hostile: feedback.hostile.into(),
        cycles_168mhz: output::Cycles::per_class(&feedback),
        kernels_instructions: (&fw.kernels).into(),
        flash_bytes: goal_flash.text_rodata(),
        flash: output::Images {
            control_image: press_flash.as_ref().map(Into::into),
            measurement_image: (&flash).into(),
        },
        stack_bytes,
        stack: (&fb.fw.stack).into(),
        strategies: strategies.collect::<Result<_, String>>()?,
        adaptive: adaptive_pair
            .zip(adaptive.as_ref())
            .map(|(p, c)| output::Adaptive::of(p, c)),
        safety: pairs.iter().map(|p| (p.name, p.into())).collect(),
        calibration: output::Calibration::of(&fw.calibration, args.shift),
        checks_failed: failures.len(),
    })?;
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
