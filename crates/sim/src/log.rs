//! MCAP logs: chunked, zstd-compressed, JSON messages with JSON Schema so Foxglove opens them as
//! they are. Log time is simulation time; in a campaign the bricks follow each other on one
//! timeline (each press starts 0.5 s after the previous one ended), and every message carries its
//! brick index. The file is written as `NAME.partial` and renamed when `finish` succeeds, so a
//! file under its final name is always complete; a killed run leaves the `.partial` file, whose
//! finished chunks stay readable.

use crate::press::{PressSummary, TraceRow};
use crate::SimError;
use mcap::records::MessageHeader;
use mcap::{Compression, WriteOptions, Writer};
use nalgebra::{Quaternion, Rotation3, UnitQuaternion};
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use trowel_robot::{forward_kinematics, Data, Model};

/// Topic names and their schemas, registered once.
const TOPICS: [(&str, &str); 7] = [
    ("/press/force", "trowel.PressForce"),
    ("/press/state", "trowel.PressState"),
    ("/joint_states", "trowel.JointStates"),
    ("/tf", "foxglove.FrameTransforms"),
    ("/scene", "foxglove.SceneUpdate"),
    ("/events", "trowel.Event"),
    ("/summary", "trowel.PressSummary"),
];

fn number() -> Value {
    json!({"type": "number"})
}

