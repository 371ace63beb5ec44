//! Wall layouts: the TOML format (explicit brick poses or a generated corner wall), validated
//! into brick placements with no two bricks overlapping.

use crate::SimError;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use trowel_robot::arm;

/// A generated corner wall: two perpendicular legs meeting at `origin`, in running bond.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CornerSpec {
    /// Courses (rows).
    pub courses: usize,
    /// Bricks per leg and course.
    pub bricks_per_leg: usize,
}

/// A wall layout file. Positions are the brick centres after placement in the robot base frame,
/// mm; yaw about the vertical, degrees (0: long side along x). Either `bricks` or `corner`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LayoutFile {
    /// Name.
    pub name: String,
    /// Brick edge lengths, mm (default: the paper's 1:6 scale brick).
    #[serde(default)]
    pub brick_size_mm: Option<[f64; 3]>,
    /// Corner of the wall (outer corner of the first course), mm.
    #[serde(default)]
    pub origin_mm: [f64; 3],
    /// Head joint between bricks of a course, mm.
    #[serde(default = "default_head")]
    pub head_joint_mm: f64,
    /// Explicit brick placements [x, y, z, yaw_deg].
    #[serde(default)]
    pub bricks: Vec<[f64; 4]>,
    /// A generated corner wall.
    #[serde(default)]
    pub corner: Option<CornerSpec>,
}

fn default_head() -> f64 {
    1.0
}

/// One brick of the design.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct BrickPlacement {
    /// Centre after placement, m.
    pub center: [f64; 3],
    /// Yaw, rad.
    pub yaw: f64,
}

/// A validated wall layout.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// Name.
    pub name: String,
    /// Brick edge lengths, m.
    pub size: Vector3<f64>,
    /// Placements in build order (course by course).
    pub bricks: Vec<BrickPlacement>,
}

/// The paper's corner wall (Fig. 16), shipped as `layouts/corner.toml`.
pub const CORNER_TOML: &str = include_str!("../../../../layouts/corner.toml");

impl Layout {
    /// Reads a layout: `corner` names the shipped one, anything else is a TOML file path;
    /// `bed_joint` (m) is the mortar gap between courses.
    pub fn load(name_or_path: &str, bed_joint: f64) -> Result<Layout, SimError> {
        let text = if name_or_path == "corner" {
            CORNER_TOML.to_string()
        } else {
            std::fs::read_to_string(name_or_path)
                .map_err(|e| SimError::read(std::path::Path::new(name_or_path), e))?
        };
        let file: LayoutFile = toml::from_str(&text).map_err(|e| SimError::Parse {
            path: name_or_path.into(),
            reason: e.to_string(),
        })?;
        Layout::from_file(&file, bed_joint)
    }

    /// Builds the placements (generating a corner wall if asked) and checks that no two bricks
    /// overlap; `bed_joint` (m) is the mortar gap between courses.
    pub fn from_file(f: &LayoutFile, bed_joint: f64) -> Result<Layout, SimError> {
        let b = arm::Brick::paper().size;
        let size = f
            .brick_size_mm
            .map_or(b, |s| Vector3::new(s[0], s[1], s[2]) * 1e-3);
        if size.iter().any(|x| !(*x > 0.0)) {
            return Err(SimError::Scenario {
                field: "brick_size_mm",
                value: size.min() * 1e3,
                why: "brick edges must be positive",
            });
        }
        let o = Vector3::new(f.origin_mm[0], f.origin_mm[1], f.origin_mm[2]) * 1e-3;
        let head = f.head_joint_mm * 1e-3;
        let mut bricks: Vec<BrickPlacement> = f
            .bricks
            .iter()
            .map(|p| BrickPlacement {
                center: [p[0] * 1e-3, p[1] * 1e-3, p[2] * 1e-3],
                yaw: p[3].to_radians(),
            })
            .collect();
        if let Some(c) = f.corner {
            let pitch = size.x + head;
            for k in 0..c.courses {
                let z = o.z + size.z / 2.0 + k as f64 * (size.z + bed_joint);
                // Running bond: the corner brick belongs to leg A on even courses and to leg B on
                // odd ones, so the head joints of successive courses are offset.
                let (a_start, b_start) = if k % 2 == 0 {
                    (0.0, size.y + head)
                } else {
                    (size.y + head, 0.0)
                };
                for i in 0..c.bricks_per_leg {
                    let x = o.x + a_start + size.x / 2.0 + i as f64 * pitch;
                    bricks.push(BrickPlacement {
                        center: [x, o.y + size.y / 2.0, z],
                        yaw: 0.0,
                    });
                }
                for i in 0..c.bricks_per_leg {
                    let y = o.y + b_start + size.x / 2.0 + i as f64 * pitch;
                    bricks.push(BrickPlacement {
                        center: [o.x + size.y / 2.0, y, z],
                        yaw: std::f64::consts::FRAC_PI_2,
                    });
                }
            }
        }
        if bricks.is_empty() {
            return Err(SimError::Scenario {
                field: "bricks",
                value: 0.0,
                why: "a layout needs `bricks` or `corner`",
            });
        }
        let half = |p: &BrickPlacement| -> Vector3<f64> {
            let (c, s) = (p.yaw.cos().abs(), p.yaw.sin().abs());
            Vector3::new(c * size.x + s * size.y, s * size.x + c * size.y, size.z) / 2.0
        };
        for i in 0..bricks.len() {
            for j in i + 1..bricks.len() {
                let (a, b) = (&bricks[i], &bricks[j]);
                let (ha, hb) = (half(a), half(b));
                let overlap =
                    (0..3).all(|k| (a.center[k] - b.center[k]).abs() < ha[k] + hb[k] - 1e-6);
                if overlap {
                    return Err(SimError::Scenario {
                        field: "bricks",
                        value: i as f64,
                        why: "two bricks of the layout overlap (brick index in value)",
                    });
                }
            }
        }
        Ok(Layout {
            name: f.name.clone(),
            size,
            bricks,
        })
    }
}
