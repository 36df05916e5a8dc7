//! Writing a finished run into a folder: the CSV, the effective configuration, the summary
//! and the figures.

use crate::plot::{write_figures, PlotError};
use cga_robotics::record::{RecordError, RunRecord, Summary};
use cga_robotics::scenario::{ConfigError, Scenario};
use std::path::{Path, PathBuf};

/// Why the outputs of a run could not be written.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// The folder could not be created or a file written.
    #[error("cannot write `{}`: {source}", path.display())]
    Io {
        /// The file or folder.
        path: PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// The CSV could not be written.
    #[error(transparent)]
    Record(#[from] RecordError),
    /// The figures could not be drawn.
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// The configuration could not be written.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The output folder exists and is not a run folder: it is not replaced.
    #[error(
        "output folder `{}` exists and is not a `cga-arm simulate` run ({reason}): it is left \
         alone; choose another --out, or remove it",
        path.display()
    )]
    NotARunFolder {
        /// The folder.
        path: PathBuf,
        /// What it holds.
        reason: String,
    },
}

/// What [`write_outputs`] wrote.
#[derive(Debug, Clone)]
pub struct Outputs {
    /// The run's summary.
    pub summary: Summary,
    /// The files written (in their final folder).
    pub files: Vec<PathBuf>,
}

/// The files a run folder may hold: what [`write_outputs`] writes. A folder holding anything
/// else is not replaced.
pub const RUN_FILES: &[&str] = &[
    "run.csv",
    "config.toml",
    "summary.txt",
    "summary.json",
    "stopped.txt",
    "arm.gif",
    "fig1a_position.png",
    "fig1a_position.svg",
    "fig1b_orientation.png",
    "fig1b_orientation.svg",
    "fig1c_errors.png",
    "fig1c_errors.svg",
    "torques.png",
    "torques.svg",
    "fig2_snapshots.png",
    "fig2_snapshots.svg",
];

/// The files of a `cga-arm sweep` (whose default folder is the same `out/`): allowed in a run
/// folder, and carried over (hard-linked) into the run that replaces it.
pub const KEPT_FILES: &[&str] = &["sweep.csv", "sweep.png", "sweep.svg"];

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Checks that `dir` may be replaced by a new run: absent, or a folder holding only
/// [`RUN_FILES`] (an earlier run, complete: [`write_outputs`] only ever renames complete runs
/// into place).
fn check_replaceable(dir: &Path) -> Result<bool, OutputError> {
    let meta = match std::fs::symlink_metadata(dir) {
        Ok(m) => m,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(false),
        Err(e) => return Err(io_err(dir)(e)),
    };
    if !meta.is_dir() {
        return Err(OutputError::NotARunFolder {
            path: dir.to_path_buf(),
            reason: "it is not a folder".into(),
        });
    }
    for entry in std::fs::read_dir(dir).map_err(io_err(dir))? {
        let entry = entry.map_err(io_err(dir))?;
        let name = entry.file_name();
        let known = name
            .to_str()
            .is_some_and(|n| RUN_FILES.contains(&n) || KEPT_FILES.contains(&n));
        let is_file = entry.file_type().map_err(io_err(dir))?.is_file();
        if !(known && is_file) {
            return Err(OutputError::NotARunFolder {
                path: dir.to_path_buf(),
                reason: format!(
                    "it holds `{}`, which a run does not write",
                    name.to_string_lossy()
                ),
            });
        }
    }
    Ok(true)
}

/// A name beside `dir` for a temporary folder: `.NAME.TAG-PID-NANOS`.
fn beside(dir: &Path, tag: &str) -> Result<PathBuf, OutputError> {
    let name = dir.file_name().ok_or_else(|| OutputError::NotARunFolder {
        path: dir.to_path_buf(),
        reason: "the path does not end in a folder name".into(),
    })?;
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.subsec_nanos());
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    Ok(parent.join(format!(
        ".{}.{tag}-{}-{nanos}",
        name.to_string_lossy(),
        std::process::id()
    )))
}

