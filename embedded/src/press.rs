//! The Fig. 9 press that the firmware and the host reference both run, defined once.
//!
//! F_d = 8 N into 2.5 mm of the paper's mortar on the 1-D axis plant (perfect velocity
//! tracking, rate-form mortar), at the paper's settings and a 1 kHz loop, in f32. The press
//! loop is `trowel_fpc::axis::run_axis_press`, the one the f64 tests of Fig. 9 use. Strategies
//! are handed to a [`StrategyVisitor`], so a new strategy is one more `visit` line in
//! [`fig9_strategies`] and every measurement picks it up.

use core::hint::black_box;
use trowel_fpc::axis::{run_axis_press, AxisScenario, PressSummary};
#[cfg(feature = "adaptive")]
use trowel_fpc::Adaptive;
use trowel_fpc::{
    AdaptiveConfig, ConstantVelocity, Feedback, FeedforwardPlayback, Method, ParamError,
    PressConfig, PressParams, PressStrategy, Real, Stage,
};
use trowel_mortar::plant::Rate;
use trowel_mortar::Identified;

/// Desired peak force of the press, N (Fig. 9 (a)).
pub const F_D_N: f64 = 8.0;
/// Mortar thickness under the brick, mm (one of Fig. 9 (a)'s 2.3-2.7 mm).
pub const THICKNESS_MM: f64 = 2.5;
/// Room in a report for this many strategies: constant, feedforward, feedback, adaptive.
pub const MAX_STRATEGIES: usize = 4;
/// The strategies' names in visit order, as the report writes them ([`Method::name`]); the
/// report's reader knows a strategy by them (an image without the adaptive strategy just never
/// writes the last). The firmware visits each strategy as its own type rather than through
/// `trowel_fpc::AnyStrategy`, so each one's instructions per tick are counted without the
/// dispatch.
pub const NAMES: [&str; MAX_STRATEGIES] = [
    Method::Constant.name(),
    Method::Feedforward.name(),
    Method::Feedback.name(),
    Method::Adaptive.name(),
];

/// The axis scenario: [`THICKNESS_MM`] of mortar, the paper's 0.5 mm gap and 0.2 mm approach.
pub fn scenario() -> AxisScenario<f32> {
    // Opaque to the optimiser, so the firmware's panic proof covers every thickness.
    AxisScenario::with_thickness(black_box(f32::lit(THICKNESS_MM * 1e-3)))
}

/// The paper's simulation settings (Sec. 3.4.2) with F_d = [`F_D_N`], validated.
pub fn params() -> Result<PressParams<f32>, ParamError> {
    let cfg = PressConfig {
        f_d: f32::lit(F_D_N),
        ..PressConfig::paper()
    };
    PressParams::new(black_box(cfg))
}

