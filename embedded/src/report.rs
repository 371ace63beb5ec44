//! What the firmware prints, as `key value` lines, written without `core::fmt`.
//!
//! Floats go out as their IEEE-754 bit patterns (`0x41000000`), so the host compares the
//! firmware's numbers with its own bit for bit and no float formatting (whose panic paths would
//! break the firmware's no-panic link) is needed on the target. Integers are decimal. The host
//! reference (`examples/host/`) reads the lines back with [`Report::decode`] and renders the JSON.

use crate::classes::Class;
use crate::hostile::Worst;
use crate::press::{PressRecord, MAX_STRATEGIES};

/// First line of a report: its format and version.
pub const HEADER: &str = "trowel-firmware 1";
/// Last line of a complete report.
pub const FOOTER: &str = "end ok";

/// Where report bytes go (semihosting on the target, a buffer in tests).
pub trait Sink {
    /// Writes all of `bytes`.
    fn write(&mut self, bytes: &[u8]);
}

/// How SysTick was turned into instruction counts.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Calibration {
    /// Timer ticks of an empty counting window.
    pub overhead_ticks: u32,
    /// Timer ticks of 1024 `nop`s, less the overhead: 1024 × 168 MHz × 2^shift ns.
    pub ticks_per_1024: u32,
    /// A block of 256 `nop`s counted with that calibration: must read 256.
    pub nop_check: u32,
}

/// Stack high-water marks, bytes below the caller's stack pointer (painting, `src/main.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StackUse {
    /// The press (strategy + axis plant + loop), bytes.
    pub press: u32,
    /// The hostile-input loop (counted steps on copied states), bytes.
    pub hostile: u32,
    /// Size of the painted region, bytes (a mark equal to it would mean the paint ran out).
    pub painted: u32,
}

/// Instructions of the float kernels the control step calls out of line on a Cortex-M4F.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Kernels {
    /// `tanh` (libm's `tanhf`, through `expm1f`) at 0.3: the tanh law of Table 1.
    pub tanh: u32,
    /// `sqrt` (libm's `sqrtf`), which the core no longer calls: the cost VSQRT saves.
    pub sqrt: u32,
    /// `Real::square_root` (VSQRT.F32 through a core register): v_fit, the trapezoid peak and
    /// the covariance clamp.
    pub square_root: u32,
    /// Of [`crate::measure::SQUARE_ROOT_INPUTS`] f32 bit patterns (edge cases, then random
    /// draws), how many roots `Real::square_root` gave other than libm's `sqrtf` (NaN against
    /// NaN agrees): must be 0.
    pub square_root_differs: u32,
    /// `f32::max` (`fmaxf`; FPv4 has no VMAXNM): the guard's clamps.
    pub max: u32,
    /// One f32 division (VDIV, inline), for comparison.
    pub div: u32,
}

/// Everything measured for one strategy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StrategyReport {
    /// The press and its per-tick counts.
    pub press: PressRecord,
    /// Whether the press re-run through the [`crate::Probe`] gave the same summary, bit for bit.
    pub probe_agrees: bool,
    /// Instructions of the first tick of each class ([`Class::ALL`] order; `None` where the
    /// press has no such tick).
    pub classes: [Option<u32>; Class::COUNT],
    /// The hostile-input search.
    pub hostile: Option<Worst>,
    /// Stack high-water marks.
    pub stack: StackUse,
}

impl StrategyReport {
    /// A report of `press` with nothing measured yet.
    pub fn new(press: PressRecord) -> Self {
        Self {
            press,
            probe_agrees: true,
            classes: [None; Class::COUNT],
            hostile: None,
            stack: StackUse::default(),
        }
    }
}

/// Everything one firmware run measured.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Report {
    /// The strategies, in the order [`crate::fig9_strategies`] visits them.
    pub strategies: [Option<StrategyReport>; MAX_STRATEGIES],
    /// Timer calibration.
    pub calibration: Calibration,
    /// The float kernels the step calls.
    pub kernels: Kernels,
    /// The safety cases, per strategy in the order of `strategies`.
    pub safety: [crate::safety::SafetyRecord; MAX_STRATEGIES],
}

/// Decimal digits of `n`, most significant first, in `buf`; returns the used tail.
fn decimal(mut n: u64, buf: &mut [u8; 20]) -> &[u8] {
    let mut i = buf.len();
    loop {
        i -= 1;
        if let Some(d) = buf.get_mut(i) {
            *d = b'0' + (n % 10) as u8;
        }
        n /= 10;
        if n == 0 || i == 0 {
            break;
        }
    }
    buf.get(i..).unwrap_or(&[])
}

/// `0x` and eight hex digits of `bits`.
fn hex32(bits: u32) -> [u8; 10] {
    let mut out = *b"0x00000000";
    for (k, d) in out.iter_mut().skip(2).enumerate() {
        let nibble = (bits >> (28 - 4 * k as u32)) & 0xf;
        *d = b"0123456789abcdef"[nibble as usize & 0xf];
    }
    out
}

struct Lines<'a, W: Sink>(&'a mut W);

