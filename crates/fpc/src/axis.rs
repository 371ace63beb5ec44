//! The 1-D axis plant: perfect velocity tracking along the press axis, so a press reproduces
//! the paper's Fig. 9 without an arm. The brick follows x̃ exactly and the mortar plant sees
//! the penetration x − x_contact.

use crate::{Fault, Measurement, Output, PressStrategy, Real, Stage, Unreachable};
use trowel_mortar::plant::MortarPlant;

/// Where the mortar is and how long a press may take, in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisScenario<T> {
    /// Mortar thickness under the brick, m (contact starts at x_d − (thickness − gap)).
    pub thickness: T,
    /// Final joint gap the target position leaves, m.
    pub gap: T,
    /// How far before contact the press starts, at rest, m.
    pub clearance: T,
    /// Longest press before it is cut off, s.
    pub max_time: T,
}

impl<T: Real> AxisScenario<T> {
    /// The paper's nominal press: 2.3 mm of mortar, 0.5 mm gap, starting 0.2 mm above contact.
    pub fn paper() -> Self {
        Self::with_thickness(T::lit(trowel_profile::PAPER_THICKNESS))
    }

    /// The paper's press with another mortar thickness (m).
    pub fn with_thickness(thickness: T) -> Self {
        Self {
            thickness,
            gap: T::lit(trowel_profile::PAPER_GAP),
            clearance: T::lit(0.2e-3),
            max_time: T::lit(30.0),
        }
    }
}

/// One tick of an axis press, for logging and plotting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tick<T> {
    /// Simulation time at the end of the tick, s.
    pub t: T,
    /// Brick position, m.
    pub x: T,
    /// Brick velocity, m/s.
    pub v: T,
    /// Contact force after the tick, N.
    pub f: T,
    /// The strategy's output for the tick.
    pub output: Output<T>,
}

/// What a press achieved.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PressSummary<T> {
    /// Peak contact force, N.
    pub f_max: T,
    /// Final position, m.
    pub x_final: T,
    /// Final position minus x_d, m.
    pub position_error: T,
    /// Final velocity, m/s.
    pub v_final: T,
    /// Time from first contact to rest, s.
    pub duration: T,
    /// Ticks simulated.
    pub ticks: u32,
    /// Stage at the end: Done, SafeStop, or another if `max_time` cut the press off.
    pub stage: Stage,
    /// The fault that stopped the press, if any.
    pub fault: Option<Fault>,
    /// Whether F_d was out of reach, by the strategy's verdict after the press
    /// ([`PressStrategy::verdict`]).
    pub unreachable: Option<Unreachable<T>>,
}

/// Runs one press on the axis plant at the strategy's control period and calls `on_tick`
/// after every tick. The plant starts unloaded; the loop stops at rest in Done or SafeStop.
pub fn run_axis_press<T, S, P, F>(
    strategy: &S,
    plant: &mut P,
    scenario: &AxisScenario<T>,
    mut on_tick: F,
) -> PressSummary<T>
where
    T: Real,
    S: PressStrategy<T>,
    P: MortarPlant<T>,
    F: FnMut(&Tick<T>),
{
    let cfg = strategy.params().config();
    let dt = cfg.dt;
    let x_contact = cfg.x_d - (scenario.thickness - scenario.gap);
    // The brick starts at rest, as the strategy's initial state has it: it ramps to v0 at A_m.
    let mut state = strategy.initial_state();
    plant.reset();
    let (mut x, mut v, mut f) = (x_contact - scenario.clearance, T::zero(), T::zero());
    let (mut f_max, mut t, mut t_contact) = (T::zero(), T::zero(), None);
    let max_ticks = (scenario.max_time / dt)
        .to_f64_lossless()
        .clamp(0.0, u32::MAX as f64) as u32;
    let mut ticks = 0;
    let mut stage = state.as_ref().stage;
    while ticks < max_ticks {
        let out = strategy.step(&mut state, &Measurement { x, f_c: f, dt });
        x = out.command.x_ref;
        v = out.command.v_ref;
        f = plant.step(x - x_contact, v, dt);
        t = t + dt;
        ticks += 1;
        if f > f_max {
            f_max = f;
        }
        if t_contact.is_none() && x > x_contact {
            t_contact = Some(t);
        }
        stage = out.stage;
        on_tick(&Tick {
            t,
            x,
            v,
            f,
            output: out,
        });
        if matches!(stage, Stage::Done | Stage::SafeStop) && v == T::zero() {
            break;
        }
    }
    PressSummary {
        f_max,
        x_final: x,
        position_error: x - cfg.x_d,
        v_final: v,
        duration: t - t_contact.unwrap_or(t),
        ticks,
        stage,
        fault: state.as_ref().fault,
        unreachable: strategy.verdict(&state),
    }
}
