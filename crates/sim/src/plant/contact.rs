//! The brick's contact with its mortar: the plant's own mortar law (not the controller's
//! model), drawn per brick, and the gripper between the tool and the brick, whose compliance
//! lets the brick lag the commanded pose under load.

use serde::{Deserialize, Serialize};
use trowel_mortar::plant::{MortarPlant, Rate, Relaxing};
use trowel_mortar::{HuntCrossley, Identified, ModelError, Papanastasiou};

/// Secant iterations of the compliance solve; the residual is monotonic and nearly linear, so
/// a handful reach rounding.
const COMPLIANCE_ITERATIONS: usize = 6;

/// The law one brick's mortar follows in the simulation, with its parameters (SI).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(tag = "law", rename_all = "snake_case")]
pub enum PlantMortar {
    /// The rate form (Eq. 30) of F = (a v + b) p.
    Identified {
        /// a, N·s/m².
        a: f64,
        /// b, N/m.
        b: f64,
    },
    /// The rate form of the Hunt-Crossley law F = (k + c v) pⁿ.
    HuntCrossley {
        /// k, N/mⁿ.
        k: f64,
        /// c, N·s/mⁿ⁺¹.
        c: f64,
        /// The exponent n.
        n: f64,
    },
    /// A standard linear solid on F = (a v + b) p: part of the force relaxes with time
    /// constant `tau`, a fraction `ratio` of the elastic stiffness never does.
    Relaxing {
        /// a, N·s/m².
        a: f64,
        /// b, N/m.
        b: f64,
        /// Relaxation time τ, s.
        tau: f64,
        /// Equilibrium fraction ρ of the elastic stiffness.
        ratio: f64,
    },
    /// Two standard linear solids in parallel on F = (a v + b) p, one Maxwell arm each: the
    /// relaxing part is shared between `tau` (weight 1 − `weight2`) and `tau2`; the fraction
    /// `ratio` of the elastic stiffness never relaxes.
    Relaxing2 {
        /// a, N·s/m².
        a: f64,
        /// b, N/m.
        b: f64,
        /// Relaxation time of the first arm, s.
        tau: f64,
        /// Relaxation time of the second arm, s.
        tau2: f64,
        /// Share of the relaxing part in the second arm.
        weight2: f64,
        /// Equilibrium fraction ρ of the elastic stiffness.
        ratio: f64,
    },
    /// The rate form of F = (a v + b (1 − e^(−v/v_y))) p: a yield part that fades below the
    /// yield speed v_y.
    Papanastasiou {
        /// a, N·s/m².
        a: f64,
        /// b, N/m.
        b: f64,
        /// Yield speed v_y, m/s.
        v_y: f64,
    },
}

impl PlantMortar {
    /// The same law with every force scaled by `s` > 0 (a softer or stiffer batch).
    pub fn scaled(self, s: f64) -> PlantMortar {
        match self {
            PlantMortar::Identified { a, b } => PlantMortar::Identified { a: a * s, b: b * s },
            PlantMortar::HuntCrossley { k, c, n } => PlantMortar::HuntCrossley {
                k: k * s,
                c: c * s,
                n,
            },
            PlantMortar::Relaxing { a, b, tau, ratio } => PlantMortar::Relaxing {
                a: a * s,
                b: b * s,
                tau,
                ratio,
            },
            PlantMortar::Relaxing2 {
                a,
                b,
                tau,
                tau2,
                weight2,
                ratio,
            } => PlantMortar::Relaxing2 {
                a: a * s,
                b: b * s,
                tau,
                tau2,
                weight2,
                ratio,
            },
            PlantMortar::Papanastasiou { a, b, v_y } => PlantMortar::Papanastasiou {
                a: a * s,
                b: b * s,
                v_y,
            },
        }
    }