fn schema(name: &str) -> Value {
    let vec3 =
        json!({"type": "object", "properties": {"x": number(), "y": number(), "z": number()}});
    let quat = json!({"type": "object", "properties": {"x": number(), "y": number(), "z": number(), "w": number()}});
    let time = json!({"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}});
    match name {
        "trowel.PressForce" => json!({"type": "object", "title": name, "properties": {
            "brick": {"type": "integer"}, "measured_n": number(), "true_n": number(),
            "estimated_n": {"type": ["number", "null"]}, "desired_n": number()}}),
        "trowel.PressState" => json!({"type": "object", "title": name, "properties": {
            "brick": {"type": "integer"}, "x_mm": number(), "v_mm_s": number(), "x_ref_mm": number(),
            "v_ref_mm_s": number(), "a_ref_mm_s2": number(), "stage": {"type": "string"}}}),
        "trowel.JointStates" => json!({"type": "object", "title": name, "properties": {
            "brick": {"type": "integer"}, "name": {"type": "array", "items": {"type": "string"}},
            "position": {"type": "array", "items": number()}, "velocity": {"type": "array", "items": number()}}}),
        "foxglove.FrameTransforms" => {
            json!({"type": "object", "title": name, "properties": {"transforms": {"type": "array", "items": {
            "type": "object", "properties": {"timestamp": time, "parent_frame_id": {"type": "string"},
            "child_frame_id": {"type": "string"}, "translation": vec3, "rotation": quat}}}}})
        }
        "foxglove.SceneUpdate" => json!({"type": "object", "title": name, "properties": {
            "deletions": {"type": "array"}, "entities": {"type": "array", "items": {"type": "object", "properties": {
                "timestamp": time, "frame_id": {"type": "string"}, "id": {"type": "string"},
                "lifetime": time, "frame_locked": {"type": "boolean"},
                "cubes": {"type": "array", "items": {"type": "object", "properties": {
                    "pose": {"type": "object", "properties": {"position": vec3, "orientation": quat}},
                    "size": vec3, "color": {"type": "object", "properties": {"r": number(), "g": number(), "b": number(), "a": number()}}}}}}}}}}),
        "trowel.Event" => json!({"type": "object", "title": name, "properties": {
            "brick": {"type": "integer"}, "kind": {"type": "string"}, "detail": {"type": "string"}}}),
        _ => json!({"type": "object", "title": name, "properties": {"brick": {"type": "integer"}}}),
    }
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

fn out_err(path: &Path, e: impl std::fmt::Display) -> SimError {
    SimError::Output {
        path: path.display().to_string(),
        reason: e.to_string(),
    }
}

fn stamp(t: f64) -> Value {
    let ns = (t.max(0.0) * 1e9).round() as u64;
    json!({"sec": ns / 1_000_000_000, "nsec": ns % 1_000_000_000})
}

impl McapLog {
    /// Creates `path.partial` (so an unwritable path fails before anything runs) and registers
    /// every channel with its schema.
    pub fn create(path: &Path) -> Result<McapLog, SimError> {
        let mut partial = path.as_os_str().to_owned();
        partial.push(".partial");
        let partial = PathBuf::from(partial);
        let file = File::create(&partial).map_err(|e| out_err(path, e))?;
        let options = WriteOptions::new()
            .compression(Some(Compression::Zstd))
            .chunk_size(Some(256 * 1024))
            .profile("")
            .library(format!("trowel {}", env!("CARGO_PKG_VERSION")));
        let mut writer = options
            .create(BufWriter::new(file))
            .map_err(|e| out_err(path, e))?;
        let mut channels = BTreeMap::new();
        for (topic, name) in TOPICS {
            let data = serde_json::to_vec(&schema(name)).map_err(|e| out_err(path, e))?;
            let schema_id = writer
                .add_schema(name, "jsonschema", &data)
                .map_err(|e| out_err(path, e))?;
            let id = writer
                .add_channel(schema_id, topic, "json", &BTreeMap::new())
                .map_err(|e| out_err(path, e))?;
            channels.insert(topic, id);
        }
        Ok(McapLog {
            writer,
            channels,
            sequence: 0,
            partial,
            path: path.to_path_buf(),
            timeline_s: 0.0,
        })
    }

    /// Writes one JSON message on `topic` at simulation time `t` (s).
    pub fn write(&mut self, topic: &'static str, t: f64, message: &Value) -> Result<(), SimError> {
        let id = self.channels[topic];
        let data = serde_json::to_vec(message).map_err(|e| out_err(&self.path, e))?;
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
            .map_err(|e| out_err(&self.path, e))
    }

    /// Writes a press on the timeline after the previous one: force and state every
    /// `every.0` ticks, joints, /tf and /scene every `every.1` ticks, stage events, faults and
    /// the summary. A single press logs (1, 10); a campaign (10, 50) keeps files small.
    pub fn write_press(
        &mut self,
        brick: u64,
        trace: &[TraceRow],
        summary: &PressSummary,
        model: Option<&Model>,
        every: (usize, usize),
    ) -> Result<(), SimError> {
        let (every_force, decimate) = (every.0.max(1), every.1.max(1));
        let t0 = self.timeline_s;
        let mut data = model.map(Data::new);
        let mut last_stage = "";
        for (k, row) in trace.iter().enumerate() {
            let t = t0 + row.t;
            if row.stage != last_stage {
                self.write(
                    "/events",
                    t,
                    &json!({"brick": brick, "kind": "stage", "detail": row.stage}),
                )?;
                last_stage = row.stage;
            }
            if k % every_force != 0 {
                continue;
            }
            self.write("/press/force", t, &json!({"brick": brick, "measured_n": finite(row.f_measured), "true_n": row.f_true, "estimated_n": row.f_hat, "desired_n": summary.f_d_n}))?;
            self.write("/press/state", t, &json!({"brick": brick, "x_mm": row.x * 1e3, "v_mm_s": row.v * 1e3, "x_ref_mm": row.x_ref * 1e3, "v_ref_mm_s": row.v_ref * 1e3, "a_ref_mm_s2": row.a_ref * 1e3, "stage": row.stage}))?;
            if row.stage != last_stage {
                self.write(
                    "/events",
                    t,
                    &json!({"brick": brick, "kind": "stage", "detail": row.stage}),
                )?;
                last_stage = row.stage;
            }
            if k % decimate.max(1) == 0 {
                self.write(
                    "/scene",
                    t,
                    &scene(t, brick, row, summary.thickness_mm * 1e-3),
                )?;
                if let (Some(model), Some(data), Some(q), Some(qd)) =
                    (model, data.as_mut(), row.q, row.qd)
                {
                    let names: Vec<&str> = model.joints.iter().map(|j| j.name.as_str()).collect();
                    self.write(
                        "/joint_states",
                        t,
                        &json!({"brick": brick, "name": names, "position": q, "velocity": qd}),
                    )?;
                    self.write("/tf", t, &transforms(model, data, &q, t)?)?;
                }
            }
        }
        let end = t0 + trace.last().map_or(0.0, |r| r.t);
        for fault in &summary.faults {
            self.write(
                "/events",
                end,
                &json!({"brick": brick, "kind": "fault", "detail": fault}),
            )?;
        }
        if let Some((low, high)) = summary.unreachable {
            self.write("/events", end, &json!({"brick": brick, "kind": "unreachable", "detail": format!("F_d {} N outside [{low:.3}, {high:.3}] N", summary.f_d_n)}))?;
        }
        let mut s = serde_json::to_value(summary).map_err(|e| out_err(&self.path, e))?;
        s["brick"] = json!(brick);
        self.write("/summary", end, &s)?;
        self.timeline_s = end + 0.5;
        Ok(())
    }

    /// Finishes the file (summary and index records), flushes it and gives it its final name.
    pub fn finish(mut self) -> Result<PathBuf, SimError> {
        self.writer.finish().map_err(|e| out_err(&self.path, e))?;
        let inner = self.writer.into_inner();
        inner
            .into_inner()
            .map_err(|e| out_err(&self.path, e.error()))?
            .sync_all()
            .map_err(|e| out_err(&self.path, e))?;
        std::fs::rename(&self.partial, &self.path).map_err(|e| out_err(&self.path, e))?;
        Ok(self.path)
    }
}

fn finite(x: f64) -> Value {
    if x.is_finite() {
        json!(x)
    } else {
        Value::Null
    }
}

fn cube(id: &str, t: f64, pos: [f64; 3], size: [f64; 3], rgba: [f64; 4]) -> Value {
    json!({"timestamp": stamp(t), "frame_id": "world", "id": id, "lifetime": stamp(0.0), "frame_locked": false, "metadata": [],
           "cubes": [{"pose": {"position": {"x": pos[0], "y": pos[1], "z": pos[2]}, "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}},
                      "size": {"x": size[0], "y": size[1], "z": size[2]}, "color": {"r": rgba[0], "g": rgba[1], "b": rgba[2], "a": rgba[3]}}]})
}

/// The brick above the lower brick with the mortar between them, in a world frame whose z is the
/// height above the lower brick's top face.
fn scene(t: f64, brick: u64, row: &TraceRow, thickness: f64) -> Value {
    let b = trowel_robot::arm::Brick::paper();
    let gap_at_target = 0.0005_f64.min(thickness);
    let bottom = gap_at_target - row.x;
    let mortar_top = (thickness.min(bottom)).max(0.0);
    json!({"deletions": [], "entities": [
        cube(&format!("brick/{brick}"), t, [0.0, 0.0, bottom + b.size.z / 2.0], [b.size.x, b.size.y, b.size.z], [0.8, 0.3, 0.2, 0.9]),
        cube(&format!("mortar/{brick}"), t, [0.0, 0.0, mortar_top / 2.0], [b.size.x, b.size.y, mortar_top.max(1e-5)], [0.6, 0.6, 0.6, 0.7]),
        cube("lower_brick", t, [0.0, 0.0, -b.size.z / 2.0], [b.size.x, b.size.y, b.size.z], [0.7, 0.35, 0.25, 1.0]),
    ]})
}

fn transforms(model: &Model, data: &mut Data, q: &[f64; 6], t: f64) -> Result<Value, SimError> {
    forward_kinematics(model, data, q)?;
    let mut list = Vec::new();
    for (i, j) in model.joints.iter().enumerate() {
        let parent = match j.parent {
            Some(p) => model.joints[p].link.clone(),
            None => model.frames[0].name.clone(),
        };
        let x = &data.kinematics.li_m_i[i];
        let uq =
            UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(x.rotation));
        let qv: &Quaternion<f64> = uq.quaternion();
        list.push(
            json!({"timestamp": stamp(t), "parent_frame_id": parent, "child_frame_id": j.link,
            "translation": {"x": x.translation.x, "y": x.translation.y, "z": x.translation.z},
            "rotation": {"x": qv.i, "y": qv.j, "z": qv.k, "w": qv.w}}),
        );
    }
    Ok(json!({"transforms": list}))
}

impl McapLog {
    /// Logs a whole wall build on one timeline: /tf of the arm along every planned move (20 Hz),
    /// each press with its time series, and /scene with every brick laid so far (the wall grows).
    pub fn write_wall(
        &mut self,
        model: &Model,
        moves: &[crate::wall::Move],
        results: &[crate::wall::BrickResult],
        traces: &[Vec<TraceRow>],
        size: [f64; 3],
    ) -> Result<(), SimError> {
        let mut data = Data::new(model);
        let n = model.nv();
        let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        for (i, r) in results.iter().enumerate() {
            for m in moves.iter().skip(3 * i).take(3) {
                let t0 = self.timeline_s;
                let steps = (m.path.duration() * 20.0).ceil() as usize;
                for k in 0..=steps {
                    let t = (k as f64 / 20.0).min(m.path.duration());
                    m.path.sample(t, &mut q, &mut qd, &mut qdd);
                    let mut arr = [0.0; 6];
                    arr.copy_from_slice(&q[..6]);
                    self.write("/tf", t0 + t, &transforms(model, &mut data, &arr, t0 + t)?)?;
                }
                self.timeline_s = t0 + m.path.duration();
            }
            self.write_press(r.index as u64, &traces[i], &r.press, Some(model), (10, 50))?;
            let t = self.timeline_s;
            let entities: Vec<Value> = results[..=i]
                .iter()
                .map(|b| {
                    let mut e = cube(
                        &format!("wall/{}", b.index),
                        t,
                        b.actual,
                        size,
                        [0.85, 0.35, 0.25, 0.95],
                    );
                    let (s, c) = (0.5 * b.design.yaw).sin_cos();
                    e["cubes"][0]["pose"]["orientation"] =
                        json!({"x": 0.0, "y": 0.0, "z": s, "w": c});
                    e
                })
                .collect();
            self.write("/scene", t, &json!({"deletions": [], "entities": entities}))?;
        }
        Ok(())
    }
}
