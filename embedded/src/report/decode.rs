//! Reading a report back: the inverse of [`Report::encode`], for the host reference.
//!
//! The host holds the firmware's numbers against its own, so it needs them as the types the
//! firmware measured rather than as text; a reader beside the writer keeps the two one format.
//! Everything the report writes comes back exactly (floats as their bits). What it does not
//! write does not: a safety case's fault comes back as the variant its number names, with its
//! values 0. Strategies are known by [`NAMES`] and fill the slots in that order. Only the host
//! calls it, so it may use `core::fmt` for its messages: no firmware image links it.

use super::{Calibration, Kernels, Report, StackUse, StrategyReport, FOOTER, HEADER};
use crate::classes::Class;
use crate::hostile::Worst;
use crate::press::{PressRecord, NAMES};
use crate::safety::{SafetyRecord, CASES};
use core::fmt;
use core::str::FromStr;
use trowel_fpc::{Fault, Measurement, Signal, Stage};

/// Why a text is not a complete report.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DecodeError<'a> {
    /// The first line is not [`HEADER`] (`None`: there is no first line).
    NotAReport(Option<&'a str>),
    /// The firmware failed, and its `error` line says why.
    Firmware(&'a str),
    /// A line that is not `key value`.
    Malformed(&'a str),
    /// No [`FOOTER`] line: the report stops early.
    Truncated,
    /// A key the report must have, as its dot-separated parts.
    Missing(Key),
    /// A value that is not of its key's kind.
    BadValue {
        /// The key.
        key: Key,
        /// The value it carried.
        value: &'a str,
    },
}

/// A report key as its parts, at most four (`["feedback", "press", "ticks", ""]` is
/// `feedback.press.ticks`); the unused ones are empty.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Key(pub [&'static str; 4]);

impl Key {
    fn of(parts: &[&'static str]) -> Self {
        let mut key = [""; 4];
        for (slot, part) in key.iter_mut().zip(parts) {
            *slot = part;
        }
        Self(key)
    }
}

impl fmt::Display for Key {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, part) in self.0.iter().filter(|p| !p.is_empty()).enumerate() {
            if i > 0 {
                f.write_str(".")?;
            }
            f.write_str(part)?;
        }
        Ok(())
    }
}

impl fmt::Display for DecodeError<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotAReport(first) => write!(f, "not a firmware report (first line {first:?})"),
            Self::Firmware(what) => write!(f, "the firmware failed: {what}"),
            Self::Malformed(line) => write!(f, "malformed report line {line:?}"),
            Self::Truncated => f.write_str("the firmware report is truncated (no `end ok` line)"),
            Self::Missing(key) => write!(f, "the firmware report lacks `{key}`"),
            Self::BadValue { key, value } => write!(f, "`{key}`: bad value {value:?}"),
        }
    }
}

impl Report {
    /// Reads a report that [`Report::encode`] wrote, from [`HEADER`] to [`FOOTER`]: an `error`
    /// line from the firmware, a missing line or a value of the wrong kind is an error.
    pub fn decode(text: &str) -> Result<Self, DecodeError<'_>> {
        let l = Lines::new(text)?;
        let mut report = Report::default();
        let present = NAMES.iter().filter(|n| l.has(&[**n, "press", "f_max"]));
        let slots = report.strategies.iter_mut().zip(report.safety.iter_mut());
        for (name, (slot, safety)) in present.zip(slots) {
            *slot = Some(strategy(&l, name)?);
            *safety = SafetyRecord {
                digest: l.value(&[name, "safety", "digest"])?,
                broken: l.value(&[name, "safety", "broken"])?,
                ticks: l.value(&[name, "safety", "ticks"])?,
                faults: [None; CASES.len()],
            };
            for (case, f) in CASES.iter().zip(safety.faults.iter_mut()) {
                *f = l.parse(&[name, "safety", *case], |v| fault(v.parse().ok()?))?;
            }
        }
        report.calibration = Calibration {
            overhead_ticks: l.value(&["calibration", "overhead_ticks"])?,
            ticks_per_1024: l.value(&["calibration", "ticks_per_1024"])?,
            nop_check: l.value(&["calibration", "nop_check"])?,
        };
        report.kernels = Kernels {
            tanh: l.value(&["kernel", "tanh"])?,
            sqrt: l.value(&["kernel", "sqrt"])?,
            square_root: l.value(&["kernel", "square_root"])?,
            square_root_differs: l.value(&["kernel", "square_root_differs"])?,
            max: l.value(&["kernel", "max"])?,
            div: l.value(&["kernel", "div"])?,
        };
        Ok(report)
    }
}

