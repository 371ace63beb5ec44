//! The command line: `--report FILE --elf FILE [--elf-press FILE] [--icount-shift N] [--check]`.

/// What `scripts/firmware.sh` hands the host reference.
#[derive(Debug, PartialEq)]
pub struct Args {
    /// The report the firmware printed under QEMU.
    pub report: String,
    /// The measurement image (`trowel-firmware`).
    pub elf: String,
    /// The control image (`trowel-press`), whose flash the goal is about when it is given.
    pub elf_press: Option<String>,
    /// QEMU's `-icount shift`: 2^shift ns per instruction (10 unless given).
    pub shift: u32,
    /// Fail (exit 1) when a check fails, rather than only counting it in the JSON.
    pub check: bool,
}

/// Reads the arguments after the program's name.
pub fn parse(args: impl IntoIterator<Item = String>) -> Result<Args, String> {
    let mut it = args.into_iter();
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

#[cfg(test)]
mod tests {
    use super::*;

    fn parse_str(args: &str) -> Result<Args, String> {
        parse(args.split_whitespace().map(String::from))
    }

    #[test]
    fn what_firmware_sh_passes_is_read() {
        let a = parse_str("--report r.txt --elf fw.elf --elf-press p.elf --icount-shift 8 --check");
        assert_eq!(
            a,
            Ok(Args {
                report: "r.txt".into(),
                elf: "fw.elf".into(),
                elf_press: Some("p.elf".into()),
                shift: 8,
                check: true,
            })
        );
        let a = parse_str("--elf fw.elf --report r.txt").unwrap();
        assert_eq!((a.elf_press, a.shift, a.check), (None, 10, false));
    }

    #[test]
    fn a_wrong_command_line_says_why() {
        assert_eq!(
            parse_str("--elf fw.elf").unwrap_err(),
            "--report FILE is required"
        );
        assert_eq!(
            parse_str("--report r.txt").unwrap_err(),
            "--elf FILE is required"
        );
        assert_eq!(parse_str("--report").unwrap_err(), "--report needs a value");
        assert_eq!(
            parse_str("--verbose").unwrap_err(),
            "unknown argument --verbose"
        );
        assert!(parse_str("--report r --elf e --icount-shift ten")
            .unwrap_err()
            .starts_with("--icount-shift: "));
    }
}
