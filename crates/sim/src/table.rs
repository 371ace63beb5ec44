//! The per-press table of a campaign as Parquet (feature `parquet`): one typed row per press,
//! written incrementally in row groups so it streams like the campaign, to `NAME.partial`
//! until finished. The columns match Python's `trowel.presses_table`.
//!
//! The `parquet` crate's column writers are used without its Arrow layer: the table is flat
//! and the rows arrive one at a time, so buffering columns and writing them per row group is
//! all that is needed, and the Arrow crates would double the build.

use crate::campaign::CampaignPress;
use crate::plant::PlantMortar;
use crate::SimError;
use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::parser::parse_message_type;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Rows per row group: a few MB of columns in memory at most.
const ROW_GROUP_ROWS: usize = 65_536;

/// The table's schema; the order of the columns is the order [`Columns::write`] writes them.
const SCHEMA: &str = "
message press {
  REQUIRED INT64 brick;
  REQUIRED INT64 seed (INTEGER(64,false));
  REQUIRED BYTE_ARRAY method (UTF8);
  REQUIRED DOUBLE f_d_n;
  REQUIRED DOUBLE thickness_mm;
  REQUIRED BYTE_ARRAY mortar_law (UTF8);
  OPTIONAL DOUBLE mortar_a_n_s_per_m2;
  OPTIONAL DOUBLE mortar_b_n_per_m;
  OPTIONAL DOUBLE mortar_tau_s;
  OPTIONAL DOUBLE mortar_ratio;
  OPTIONAL DOUBLE mortar_k;
  OPTIONAL DOUBLE mortar_c;
  OPTIONAL DOUBLE mortar_n;
  REQUIRED DOUBLE f_max_n;
  REQUIRED DOUBLE position_error_mm;
  REQUIRED DOUBLE duration_s;
  REQUIRED BOOLEAN reachable;
  OPTIONAL DOUBLE reach_low_n;
  OPTIONAL DOUBLE reach_high_n;
  REQUIRED BOOLEAN completed;
  REQUIRED BYTE_ARRAY faults (UTF8);
}";

/// A nullable double column: values and definition levels (1 present, 0 null).
#[derive(Default)]
struct Nullable {
    values: Vec<f64>,
    defined: Vec<i16>,
}

impl Nullable {
    fn push(&mut self, v: Option<f64>) {
        match v {
            Some(v) => {
                self.values.push(v);
                self.defined.push(1);
            }
            None => self.defined.push(0),
        }
    }
}

/// The current row group, column by column.
#[derive(Default)]
struct Columns {
    brick: Vec<i64>,
    seed: Vec<i64>,
    method: Vec<ByteArray>,
    f_d: Vec<f64>,
    thickness: Vec<f64>,
    law: Vec<ByteArray>,
    mortar: [Nullable; 7],
    f_max: Vec<f64>,
    position_error: Vec<f64>,
    duration: Vec<f64>,
    reachable: Vec<bool>,
    reach: [Nullable; 2],
    completed: Vec<bool>,
    faults: Vec<ByteArray>,
}

impl Columns {
    fn push(&mut self, p: &CampaignPress) {
        let s = &p.summary;
        self.brick.push(p.brick as i64);
        // Parquet has no unsigned physical type: the bits of the u64, annotated unsigned.
        self.seed.push(p.seed as i64);
        self.method.push(s.method.name().into());
        self.f_d.push(s.f_d_n);
        self.thickness.push(s.thickness_mm);
        let (law, params) = match s.mortar {
            PlantMortar::Identified { a, b } => (
                "identified",
                [Some(a), Some(b), None, None, None, None, None],
            ),
            PlantMortar::Relaxing { a, b, tau, ratio } => (
                "relaxing",
                [Some(a), Some(b), Some(tau), Some(ratio), None, None, None],
            ),
            PlantMortar::HuntCrossley { k, c, n } => (
                "hunt_crossley",
                [None, None, None, None, Some(k), Some(c), Some(n)],
            ),
        };
        self.law.push(law.into());
        for (col, v) in self.mortar.iter_mut().zip(params) {
            col.push(v);
        }
        self.f_max.push(s.f_max_n);
        self.position_error.push(s.position_error_mm);
        self.duration.push(s.duration_s);
        self.reachable.push(p.reachable);
        self.reach[0].push(p.reach.map(|r| r.low));
        self.reach[1].push(p.reach.map(|r| r.high));
        self.completed.push(s.completed);
        self.faults.push(s.faults.join("; ").as_str().into());
    }

