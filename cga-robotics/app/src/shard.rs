//! Sweeps past one machine: shard `K` of `N` runs the draws `i` with `i mod N = K − 1` of the
//! same seeded sweep (a draw depends only on the seed and its index, see [`crate::sweep`]),
//! and [`merge_sweeps`] joins the shards' `sweep.csv` files into the rows one run of all the
//! draws gives, in the same order: written by [`crate::sweep::write_sweep_csv`], the merged
//! `sweep.csv` is byte for byte the single run's.
//!
//! Each shard also writes `shard.json` ([`ShardInfo`]: `K`, `N`, the number of draws, the
//! seed and the duration), so that a merge can tell a missing or repeated shard, or shards
//! of different sweeps, and names it.

use crate::sweep::{read_sweep_csv, SweepError, SweepRow};
use cga_robotics::scenario::ControllerKind;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::{Path, PathBuf};
use std::str::FromStr;

/// The file a shard writes beside its `sweep.csv`.
pub const SHARD_FILE: &str = "shard.json";

/// Shard `index` of `count` (`1 ≤ index ≤ count`), written `K/N`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    index: usize,
    count: usize,
}

/// Why a `K/N` shard is not valid.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ShardError {
    /// Not two whole numbers `K/N`.
    #[error("`{0}` is not K/N (two whole numbers, e.g. 2/4)")]
    Format(String),
    /// `K` is not in `1..=N`.
    #[error("shard {index}/{count}: K must be between 1 and N = {count}")]
    Range {
        /// `K`.
        index: usize,
        /// `N`.
        count: usize,
    },
}

impl Shard {
    /// Shard `index` of `count`.
    pub fn new(index: usize, count: usize) -> Result<Shard, ShardError> {
        if index == 0 || index > count {
            return Err(ShardError::Range { index, count });
        }
        Ok(Shard { index, count })
    }

    /// `K`, from 1.
    pub fn index(self) -> usize {
        self.index
    }

    /// `N`.
    pub fn count(self) -> usize {
        self.count
    }

    /// Whether draw `run` is this shard's: `run mod N = K − 1`.
    pub fn contains(self, run: usize) -> bool {
        run % self.count == self.index - 1
    }
}

impl fmt::Display for Shard {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl FromStr for Shard {
    type Err = ShardError;

    fn from_str(s: &str) -> Result<Shard, ShardError> {
        let bad = || ShardError::Format(s.to_string());
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let k: usize = k.trim().parse().map_err(|_| bad())?;
        let n: usize = n.trim().parse().map_err(|_| bad())?;
        Shard::new(k, n)
    }
}

/// What a shard ran: `shard.json` beside its `sweep.csv`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShardInfo {
    /// `K`.
    pub shard: usize,
    /// `N`.
    pub of: usize,
    /// The number of draws of the whole sweep.
    pub runs: usize,
    /// The sweep's master seed.
    pub seed: u64,
    /// The simulated time per run (s).
    pub duration: f64,
}

/// Why shards could not be merged.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    /// A shard's `sweep.csv` could not be read.
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// A shard's `shard.json` could not be read or written.
    #[error("`{}`: {message}", path.display())]
    Info {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The folders are not the shards of one sweep.
    #[error("the folders are not the shards of one sweep: {0}")]
    Mismatch(String),
    /// Some draws are missing.
    #[error("the merged sweep is incomplete: {0}")]
    Missing(String),
    /// A draw appears twice.
    #[error(
        "draw {run} ({controller}) is in both `{}` and `{}`",
        first.display(),
        second.display()
    )]
    Duplicate {
        /// The draw.
        run: usize,
        /// Its controller.
        controller: ControllerKind,
        /// The first folder holding it.
        first: PathBuf,
        /// The second.
        second: PathBuf,
    },
    /// No folder was given.
    #[error("no shard folder to merge")]
    Empty,
}

