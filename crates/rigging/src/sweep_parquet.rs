//! A sweep's table as Parquet (docs/formats.md, the Parquet sweep table):
//! the CSV's columns ([`CsvColumns`], `--columns` applies) with the same
//! names and rows, for pandas, polars and pyarrow to read directly.
//!
//! Parquet is binary, so every number is written at full `f64` precision
//! (the CSV's rounding, crate::precision, is a text format's choice). Where
//! the CSV leaves a cell empty the Parquet cell is null. The file is
//! streamed: one row group per chunk of the CSV's rows, computed while the
//! previous one is encoded, so memory stays bounded for any grid. The
//! writer needs no seek (Parquet's footer comes last), so a pipe will do.

use std::io::Write;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;
use std::time::Instant;

use parquet::basic::{Compression, LogicalType, Repetition, Type as Physical};
use parquet::data_type::{BoolType, ByteArray, ByteArrayType, DoubleType};
use parquet::errors::ParquetError;
use parquet::file::metadata::KeyValue;
use parquet::file::properties::WriterProperties;
use parquet::file::writer::{SerializedColumnWriter, SerializedFileWriter};
use parquet::schema::types::Type;

use crate::columns::Block;
use crate::csv_columns::{CsvColumn, CsvColumns};
use crate::error::RiggingError;
use crate::grid::{Grid, GridIndex};
use crate::model::RiggingModel;
use crate::sweep::{pool, Best, Plan, SweepProgress, SweepSummary, CHUNK, TABLE_BYTES};

/// Key of the rowdyn version that wrote the file.
pub const KEY_VERSION: &str = "rowdyn.version";
/// Key of the sweep's mode (`ForceConstrained`, …).
pub const KEY_MODE: &str = "rowdyn.mode";
/// Key of where the baseline's rower motion came from (`forces` or `crew`).
pub const KEY_ROWER_MOTION: &str = "rowdyn.rower_motion";
/// Key of the sweep's summary (JSON: [`SweepSummary`], written at the end).
pub const KEY_SUMMARY: &str = "rowdyn.summary";

/// The Parquet type of a column: physical type, repetition, whether text.
fn column_type(column: CsvColumn) -> (Physical, Repetition, bool) {
    match column {
        CsvColumn::Axis(_) => (Physical::DOUBLE, Repetition::REQUIRED, false),
        CsvColumn::Feasible => (Physical::BOOLEAN, Repetition::REQUIRED, false),
        CsvColumn::Reason => (Physical::BYTE_ARRAY, Repetition::OPTIONAL, true),
        CsvColumn::RowerMotion => (Physical::BYTE_ARRAY, Repetition::REQUIRED, true),
        CsvColumn::Audit(7) => (Physical::BOOLEAN, Repetition::OPTIONAL, false),
        CsvColumn::MeanSpeed | CsvColumn::Work(_) | CsvColumn::Audit(_) | CsvColumn::Band(_) => {
            (Physical::DOUBLE, Repetition::OPTIONAL, false)
        }
    }
}

/// The file's schema: one flat field per chosen column.
fn schema(columns: &CsvColumns) -> Result<Type, ParquetError> {
    let fields = columns
        .columns()
        .iter()
        .zip(columns.names())
        .map(|(column, name)| {
            let (physical, repetition, text) = column_type(*column);
            Type::primitive_type_builder(name, physical)
                .with_repetition(repetition)
                .with_logical_type(text.then_some(LogicalType::String))
                .build()
                .map(Arc::new)
        })
        .collect::<Result<Vec<_>, _>>()?;
    Type::group_type_builder("sweep").with_fields(fields).build()
}

/// A Parquet error as the sweep's I/O error, keeping an I/O error's kind
/// (a closed pipe stays [`std::io::ErrorKind::BrokenPipe`]).
fn io_error(e: ParquetError) -> RiggingError {
    let error = match e {
        ParquetError::External(inner) => match inner.downcast::<std::io::Error>() {
            Ok(io) => *io,
            Err(other) => std::io::Error::other(format!("Parquet: {other}")),
        },
        other => std::io::Error::other(format!("Parquet: {other}")),
    };
    RiggingError::Io(error)
}

