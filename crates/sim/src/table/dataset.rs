//! The per-press table as a Parquet dataset: a directory of `part-000000.parquet`,
//! `part-000001.parquet`, ..., each closed after [`FILE_ROWS`] presses or once it has been open
//! [`FILE_SECONDS`], so a killed campaign loses at most the file it had open.
//!
//! The open file is `.part-NNNNNN.parquet.partial`. `pyarrow.dataset`, Spark and DuckDB's
//! globs skip names that start with `.`, so a reader of a killed run's directory sees only
//! closed files. Presses arrive in brick order, so the parts in name order hold the rows in
//! campaign order. A finished run adds an empty `_SUCCESS`, the Hadoop convention, which
//! readers skip as well.

use super::{writer, Columns};
use crate::campaign::CampaignPress;
use crate::row::PressRow;
use crate::SimError;
use parquet::file::writer::SerializedFileWriter;
use std::fs::File;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Presses per part file at most.
pub const FILE_ROWS: usize = 1024;
/// A part is closed by the first press that finishes after it has been open this long.
pub const FILE_SECONDS: f64 = 2.0;
/// The marker a finished run leaves in its directory.
pub const SUCCESS: &str = "_SUCCESS";

/// The part file being filled.
struct Part {
    writer: SerializedFileWriter<File>,
    rows: Columns,
    partial: PathBuf,
    path: PathBuf,
    opened: Instant,
}

/// A per-press dataset being written.
pub struct PressDataset {
    dir: PathBuf,
    open: Option<Part>,
    /// Index of the next part file to open.
    next: usize,
}

impl PressDataset {
    /// Creates `dir` if needed and opens the first part in it, so an unwritable directory fails
    /// before anything runs. A directory that already holds an earlier run's parts is refused:
    /// mixing two runs would read as one.
    pub fn create(dir: &Path) -> Result<PressDataset, SimError> {
        std::fs::create_dir_all(dir).map_err(|e| SimError::output(dir, e))?;
        let entries = std::fs::read_dir(dir).map_err(|e| SimError::output(dir, e))?;
        for entry in entries.flatten() {
            let name = entry.file_name();
            let name = name.to_string_lossy();
            if (name.starts_with("part-") && name.ends_with(".parquet")) || name == SUCCESS {
                return Err(SimError::output(
                    dir,
                    format!(
                        "it already holds a dataset ({name}); remove its part files or pass \
                         an empty directory"
                    ),
                ));
            }
        }
        let mut dataset = PressDataset {
            dir: dir.to_path_buf(),
            open: None,
            next: 0,
        };
        dataset.open = Some(dataset.open_part()?);
        Ok(dataset)
    }

    fn open_part(&mut self) -> Result<Part, SimError> {
        let name = format!("part-{:06}.parquet", self.next);
        let path = self.dir.join(&name);
        let partial = self.dir.join(format!(".{name}.partial"));
        let file = File::create(&partial).map_err(|e| SimError::output(&path, e))?;
        self.next += 1;
        Ok(Part {
            writer: writer(file, &path)?,
            rows: Columns::new(),
            partial,
            path,
            opened: Instant::now(),
        })
    }

    /// Adds one press; a part that is full, or has been open [`FILE_SECONDS`], is closed.
    pub fn push(&mut self, p: &CampaignPress) -> Result<(), SimError> {
        let mut part = match self.open.take() {
            Some(part) => part,
            None => self.open_part()?,
        };
        part.rows.push(&PressRow::of(p));
        let due = part.rows.rows() >= FILE_ROWS
            || part.opened.elapsed() >= Duration::from_secs_f64(FILE_SECONDS);
        if due {
            Self::close(part)?;
        } else {
            self.open = Some(part);
        }
        Ok(())
    }

    /// Writes the part's rows and footer, flushes it to disk and gives it its final name.
    fn close(mut part: Part) -> Result<(), SimError> {
        let path = part.path.clone();
        part.rows
            .write(&mut part.writer)
            .map_err(|e| SimError::output(&path, e))?;
        let file = part
            .writer
            .into_inner()
            .map_err(|e| SimError::output(&path, e))?;
        // On disk before the rename: a crash after it must not leave a named, empty part.
        file.sync_all().map_err(|e| SimError::output(&path, e))?;
        std::fs::rename(&part.partial, &path).map_err(|e| SimError::output(&path, e))
    }

    /// Closes the open part (an empty one only when no part was written, so the dataset has
    /// its schema), writes `_SUCCESS` and returns the directory.
    pub fn finish(mut self) -> Result<PathBuf, SimError> {
        if let Some(part) = self.open.take() {
            if part.rows.rows() > 0 || self.next == 1 {
                Self::close(part)?;
            } else {
                let _ = std::fs::remove_file(&part.partial);
            }
        }
        let success = self.dir.join(SUCCESS);
        File::create(&success).map_err(|e| SimError::output(&success, e))?;
        Ok(self.dir)
    }
}