impl<W: Sink> Lines<'_, W> {
    fn key(&mut self, parts: &[&str]) {
        for (i, p) in parts.iter().enumerate() {
            if i > 0 {
                self.0.write(b".");
            }
            self.0.write(p.as_bytes());
        }
        self.0.write(b" ");
    }
    fn uint(&mut self, parts: &[&str], n: u64) {
        self.key(parts);
        let mut buf = [0u8; 20];
        self.0.write(decimal(n, &mut buf));
        self.0.write(b"\n");
    }
    fn float(&mut self, parts: &[&str], x: f32) {
        self.key(parts);
        self.0.write(&hex32(x.to_bits()));
        self.0.write(b"\n");
    }
    fn text(&mut self, parts: &[&str], s: &str) {
        self.key(parts);
        self.0.write(s.as_bytes());
        self.0.write(b"\n");
    }
}

impl Report {
    /// Writes the report as lines, from [`HEADER`] to [`FOOTER`].
    pub fn encode<W: Sink>(&self, sink: &mut W) {
        sink.write(HEADER.as_bytes());
        sink.write(b"\n");
        let mut l = Lines(sink);
        for (i, s) in self.strategies.iter().flatten().enumerate() {
            let (n, p) = (s.press.name, &s.press);
            l.float(&[n, "press", "f_max"], p.f_max);
            l.float(&[n, "press", "position_error"], p.position_error);
            l.uint(&[n, "press", "ticks"], p.ticks.into());
            l.text(&[n, "press", "stage"], p.stage.name());
            l.uint(&[n, "press", "faulted"], p.faulted.into());
            l.uint(&[n, "press", "unreachable"], p.unreachable.into());
            l.uint(&[n, "press", "tick_max"], p.tick_max.into());
            l.uint(&[n, "press", "tick_total"], p.tick_total.into());
            l.uint(&[n, "press", "probe_agrees"], s.probe_agrees.into());
            for (class, k) in Class::ALL.iter().zip(s.classes.iter()) {
                if let Some(k) = k {
                    l.uint(&[n, "class", class.name()], (*k).into());
                }
            }
            if let Some(w) = &s.hostile {
                l.uint(&[n, "hostile", "inputs"], w.inputs.into());
                l.uint(&[n, "hostile", "seed"], w.seed);
                l.uint(&[n, "hostile", "worst"], w.instructions.into());
                l.text(&[n, "hostile", "worst_before"], w.before.name());
                l.text(&[n, "hostile", "worst_after"], w.after.name());
                l.float(&[n, "hostile", "worst_x"], w.input.x);
                l.float(&[n, "hostile", "worst_f_c"], w.input.f_c);
                l.float(&[n, "hostile", "worst_dt"], w.input.dt);
                for ((class, k), mx) in Class::ALL
                    .iter()
                    .zip(w.per_class.iter())
                    .zip(w.max_per_class.iter())
                {
                    l.uint(&[n, "hostile", "draws", class.name()], (*k).into());
                    l.uint(&[n, "hostile", "max", class.name()], (*mx).into());
                }
            }
            if let Some(r) = self.safety.get(i) {
                l.uint(&[n, "safety", "digest"], r.digest);
                l.uint(&[n, "safety", "broken"], r.broken.into());
                l.uint(&[n, "safety", "ticks"], r.ticks.into());
                for (case, f) in crate::safety::CASES.iter().zip(r.faults.iter()) {
                    l.uint(&[n, "safety", case], crate::safety::fault_code(*f).into());
                }
            }
            l.uint(&[n, "stack", "press"], s.stack.press.into());
            l.uint(&[n, "stack", "hostile"], s.stack.hostile.into());
            l.uint(&[n, "stack", "painted"], s.stack.painted.into());
        }
        let c = &self.calibration;
        l.uint(&["calibration", "overhead_ticks"], c.overhead_ticks.into());
        l.uint(&["calibration", "ticks_per_1024"], c.ticks_per_1024.into());
        l.uint(&["calibration", "nop_check"], c.nop_check.into());
        let k = &self.kernels;
        l.uint(&["kernel", "tanh"], k.tanh.into());
        l.uint(&["kernel", "sqrt"], k.sqrt.into());
        l.uint(&["kernel", "square_root"], k.square_root.into());
        l.uint(
            &["kernel", "square_root_differs"],
            k.square_root_differs.into(),
        );
        l.uint(&["kernel", "max"], k.max.into());
        l.uint(&["kernel", "div"], k.div.into());
        sink.write(FOOTER.as_bytes());
        sink.write(b"\n");
    }
}

/// Writes one `error <what>` line: the firmware's way of failing with a reason.
pub fn error<W: Sink>(sink: &mut W, what: &str) {
    sink.write(b"error ");
    sink.write(what.as_bytes());
    sink.write(b"\n");
}

mod decode;
pub use decode::DecodeError;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_written_exactly() {
        let mut buf = [0u8; 20];
        assert_eq!(decimal(0, &mut buf), b"0");
        assert_eq!(decimal(1_234_567_890_123, &mut buf), b"1234567890123");
        assert_eq!(decimal(u64::MAX, &mut buf), b"18446744073709551615");
        assert_eq!(&hex32(8.0f32.to_bits()), b"0x41000000");
        assert_eq!(&hex32(0xdead_beef), b"0xdeadbeef");
    }
}