/// Runs the grid on `threads` threads (0 = all cores), writing the table
/// in `columns` to `writer` as Parquet, one row group per chunk of rows.
/// `metadata` is added to the file's key-value metadata beside rowdyn's own
/// ([`KEY_VERSION`], [`KEY_MODE`], [`KEY_ROWER_MOTION`], [`KEY_SUMMARY`]).
///
/// # Errors
/// An axis of a seat the model lacks, a thread pool that cannot start, or a
/// failed write ([`RiggingError::Io`]).
pub fn run_sweep_parquet<W: Write + Send>(
    model: &RiggingModel,
    grid: &Grid,
    columns: &CsvColumns,
    threads: usize,
    writer: &mut W,
    progress: &SweepProgress<'_>,
    metadata: &[(String, String)],
) -> Result<SweepSummary, RiggingError> {
    let start = Instant::now();
    let pool = pool(threads)?;
    let index = GridIndex::new(grid, &model.seats())?;
    let plan = Plan::new(model, &index, &pool, progress.tables, TABLE_BYTES);
    let mut keys: Vec<KeyValue> = vec![
        KeyValue::new(KEY_VERSION.to_owned(), env!("CARGO_PKG_VERSION").to_owned()),
        KeyValue::new(KEY_MODE.to_owned(), model.mode().name().to_owned()),
        KeyValue::new(KEY_ROWER_MOTION.to_owned(), plan.rower_motion().to_owned()),
    ];
    keys.extend(metadata.iter().map(|(k, v)| KeyValue::new(k.clone(), v.clone())));
    let properties = WriterProperties::builder()
        .set_compression(Compression::SNAPPY)
        .set_created_by(format!("rowdyn {}", env!("CARGO_PKG_VERSION")))
        .set_key_value_metadata(Some(keys))
        .build();
    let mut file =
        SerializedFileWriter::new(writer, Arc::new(schema(columns).map_err(io_error)?), Arc::new(properties)).map_err(io_error)?;
    let (feasible, energy_creating, best) = write_row_groups(&plan, &pool, columns, &mut file, progress)?;
    let summary = plan.summary(feasible, energy_creating, best, start);
    let json = serde_json::to_string(&summary).map_err(|e| RiggingError::Io(std::io::Error::other(e)))?;
    file.append_key_value_metadata(KeyValue::new(KEY_SUMMARY.to_owned(), json));
    file.close().map_err(io_error)?;
    Ok(summary)
}

/// Every chunk of rows as a row group, in grid order: chunk `k + 1` is
/// evaluated on the pool while chunk `k` is encoded. Returns the feasible
/// and energy-creating counts and the best row.
fn write_row_groups<W: Write + Send>(
    plan: &Plan<'_>,
    pool: &rayon::ThreadPool,
    columns: &CsvColumns,
    file: &mut SerializedFileWriter<W>,
    progress: &SweepProgress<'_>,
) -> Result<(u64, u64, Best), RiggingError> {
    let total = plan.index.configurations();
    let never = AtomicBool::new(false);
    let chunk = |first: u64| {
        let rows = usize::try_from(CHUNK.min(total - first)).unwrap_or(usize::MAX);
        Block::fill(plan, pool, first, rows, &never, &|_| {})
    };
    let (mut feasible, mut energy_creating, mut best) = (0, 0, Best::default());
    let mut next = Some(chunk(0));
    let mut first = 0u64;
    while let Some(block) = next.take() {
        let following = first + block.feasible.len() as u64;
        // Encoded on this thread while the next chunk runs on the pool.
        let mut computed = None;
        let written = pool.in_place_scope(|scope| {
            if following < total {
                scope.spawn(|_| computed = Some(chunk(following)));
            }
            write_block(file, columns, &block, plan.rower_motion())
        });
        written?;
        feasible += block.feasible_rows;
        energy_creating += block.energy_creating;
        best.merge(block.best);
        (progress.rows)(following);
        next = computed;
        first = following;
    }
    Ok((feasible, energy_creating, best))
}