/// Writes `dir/shard.json`.
pub fn write_shard_info(dir: &Path, info: &ShardInfo) -> Result<(), MergeError> {
    let path = dir.join(SHARD_FILE);
    let err = |e: std::io::Error| MergeError::Info {
        path: path.clone(),
        message: e.to_string(),
    };
    let text = serde_json::to_string_pretty(info).map_err(|e| MergeError::Info {
        path: path.clone(),
        message: e.to_string(),
    })? + "\n";
    crate::write_atomically(&path, |tmp| std::fs::write(tmp, &text).map_err(err), err)
}

/// Reads `dir/shard.json`, `None` when there is none.
pub fn read_shard_info(dir: &Path) -> Result<Option<ShardInfo>, MergeError> {
    let path = dir.join(SHARD_FILE);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => {
            return Err(MergeError::Info {
                path,
                message: e.to_string(),
            })
        }
    };
    serde_json::from_str(&text)
        .map(Some)
        .map_err(|e| MergeError::Info {
            path,
            message: e.to_string(),
        })
}

fn controller_rank(c: ControllerKind) -> usize {
    ControllerKind::ALL
        .iter()
        .position(|&k| k == c)
        .unwrap_or(usize::MAX)
}

/// Joins the shards in `dirs` (each holding a `sweep.csv`, and `shard.json` when written by
/// `--shard`) into the rows of the whole sweep: draw order, the controllers in
/// [`ControllerKind::ALL`] order, as [`crate::sweep::run_sweep`] gives them. Fails, naming
/// the folder or the draw, when the shards are of different sweeps (seed, duration, draws,
/// `N` or joints), when a shard or a draw is missing or appears twice.
pub fn merge_sweeps(dirs: &[PathBuf]) -> Result<Vec<SweepRow>, MergeError> {
    if dirs.is_empty() {
        return Err(MergeError::Empty);
    }
    let mut infos = Vec::with_capacity(dirs.len());
    for d in dirs {
        infos.push(read_shard_info(d)?);
    }
    let runs = check_infos(dirs, &infos)?;

    let mut rows: Vec<(SweepRow, usize)> = Vec::new();
    let mut joints: Option<(usize, &PathBuf)> = None;
    for (i, d) in dirs.iter().enumerate() {
        let part = read_sweep_csv(&d.join("sweep.csv"))?;
        for r in part {
            let n = r.draw.offset.len();
            match joints {
                None => joints = Some((n, d)),
                Some((m, first)) if m != n => {
                    return Err(MergeError::Mismatch(format!(
                        "`{}` has {m} joints, `{}` has {n}",
                        first.display(),
                        d.display()
                    )))
                }
                Some(_) => {}
            }
            if let Some(Some(info)) = infos.get(i) {
                let shard = Shard::new(info.shard, info.of).map_err(|e| MergeError::Info {
                    path: d.join(SHARD_FILE),
                    message: e.to_string(),
                })?;
                if !shard.contains(r.draw.run) || r.draw.run >= info.runs {
                    return Err(MergeError::Mismatch(format!(
                        "`{}` holds draw {}, which is not shard {shard}'s of {} draws",
                        d.display(),
                        r.draw.run,
                        info.runs
                    )));
                }
            }
            rows.push((r, i));
        }
    }
    rows.sort_by_key(|(r, _)| (r.draw.run, controller_rank(r.controller)));
    for w in rows.windows(2) {
        let ((a, i), (b, j)) = (&w[0], &w[1]);
        if a.draw.run == b.draw.run && a.controller == b.controller {
            return Err(MergeError::Duplicate {
                run: a.draw.run,
                controller: a.controller,
                first: dirs[*i].clone(),
                second: dirs[*j].clone(),
            });
        }
    }
    let rows: Vec<SweepRow> = rows.into_iter().map(|(r, _)| r).collect();
    let runs = runs.unwrap_or_else(|| rows.last().map_or(0, |r| r.draw.run + 1));
    let mut missing = Vec::new();
    let mut k = 0;
    for run in 0..runs {
        for c in ControllerKind::ALL {
            if rows
                .get(k)
                .is_some_and(|r| r.draw.run == run && r.controller == c)
            {
                k += 1;
            } else {
                missing.push(format!("{run} ({c})"));
            }
        }
    }
    if !missing.is_empty() {
        let shown = missing.len().min(8);
        return Err(MergeError::Missing(format!(
            "{} of {} rows missing: draw {}{}",
            missing.len(),
            runs * ControllerKind::ALL.len(),
            missing[..shown].join(", "),
            if missing.len() > shown { ", …" } else { "" }
        )));
    }
    Ok(rows)
}

