//! MCAP logs: chunked, zstd-compressed, JSON messages under JSON Schemas generated from their
//! types ([`messages`]), so Foxglove opens them as they are. Log time is simulation time; in a
//! campaign the presses follow each other on one timeline (each starts 0.5 s after the previous
//! one ended) and every message carries its brick index. The file is written as `NAME.partial`
//! and renamed when [`McapLog::finish`] succeeds, so a file under its final name is complete; a
//! killed run leaves the `.partial` file, whose finished chunks stay readable.

pub mod messages;

use crate::press::{PressSummary, TraceRow};
use crate::wall::BrickBuild;
use crate::SimError;
use mcap::records::MessageHeader;
use mcap::{Compression, WriteOptions, Writer};
use messages::*;
use nalgebra::{Rotation3, UnitQuaternion};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use trowel_fpc::Stage;
use trowel_robot::{forward_kinematics, Data, Model};

/// The library string written into every file: crate version and the commit it was built from.
pub const LIBRARY: &str = concat!(
    "trowel ",
    env!("CARGO_PKG_VERSION"),
    " (",
    env!("TROWEL_GIT_HASH"),
    ")"
);

/// Uncompressed size at which a chunk is closed, bytes: small enough that a killed run loses
/// little, large enough for zstd to work well.
pub const CHUNK_SIZE: u64 = 256 * 1024;

/// Time between one press's end and the next one's start on a campaign's timeline, s.
pub const PRESS_SPACING_S: f64 = 0.5;

/// How densely a press is logged: force and state every `force_every` ticks; joints, /tf and
/// /scene every `frames_every` ticks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LogRate {
    /// Ticks between force and state messages.
    pub force_every: usize,
    /// Ticks between frame messages.
    pub frames_every: usize,
}

impl LogRate {
    /// A single press: every tick, frames at 100 Hz (1 kHz control).
    pub const SINGLE_PRESS: LogRate = LogRate {
        force_every: 1,
        frames_every: 10,
    };
    /// Campaigns and walls: 100 Hz and 20 Hz, so thousands of presses stay small.
    pub const CAMPAIGN: LogRate = LogRate {
        force_every: 10,
        frames_every: 50,
    };
}

/// An open MCAP log.
pub struct McapLog {
    writer: Writer<BufWriter<File>>,
    channels: BTreeMap<&'static str, u16>,
    sequence: u32,
    partial: PathBuf,
    path: PathBuf,
    /// Where the next press starts on the log's timeline, s.
    pub timeline_s: f64,
}

/// The schema of a channel's message type, as JSON bytes.
pub fn schema_of<T: Channel>() -> Vec<u8> {
    let mut schema = schemars::schema_for!(T);
    schema.insert("title".into(), T::SCHEMA.into());
    serde_json::to_vec(&schema).unwrap_or_default()
}

