//! Logs of presses for Foxglove: an MCAP file (chunked, zstd), a live WebSocket view
//! (feature `live`), or both, written through the official Foxglove SDK. The `trowel.*` topics
//! are JSON under JSON Schemas generated from their types ([`messages`]); `/tf` and `/scene` are
//! the SDK's own `foxglove.*` messages in protobuf ([`scene`]). Log time is simulation time; in
//! a campaign the presses follow each other on one timeline (each starts 0.5 s after the previous
//! one ended) and every message carries its brick index. The file is written as `NAME.partial`
//! and renamed when [`McapLog::finish`] succeeds, so a file under its final name is complete; a
//! killed run leaves the `.partial` file, whose finished chunks stay readable.

#[cfg(feature = "live")]
mod live;
pub mod messages;
pub mod scene;

#[cfg(feature = "live")]
pub use live::{LiveOptions, LiveView};

use crate::press::{PressSummary, TraceRow};
use crate::row::PressRow;
use crate::wall::BrickBuild;
use crate::SimError;
use foxglove::{Context, McapCompression, McapWriteOptions, McapWriterHandle, RawChannel, Schema};
use messages::*;
use std::collections::BTreeMap;
use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use trowel_fpc::Stage;
use trowel_robot::{Data, Model};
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

/// The `trowel.*` channels, by topic, and the two `foxglove.*` ones.
struct Channels {
    json: BTreeMap<&'static str, Arc<RawChannel>>,
    tf: foxglove::Channel<foxglove::messages::FrameTransforms>,
    scene: foxglove::Channel<foxglove::messages::SceneUpdate>,
}

impl Channels {
    fn new(ctx: &Arc<Context>) -> Result<Channels, SimError> {
        let mut json = BTreeMap::new();
        let mut add = |topic: &'static str, name: &str, schema: Vec<u8>| {
            let channel = ctx
                .channel_builder(topic)
                .message_encoding("json")
                .schema(Schema::new(name, "jsonschema", schema))
                .build_raw()
                .map_err(|e| SimError::output(Path::new(topic), e))?;
            json.insert(topic, channel);
            Ok::<(), SimError>(())
        };
        add(
            PressForce::TOPIC,
            PressForce::SCHEMA,
            schema_of::<PressForce>(),
        )?;
        add(
            PressState::TOPIC,
            PressState::SCHEMA,
            schema_of::<PressState>(),
        )?;
        add(
            JointStates::TOPIC,
            JointStates::SCHEMA,
            schema_of::<JointStates>(),
        )?;
        add(Event::TOPIC, Event::SCHEMA, schema_of::<Event>())?;
        add(Summary::TOPIC, Summary::SCHEMA, schema_of::<Summary>())?;
        Ok(Channels {
            json,
            tf: ctx.channel_builder("/tf").build(),
            scene: ctx.channel_builder("/scene").build(),
        })
    }
}

/// The MCAP file of a log.
struct McapFile {
    handle: McapWriterHandle<BufWriter<File>>,
    partial: PathBuf,
    path: PathBuf,
}

/// An open log: an MCAP file, a live view, or both, fed the same messages.
pub struct McapLog {
    ctx: Arc<Context>,
    channels: Channels,
    file: Option<McapFile>,
    #[cfg(feature = "live")]
    live: Option<LiveView>,
    /// Where the next press starts on the log's timeline, s.
    pub timeline_s: f64,
}

/// The schema of a channel's message type, as JSON bytes.
pub fn schema_of<T: Channel>() -> Vec<u8> {
    let mut schema = schemars::schema_for!(T);
    schema.insert("title".into(), T::SCHEMA.into());
    serde_json::to_vec(&schema).unwrap_or_default()
}

fn nanos(t: f64) -> u64 {
    (t.max(0.0) * 1e9).round() as u64
}