/// Checks that the shards' `shard.json` agree and cover `1..=N` once; the number of draws
/// when they say it.
fn check_infos(dirs: &[PathBuf], infos: &[Option<ShardInfo>]) -> Result<Option<usize>, MergeError> {
    let given: Vec<(&PathBuf, &ShardInfo)> = dirs
        .iter()
        .zip(infos)
        .filter_map(|(d, i)| i.as_ref().map(|i| (d, i)))
        .collect();
    let Some(&(first_dir, first)) = given.first() else {
        return Ok(None);
    };
    if let Some((d, _)) = dirs.iter().zip(infos).find(|(_, i)| i.is_none()) {
        return Err(MergeError::Mismatch(format!(
            "`{}` has no {SHARD_FILE} (not a `sweep --shard` folder) while `{}` has one",
            d.display(),
            first_dir.display()
        )));
    }
    for &(d, i) in &given[1..] {
        if (i.of, i.runs, i.seed) != (first.of, first.runs, first.seed)
            || i.duration.to_bits() != first.duration.to_bits()
        {
            return Err(MergeError::Mismatch(format!(
                "`{}` is shard {}/{} of {} draws, seed {}, {} s; `{}` is shard {}/{} of {} \
                 draws, seed {}, {} s",
                first_dir.display(),
                first.shard,
                first.of,
                first.runs,
                first.seed,
                first.duration,
                d.display(),
                i.shard,
                i.of,
                i.runs,
                i.seed,
                i.duration
            )));
        }
    }
    let mut seen: Vec<Option<&PathBuf>> = vec![None; first.of + 1];
    for &(d, i) in &given {
        if i.shard == 0 || i.shard > first.of {
            return Err(MergeError::Info {
                path: d.join(SHARD_FILE),
                message: format!("shard {}/{} is out of range", i.shard, i.of),
            });
        }
        if let Some(prev) = seen[i.shard] {
            return Err(MergeError::Mismatch(format!(
                "shard {}/{} is both `{}` and `{}`",
                i.shard,
                i.of,
                prev.display(),
                d.display()
            )));
        }
        seen[i.shard] = Some(d);
    }
    let absent: Vec<String> = (1..=first.of)
        .filter(|&k| seen[k].is_none())
        .map(|k| format!("{k}/{}", first.of))
        .collect();
    if !absent.is_empty() {
        return Err(MergeError::Missing(format!(
            "shard {} not given",
            absent.join(", ")
        )));
    }
    Ok(Some(first.runs))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_parse_and_partition_the_draws() {
        let s: Shard = "2/4".parse().unwrap();
        assert_eq!(
            (s.index(), s.count(), s.to_string()),
            (2, 4, "2/4".to_string())
        );
        for bad in ["", "2", "2/", "/4", "a/4", "2/b", "-1/4", "2/4/1"] {
            assert!(
                matches!(bad.parse::<Shard>(), Err(ShardError::Format(_))),
                "{bad}"
            );
        }
        assert_eq!(
            "0/4".parse::<Shard>(),
            Err(ShardError::Range { index: 0, count: 4 })
        );
        assert_eq!(
            "5/4".parse::<Shard>(),
            Err(ShardError::Range { index: 5, count: 4 })
        );
        assert!("1/0".parse::<Shard>().is_err());
        // every draw in exactly one of the N shards
        for n in 1..6 {
            let shards: Vec<Shard> = (1..=n).map(|k| Shard::new(k, n).unwrap()).collect();
            for run in 0..23 {
                assert_eq!(shards.iter().filter(|s| s.contains(run)).count(), 1);
            }
        }
    }
}
