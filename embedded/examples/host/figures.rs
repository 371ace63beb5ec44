//! The firmware's figures beside the host's: one [`Pair`] per strategy, and what a regulating
//! controller's instruction counts come to ([`Controller`]).

use crate::reference::Host;
use trowel_firmware::hostile::Worst;
use trowel_firmware::press::PressRecord;
use trowel_firmware::report::StrategyReport;
use trowel_firmware::safety::SafetyRecord;
use trowel_firmware::{Class, Report};

/// One strategy as the firmware and the host ran it.
pub struct Pair<'a> {
    /// The strategy's name.
    pub name: &'static str,
    /// The firmware's measurement.
    pub fw: &'a StrategyReport,
    /// The firmware's safety cases.
    pub fw_safety: &'a SafetyRecord,
    /// The host's measurement.
    pub host: &'a StrategyReport,
    /// The host's safety cases.
    pub host_safety: &'a SafetyRecord,
}

impl<'a> Pair<'a> {
    /// Whether the two presses agree bit for bit.
    pub fn identical(&self) -> bool {
        let (f, h) = (&self.fw.press, &self.host.press);
        f.f_max.to_bits() == h.f_max.to_bits()
            && f.position_error.to_bits() == h.position_error.to_bits()
            && f.ticks == h.ticks
    }

    /// Whether the firmware's safety cases gave the host's commands (digest) and ticks.
    pub fn safety_identical(&self) -> bool {
        self.fw_safety.digest == self.host_safety.digest
            && self.fw_safety.ticks == self.host_safety.ticks
    }

    /// The firmware's hostile search.
    pub fn hostile(&self) -> Result<&'a Worst, String> {
        let n = self.name;
        let w = self.fw.hostile.as_ref();
        w.ok_or_else(|| format!("the firmware report lacks `{n}.hostile.worst`"))
    }

    /// The firmware's deeper stack of the press and the hostile loop, bytes.
    pub fn stack_bytes(&self) -> u32 {
        self.fw.stack.press.max(self.fw.stack.hostile)
    }
}

/// The host's strategies, each with the firmware's of the same name.
pub fn pairs<'a>(fw: &'a Report, host: &'a Host) -> Result<Vec<Pair<'a>>, String> {
    host.strategies
        .iter()
        .zip(&host.safety)
        .map(|(h, host_safety)| {
            let name = h.press.name;
            let (fw, fw_safety) = fw
                .strategies
                .iter()
                .zip(&fw.safety)
                .find_map(|(s, safety)| {
                    s.as_ref()
                        .filter(|s| s.press.name == name)
                        .zip(Some(safety))
                })
                .ok_or_else(|| format!("the firmware report lacks `{name}.press.f_max`"))?;
            Ok(Pair {
                name,
                fw,
                fw_safety,
                host: h,
                host_safety,
            })
        })
        .collect()
}

/// The classes of a regulating controller's tick, in report order (the feedback controller has
/// all six; a press without one of them reports the others).
const CONTROLLER_CLASSES: [Class; 6] = [
    Class::Approach,
    Class::Activation,
    Class::Case1,
    Class::Case2,
    Class::Landing,
    Class::Fault,
];

/// What the report gives for a regulating controller (feedback or adaptive).
pub struct Controller<'a> {
    /// The firmware's press.
    pub press: &'a PressRecord,
    /// Instructions of the first tick of each class it met.
    pub counts: Vec<(&'static str, u32)>,
    /// Their median.
    pub median: f64,
    /// The class of the slowest.
    pub slowest_class: &'static str,
    /// The slowest over the median.
    pub ratio: f64,
    /// The hostile search.
    pub hostile: &'a Worst,
}

/// The figures of `p`'s firmware run. With `all_classes` every one of [`CONTROLLER_CLASSES`]
/// must be there (the feedback press meets them all); otherwise those the press met count.
pub fn controller<'a>(p: &Pair<'a>, all_classes: bool) -> Result<Controller<'a>, String> {
    let mut counts = Vec::new();
    for c in CONTROLLER_CLASSES {
        match p.fw.classes.get(c.index()).copied().flatten() {
            Some(k) => counts.push((c.name(), k)),
            None if all_classes => {
                return Err(format!(
                    "the firmware report lacks `{}.class.{}`",
                    p.name,
                    c.name()
                ))
            }
            None => {}
        }
    }
    let mut values: Vec<u64> = counts.iter().map(|&(_, k)| k.into()).collect();
    let median = median(&mut values);
    let (slowest_class, slowest) = counts
        .iter()
        .copied()
        .max_by_key(|&(_, k)| k)
        .ok_or("no classes")?;
    Ok(Controller {
        press: &p.fw.press,
        median,
        slowest_class,
        ratio: f64::from(slowest) / median,
        hostile: p.hostile()?,
        counts,
    })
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

#[cfg(test)]
mod tests {
    use super::median;

    #[test]
    fn the_median_of_an_even_count_is_the_mean_of_the_middle_two() {
        assert_eq!(median(&mut [846, 451, 637]), 637.0);
        assert_eq!(median(&mut [451, 846, 637, 594, 480, 339]), 537.0);
        assert!(median(&mut []).is_nan());
    }
}