impl McapLog {
    /// Creates `path.partial` (so an unwritable path fails before anything runs) and registers
    /// every channel with its schema. The build that wrote the file is its `trowel` metadata
    /// record (the header's library string is the SDK's).
    pub fn create(path: &Path) -> Result<McapLog, SimError> {
        Self::open(Some(path), None)
    }

    /// A log into `mcap` (if given) and onto `live` (if given, feature `live`).
    pub fn open(
        mcap: Option<&Path>,
        #[cfg(feature = "live")] live: Option<live::LiveOptions>,
        #[cfg(not(feature = "live"))] _live: Option<std::convert::Infallible>,
    ) -> Result<McapLog, SimError> {
        let ctx = Context::new();
        let file = match mcap {
            Some(path) => {
                let partial = SimError::partial_path(path);
                let writer = File::create(&partial).map_err(|e| SimError::output(path, e))?;
                let options = McapWriteOptions::new()
                    .compression(Some(McapCompression::Zstd))
                    .chunk_size(Some(CHUNK_SIZE))
                    .profile("");
                let handle = ctx
                    .mcap_writer_with_options(options)
                    .create(BufWriter::new(writer))
                    .map_err(|e| SimError::output(path, e))?;
                let build = BTreeMap::from([
                    ("library".to_string(), LIBRARY.to_string()),
                    ("version".to_string(), env!("CARGO_PKG_VERSION").to_string()),
                    ("commit".to_string(), env!("TROWEL_GIT_HASH").to_string()),
                ]);
                handle
                    .write_metadata("trowel", build)
                    .map_err(|e| SimError::output(path, e))?;
                Some(McapFile {
                    handle,
                    partial,
                    path: path.to_path_buf(),
                })
            }
            None => None,
        };
        #[cfg(feature = "live")]
        let live = live.map(|o| LiveView::start(&ctx, o)).transpose()?;
        let channels = Channels::new(&ctx)?;
        Ok(McapLog {
            ctx,
            channels,
            file,
            #[cfg(feature = "live")]
            live,
            timeline_s: 0.0,
        })
    }

    /// The live view, when one streams.
    #[cfg(feature = "live")]
    pub fn live(&self) -> Option<&LiveView> {
        self.live.as_ref()
    }

    /// Holds a live view to simulation time `t` (s) before a message stamped `t` goes out.
    fn pace(&mut self, _t: f64) {
        #[cfg(feature = "live")]
        if let Some(live) = self.live.as_mut() {
            live.pace(_t);
        }
    }

    /// Writes one `trowel.*` message on its channel at simulation time `t` (s).
    pub fn write<T: Channel>(&mut self, t: f64, message: &T) -> Result<(), SimError> {
        self.pace(t);
        let data = serde_json::to_vec(message).map_err(|e| SimError::output(self.name(), e))?;
        self.channels.json[T::TOPIC]
            .log_with_meta(&data, foxglove::PartialMetadata::with_log_time(nanos(t)));
        Ok(())
    }

    /// Writes the arm's link transforms (`/tf`) at `t`.
    pub fn write_tf(&mut self, t: f64, tf: &foxglove::messages::FrameTransforms) {
        self.pace(t);
        self.channels.tf.log_with_time(tf, nanos(t));
    }

    /// Writes a scene update (`/scene`) at `t`.
    pub fn write_scene(&mut self, t: f64, scene: &foxglove::messages::SceneUpdate) {
        self.pace(t);
        self.channels.scene.log_with_time(scene, nanos(t));
    }

    fn name(&self) -> &Path {
        self.file
            .as_ref()
            .map_or(Path::new("the live view"), |f| f.path.as_path())
    }