impl McapLog {
    /// Creates `path.partial` (so an unwritable path fails before anything runs) and registers
    /// every channel with its schema.
    pub fn create(path: &Path) -> Result<McapLog, SimError> {
        let partial = SimError::partial_path(path);
        let file = File::create(&partial).map_err(|e| SimError::output(path, e))?;
        let options = WriteOptions::new()
            .compression(Some(Compression::Zstd))
            .chunk_size(Some(CHUNK_SIZE))
            .profile("")
            .library(LIBRARY);
        let mut writer = options
            .create(BufWriter::new(file))
            .map_err(|e| SimError::output(path, e))?;
        let mut channels = BTreeMap::new();
        let mut register = |topic: &'static str, name: &str, schema: Vec<u8>| {
            let schema_id = writer
                .add_schema(name, "jsonschema", &schema)
                .map_err(|e| SimError::output(path, e))?;
            let id = writer
                .add_channel(schema_id, topic, "json", &BTreeMap::new())
                .map_err(|e| SimError::output(path, e))?;
            channels.insert(topic, id);
            Ok::<(), SimError>(())
        };
        register(
            PressForce::TOPIC,
            PressForce::SCHEMA,
            schema_of::<PressForce>(),
        )?;
        register(
            PressState::TOPIC,
            PressState::SCHEMA,
            schema_of::<PressState>(),
        )?;
        register(
            JointStates::TOPIC,
            JointStates::SCHEMA,
            schema_of::<JointStates>(),
        )?;
        register(
            FrameTransforms::TOPIC,
            FrameTransforms::SCHEMA,
            schema_of::<FrameTransforms>(),
        )?;
        register(
            SceneUpdate::TOPIC,
            SceneUpdate::SCHEMA,
            schema_of::<SceneUpdate>(),
        )?;
        register(Event::TOPIC, Event::SCHEMA, schema_of::<Event>())?;
        register(Summary::TOPIC, Summary::SCHEMA, schema_of::<Summary>())?;
        Ok(McapLog {
            writer,
            channels,
            sequence: 0,
            partial,
            path: path.to_path_buf(),
            timeline_s: 0.0,
        })
    }

    /// Writes one message on its channel at simulation time `t` (s).
    pub fn write<T: Channel>(&mut self, t: f64, message: &T) -> Result<(), SimError> {
        let id = self.channels[T::TOPIC];
        let data = serde_json::to_vec(message).map_err(|e| SimError::output(&self.path, e))?;
        let time = (t.max(0.0) * 1e9).round() as u64;
        self.sequence += 1;
        let header = MessageHeader {
            channel_id: id,
            sequence: self.sequence,
            log_time: time,
            publish_time: time,
        };
        self.writer
            .write_to_known_channel(&header, &data)
            .map_err(|e| SimError::output(&self.path, e))
    }

    /// Writes a press on the timeline after the previous one: force and state, joints, /tf and
    /// /scene at `rate`, every stage change, faults, the unreachable report and the summary.
    pub fn write_press(
        &mut self,
        brick: u64,
        trace: &[TraceRow],
        summary: &PressSummary,
        model: Option<&Model>,
        rate: LogRate,
    ) -> Result<(), SimError> {
        let (force_every, frames_every) = (rate.force_every.max(1), rate.frames_every.max(1));
        let t0 = self.timeline_s;
        let mut data = model.map(Data::new);
        let names: Vec<String> = model.map_or(Vec::new(), |m| {
            m.joints.iter().map(|j| j.name.clone()).collect()
        });
        let mut last_stage: Option<Stage> = None;
        for (k, row) in trace.iter().enumerate() {
            let t = t0 + row.t;
            if last_stage != Some(row.stage) {
                self.write(
                    t,
                    &Event {
                        brick,
                        kind: EventKind::Stage,
                        detail: row.stage.name().into(),
                    },
                )?;
                last_stage = Some(row.stage);
            }
            if k % force_every != 0 {
                continue;
            }
            self.write(
                t,
                &PressForce {
                    brick,
                    measured_n: Some(row.f_measured).filter(|f| f.is_finite()),
                    true_n: row.f_true,
                    estimated_n: row.f_hat.filter(|f| f.is_finite()),
                    desired_n: summary.f_d_n,
                },
            )?;
            self.write(
                t,
                &PressState {
                    brick,
                    x_mm: row.x * 1e3,
                    v_mm_s: row.v * 1e3,
                    x_ref_mm: row.x_ref * 1e3,
                    v_ref_mm_s: row.v_ref * 1e3,
                    a_ref_mm_s2: row.a_ref * 1e3,
                    stage: row.stage,
                },
            )?;
            if k % frames_every == 0 {
                self.write(t, &press_scene(t, brick, row, summary.thickness_mm * 1e-3))?;
                if let (Some(model), Some(data), Some(q), Some(qd)) =
                    (model, data.as_mut(), &row.q, &row.qd)
                {
                    self.write(
                        t,
                        &JointStates {
                            brick,
                            name: names.clone(),
                            position: q.clone(),
                            velocity: qd.clone(),
                        },
                    )?;
                    self.write(t, &transforms(model, data, q, t)?)?;
                }
            }
        }
        let end = t0 + trace.last().map_or(0.0, |r| r.t);
        for fault in &summary.faults {
            self.write(
                end,
                &Event {
                    brick,
                    kind: EventKind::Fault,
                    detail: fault.to_string(),
                },
            )?;
        }
        if let Some((low, high)) = summary.unreachable {
            self.write(
                end,
                &Event {
                    brick,
                    kind: EventKind::Unreachable,
                    detail: format!("F_d {} N outside [{low:.3}, {high:.3}] N", summary.f_d_n),
                },
            )?;
        }
        self.write(
            end,
            &Summary {
                brick,
                press: summary.clone(),
            },
        )?;
        self.timeline_s = end + PRESS_SPACING_S;
        Ok(())
    }

    /// Logs one brick of a wall build on the timeline: /tf of the arm along its three planned
    /// moves (20 Hz), its press, then /scene with every brick laid so far (`laid`, this one
    /// last), so the wall grows in Foxglove.
    pub fn write_wall_brick(
        &mut self,
        model: &Model,
        build: &BrickBuild,
        laid: &[&crate::wall::BrickResult],
        size: [f64; 3],
    ) -> Result<(), SimError> {
        const MOVE_RATE_HZ: f64 = 20.0;
        let mut data = Data::new(model);
        let n = model.nv();
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for path in build.moves.in_order() {
            let t0 = self.timeline_s;
            let steps = (path.duration() * MOVE_RATE_HZ).ceil() as usize;
            for k in 0..=steps {
                let t = (k as f64 / MOVE_RATE_HZ).min(path.duration());
                path.sample(t, &mut q, &mut qd, &mut qdd);
                self.write(t0 + t, &transforms(model, &mut data, &q, t0 + t)?)?;
            }
            self.timeline_s = t0 + path.duration();
        }
        let r = &build.result;
        self.write_press(
            r.index as u64,
            &build.trace,
            &r.press,
            Some(model),
            LogRate::CAMPAIGN,
        )?;
        let t = self.timeline_s;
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
                e.cubes[0].pose.orientation = Quaternion {
                    x: 0.0,
                    y: 0.0,
                    z: s,
                    w: c,
                };
                e.metadata.push(KeyValuePair {
                    key: "brick".into(),
                    value: b.index.to_string(),
                });
                e
            })
            .collect();
        self.write(
            t,
            &SceneUpdate {
                deletions: Vec::new(),
                entities,
            },
        )
    }

    /// Closes the current chunk and writes it out, so a reader of the `.partial` file finds
    /// every message written so far even if the process is killed next.
    pub fn flush(&mut self) -> Result<(), SimError> {
        self.writer
            .flush()
            .map_err(|e| SimError::output(&self.path, e))
    }

    /// Finishes the file (summary and index records), flushes it and gives it its final name.
    pub fn finish(mut self) -> Result<PathBuf, SimError> {
        self.writer
            .finish()
            .map_err(|e| SimError::output(&self.path, e))?;
        let inner = self.writer.into_inner();
        inner
            .into_inner()
            .map_err(|e| SimError::output(&self.path, e.error()))?
            .sync_all()
            .map_err(|e| SimError::output(&self.path, e))?;
        std::fs::rename(&self.partial, &self.path).map_err(|e| SimError::output(&self.path, e))?;
        Ok(self.path)
    }
}