    fn rows(&self) -> usize {
        self.brick.len()
    }

    fn write(&self, w: &mut SerializedFileWriter<File>) -> parquet::errors::Result<()> {
        let mut rg = w.next_row_group()?;
        let mut k = 0;
        while let Some(mut col) = rg.next_column()? {
            match k {
                0 => col
                    .typed::<Int64Type>()
                    .write_batch(&self.brick, None, None)?,
                1 => col
                    .typed::<Int64Type>()
                    .write_batch(&self.seed, None, None)?,
                2 => col
                    .typed::<ByteArrayType>()
                    .write_batch(&self.method, None, None)?,
                3 => col
                    .typed::<DoubleType>()
                    .write_batch(&self.f_d, None, None)?,
                4 => col
                    .typed::<DoubleType>()
                    .write_batch(&self.thickness, None, None)?,
                5 => col
                    .typed::<ByteArrayType>()
                    .write_batch(&self.law, None, None)?,
                6..=12 => {
                    let m = &self.mortar[k - 6];
                    col.typed::<DoubleType>()
                        .write_batch(&m.values, Some(&m.defined), None)?
                }
                13 => col
                    .typed::<DoubleType>()
                    .write_batch(&self.f_max, None, None)?,
                14 => col
                    .typed::<DoubleType>()
                    .write_batch(&self.position_error, None, None)?,
                15 => col
                    .typed::<DoubleType>()
                    .write_batch(&self.duration, None, None)?,
                16 => col
                    .typed::<BoolType>()
                    .write_batch(&self.reachable, None, None)?,
                17 | 18 => {
                    let r = &self.reach[k - 17];
                    col.typed::<DoubleType>()
                        .write_batch(&r.values, Some(&r.defined), None)?
                }
                19 => col
                    .typed::<BoolType>()
                    .write_batch(&self.completed, None, None)?,
                _ => col
                    .typed::<ByteArrayType>()
                    .write_batch(&self.faults, None, None)?,
            };
            col.close()?;
            k += 1;
        }
        rg.close()?;
        Ok(())
    }
}

/// A per-press table being written.
pub struct PressTable {
    writer: SerializedFileWriter<File>,
    rows: Columns,
    partial: PathBuf,
    path: PathBuf,
}

impl PressTable {
    /// Creates `path.partial` (so an unwritable path fails before anything runs).
    pub fn create(path: &Path) -> Result<PressTable, SimError> {
        let partial = SimError::partial_path(path);
        let file = File::create(&partial).map_err(|e| SimError::output(path, e))?;
        let schema = Arc::new(parse_message_type(SCHEMA).map_err(|e| SimError::output(path, e))?);
        let props = Arc::new(WriterProperties::builder().build());
        let writer = SerializedFileWriter::new(file, schema, props)
            .map_err(|e| SimError::output(path, e))?;
        Ok(PressTable {
            writer,
            rows: Columns::default(),
            partial,
            path: path.to_path_buf(),
        })
    }

    /// Adds one press; a full row group is written out.
    pub fn push(&mut self, p: &CampaignPress) -> Result<(), SimError> {
        self.rows.push(p);
        if self.rows.rows() >= ROW_GROUP_ROWS {
            self.flush()?;
        }
        Ok(())
    }

    fn flush(&mut self) -> Result<(), SimError> {
        if self.rows.rows() > 0 {
            self.rows
                .write(&mut self.writer)
                .map_err(|e| SimError::output(&self.path, e))?;
            self.rows = Columns::default();
        }
        Ok(())
    }

    /// Writes the last row group and the footer, and gives the file its final name.
    pub fn finish(mut self) -> Result<PathBuf, SimError> {
        self.flush()?;
        self.writer
            .close()
            .map_err(|e| SimError::output(&self.path, e))?;
        std::fs::rename(&self.partial, &self.path).map_err(|e| SimError::output(&self.path, e))?;
        Ok(self.path)
    }
}