/// Receives each strategy of the press in turn, whatever its concrete type.
pub trait StrategyVisitor {
    /// Called once per strategy, in report order.
    fn visit<S: PressStrategy<f32>>(&mut self, name: &'static str, strategy: &S);
}

/// Builds the strategies of Fig. 9 / Table 3 and hands each to `visitor`: the 1 mm/s baseline,
/// feedforward playback planned for the nominal 2.3 mm (so it overshoots at 2.5 mm, as in the
/// paper), the force-position feedback controller (Table 1, Eq. 13-22), and, with the
/// `adaptive` feature, the adaptive controller (the same regulator on an online mortar
/// estimate, started from the identified model).
pub fn fig9_strategies<V: StrategyVisitor>(visitor: &mut V) -> Result<(), ParamError> {
    strategies(params()?, visitor)
}

/// The paper's settings with a 4 N load cell (`sensor_range`): the safety case of a cell too
/// small for F_d, which must end in `SensorSaturated`.
pub fn saturating_params() -> Result<PressParams<f32>, ParamError> {
    let cfg = PressConfig {
        f_d: f32::lit(F_D_N),
        sensor_range: f32::lit(4.0),
        ..PressConfig::paper()
    };
    PressParams::new(black_box(cfg))
}

/// The strategies of [`fig9_strategies`] on `params`, handed to `visitor` in report order.
pub fn strategies<V: StrategyVisitor>(
    params: PressParams<f32>,
    visitor: &mut V,
) -> Result<(), ParamError> {
    let mortar = Identified::<f32>::paper();
    let nominal = AxisScenario::<f32>::paper();
    #[cfg_attr(not(feature = "adaptive"), allow(unused_variables))]
    let [constant, feedforward, feedback, adaptive] = NAMES;
    visitor.visit(constant, &ConstantVelocity::at_v0(params));
    visitor.visit(
        feedforward,
        &FeedforwardPlayback::new(params, &mortar, nominal.thickness, nominal.gap)?,
    );
    visitor.visit(feedback, &Feedback::new(params, mortar));
    // Behind a feature until the core's estimator is panic-free (Cargo.toml, README.md).
    #[cfg(feature = "adaptive")]
    visitor.visit(
        adaptive,
        &Adaptive::new(params, mortar, adaptive_config(&params))?,
    );
    Ok(())
}

/// The adaptive strategy's configuration for this press: the defaults for a load cell read at
/// the control rate of `params` (1 kHz) with no filter and no delay, which is what the axis
/// plant gives (an exact, immediate reading). Relaxation stays off (τ = 0), as in the paper's
/// model that the plant integrates; `crates/sim` sets τ and ρ from a hold test only because
/// its plants can relax. Opaque to the optimiser, as [`params`] is, so the panic proof covers
/// every configuration `Adaptive::new` accepts. The `shaped` feature adds a power-shaped
/// stiffening, to count that configuration.
pub fn adaptive_config(params: &PressParams<f32>) -> AdaptiveConfig<f32> {
    let cfg = AdaptiveConfig::for_period(params.config().dt);
    // With `shaped`, a loading test's power law p^1.5 from 0.22 mm: the plant stays the paper's
    // straight mortar, so the estimate drives q down, but every tick takes the shaped path.
    #[cfg(feature = "shaped")]
    let cfg = AdaptiveConfig {
        stiffening: 1.5e6,
        stiffening_exponent: 1.5,
        stiffening_origin: 2.2e-4,
        ..cfg
    };
    black_box(cfg)
}

/// One press on the axis plant of [`scenario`], with the paper's mortar as the plant.
pub fn press<S: PressStrategy<f32>>(strategy: &S) -> PressSummary<f32> {
    let mut plant = Rate::new(Identified::<f32>::paper());
    run_axis_press(strategy, &mut plant, &scenario(), |_| {})
}

/// What the report keeps of one press.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PressRecord {
    /// The strategy's name.
    pub name: &'static str,
    /// Peak contact force F_max, N.
    pub f_max: f32,
    /// Final position minus x_d, m.
    pub position_error: f32,
    /// Control ticks (1 ms each) until rest.
    pub ticks: u32,
    /// Stage at the end (Done for a press that finished).
    pub stage: Stage,
    /// Whether a fault stopped the press.
    pub faulted: bool,
    /// Whether F_d was reported unreachable: the strategy's verdict after the press.
    pub unreachable: bool,
    /// Most instructions one tick's `step` took (0 where nothing counts).
    pub tick_max: u32,
    /// Instructions of all ticks' `step` together.
    pub tick_total: u32,
}

impl PressRecord {
    /// The record of `summary`, before any instruction counts.
    pub fn new(name: &'static str, summary: &PressSummary<f32>) -> Self {
        Self {
            name,
            f_max: summary.f_max,
            position_error: summary.position_error,
            ticks: summary.ticks,
            stage: summary.stage,
            faulted: summary.fault.is_some(),
            unreachable: summary.unreachable.is_some(),
            tick_max: 0,
            tick_total: 0,
        }
    }
}
