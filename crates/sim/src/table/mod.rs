//! The per-press table of a campaign as Parquet (feature `parquet`): one typed row per press.
//! The columns are [`PressRow::COLUMNS`], which Python's `trowel.table` reads too. Two shapes:
//! one file written atomically at the end ([`PressTable`], `--out FILE.parquet`), or a dataset
//! directory of files closed as the campaign runs, so a killed run keeps its finished presses
//! ([`PressDataset`], `--out DIR/`). [`PressOutput`] picks by the path.
//!
//! The `parquet` crate's column writers are used without its Arrow layer: the table is flat
//! and the rows arrive one at a time, so buffering columns and writing them per row group is
//! all that is needed, and the Arrow crates would double the build.

mod dataset;
mod file;

pub use dataset::PressDataset;
pub use file::PressTable;

use crate::campaign::CampaignPress;
use crate::row::{Cell, ColumnKind, PressRow};
use crate::SimError;
use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DoubleType, Int64Type};
use parquet::errors::ParquetError;
use parquet::file::properties::WriterProperties;
use parquet::file::writer::{SerializedColumnWriter, SerializedFileWriter};
use parquet::schema::parser::parse_message_type;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// The Parquet schema of [`PressRow::COLUMNS`], in their order.
fn schema() -> String {
    let mut s = String::from("message press {\n");
    for c in PressRow::COLUMNS {
        let ty = match c.kind {
            ColumnKind::Int64 => "REQUIRED INT64",
            // Parquet has no unsigned physical type: the bits of the u64, annotated unsigned.
            ColumnKind::UInt64 => "REQUIRED INT64",
            ColumnKind::Float64 => "REQUIRED DOUBLE",
            ColumnKind::NullableFloat64 => "OPTIONAL DOUBLE",
            ColumnKind::Bool => "REQUIRED BOOLEAN",
            ColumnKind::Utf8 => "REQUIRED BYTE_ARRAY",
        };
        let note = match c.kind {
            ColumnKind::UInt64 => " (INTEGER(64,false))",
            ColumnKind::Utf8 => " (UTF8)",
            _ => "",
        };
        s.push_str(&format!("  {ty} {}{note};\n", c.name));
    }
    s.push('}');
    s
}

/// One column of the current row group: values, and definition levels when nullable.
enum Buffer {
    Int64(Vec<i64>),
    Double(Vec<f64>),
    Nullable(Vec<f64>, Vec<i16>),
    Bool(Vec<bool>),
    Text(Vec<ByteArray>),
}

impl Buffer {
    fn new(kind: ColumnKind) -> Buffer {
        match kind {
            ColumnKind::Int64 | ColumnKind::UInt64 => Buffer::Int64(Vec::new()),
            ColumnKind::Float64 => Buffer::Double(Vec::new()),
            ColumnKind::NullableFloat64 => Buffer::Nullable(Vec::new(), Vec::new()),
            ColumnKind::Bool => Buffer::Bool(Vec::new()),
            ColumnKind::Utf8 => Buffer::Text(Vec::new()),
        }
    }

    fn push(&mut self, cell: Cell<'_>) {
        match (self, cell) {
            (Buffer::Int64(v), Cell::Int64(x)) => v.push(x),
            (Buffer::Int64(v), Cell::UInt64(x)) => v.push(x as i64),
            (Buffer::Double(v), Cell::Float64(x)) => v.push(x),
            (Buffer::Nullable(v, d), Cell::NullableFloat64(x)) => {
                if let Some(x) = x {
                    v.push(x);
                }
                d.push(i16::from(x.is_some()));
            }
            (Buffer::Bool(v), Cell::Bool(x)) => v.push(x),
            (Buffer::Text(v), Cell::Utf8(x)) => v.push(x.into()),
            // Both sides come from PressRow::COLUMNS and PressRow::cells, generated together.
            _ => unreachable!("a cell of another column's type"),
        }
    }

    fn write(&self, col: &mut SerializedColumnWriter<'_>) -> Result<usize, ParquetError> {
        match self {
            Buffer::Int64(v) => col.typed::<Int64Type>().write_batch(v, None, None),
            Buffer::Double(v) => col.typed::<DoubleType>().write_batch(v, None, None),
            Buffer::Nullable(v, d) => col.typed::<DoubleType>().write_batch(v, Some(d), None),
            Buffer::Bool(v) => col.typed::<BoolType>().write_batch(v, None, None),
            Buffer::Text(v) => col.typed::<ByteArrayType>().write_batch(v, None, None),
        }
    }
}

/// The current row group, column by column.
pub(crate) struct Columns {
    buffers: Vec<Buffer>,
    rows: usize,
}

impl Columns {
    pub(crate) fn new() -> Columns {
        Columns {
            buffers: PressRow::COLUMNS
                .iter()
                .map(|c| Buffer::new(c.kind))
                .collect(),
            rows: 0,
        }
    }

    pub(crate) fn push(&mut self, row: &PressRow) {
        for (b, cell) in self.buffers.iter_mut().zip(row.cells()) {
            b.push(cell);
        }
        self.rows += 1;
    }

    /// Rows buffered.
    pub(crate) fn rows(&self) -> usize {
        self.rows
    }

    /// Writes the buffered rows as one row group.
    pub(crate) fn write(&self, w: &mut SerializedFileWriter<File>) -> Result<(), ParquetError> {
        let mut rg = w.next_row_group()?;
        let mut buffers = self.buffers.iter();
        while let Some(mut col) = rg.next_column()? {
            if let Some(b) = buffers.next() {
                b.write(&mut col)?;
            }
            col.close()?;
        }
        rg.close()?;
        Ok(())
    }
}

/// A Parquet writer of the press schema on `file`; errors name `path`, the file's final name.
pub(crate) fn writer(file: File, path: &Path) -> Result<SerializedFileWriter<File>, SimError> {
    let schema = Arc::new(parse_message_type(&schema()).map_err(|e| SimError::output(path, e))?);
    let props = Arc::new(WriterProperties::builder().build());
    SerializedFileWriter::new(file, schema, props).map_err(|e| SimError::output(path, e))
}

/// Where a campaign's per-press rows go: one file, or a dataset directory.
pub enum PressOutput {
    /// `--out FILE.parquet`: one file, renamed into place when the campaign ends.
    File(PressTable),
    /// `--out DIR/`: a directory of part files, each closed as it fills.
    Dataset(PressDataset),
}

impl PressOutput {
    /// A dataset when `path` ends in a separator or is an existing directory, else one file.
    pub fn create(path: &Path) -> Result<PressOutput, SimError> {
        if Self::is_dataset(path) {
            PressDataset::create(path).map(PressOutput::Dataset)
        } else {
            PressTable::create(path).map(PressOutput::File)
        }
    }

    /// Whether `path` names a dataset directory: it ends in `/` (or the platform's separator)
    /// or it is a directory already.
    pub fn is_dataset(path: &Path) -> bool {
        let text = path.as_os_str().to_string_lossy();
        text.ends_with('/') || text.ends_with(std::path::MAIN_SEPARATOR) || path.is_dir()
    }

    /// Adds one press, in brick order.
    pub fn push(&mut self, p: &CampaignPress) -> Result<(), SimError> {
        match self {
            PressOutput::File(t) => t.push(p),
            PressOutput::Dataset(d) => d.push(p),
        }
    }

    /// Closes what is open and returns the file or directory written.
    pub fn finish(self) -> Result<PathBuf, SimError> {
        match self {
            PressOutput::File(t) => t.finish(),
            PressOutput::Dataset(d) => d.finish(),
        }
    }
}
