//! Tables: plain columns from the library's records turned into polars DataFrames and written
//! as Parquet and CSV. All polars use of the crate is here.
//!
//! A set of tables goes into an [`OutputDir`] (written in a hidden sibling folder, renamed
//! into place when complete: a failure leaves nothing). Parquet files are uncompressed, so
//! the same data give the same bytes.

use std::fs::File;
use std::path::{Path, PathBuf};

use super::output::OutputDir;
use polars::prelude::{Column, CsvWriter, DataFrame, ParquetCompression, ParquetWriter, SerWriter};

/// The values of one column.
#[derive(Debug, Clone, PartialEq)]
pub enum ColumnData {
    F64(Vec<f64>),
    U64(Vec<u64>),
    U32(Vec<u32>),
    Str(Vec<String>),
    /// Floats with nulls (e.g. a time to limit that was not reached).
    OptF64(Vec<Option<f64>>),
    /// Counts or indices with nulls (e.g. no irregularity realisation drawn).
    OptU32(Vec<Option<u32>>),
    /// Strings with nulls.
    OptStr(Vec<Option<String>>),
    Bool(Vec<bool>),
}

impl ColumnData {
    fn len(&self) -> usize {
        match self {
            ColumnData::F64(v) => v.len(),
            ColumnData::U64(v) => v.len(),
            ColumnData::U32(v) => v.len(),
            ColumnData::Str(v) => v.len(),
            ColumnData::OptF64(v) => v.len(),
            ColumnData::OptU32(v) => v.len(),
            ColumnData::OptStr(v) => v.len(),
            ColumnData::Bool(v) => v.len(),
        }
    }
}

/// A named table of equally long columns.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub name: String,
    pub columns: Vec<(String, ColumnData)>,
}

impl Table {
    pub fn new(name: impl Into<String>) -> Self {
        Table {
            name: name.into(),
            columns: Vec::new(),
        }
    }

    /// Adds a column (builder style).
    pub fn with(mut self, name: impl Into<String>, data: ColumnData) -> Self {
        self.columns.push((name.into(), data));
        self
    }

    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, |(_, c)| c.len())
    }
}

/// A table set could not be written.
#[derive(Debug, thiserror::Error)]
pub enum TableError {
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("table {table}: {message}")]
    Frame { table: String, message: String },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> TableError + '_ {
    move |source| TableError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// The DataFrame of a table.
pub fn to_data_frame(table: &Table) -> Result<DataFrame, TableError> {
    let height = table.rows();
    let mut columns = Vec::with_capacity(table.columns.len());
    for (name, data) in &table.columns {
        if data.len() != height {
            return Err(TableError::Frame {
                table: table.name.clone(),
                message: format!(
                    "column {name} has {} rows, the first column {height}",
                    data.len()
                ),
            });
        }
        let name = name.as_str().into();
        columns.push(match data {
            ColumnData::F64(v) => Column::new(name, v),
            ColumnData::U64(v) => Column::new(name, v),
            ColumnData::U32(v) => Column::new(name, v),
            ColumnData::Str(v) => Column::new(name, v),
            ColumnData::OptF64(v) => Column::new(name, v),
            ColumnData::OptU32(v) => Column::new(name, v),
            ColumnData::OptStr(v) => Column::new(name, v),
            ColumnData::Bool(v) => Column::new(name, v),
        });
    }
    DataFrame::new(height, columns).map_err(|e| TableError::Frame {
        table: table.name.clone(),
        message: e.to_string(),
    })
}

fn frame_error(table: &Table, e: impl std::fmt::Display) -> TableError {
    TableError::Frame {
        table: table.name.clone(),
        message: e.to_string(),
    }
}

/// Writes `table` as `<dir>/<name>.parquet` and `<dir>/<name>.csv`.
pub fn write_table(dir: &Path, table: &Table) -> Result<(), TableError> {
    let mut df = to_data_frame(table)?;
    let parquet = dir.join(format!("{}.parquet", table.name));
    let file = File::create(&parquet).map_err(io(&parquet))?;
    ParquetWriter::new(file)
        .with_compression(ParquetCompression::Uncompressed)
        .finish(&mut df)
        .map_err(|e| frame_error(table, e))?;
    let csv = dir.join(format!("{}.csv", table.name));
    let file = File::create(&csv).map_err(io(&csv))?;
    CsvWriter::new(file)
        .finish(&mut df)
        .map_err(|e| frame_error(table, e))?;
    Ok(())
}

/// Extra files of a set (e.g. Markdown), written beside the tables.
#[derive(Debug, Clone, PartialEq)]
pub struct TextFile {
    pub name: String,
    pub text: String,
}

/// Writes every table (Parquet + CSV) and text file into an output folder being prepared;
/// the caller commits it ([`OutputDir::commit`]) once everything is written.
pub fn write_tables(
    out: &OutputDir,
    tables: &[Table],
    texts: &[TextFile],
) -> Result<(), TableError> {
    let dir = out.file("");
    for t in tables {
        write_table(&dir, t)?;
    }
    for t in texts {
        let path = out.file(&t.name);
        std::fs::write(&path, &t.text).map_err(io(&path))?;
    }
    Ok(())
}