    /// Writes a press on the timeline after the previous one: force and state, joints, /tf and
    /// /scene at `rate`, every stage change, faults, the unreachable report, and its row of the
    /// per-press table on `/summary`.
    pub fn write_press(
        &mut self,
        row: &PressRow,
        trace: &[TraceRow],
        summary: &PressSummary,
        model: Option<&Model>,
        rate: LogRate,
    ) -> Result<(), SimError> {
        let brick = row.brick;
        let (force_every, frames_every) = (rate.force_every.max(1), rate.frames_every.max(1));
        let t0 = self.timeline_s;
        let mut data = model.map(Data::new);
        let names: Vec<String> = model.map_or(Vec::new(), |m| {
            m.joints.iter().map(|j| j.name.clone()).collect()
        });
        let mut last_stage: Option<Stage> = None;
        for (k, tick) in trace.iter().enumerate() {
            let t = t0 + tick.t;
            if last_stage != Some(tick.stage) {
                self.write(
                    t,
                    &Event {
                        brick,
                        kind: EventKind::Stage,
                        detail: tick.stage.name().into(),
                    },
                )?;
                last_stage = Some(tick.stage);
            }
            if k % force_every != 0 {
                continue;
            }
            self.write(
                t,
                &PressForce {
                    brick,
                    measured_n: Some(tick.f_measured).filter(|f| f.is_finite()),
                    true_n: tick.f_true,
                    estimated_n: tick.f_hat.filter(|f| f.is_finite()),
                    desired_n: summary.f_d_n,
                },
            )?;
            self.write(
                t,
                &PressState {
                    brick,
                    x_mm: tick.x * 1e3,
                    v_mm_s: tick.v * 1e3,
                    x_ref_mm: tick.x_ref * 1e3,
                    v_ref_mm_s: tick.v_ref * 1e3,
                    a_ref_mm_s2: tick.a_ref * 1e3,
                    stage: tick.stage,
                },
            )?;
            if k % frames_every == 0 {
                let scene = scene::press_scene(t, brick, tick, summary.thickness_mm * 1e-3);
                self.write_scene(t, &scene);
                if let (Some(model), Some(data), Some(q), Some(qd)) =
                    (model, data.as_mut(), &tick.q, &tick.qd)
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
                    let tf = scene::transforms(model, data, q, t)?;
                    self.write_tf(t, &tf);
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
        self.write(end, row)?;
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
                let tf = scene::transforms(model, &mut data, &q, t0 + t)?;
                self.write_tf(t0 + t, &tf);
            }
            self.timeline_s = t0 + path.duration();
        }
        let r = &build.result;
        let row = PressRow::of_press(r.index as u64, build.seed, &r.press);
        self.write_press(&row, &build.trace, &r.press, Some(model), LogRate::CAMPAIGN)?;
        let t = self.timeline_s;
        self.write_scene(t, &scene::wall_scene(t, laid, size));
        Ok(())
    }

    /// Closes the current chunk and writes it out, so a reader of the `.partial` file finds
    /// every message written so far even if the process is killed next. The SDK reports a
    /// failed write of a chunk only here (and at [`McapLog::finish`]), so a long run calls it
    /// after every press.
    pub fn flush(&mut self) -> Result<(), SimError> {
        match &self.file {
            Some(f) => f.handle.flush().map_err(|e| SimError::output(&f.path, e)),
            None => Ok(()),
        }
    }

    /// Finishes the file (summary and index records), flushes it and gives it its final name;
    /// stops the live view. Returns the file's path (`None` for a live view alone).
    pub fn finish(self) -> Result<Option<PathBuf>, SimError> {
        #[cfg(feature = "live")]
        if let Some(live) = self.live {
            live.stop();
        }
        drop(self.channels);
        drop(self.ctx);
        let Some(f) = self.file else {
            return Ok(None);
        };
        let out = f.handle.close().map_err(|e| SimError::output(&f.path, e))?;
        out.into_inner()
            .map_err(|e| SimError::output(&f.path, e.error()))?
            .sync_all()
            .map_err(|e| SimError::output(&f.path, e))?;
        std::fs::rename(&f.partial, &f.path).map_err(|e| SimError::output(&f.path, e))?;
        Ok(Some(f.path))
    }
}
