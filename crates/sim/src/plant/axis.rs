//! Perfect velocity tracking along the press axis: the plant of the paper's Fig. 9, with the
//! brick's own mortar instead of the controller's.

use super::PlantState;
use trowel_fpc::Command;
use trowel_mortar::plant::{MortarPlant, Rate};
use trowel_mortar::Identified;

/// The brick follows x̃ exactly.
#[derive(Debug, Clone)]
pub struct AxisPlant {
    mortar: Rate<Identified<f64>, f64>,
    x_contact: f64,
    state: PlantState,
}

impl AxisPlant {
    /// A brick at rest `clearance` above mortar of `thickness` (m) with final `gap`.
    pub fn new(mortar: Identified<f64>, thickness: f64, gap: f64, clearance: f64) -> Self {
        let x_contact = -(thickness - gap);
        Self {
            mortar: Rate::new(mortar),
            x_contact,
            state: PlantState {
                x: x_contact - clearance,
                ..PlantState::default()
            },
        }
    }

    /// Applies one tick's command over `dt`.
    pub fn tick(&mut self, cmd: &Command<f64>, dt: f64) {
        self.state.a = cmd.a_ref;
        self.state.x = cmd.x_ref;
        self.state.v = cmd.v_ref;
        self.state.f_contact = self
            .mortar
            .step(self.state.x - self.x_contact, self.state.v, dt);
    }

    /// The current state.
    pub fn state(&self) -> PlantState {
        self.state
    }
}