    /// The plant in its unloaded state.
    pub fn plant(&self) -> Result<MortarState, ModelError> {
        Ok(match *self {
            PlantMortar::Identified { a, b } => {
                MortarState::Identified(Rate::new(Identified::new(a, b)?))
            }
            PlantMortar::HuntCrossley { k, c, n } => {
                MortarState::HuntCrossley(Rate::new(HuntCrossley::new(k, c, n)?))
            }
            PlantMortar::Relaxing { a, b, tau, ratio } => {
                MortarState::Relaxing(Relaxing::new(Identified::new(a, b)?, tau, ratio)?)
            }
            PlantMortar::Relaxing2 {
                a,
                b,
                tau,
                tau2,
                weight2,
                ratio,
            } => {
                // Each arm's solid carries its weight of the law; both keep the share ρ, so
                // together they keep ρ of it and relax the rest with two times.
                let arm = |w: f64, t: f64| Relaxing::new(Identified::new(w * a, w * b)?, t, ratio);
                MortarState::Relaxing2(arm(1.0 - weight2, tau)?, arm(weight2, tau2)?)
            }
            PlantMortar::Papanastasiou { a, b, v_y } => {
                MortarState::Papanastasiou(Rate::new(Papanastasiou::new(a, b, v_y)?))
            }
        })
    }
}

/// A running mortar plant of any law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MortarState {
    /// See [`PlantMortar::Identified`].
    Identified(Rate<Identified<f64>, f64>),
    /// See [`PlantMortar::HuntCrossley`].
    HuntCrossley(Rate<HuntCrossley<f64>, f64>),
    /// See [`PlantMortar::Relaxing`].
    Relaxing(Relaxing<Identified<f64>, f64>),
    /// See [`PlantMortar::Relaxing2`].
    Relaxing2(
        Relaxing<Identified<f64>, f64>,
        Relaxing<Identified<f64>, f64>,
    ),
    /// See [`PlantMortar::Papanastasiou`].
    Papanastasiou(Rate<Papanastasiou<f64>, f64>),
}

impl MortarPlant<f64> for MortarState {
    fn step(&mut self, p: f64, v: f64, dt: f64) -> f64 {
        match self {
            MortarState::Identified(m) => m.step(p, v, dt),
            MortarState::HuntCrossley(m) => m.step(p, v, dt),
            MortarState::Relaxing(m) => m.step(p, v, dt),
            MortarState::Relaxing2(m, n) => m.step(p, v, dt) + n.step(p, v, dt),
            MortarState::Papanastasiou(m) => m.step(p, v, dt),
        }
    }
    fn force(&self) -> f64 {
        match self {
            MortarState::Identified(m) => m.force(),
            MortarState::HuntCrossley(m) => m.force(),
            MortarState::Relaxing(m) => m.force(),
            MortarState::Relaxing2(m, n) => m.force() + n.force(),
            MortarState::Papanastasiou(m) => m.force(),
        }
    }
    fn reset(&mut self) {
        match self {
            MortarState::Identified(m) => m.reset(),
            MortarState::HuntCrossley(m) => m.reset(),
            MortarState::Relaxing(m) => m.reset(),
            MortarState::Relaxing2(m, n) => {
                m.reset();
                n.reset();
            }
            MortarState::Papanastasiou(m) => m.reset(),
        }
    }
}

/// The mortar under the brick and the gripper above it. Penetrations are measured from first
/// contact; the tool's is what the robot commands, the brick's is what the mortar feels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    mortar: MortarState,
    /// Gripper stiffness along the press axis, N/m (`None`: rigid).
    stiffness: Option<f64>,
    p_brick: f64,
}

impl Contact {
    /// The brick above unloaded mortar, held by a gripper of `stiffness` (N/m, or rigid).
    pub fn new(mortar: MortarState, stiffness: Option<f64>) -> Self {
        Self {
            mortar,
            stiffness,
            p_brick: 0.0,
        }
    }

    /// The contact force, N.
    pub fn force(&self) -> f64 {
        self.mortar.force()
    }

    /// The brick's penetration, m (behind the tool's by force / stiffness).
    pub fn brick_penetration(&self) -> f64 {
        self.p_brick
    }