/// One block as one row group, column by column.
fn write_block<W: Write + Send>(
    file: &mut SerializedFileWriter<W>,
    columns: &CsvColumns,
    block: &Block,
    rower_motion: &str,
) -> Result<(), RiggingError> {
    let mut group = file.next_row_group().map_err(io_error)?;
    for &column in columns.columns() {
        let Some(mut writer) = group.next_column().map_err(io_error)? else {
            break;
        };
        write_column(&mut writer, column, block, rower_motion).map_err(io_error)?;
        writer.close().map_err(io_error)?;
    }
    group.close().map_err(io_error)?;
    Ok(())
}

/// One column of a block: nulls where the CSV leaves the cell empty.
fn write_column(writer: &mut SerializedColumnWriter<'_>, column: CsvColumn, block: &Block, rower_motion: &str) -> Result<(), ParquetError> {
    let a = &block.audit;
    match column {
        CsvColumn::Axis(k) => writer.typed::<DoubleType>().write_batch(&block.axis_values[k], None, None).map(drop),
        CsvColumn::Feasible => writer.typed::<BoolType>().write_batch(&block.feasible, None, None).map(drop),
        CsvColumn::MeanSpeed => doubles(writer, &block.speed),
        CsvColumn::Work(r) => doubles(writer, &block.work[r]),
        CsvColumn::Reason => {
            let rows = block.feasible.len();
            let present: Vec<ByteArray> =
                (0..rows).filter_map(|k| block.reason(k)).map(|r| ByteArray::from(r.as_bytes().to_vec())).collect();
            let defs: Vec<i16> = (0..rows).map(|k| i16::from(block.reason(k).is_some())).collect();
            writer.typed::<ByteArrayType>().write_batch(&present, Some(&defs), None).map(drop)
        }
        CsvColumn::Audit(7) => {
            let present: Vec<bool> = a.creates_energy.iter().zip(&block.feasible).filter(|(_, f)| **f).map(|(c, _)| *c).collect();
            let defs: Vec<i16> = block.feasible.iter().map(|f| i16::from(*f)).collect();
            writer.typed::<BoolType>().write_batch(&present, Some(&defs), None).map(drop)
        }
        CsvColumn::Audit(k) => {
            let audit = [&a.w_handle_j, &a.w_slip_j, &a.w_prop_j, &a.w_drag_j, &a.w_crew_j, &a.closure_j, &a.implied_slip_j];
            doubles(writer, audit.get(k).map_or(&a.blade_law_ratio, |c| *c))
        }
        CsvColumn::RowerMotion => {
            let values = vec![ByteArray::from(rower_motion.as_bytes().to_vec()); block.feasible.len()];
            writer.typed::<ByteArrayType>().write_batch(&values, None, None).map(drop)
        }
        CsvColumn::Band(k) if block.band[k].is_empty() => {
            // No band: every cell null, as the CSV leaves them empty.
            writer.typed::<DoubleType>().write_batch(&[], Some(&vec![0; block.feasible.len()]), None).map(drop)
        }
        CsvColumn::Band(k) => doubles(writer, &block.band[k]),
    }
}

/// An optional `f64` column: `NaN` (an infeasible row, an end of the band
/// that is infeasible, no blade law) as null; every other value is finite (the sweep
/// writes no non-finite number, `Plan::evaluate_row`).
fn doubles(writer: &mut SerializedColumnWriter<'_>, values: &[f64]) -> Result<(), ParquetError> {
    let present: Vec<f64> = values.iter().copied().filter(|v| !v.is_nan()).collect();
    let defs: Vec<i16> = values.iter().map(|v| i16::from(!v.is_nan())).collect();
    writer.typed::<DoubleType>().write_batch(&present, Some(&defs), None).map(drop)
}