/// What the report says of strategy `n`, but its safety cases.
fn strategy<'a>(l: &Lines<'a>, n: &'static str) -> Result<StrategyReport, DecodeError<'a>> {
    let mut s = StrategyReport::new(PressRecord {
        name: n,
        f_max: l.float(&[n, "press", "f_max"])?,
        position_error: l.float(&[n, "press", "position_error"])?,
        ticks: l.value(&[n, "press", "ticks"])?,
        stage: l.parse(&[n, "press", "stage"], stage)?,
        faulted: l.parse(&[n, "press", "faulted"], flag)?,
        unreachable: l.parse(&[n, "press", "unreachable"], flag)?,
        tick_max: l.value(&[n, "press", "tick_max"])?,
        tick_total: l.value(&[n, "press", "tick_total"])?,
    });
    s.probe_agrees = l.parse(&[n, "press", "probe_agrees"], flag)?;
    for (class, k) in Class::ALL.iter().zip(s.classes.iter_mut()) {
        let key = [n, "class", class.name()];
        *k = if l.has(&key) {
            Some(l.value(&key)?)
        } else {
            None
        };
    }
    if l.has(&[n, "hostile", "inputs"]) {
        let mut w = Worst {
            inputs: l.value(&[n, "hostile", "inputs"])?,
            seed: l.value(&[n, "hostile", "seed"])?,
            instructions: l.value(&[n, "hostile", "worst"])?,
            before: l.parse(&[n, "hostile", "worst_before"], stage)?,
            after: l.parse(&[n, "hostile", "worst_after"], stage)?,
            input: Measurement {
                x: l.float(&[n, "hostile", "worst_x"])?,
                f_c: l.float(&[n, "hostile", "worst_f_c"])?,
                dt: l.float(&[n, "hostile", "worst_dt"])?,
            },
            per_class: [0; Class::COUNT],
            max_per_class: [0; Class::COUNT],
        };
        for ((class, k), mx) in Class::ALL
            .iter()
            .zip(w.per_class.iter_mut())
            .zip(w.max_per_class.iter_mut())
        {
            *k = l.value(&[n, "hostile", "draws", class.name()])?;
            *mx = l.value(&[n, "hostile", "max", class.name()])?;
        }
        s.hostile = Some(w);
    }
    s.stack = StackUse {
        press: l.value(&[n, "stack", "press"])?,
        hostile: l.value(&[n, "stack", "hostile"])?,
        painted: l.value(&[n, "stack", "painted"])?,
    };
    Ok(s)
}

/// A report's `key value` lines, between its header and its footer, looked up by key.
struct Lines<'a>(&'a str);

impl<'a> Lines<'a> {
    /// The lines of `text`, once its header, its footer and every line's shape are checked.
    fn new(text: &'a str) -> Result<Self, DecodeError<'a>> {
        let mut lines = text.lines();
        match lines.next() {
            Some(HEADER) => {}
            other => return Err(DecodeError::NotAReport(other)),
        }
        for line in lines {
            if line == FOOTER {
                return Ok(Self(text));
            }
            if let Some(what) = line.strip_prefix("error ") {
                return Err(DecodeError::Firmware(what));
            }
            if !line.contains(' ') {
                return Err(DecodeError::Malformed(line));
            }
        }
        Err(DecodeError::Truncated)
    }

    /// The value of the last line with key `parts` (a repeated key's last value counts).
    fn get(&self, parts: &[&str]) -> Option<&'a str> {
        self.0
            .lines()
            .skip(1)
            .take_while(|line| *line != FOOTER)
            .filter_map(|line| line.split_once(' '))
            .filter(|(k, _)| k.split('.').eq(parts.iter().copied()))
            .last()
            .map(|(_, v)| v)
    }

