//! The work cell around the wall (Sec. 3.6, Fig. 16): the brick basket and the mortar tray with
//! its scraper as boxes, and the poses the arm visits above them.

use nalgebra::Vector3;
use trowel_robot::planning::{BoxObstacle, Scene};

/// The fixed part of the work cell.
#[derive(Debug, Clone, PartialEq)]
pub struct WorkCell {
    /// Basket and tray as obstacles (the laid bricks join them as the wall grows).
    pub scene: Scene,
    /// Where the brick is picked: above the basket, m.
    pub above_basket: Vector3<f64>,
    /// Where the brick is dipped and scraped: above the tray, m.
    pub above_tray: Vector3<f64>,
}

impl WorkCell {
    /// The cell of the corner-wall job: basket at (0.05, −0.38) and tray with scraper at
    /// (−0.25, −0.30) on the table, each visited 0.12 m above its centre.
    pub fn corner_wall() -> Self {
        let basket = Vector3::new(0.05, -0.38, 0.05);
        let tray = Vector3::new(-0.25, -0.30, 0.03);
        let visit = Vector3::new(0.0, 0.0, 0.12);
        Self {
            scene: Scene {
                boxes: vec![
                    BoxObstacle {
                        center: basket,
                        half: Vector3::new(0.08, 0.06, 0.05),
                    },
                    BoxObstacle {
                        center: tray,
                        half: Vector3::new(0.08, 0.08, 0.03),
                    },
                ],
            },
            above_basket: basket + visit,
            above_tray: tray + visit,
        }
    }
}
