//! The Globals file `BGlobalsNN.dat` (seed section 5): space-separated, one line per output, the
//! first line names the columns. Rank 0 holds the totals over ranks.

use crate::IoError;
use sphdem_core::diagnostics::Summary;
use sphdem_core::globals::Globals;
use std::path::{Path, PathBuf};

/// The column names, in order.
pub const COLUMNS: [&str; 29] = [
    "outstep",
    "time",
    "step",
    "dt",
    "kinetic_energy",
    "momentum_x",
    "momentum_y",
    "momentum_z",
    "max_v",
    "dens_mean",
    "dens_var",
    "dens_min",
    "dens_max",
    "n",
    "n_sph",
    "wt_step",
    "wt_rebuild",
    "wt_force",
    "wt_continuity",
    "wt_io",
    "custom0",
    "custom1",
    "custom2",
    "custom3",
    "custom4",
    "custom5",
    "custom6",
    "custom7",
    "custom8",
];

/// A Globals file being written: all lines are kept and the file is rewritten atomically.
pub struct GlobalsFile {
    path: PathBuf,
    text: String,
}

impl GlobalsFile {
    /// Start a new file at `path` (written at the first [`GlobalsFile::append`]).
    pub fn create(path: &Path) -> Self {
        let mut text = String::from("# ");
        text.push_str(&COLUMNS.join(" "));
        text.push('\n');
        GlobalsFile {
            path: path.to_path_buf(),
            text,
        }
    }

    /// Append the line of one output and rewrite the file.
    pub fn append(&mut self, g: &Globals, s: &Summary) -> Result<(), IoError> {
        let t = &g.timers;
        let mut values = vec![
            g.out_step as f64,
            g.time,
            g.step as f64,
            g.dt,
            s.kinetic_energy,
            s.momentum[0],
            s.momentum[1],
            s.momentum[2],
            s.max_v,
            s.dens_mean,
            s.dens_var,
            s.dens_min,
            s.dens_max,
            s.n as f64,
            s.n_sph as f64,
            t.step,
            t.rebuild,
            t.force,
            t.continuity,
            t.io,
        ];
        values.extend_from_slice(&g.custom);
        let line: Vec<String> = values.iter().map(|v| format!("{v:.12e}")).collect();
        self.text.push_str(&line.join(" "));
        self.text.push('\n');
        crate::atomic::write_atomic(&self.path, self.text.as_bytes())
    }
}

/// A whitespace-separated table whose first line (after `#`) names the columns.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// Column names.
    pub columns: Vec<String>,
    /// Rows of numbers.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// The values of column `name`.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let i = self.columns.iter().position(|c| c == name)?;
        Some(self.rows.iter().map(|r| r[i]).collect())
    }
}

/// Read a Globals file.
pub fn read_table(path: &Path) -> Result<Table, IoError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| IoError::new(path, format!("cannot read ({e})")))?;
    let mut lines = text.lines();
    let header = lines
        .next()
        .and_then(|l| l.strip_prefix('#'))
        .ok_or_else(|| IoError::new(path, "first line must name the columns after '#'"))?;
    let columns: Vec<String> = header.split_whitespace().map(String::from).collect();
    let mut rows = Vec::new();
    for (i, l) in lines.enumerate() {
        let row: Result<Vec<f64>, _> = l.split_whitespace().map(str::parse).collect();
        match row {
            Ok(r) if r.len() == columns.len() => rows.push(r),
            _ => {
                return Err(IoError::new(
                    path,
                    format!("line {} does not hold {} numbers", i + 2, columns.len()),
                ))
            }
        }
    }
    Ok(Table { columns, rows })
}