    fn has(&self, parts: &[&str]) -> bool {
        self.get(parts).is_some()
    }

    /// The value of `key` through `read`, which gives `None` for a value of the wrong kind.
    fn parse<T>(
        &self,
        key: &[&'static str],
        read: impl FnOnce(&'a str) -> Option<T>,
    ) -> Result<T, DecodeError<'a>> {
        let v = self.get(key).ok_or(DecodeError::Missing(Key::of(key)))?;
        read(v).ok_or(DecodeError::BadValue {
            key: Key::of(key),
            value: v,
        })
    }

    /// A decimal value.
    fn value<T: FromStr>(&self, key: &[&'static str]) -> Result<T, DecodeError<'a>> {
        self.parse(key, |v| v.parse().ok())
    }

    /// A float, written as its bits: `0x` and hex digits.
    fn float(&self, key: &[&'static str]) -> Result<f32, DecodeError<'a>> {
        self.parse(key, |v| {
            u32::from_str_radix(v.strip_prefix("0x")?, 16)
                .ok()
                .map(f32::from_bits)
        })
    }
}

fn flag(v: &str) -> Option<bool> {
    match v {
        "0" => Some(false),
        "1" => Some(true),
        _ => None,
    }
}

fn stage(v: &str) -> Option<Stage> {
    Stage::from_name(v)
}

/// The fault a safety case's number names (`Fault::code`), its values 0: the report keeps only
/// the number. `Some(None)` is number 0, no fault; `None` a number no fault has.
fn fault(code: u32) -> Option<Option<Fault>> {
    let f = match code {
        0 => return Some(None),
        1 => Fault::NonFinite(Signal::Position),
        2 => Fault::NonFinite(Signal::Force),
        3 => Fault::BadDt(0.0),
        4 => Fault::OverForce {
            force: 0.0,
            limit: 0.0,
        },
        5 => Fault::TrackingError {
            measured: 0.0,
            expected: 0.0,
        },
        6 => Fault::NoContact { depth: 0.0 },
        7 => Fault::SensorSaturated {
            force: 0.0,
            limit: 0.0,
        },
        8 => Fault::BadZero {
            force: 0.0,
            zero: 0.0,
        },
        9 => Fault::ForceLost {
            force: 0.0,
            peak: 0.0,
        },
        _ => return None,
    };
    Some(Some(f))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::Sink;

    /// A report's bytes, in a buffer large enough for every strategy.
    struct Text {
        bytes: [u8; 1 << 15],
        len: usize,
    }

    impl Sink for Text {
        fn write(&mut self, bytes: &[u8]) {
            for b in bytes {
                if let Some(slot) = self.bytes.get_mut(self.len) {
                    *slot = *b;
                    self.len += 1;
                }
            }
        }
    }

    impl Text {
        fn of(report: &Report) -> Self {
            let mut t = Text {
                bytes: [0; 1 << 15],
                len: 0,
            };
            report.encode(&mut t);
            assert!(
                t.len < t.bytes.len(),
                "the buffer is too small for the report"
            );
            t
        }
        fn as_str(&self) -> &str {
            core::str::from_utf8(&self.bytes[..self.len]).expect("the report is text")
        }
    }

    /// A report with a distinct value in every field the format writes, and faults as decode
    /// gives them back (values 0).
    fn sample() -> Report {
        let mut report = Report::default();
        for (i, name) in NAMES.iter().enumerate().take(3) {
            let k = i as u32 + 1;
            let mut r = StrategyReport::new(PressRecord {
                name,
                f_max: 7.999 + k as f32,
                position_error: -1.5e-6 * k as f32,
                ticks: 1090 + k,
                stage: Stage::ALL[i + 3],
                faulted: i == 2,
                unreachable: i == 1,
                tick_max: 800 + k,
                tick_total: 500_000 + k,
            });
            r.probe_agrees = i != 1;
            // The classes a press did not meet are left out.
            r.classes = [
                Some(451),
                Some(846),
                Some(637),
                None,
                Some(594),
                Some(480),
                None,
            ];
            r.classes[i] = Some(400 + k);
            r.stack = StackUse {
                press: 768 + k,
                hostile: 1088 + k,
                painted: 13_396,
            };
            if i != 0 {
                r.hostile = Some(Worst {
                    inputs: 10_000,
                    seed: u64::MAX - u64::from(k),
                    instructions: 835 + k,
                    before: Stage::ALL[i],
                    after: Stage::ALL[5 - i],
                    input: Measurement {
                        x: -2e-3,
                        f_c: 1e30,
                        dt: -1e-3,
                    },
                    per_class: [39, 3, 9, 28, 0, 13, 9723 + k],
                    max_per_class: [464, 835, 640, 632, 0, 480, 443 + k],
                });
            }
            report.strategies[i] = Some(r);
            report.safety[i] = SafetyRecord {
                digest: 0x1bc9_8a95_6631_41ed + u64::from(k),
                broken: k - 1,
                ticks: 123_456 + k,
                faults: core::array::from_fn(|c| fault((c as u32 + k) % 10).unwrap()),
            };
        }
        report.calibration = Calibration {
            overhead_ticks: 3,
            ticks_per_1024: 176_161,
            nop_check: 256,
        };
        report.kernels = Kernels {
            tanh: 90,
            sqrt: 61,
            square_root: 18,
            square_root_differs: 0,
            max: 25,
            div: 14,
        };
        report
    }

    #[test]
    fn a_report_reads_back_as_it_was_written() {
        let report = sample();
        assert_eq!(Report::decode(Text::of(&report).as_str()), Ok(report));
    }

    #[test]
    fn a_nan_reads_back_bit_for_bit() {
        // A hostile worst input is often NaN, which no `==` compares: the bits and the text of
        // what decode gives back are those it read.
        let mut report = sample();
        let nan = f32::from_bits(0x7fc0_0001);
        let w = report.strategies[1]
            .as_mut()
            .and_then(|s| s.hostile.as_mut());
        w.expect("the sample's feedforward has a hostile search")
            .input
            .x = nan;
        let text = Text::of(&report);
        let decoded = Report::decode(text.as_str()).expect("the report decodes");
        let x = decoded.strategies[1]
            .and_then(|s| s.hostile)
            .map(|w| w.input.x);
        assert_eq!(x.map(f32::to_bits), Some(nan.to_bits()));
        assert_eq!(Text::of(&decoded).as_str(), text.as_str());
    }

    #[test]
    fn every_stage_and_fault_number_reads_back() {
        for s in Stage::ALL {
            assert_eq!(stage(s.name()), Some(s));
        }
        for code in 0..10 {
            let f = fault(code).expect("a fault number");
            assert_eq!(crate::safety::fault_code(f), code);
        }
        assert_eq!(fault(10), None);
    }

    #[test]
    fn a_broken_report_says_what_is_wrong() {
        let report = sample();
        let text = Text::of(&report);
        let full = text.as_str();
        assert_eq!(
            Report::decode("hello\n"),
            Err(DecodeError::NotAReport(Some("hello")))
        );
        let cut = full.strip_suffix("end ok\n").unwrap();
        assert_eq!(Report::decode(cut), Err(DecodeError::Truncated));
        let mut failed = Text {
            bytes: [0; 1 << 15],
            len: 0,
        };
        failed.write(HEADER.as_bytes());
        failed.write(b"\n");
        crate::report::error(&mut failed, "press parameters rejected");
        assert_eq!(
            Report::decode(failed.as_str()),
            Err(DecodeError::Firmware("press parameters rejected"))
        );
        // One line less, and the report says which.
        let dropped = "feedback.hostile.max.case2 632\n";
        let mut lacking = Text {
            bytes: [0; 1 << 15],
            len: 0,
        };
        let (before, after) = full.split_once(dropped).expect("the line is in the report");
        lacking.write(before.as_bytes());
        lacking.write(after.as_bytes());
        assert_eq!(
            Report::decode(lacking.as_str()),
            Err(DecodeError::Missing(Key([
                "feedback", "hostile", "max", "case2"
            ])))
        );
    }
}
