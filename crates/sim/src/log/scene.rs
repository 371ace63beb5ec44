//! The `foxglove.*` messages of a log, built from the Foxglove SDK's own types: the arm's link
//! transforms (`/tf`) and the bricks, mortar and wall as boxes (`/scene`).

use crate::press::TraceRow;
use crate::SimError;
use foxglove::messages::{
    Color, CubePrimitive, Duration, FrameTransform, FrameTransforms, KeyValuePair, Pose,
    Quaternion, SceneEntity, SceneUpdate, Timestamp, Vector3,
};
use nalgebra::{Rotation3, UnitQuaternion};
use trowel_robot::{forward_kinematics, Data, Model};

/// `t` seconds on the log's timeline (clamped at 0).
pub fn timestamp(t: f64) -> Timestamp {
    let ns = (t.max(0.0) * 1e9).round() as u64;
    Timestamp::new((ns / 1_000_000_000) as u32, (ns % 1_000_000_000) as u32)
}

fn vector(v: [f64; 3]) -> Vector3 {
    Vector3 {
        x: v[0],
        y: v[1],
        z: v[2],
    }
}

/// A box entity in the world frame, shown until replaced.
pub fn cube(id: &str, t: f64, pos: [f64; 3], size: [f64; 3], rgba: [f64; 4]) -> SceneEntity {
    SceneEntity {
        timestamp: Some(timestamp(t)),
        frame_id: "world".into(),
        id: id.into(),
        lifetime: Some(Duration::new(0, 0)),
        cubes: vec![CubePrimitive {
            pose: Some(Pose {
                position: Some(vector(pos)),
                orientation: Some(Quaternion {
                    x: 0.0,
                    y: 0.0,
                    z: 0.0,
                    w: 1.0,
                }),
            }),
            size: Some(vector(size)),
            color: Some(Color {
                r: rgba[0],
                g: rgba[1],
                b: rgba[2],
                a: rgba[3],
            }),
        }],
        ..Default::default()
    }
}

/// Tags an entity with the brick it belongs to.
pub fn tagged(mut e: SceneEntity, brick: u64) -> SceneEntity {
    e.metadata.push(KeyValuePair {
        key: "brick".into(),
        value: brick.to_string(),
    });
    e
}

/// The brick above the lower brick with the mortar between them, in a world frame whose z is the
/// height above the lower brick's top face.
pub fn press_scene(t: f64, brick: u64, row: &TraceRow, thickness: f64) -> SceneUpdate {
    let b = trowel_robot::arm::Brick::paper();
    let size = [b.size.x, b.size.y, b.size.z];
    let gap_at_target = 0.0005_f64.min(thickness);
    let bottom = gap_at_target - row.x;
    let mortar_top = (thickness.min(bottom)).max(0.0);
    SceneUpdate {
        deletions: Vec::new(),
        entities: vec![
            tagged(
                cube(
                    &format!("brick/{brick}"),
                    t,
                    [0.0, 0.0, bottom + b.size.z / 2.0],
                    size,
                    [0.8, 0.3, 0.2, 0.9],
                ),
                brick,
            ),
            tagged(
                cube(
                    &format!("mortar/{brick}"),
                    t,
                    [0.0, 0.0, mortar_top / 2.0],
                    [b.size.x, b.size.y, mortar_top.max(1e-5)],
                    [0.6, 0.6, 0.6, 0.7],
                ),
                brick,
            ),
            cube(
                "lower_brick",
                t,
                [0.0, 0.0, -b.size.z / 2.0],
                size,
                [0.7, 0.35, 0.25, 1.0],
            ),
        ],
    }
}

/// The laid wall: one box per brick at its actual place, turned by its design yaw.
pub fn wall_scene(t: f64, laid: &[&crate::wall::BrickResult], size: [f64; 3]) -> SceneUpdate {
    let entities = laid
        .iter()
        .map(|b| {
            let (s, c) = (0.5 * b.design.yaw).sin_cos();
            let mut e = cube(
                &format!("wall/{}", b.index),
                t,
                b.actual,
                size,
                [0.85, 0.35, 0.25, 0.95],
            );
            if let Some(pose) = e.cubes[0].pose.as_mut() {
                pose.orientation = Some(Quaternion {
                    x: 0.0,
                    y: 0.0,
                    z: s,
                    w: c,
                });
            }
            tagged(e, b.index as u64)
        })
        .collect();
    SceneUpdate {
        deletions: Vec::new(),
        entities,
    }
}

/// Every joint's parent-to-child link transform at configuration `q`.
pub fn transforms(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    t: f64,
) -> Result<FrameTransforms, SimError> {
    forward_kinematics(model, data, q)?;
    let transforms = model
        .joints
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let parent = match j.parent {
                Some(p) => model.joints[p].link.clone(),
                None => model.frames[0].name.clone(),
            };
            let x = &data.kinematics.li_m_i[i];
            let uq =
                UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(x.rotation));
            FrameTransform {
                timestamp: Some(timestamp(t)),
                parent_frame_id: parent,
                child_frame_id: j.link.clone(),
                translation: Some(vector([x.translation.x, x.translation.y, x.translation.z])),
                rotation: Some(Quaternion {
                    x: uq.i,
                    y: uq.j,
                    z: uq.k,
                    w: uq.w,
                }),
            }
        })
        .collect();
    Ok(FrameTransforms { transforms })
}
