//! The per-press table as one Parquet file, written in row groups as the campaign streams, to
//! `NAME.partial` until finished and then renamed, so a file under its final name is complete.

use super::{writer, Columns};
use crate::campaign::CampaignPress;
use crate::row::PressRow;
use crate::SimError;
use parquet::file::writer::SerializedFileWriter;
use std::fs::File;
use std::path::{Path, PathBuf};

/// Rows per row group: a few MB of columns in memory at most.
const ROW_GROUP_ROWS: usize = 65_536;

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
        Ok(PressTable {
            writer: writer(file, path)?,
            rows: Columns::new(),
            partial,
            path: path.to_path_buf(),
        })
    }

    /// Adds one press; a full row group is written out.
    pub fn push(&mut self, p: &CampaignPress) -> Result<(), SimError> {
        self.rows.push(&PressRow::of(p));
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
            self.rows = Columns::new();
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
