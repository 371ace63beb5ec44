//! Perfect velocity tracking along the press axis: the plant of the paper's Fig. 9, with the
//! brick's own mortar and gripper instead of the controller's model.

use super::{Contact, PlantState};
use trowel_fpc::Command;

/// The tool follows x̃ exactly; the brick follows the tool through the gripper.
#[derive(Debug, Clone)]
pub struct AxisPlant {
    contact: Contact,
    x_contact: f64,
    state: PlantState,
}

impl AxisPlant {
    /// A brick at rest `clearance` above mortar of `thickness` (m) with final `gap`.
    pub fn new(contact: Contact, thickness: f64, gap: f64, clearance: f64) -> Self {
        let x_contact = -(thickness - gap);
        let x0 = x_contact - clearance;
        Self {
            contact,
            x_contact,
            state: PlantState {
                x: x0,
                x_brick: x0,
                ..PlantState::default()
            },
        }
    }

    /// Applies one tick's command over `dt`.
    pub fn tick(&mut self, cmd: &Command<f64>, dt: f64) {
        self.state.a = cmd.a_ref;
        self.state.x = cmd.x_ref;
        self.state.v = cmd.v_ref;
        self.state.f_contact = self.contact.step(self.state.x - self.x_contact, dt);
        self.state.x_brick = self.contact.brick_position(self.state.x, self.x_contact);
    }

    /// The current state.
    pub fn state(&self) -> PlantState {
        self.state
    }
}
