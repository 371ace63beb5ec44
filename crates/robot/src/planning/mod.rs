//! Motion planning for brick-to-brick moves (Sec. 3.4.1, Eq. 29): collision checks of the arm
//! against box obstacles, RRT and RRT-Connect in joint space with shortcutting, cubic-spline
//! smoothing, and time-optimal path parameterisation under joint velocity and acceleration
//! limits by reachability analysis.

mod collision;
mod rrt;
mod spline;
mod topp;

pub use collision::{BoxObstacle, CollisionModel, Scene};
pub use rrt::{plan, shortcut, smooth, Planner, PlannerSettings};
pub use spline::CubicSpline;
pub use topp::{parameterize, TimedPath};
