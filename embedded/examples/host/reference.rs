//! The host's own run of the firmware library: the independent execution the firmware's
//! numbers are held against (counts are zero here; presses and safety cases are real).

use trowel_firmware::measure::{Measure, HOSTILE_INPUTS};
use trowel_firmware::report::StrategyReport;
use trowel_firmware::safety::SafetyRecord;
use trowel_firmware::{fig9_strategies, NoCounter, MAX_STRATEGIES};

/// What the host measured, in the firmware's visit order.
pub struct Host {
    /// The presses, with their classes, hostile search and (zero) stack.
    pub strategies: Vec<StrategyReport>,
    /// The safety cases, per strategy in the order of `strategies`.
    pub safety: [SafetyRecord; MAX_STRATEGIES],
}

/// Runs the measurement programme and the safety cases on the host.
pub fn run() -> Result<Host, String> {
    let mut m = Measure::new(&NoCounter, HOSTILE_INPUTS);
    fig9_strategies(&mut m).map_err(|e| format!("press parameters rejected: {e}"))?;
    let mut safety = [SafetyRecord::default(); MAX_STRATEGIES];
    trowel_firmware::safety::run(&mut safety)
        .map_err(|e| format!("safety parameters rejected: {e}"))?;
    Ok(Host {
        strategies: m.report.strategies.iter().flatten().copied().collect(),
        safety,
    })
}