    /// Where the brick is on the press axis (m) with the tool at `x_tool` and first contact at
    /// `x_contact`: with the tool, until the mortar holds it back through the gripper.
    pub fn brick_position(&self, x_tool: f64, x_contact: f64) -> f64 {
        if x_tool > x_contact {
            x_contact + self.p_brick
        } else {
            x_tool
        }
    }

    /// Advances to tool penetration `p_tool` (m) over `dt` (s) and returns the contact force.
    /// With a compliant gripper the brick settles where the gripper's spring force equals the
    /// mortar's: k (p_tool − p_brick) = F(p_brick), solved by a few secant steps on a copy of
    /// the mortar, then committed.
    pub fn step(&mut self, p_tool: f64, dt: f64) -> f64 {
        let previous = self.p_brick;
        let rate = |p: f64| if dt > 0.0 { (p - previous) / dt } else { 0.0 };
        let Some(k) = self.stiffness else {
            self.p_brick = p_tool;
            return self.mortar.step(p_tool, rate(p_tool), dt);
        };
        let trial = |p: f64| {
            let mut m = self.mortar;
            m.step(p, rate(p), dt)
        };
        // g(p) = k (p_tool − p) − F(p) falls with p: g(p_tool) <= 0 <= g(p_tool − F(p_tool)/k).
        let g = |p: f64| k * (p_tool - p) - trial(p);
        // g(p_tool) = −F(p_tool): one trial serves both ends of the bracket.
        let f_tool = trial(p_tool);
        let (mut hi, mut g_hi) = (p_tool, -f_tool);
        let mut lo = p_tool - f_tool / k;
        let mut g_lo = g(lo);
        let mut p = lo;
        // Which end moved last: +1 lo, −1 hi, for the Illinois step.
        let mut side = 0i8;
        for _ in 0..COMPLIANCE_ITERATIONS {
            if g_hi >= 0.0 {
                p = hi;
                break;
            }
            if g_lo <= 0.0 || hi - lo <= 1e-15 {
                p = lo;
                break;
            }
            // Regula falsi inside the bracket, with the Illinois halving of the end that stays,
            // since the rate term a·p·(p − p_prev)/δt curves the residual and plain regula
            // falsi would then creep in from one side.
            p = lo + (hi - lo) * g_lo / (g_lo - g_hi);
            let gp = g(p);
            if gp > 0.0 {
                (lo, g_lo) = (p, gp);
                if side == 1 {
                    g_hi *= 0.5;
                }
                side = 1;
            } else {
                (hi, g_hi) = (p, gp);
                if side == -1 {
                    g_lo *= 0.5;
                }
                side = -1;
            }
        }
        self.p_brick = p;
        self.mortar.step(p, rate(p), dt)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_compliant_gripper_puts_the_brick_behind_the_tool_by_force_over_stiffness() {
        // Rate form at constant speed: F = (a v + b) p_brick and k (p_tool − p_brick) = F, so
        // p_brick = p_tool k / (k + a v + b) when v is the brick's speed (the same as the tool's
        // once the lag is steady), here checked at the end of a slow ramp.
        let law = PlantMortar::Identified {
            a: 3.05e5,
            b: 3.25e3,
        };
        let k = 5e5;
        let mut c = Contact::new(law.plant().unwrap(), Some(k));
        let (v, dt) = (1e-3, 1e-4);
        let mut p = 0.0;
        for _ in 0..18_000 {
            p += v * dt;
            c.step(p, dt);
        }
        let f = c.force();
        assert!((k * (p - c.brick_penetration()) - f).abs() < 1e-9 * f);
        let slope = 3.05e5 * v + 3.25e3;
        let expected = p * k / (k + slope);
        assert!((c.brick_penetration() - expected).abs() < 1e-3 * expected);
        let mut rigid = Contact::new(law.plant().unwrap(), None);
        let mut p = 0.0;
        for _ in 0..18_000 {
            p += v * dt;
            rigid.step(p, dt);
        }
        assert!(rigid.force() > f && rigid.brick_penetration() == p);
    }
}