/// Writes a run's outputs into the folder `dir`: `run.csv`, `config.toml` (the effective
/// configuration), `summary.txt`, `summary.json`, for a run that stopped early `stopped.txt`
/// (why and when), and with `figures` the figures of [`write_figures`].
///
/// Atomic: everything is written into a temporary folder beside `dir`, which is renamed into
/// place once complete, so `dir` is always either the previous complete run or the new one
/// (never a mix, never partial). An existing `dir` is replaced only if it holds nothing but
/// [`RUN_FILES`] and [`KEPT_FILES`] (the latter carried over); otherwise
/// [`OutputError::NotARunFolder`].
pub fn write_outputs(
    dir: &Path,
    scenario: &Scenario,
    record: &RunRecord,
    figures: bool,
) -> Result<Outputs, OutputError> {
    let replace = check_replaceable(dir)?;
    let tmp = beside(dir, "partial")?;
    if let Some(parent) = tmp.parent() {
        std::fs::create_dir_all(parent).map_err(io_err(parent))?;
    }
    std::fs::create_dir(&tmp).map_err(io_err(&tmp))?;
    let written = write_into(&tmp, dir, scenario, record, figures);
    let summary = match written {
        Ok(s) => s,
        Err(e) => {
            let _ = std::fs::remove_dir_all(&tmp);
            return Err(e);
        }
    };
    let files: Vec<PathBuf> = {
        let mut names: Vec<_> = std::fs::read_dir(&tmp)
            .map_err(io_err(&tmp))?
            .filter_map(|e| e.ok().map(|e| e.file_name()))
            .collect();
        names.sort();
        names.into_iter().map(|n| dir.join(n)).collect()
    };
    if replace {
        for name in KEPT_FILES {
            let (from, to) = (dir.join(name), tmp.join(name));
            if from.is_file() && std::fs::hard_link(&from, &to).is_err() {
                if let Err(e) = std::fs::copy(&from, &to) {
                    let _ = std::fs::remove_dir_all(&tmp);
                    return Err(io_err(&from)(e));
                }
            }
        }
        let old = beside(dir, "old")?;
        std::fs::rename(dir, &old).map_err(io_err(dir))?;
        if let Err(e) = std::fs::rename(&tmp, dir) {
            let _ = std::fs::rename(&old, dir);
            let _ = std::fs::remove_dir_all(&tmp);
            return Err(io_err(dir)(e));
        }
        let _ = std::fs::remove_dir_all(&old);
    } else if let Err(e) = std::fs::rename(&tmp, dir) {
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(io_err(dir)(e));
    }
    Ok(Outputs { summary, files })
}

/// Writes the files into `tmp` (the run's final folder is `dir`, named in `config.toml`).
fn write_into(
    tmp: &Path,
    dir: &Path,
    scenario: &Scenario,
    record: &RunRecord,
    figures: bool,
) -> Result<Summary, OutputError> {
    record.write_csv(tmp.join("run.csv"))?;
    scenario.config().write(
        tmp.join("config.toml"),
        &format!(
            "The effective configuration of a `cga-arm simulate` run: every default filled in.\n\
             `cga-arm simulate --config {}` repeats the run exactly.\n{}",
            dir.join("config.toml").display(),
            scenario.describe()
        ),
    )?;
    let summary = scenario.summarize(record);
    let write = |name: &str, text: String| {
        let p = tmp.join(name);
        std::fs::write(&p, text).map_err(io_err(&p))
    };
    write(
        "summary.txt",
        format!("{}\n{summary}\n", scenario.describe()),
    )?;
    write("summary.json", summary_json(&summary))?;
    if let Some(why) = &record.stopped {
        let t = record.t.last().copied().unwrap_or(0.0);
        write(
            "stopped.txt",
            format!(
                "This run stopped early, after {} samples (last t = {t} s of {} s): {why}\n",
                record.len(),
                scenario.options().simulated_duration()
            ),
        )?;
    }
    if figures && !record.is_empty() {
        write_figures(record, tmp)?;
    }
    Ok(summary)
}

/// The summary as JSON (non-finite numbers, which JSON lacks, become `null`, as the
/// `stopped` field explains).
fn summary_json(summary: &Summary) -> String {
    match serde_json::to_string_pretty(summary) {
        Ok(s) => s + "\n",
        Err(e) => format!("{{\"error\": \"{e}\"}}\n"),
    }
}