fn cube(id: &str, t: f64, pos: [f64; 3], size: [f64; 3], rgba: [f64; 4]) -> SceneEntity {
    SceneEntity {
        timestamp: Time::from_secs(t),
        frame_id: "world".into(),
        id: id.into(),
        lifetime: Time::from_secs(0.0),
        frame_locked: false,
        metadata: Vec::new(),
        arrows: Vec::new(),
        spheres: Vec::new(),
        cylinders: Vec::new(),
        lines: Vec::new(),
        triangles: Vec::new(),
        texts: Vec::new(),
        models: Vec::new(),
        cubes: vec![CubePrimitive {
            pose: Pose {
                position: Vector3 {
                    x: pos[0],
                    y: pos[1],
                    z: pos[2],
                },
                orientation: Quaternion {
                    x: 0.0,
                    y: 0.0,
                    z: 0.0,
                    w: 1.0,
                },
            },
            size: Vector3 {
                x: size[0],
                y: size[1],
                z: size[2],
            },
            color: Color {
                r: rgba[0],
                g: rgba[1],
                b: rgba[2],
                a: rgba[3],
            },
        }],
    }
}

/// The brick above the lower brick with the mortar between them, in a world frame whose z is the
/// height above the lower brick's top face.
fn press_scene(t: f64, brick: u64, row: &TraceRow, thickness: f64) -> SceneUpdate {
    let b = trowel_robot::arm::Brick::paper();
    let size = [b.size.x, b.size.y, b.size.z];
    let gap_at_target = 0.0005_f64.min(thickness);
    let bottom = gap_at_target - row.x;
    let mortar_top = (thickness.min(bottom)).max(0.0);
    let tag = |mut e: SceneEntity| {
        e.metadata.push(KeyValuePair {
            key: "brick".into(),
            value: brick.to_string(),
        });
        e
    };
    SceneUpdate {
        deletions: Vec::new(),
        entities: vec![
            tag(cube(
                &format!("brick/{brick}"),
                t,
                [0.0, 0.0, bottom + b.size.z / 2.0],
                size,
                [0.8, 0.3, 0.2, 0.9],
            )),
            tag(cube(
                &format!("mortar/{brick}"),
                t,
                [0.0, 0.0, mortar_top / 2.0],
                [b.size.x, b.size.y, mortar_top.max(1e-5)],
                [0.6, 0.6, 0.6, 0.7],
            )),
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

fn transforms(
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
                timestamp: Time::from_secs(t),
                parent_frame_id: parent,
                child_frame_id: j.link.clone(),
                translation: Vector3 {
                    x: x.translation.x,
                    y: x.translation.y,
                    z: x.translation.z,
                },
                rotation: Quaternion {
                    x: uq.i,
                    y: uq.j,
                    z: uq.k,
                    w: uq.w,
                },
            }
        })
        .collect();
    Ok(FrameTransforms { transforms })
}
