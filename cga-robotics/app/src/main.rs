//! `cga-arm`: the command-line front end of `cga-robotics` (the binary of the `cga-arm` crate).
//!
//! ```text
//! cga-arm eval --urdf FILE --tool LINK [--lock NAME=VALUE]... [--lock-others]
//!               [--gravity GX,GY,GZ] --states STATES.json [--pretty] [--view VIEW.html]
//! cga-arm eval --urdf FILE --tree [--tool LINK] ...  (the whole tree; the same options)
//! cga-arm eval --paper-arm [--gravity GX,GY,GZ] --states STATES.json
//! cga-arm simulate [--out DIR] [--duration SECONDS] [--config FILE.toml]
//!                  [--controller super-twisting|computed-torque|robust-super-twisting]
//!                  [--no-figures]
//!                  [--lock NAME=VALUE]... [--lock-others]
//! cga-arm sweep [--runs N] [--out DIR] [--duration SECONDS] [--seed SEED] [--config FILE.toml]
//!               [--controller NAME]... [--lock NAME=VALUE]... [--lock-others] [--shard K/N]
//! cga-arm sweep merge DIR... [--out DIR]
//! cga-arm links --urdf FILE
//! ```
//!
//! `--lock NAME=VALUE` holds a joint at a position (rad or m); `--lock-others` holds every
//! movable joint off the root→tool chain at its `--lock` value or 0 (a gripper, a head, the
//! other arm). For `simulate` and `sweep` they add to the scenario's `robot` table (which must
//! be a URDF). `links` prints the link tree with the joint types and marks the leaves (the
//! candidate tool links).
//!
//! `simulate` runs the closed loop (default: the paper's scenario for 10 s; see
//! [`cga_robotics::scenario`] for the configuration) and writes `run.csv`, `config.toml` (the
//! effective configuration: `--config DIR/config.toml` repeats the run), `summary.txt`,
//! `summary.json`, `view.html` (the run in 3-D, opened in any browser: [`cga_arm::view`])
//! and the figures into `--out` (default `out/`), and prints the summary.
//! `sweep` runs the controllers (all, or those `--controller` names) over randomised plants,
//! disturbances and starts ([`cga_arm::sweep`]) and writes `sweep.csv`, `sweep.png` and
//! `sweep.svg`; with `--shard K/N` only the K-th of N slices of the same draws (and
//! `shard.json`), and `sweep merge` joins the shards' folders into the whole sweep's files
//! ([`cga_arm::shard`]).
//!
//! `eval` reads a JSON list of states `{q, qd, qdd, tau_in}` (or an object with a `states`
//! field holding one, like the reference file `paper_arm.json`; `-` reads standard input) and
//! prints `{"states": [...]}` with every kinematic and dynamic quantity of
//! [`cga_robotics::eval::StateOut`]. Joint limits are ignored. `--view FILE` also writes the
//! states as a 3-D view, one frame per state.
//!
//! Every error (unreadable or malformed file, wrong vector length, bad option, a result that
//! is not a finite number, a run too large to start) prints a message naming the file or
//! field and what to fix, and exits with code 2. A `simulate` run that stops early (it
//! diverged) writes its partial record, marked as such (`stopped.txt`, the summary), and exits
//! with code 3; so does an `eval` whose states have no forward dynamics (a chain that moves no
//! mass: the JSON is printed, those states carry a `dynamics_error` instead of
//! `forward_dynamics_qdd`). `simulate` writes its folder atomically: `--out` is always either the previous
//! complete run or the new one.
//!
//! `sweep` shows a progress bar on a terminal; when standard error is not one, it prints a
//! progress line every 5 seconds (`CGA_ARM_PROGRESS_SECONDS` changes the interval).
//!
//! Adding a subcommand: a variant of [`Command`] with its own `Args` struct (flatten
//! [`RobotArgs`] to select the robot the same way) and a `run_…` function returning
//! `Result<(), CliError>`; `main` dispatches.

// `CliError` carries the library's errors by value; one is returned per process, so its size
// does not matter.
#![allow(clippy::result_large_err)]

use cga_arm::eval_stream::{stream_eval, EvalStreamError};
use cga_arm::outputs::{write_outputs, OutputError};
use cga_arm::plot::PlotError;
use cga_arm::shard::{merge_sweeps, write_shard_info, MergeError, Shard, ShardInfo, SHARD_FILE};
use cga_arm::sweep::{
    run_sweep, sweep_table, write_sweep_csv, write_sweep_plot, SweepError, SweepOptions,
};
use cga_arm::view::{ViewData, ViewError};
use cga_robotics::chain::Chain;
use cga_robotics::eval::{parse_states, EvalError, StateIn, StatesParseError};
use cga_robotics::model::{Model, ModelError};
use cga_robotics::scenario::RobotSpec;
use cga_robotics::scenario::{ConfigError, ControllerKind, Scenario, ScenarioConfig};
use cga_robotics::urdf::{link_tree, render_link_tree, UrdfError, UrdfOptions};
use clap::{ArgGroup, Args, Parser, Subcommand};
use indicatif::{ProgressBar, ProgressStyle};
use nalgebra::Vector3;
use std::io::{IsTerminal, Read, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// `--controller`: the command-line names of [`ControllerKind`] (the library has no clap types).
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
enum ControllerArg {
    /// The paper's block-control super-twisting law.
    SuperTwisting,
    /// The computed-torque task-space PD baseline.
    ComputedTorque,
    /// The robust super-twisting variant (conditioning-scheduled damping, bounded virtual
    /// control, boundary layer).
    RobustSuperTwisting,
}

impl From<ControllerArg> for ControllerKind {
    fn from(c: ControllerArg) -> ControllerKind {
        match c {
            ControllerArg::SuperTwisting => ControllerKind::SuperTwisting,
            ControllerArg::ComputedTorque => ControllerKind::ComputedTorque,
            ControllerArg::RobustSuperTwisting => ControllerKind::RobustSuperTwisting,
        }
    }
}

/// Kinematics and dynamics of serial arms in conformal geometric algebra.
#[derive(Debug, Parser)]
#[command(name = "cga-arm", version, about, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// The subcommands, one variant each.
#[derive(Debug, Subcommand)]
enum Command {
    /// Evaluate kinematics and dynamics at a list of states; prints {"states": [...]} as JSON.
    Eval(EvalArgs),
    /// Simulate the closed loop (default: the paper's scenario, 10 s) and write run.csv,
    /// config.toml, the figures and the summary into one folder.
    Simulate(SimulateArgs),
    /// Monte-Carlo robustness study of both controllers over randomised plants,
    /// disturbances and starts; writes sweep.csv and sweep.png/.svg.
    Sweep(SweepArgs),
    /// Print a URDF's link tree: joint types, mimic joints, and the leaves (tool candidates).
    Links(LinksArgs),
}

/// `links` options.
#[derive(Debug, Args)]
struct LinksArgs {
    /// The URDF file.
    #[arg(long, value_name = "FILE")]
    urdf: PathBuf,
}

/// `--lock` / `--lock-others`: joints held still.
#[derive(Debug, Args, Clone, Default)]
struct LockArgs {
    /// Hold joint NAME at VALUE (rad or m); repeatable.
    #[arg(long = "lock", value_name = "NAME=VALUE", allow_hyphen_values = true, value_parser = parse_lock)]
    lock: Vec<(String, f64)>,
    /// Hold every movable joint off the root→tool chain at its --lock value or 0.
    #[arg(long)]
    lock_others: bool,
}

impl LockArgs {
    fn is_empty(&self) -> bool {
        self.lock.is_empty() && !self.lock_others
    }

    fn options(&self) -> UrdfOptions {
        let mut o = UrdfOptions::default().lock_others(self.lock_others);
        for (name, q) in &self.lock {
            o = o.lock(name.clone(), *q);
        }
        o
    }

    /// Adds these locks to a scenario's URDF robot.
    fn apply(&self, config: &mut ScenarioConfig) -> Result<(), CliError> {
        if self.is_empty() {
            return Ok(());
        }
        match &mut config.robot {
            RobotSpec::Urdf {
                lock, lock_others, ..
            } => {
                lock.extend(self.lock.iter().cloned());
                *lock_others |= self.lock_others;
                Ok(())
            }
            RobotSpec::PaperArm => Err(CliError::Lock(
                "--lock and --lock-others need a URDF robot: the scenario's robot is the paper \
                 arm (set `robot = { urdf = \"…\", tool = \"…\" }` in --config)",
            )),
        }
    }
}

fn parse_lock(s: &str) -> Result<(String, f64), String> {
    let Some((name, value)) = s.split_once('=') else {
        return Err(format!(
            "expected NAME=VALUE (e.g. finger_joint=0), got `{s}`"
        ));
    };
    let name = name.trim();
    if name.is_empty() {
        return Err(format!("no joint name before `=` in `{s}`"));
    }
    let v: f64 = value
        .trim()
        .parse()
        .map_err(|_| format!("`{value}` in `{s}` is not a number (expected NAME=VALUE)"))?;
    if !v.is_finite() {
        return Err(format!("`{value}` in `{s}` is not a finite number"));
    }
    Ok((name.to_owned(), v))
}

/// `simulate` options.
#[derive(Debug, Args)]
struct SimulateArgs {
    /// Output folder (created if needed).
    #[arg(long, value_name = "DIR", default_value = "out")]
    out: PathBuf,
    /// Simulated time in seconds [default: 10, or the config's].
    #[arg(long, value_name = "SECONDS", allow_hyphen_values = true)]
    duration: Option<f64>,
    /// Scenario configuration (TOML); absent fields take the paper scenario's values. An
    /// output folder's config.toml repeats that run.
    #[arg(long, value_name = "FILE.toml")]
    config: Option<PathBuf>,
    /// The controller [default: super-twisting, or the config's].
    #[arg(long, value_enum)]
    controller: Option<ControllerArg>,
    /// Do not draw the figures.
    #[arg(long)]
    no_figures: bool,
    #[command(flatten)]
    locks: LockArgs,
}

/// `sweep` options.
#[derive(Debug, Args)]
#[command(args_conflicts_with_subcommands = true)]
struct SweepArgs {
    /// `sweep merge`: join shards instead of running.
    #[command(subcommand)]
    action: Option<SweepAction>,
    /// Run only shard K of N: the draws i with i mod N = K − 1 (K from 1), writing their
    /// sweep.csv and shard.json; `sweep merge` joins the N folders.
    #[arg(long, value_name = "K/N")]
    shard: Option<Shard>,
    /// Number of randomised draws (each runs every selected controller).
    #[arg(long, value_name = "N", default_value_t = 32)]
    runs: usize,
    /// Output folder (created if needed).
    #[arg(long, value_name = "DIR", default_value = "out")]
    out: PathBuf,
    /// Simulated time per run in seconds.
    #[arg(
        long,
        value_name = "SECONDS",
        default_value_t = 10.0,
        allow_hyphen_values = true
    )]
    duration: f64,
    /// Master seed of the draws.
    #[arg(long, value_name = "SEED", default_value_t = 1)]
    seed: u64,
    /// Base scenario (TOML) the draws modify [default: the paper's].
    #[arg(long, value_name = "FILE.toml")]
    config: Option<PathBuf>,
    /// A controller to run on every draw (repeat for several) [default: all of them].
    #[arg(long, value_enum)]
    controller: Vec<ControllerArg>,
    #[command(flatten)]
    locks: LockArgs,
}

/// What `sweep` does besides running.
#[derive(Debug, Subcommand)]
enum SweepAction {
    /// Join the sweep.csv of shards (`sweep --shard K/N` folders) into the table and the
    /// figures one run of all the draws gives; the merged sweep.csv is byte for byte the one
    /// of that single run.
    Merge(MergeArgs),
}

/// `sweep merge` options.
#[derive(Debug, Args)]
struct MergeArgs {
    /// The shards' folders.
    #[arg(required = true, value_name = "DIR")]
    dirs: Vec<PathBuf>,
    /// Output folder for sweep.csv, sweep.png and sweep.svg (created if needed).
    #[arg(long, value_name = "DIR", default_value = "out")]
    out: PathBuf,
}

/// Which robot: a URDF chain or the paper's built-in arm.
#[derive(Debug, Args)]
#[command(group(ArgGroup::new("robot").required(true).args(["urdf", "paper_arm"])))]
struct RobotArgs {
    /// URDF file of the robot (with --tool, or --tree).
    #[arg(long, value_name = "FILE")]
    urdf: Option<PathBuf>,
    /// The tool (end-effector) link of the URDF: the chain runs from the root link to it
    /// (with --tree: the tool frame of the whole tree).
    #[arg(long, value_name = "LINK", requires = "urdf")]
    tool: Option<String>,
    /// Load the URDF's whole tree: every movable joint a coordinate, depth-first from the
    /// root (--tool optional: the tool frame, the last body's link without it).
    #[arg(long, requires = "urdf")]
    tree: bool,
    /// Use the paper's built-in 5-DOF arm instead of a URDF.
    #[arg(long)]
    paper_arm: bool,
    /// Gravity in m/s², world frame, as GX,GY,GZ [default: 0,0,-9.81 for a URDF,
    /// 0,-9.81,0 for --paper-arm].
    #[arg(long, value_name = "GX,GY,GZ", allow_hyphen_values = true, value_parser = parse_gravity)]
    gravity: Option<Gravity>,
    #[command(flatten)]
    locks: LockArgs,
}

/// `eval` options.
#[derive(Debug, Args)]
struct EvalArgs {
    #[command(flatten)]
    robot: RobotArgs,
    /// JSON file of states: a list of {q, qd, qdd, tau_in} or an object with a `states` list
    /// (`-` for standard input). Missing qd, qdd, tau_in are zeros.
    #[arg(long, value_name = "STATES.json")]
    states: PathBuf,
    /// Indent the output.
    #[arg(long)]
    pretty: bool,
    /// Also write the states as a 3-D view (one self-contained HTML page, one frame per
    /// state) to this file.
    #[arg(long, value_name = "VIEW.html")]
    view: Option<PathBuf>,
}

/// A parsed `--gravity` value.
#[derive(Debug, Clone, Copy)]
struct Gravity(Vector3<f64>);

/// Why a `--gravity` value was refused.
#[derive(Debug, thiserror::Error)]
enum GravityError {
    /// Not three parts.
    #[error("expected three comma-separated numbers GX,GY,GZ (e.g. 0,0,-9.81), got `{0}`")]
    Count(String),
    /// A part is not a number.
    #[error("`{part}` in `{all}` is not a number (expected GX,GY,GZ)")]
    NotANumber { part: String, all: String },
    /// A part is NaN or infinite.
    #[error("`{part}` in `{all}` is not a finite number")]
    NotFinite { part: String, all: String },
}

fn parse_gravity(s: &str) -> Result<Gravity, GravityError> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(GravityError::Count(s.to_owned()));
    }
    let mut g = [0.0; 3];
    for (k, p) in parts.iter().enumerate() {
        let (part, all) = (p.to_string(), s.to_owned());
        let v: f64 = p
            .parse()
            .map_err(|_| GravityError::NotANumber { part, all })?;
        if !v.is_finite() {
            let (part, all) = (p.to_string(), s.to_owned());
            return Err(GravityError::NotFinite { part, all });
        }
        g[k] = v;
    }
    Ok(Gravity(Vector3::from(g)))
}

/// A failure to report (exit code 2, or 3 for a run that stopped early or an `eval` with
/// states lacking forward dynamics).
#[derive(Debug, thiserror::Error)]
enum CliError {
    /// Neither a URDF nor the paper arm.
    #[error("give --urdf FILE --tool LINK, --urdf FILE --tree, or --paper-arm")]
    NoRobot,
    /// A sharded sweep runs every controller (its shards merge into the whole sweep).
    #[error("--shard runs every controller: leave out --controller (the shards of a sweep are merged into the whole sweep's table, which has all of them)")]
    ShardControllers,
    /// `--lock`/`--lock-others` without a URDF robot.
    #[error("{0}")]
    Lock(&'static str),
    /// The URDF could not be read (the error names the file).
    #[error(transparent)]
    Urdf(UrdfError),
    /// The URDF's chain could not be made into a model.
    #[error("URDF `{}`: {source}", path.display())]
    Model { path: PathBuf, source: ModelError },
    /// An input could not be read.
    #[error("cannot read {what} {}: {source}", if path.as_os_str() == "-" { "from standard input".to_owned() } else { format!("file `{}`", path.display()) })]
    Read {
        what: &'static str,
        path: PathBuf,
        source: std::io::Error,
    },
    /// The states file is malformed.
    #[error("states file `{name}`: {source}")]
    States {
        name: String,
        source: StatesParseError,
    },
    /// A state could not be evaluated (or gave a non-finite result).
    #[error("states file `{name}`: {source}")]
    Eval { name: String, source: EvalError },
    /// Some states have no forward dynamics (a singular mass matrix); the JSON was printed
    /// with a `dynamics_error` in those states.
    #[error(
        "states file `{name}`: {count} state(s) without forward dynamics (their \
         `forward_dynamics_qdd` is left out; see `dynamics_error`); the first: {first}"
    )]
    Incomplete {
        name: String,
        count: usize,
        first: String,
    },
    /// The output could not be written.
    #[error("cannot write the output: {0}")]
    Write(std::io::Error),
    /// The scenario is not valid.
    #[error(transparent)]
    Config(#[from] ConfigError),
    /// The run's folder could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// The sweep failed.
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// The shards could not be merged, or a shard's record written.
    #[error(transparent)]
    Merge(#[from] MergeError),
    /// The sweep figure failed.
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// The `eval --view` page could not be written.
    #[error("--view: {0}")]
    View(#[from] ViewError),
    /// A bad `sweep` option.
    #[error("--{option} {message}")]
    Option {
        option: &'static str,
        message: String,
    },
    /// The output folder could not be created.
    #[error("cannot create `{}`: {source}", path.display())]
    CreateDir {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The run diverged; its partial record was written.
    #[error(
        "the run stopped early: {reason}; its partial record is in `{}` (marked in stopped.txt \
         and the summary)",
        dir.display()
    )]
    Stopped { reason: String, dir: PathBuf },
}

impl CliError {
    fn exit_code(&self) -> u8 {
        match self {
            CliError::Stopped { .. } | CliError::Incomplete { .. } => EXIT_STOPPED,
            _ => EXIT_FAILURE,
        }
    }
}

const EXIT_FAILURE: u8 = 2;
const EXIT_STOPPED: u8 = 3;

fn load_model(robot: &RobotArgs) -> Result<Model, CliError> {
    if robot.paper_arm {
        if !robot.locks.is_empty() {
            return Err(CliError::Lock(
                "--lock and --lock-others apply to a URDF (--urdf FILE --tool LINK), not --paper-arm",
            ));
        }
        let mut model = Model::paper_arm();
        if let Some(Gravity(g)) = robot.gravity {
            model.set_gravity(g);
        }
        return Ok(model);
    }
    let Some(path) = &robot.urdf else {
        return Err(CliError::NoRobot);
    };
    let gravity = robot
        .gravity
        .map_or(Vector3::new(0.0, 0.0, -9.81), |Gravity(g)| g);
    let options = robot.locks.options();
    let chain = match (&robot.tool, robot.tree) {
        (tool, true) => Chain::from_urdf_tree_file(path, tool.as_deref(), &options),
        (Some(tool), false) => Chain::from_urdf_file_with(path, tool, &options),
        (None, false) => return Err(CliError::NoRobot),
    }
    .map_err(CliError::Urdf)?;
    Model::from_chain(&chain, gravity).map_err(|e| match e {
        ModelError::Urdf(e) => CliError::Urdf(e),
        source => CliError::Model {
            path: path.clone(),
            source,
        },
    })
}

fn read_input(path: &PathBuf, what: &'static str) -> Result<String, CliError> {
    let err = |source| CliError::Read {
        what,
        path: path.clone(),
        source,
    };
    if path.as_os_str() == "-" {
        let mut s = String::new();
        std::io::stdin().read_to_string(&mut s).map_err(err)?;
        return Ok(s);
    }
    std::fs::read_to_string(path).map_err(err)
}

/// `eval`'s JSON streamed into the file `path`.
fn stream_to(
    path: &std::path::Path,
    model: &Model,
    states: &[StateIn],
    pretty: bool,
) -> Result<Vec<String>, EvalStreamError> {
    let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
    let incomplete = stream_eval(model, states, pretty, &mut out)?;
    out.flush()?;
    Ok(incomplete)
}

/// Copies the file `path` to standard output; a closed pipe (e.g. `| head`) is not an error.
fn print_file(path: &std::path::Path) -> Result<(), EvalStreamError> {
    let mut file = std::fs::File::open(path)?;
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    match std::io::copy(&mut file, &mut out).and_then(|_| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e.into()),
        _ => Ok(()),
    }
}

fn run_eval(args: &EvalArgs) -> Result<(), CliError> {
    let model = load_model(&args.robot)?;
    let text = read_input(&args.states, "states")?;
    let name = args.states.display().to_string();
    let states = parse_states(&text).map_err(|source| CliError::States {
        name: name.clone(),
        source,
    })?;
    // streamed into a temporary file (one state in memory at a time), printed once complete:
    // a state that fails leaves no partial JSON on standard output
    let tmp = std::env::temp_dir().join(format!(
        "cga-arm-eval-{}-{}.json",
        std::process::id(),
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos())
    ));
    let result = stream_to(&tmp, &model, &states, args.pretty).and_then(|incomplete| {
        print_file(&tmp)?;
        Ok(incomplete)
    });
    let _ = std::fs::remove_file(&tmp);
    let incomplete = result.map_err(|e| match e {
        EvalStreamError::Eval(source) => CliError::Eval {
            name: name.clone(),
            source,
        },
        EvalStreamError::Io(e) => CliError::Write(e),
    })?;
    if let Some(path) = &args.view {
        let title = format!("cga-arm eval: {name}");
        ViewData::from_states(&model, states.iter().map(|s| s.q.as_slice()), &title)?
            .write(path)?;
    }
    if incomplete.is_empty() {
        Ok(())
    } else {
        Err(CliError::Incomplete {
            name,
            count: incomplete.len(),
            first: incomplete[0].clone(),
        })
    }
}

fn run_simulate(args: &SimulateArgs) -> Result<(), CliError> {
    let mut config = match &args.config {
        Some(path) => ScenarioConfig::from_file(path)?,
        None => ScenarioConfig::default(),
    };
    if let Some(d) = args.duration {
        config.duration = d;
    }
    if let Some(c) = args.controller {
        config.controller = c.into();
    }
    args.locks.apply(&mut config)?;
    let scenario = Scenario::new(config)?;
    let start = Instant::now();
    let record = scenario.run();
    let wall = start.elapsed();
    let outputs = write_outputs(&args.out, &scenario, &record, !args.no_figures)?;
    print_text(&format!(
        "{}\n{}\nsimulation: {:.1} ms of wall time for {} s simulated ({} controller steps)\n\
         wrote {} files into {}\n",
        scenario.describe(),
        outputs.summary,
        wall.as_secs_f64() * 1e3,
        match &record.stopped {
            None => scenario.options().simulated_duration(),
            Some(_) => record.t.last().copied().unwrap_or(0.0),
        },
        record.len(),
        outputs.files.len(),
        args.out.display()
    ))?;
    match record.stopped {
        Some(reason) => Err(CliError::Stopped {
            reason,
            dir: args.out.clone(),
        }),
        None => Ok(()),
    }
}

/// Prints to standard output; a closed pipe (e.g. `| head`) is not an error.
fn print_text(text: &str) -> Result<(), CliError> {
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(CliError::Write(e)),
    }
}

/// `sweep`'s progress when standard error is not a terminal: a line every `interval`.
struct ProgressLines {
    total: u64,
    interval: Duration,
    start: Instant,
    state: Mutex<(u64, Instant)>,
}

impl ProgressLines {
    fn new(total: u64, interval: Duration) -> Self {
        let start = Instant::now();
        ProgressLines {
            total,
            interval,
            start,
            state: Mutex::new((0, start)),
        }
    }

    /// Counts one simulation; returns the line to print, if one is due.
    fn tick(&self, now: Instant) -> Option<String> {
        let mut st = self.state.lock().unwrap_or_else(|p| p.into_inner());
        st.0 += 1;
        let done = st.0;
        if now.duration_since(st.1) < self.interval && done < self.total {
            return None;
        }
        st.1 = now;
        let elapsed = now.duration_since(self.start).as_secs_f64();
        let eta = elapsed / done as f64 * (self.total - done) as f64;
        Some(format!(
            "sweep: {done}/{} simulations, {elapsed:.0} s elapsed, about {eta:.0} s left",
            self.total
        ))
    }
}

/// The interval of the progress lines: `CGA_ARM_PROGRESS_SECONDS` or 5 s.
fn progress_interval() -> Duration {
    std::env::var("CGA_ARM_PROGRESS_SECONDS")
        .ok()
        .and_then(|s| s.parse::<f64>().ok())
        .filter(|s| s.is_finite() && *s >= 0.0)
        .map_or(Duration::from_secs(5), Duration::from_secs_f64)
}

fn run_merge(args: &MergeArgs) -> Result<(), CliError> {
    let start = Instant::now();
    let rows = merge_sweeps(&args.dirs)?;
    std::fs::create_dir_all(&args.out).map_err(|source| CliError::CreateDir {
        path: args.out.clone(),
        source,
    })?;
    let csv = args.out.join("sweep.csv");
    write_sweep_csv(&csv, &rows)?;
    let figs = write_sweep_plot(&args.out, &rows)?;
    print_text(&format!(
        "{}{} simulations from {} shard folders merged in {:.1} s; wrote {} and {}\n",
        sweep_table(&rows),
        rows.len(),
        args.dirs.len(),
        start.elapsed().as_secs_f64(),
        csv.display(),
        figs.iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    ))
}

fn run_sweep_cmd(args: &SweepArgs) -> Result<(), CliError> {
    if let Some(SweepAction::Merge(merge)) = &args.action {
        return run_merge(merge);
    }
    let mut base = match &args.config {
        Some(path) => ScenarioConfig::from_file(path)?,
        None => ScenarioConfig::default(),
    };
    args.locks.apply(&mut base)?;
    if !(args.duration.is_finite() && args.duration > 0.0) {
        return Err(CliError::Option {
            option: "duration",
            message: format!(
                "must be a positive number of seconds, got {}",
                args.duration
            ),
        });
    }
    if args.runs == 0 {
        return Err(CliError::Option {
            option: "runs",
            message: "must be at least 1".into(),
        });
    }
    if args.seed > i64::MAX as u64 {
        return Err(CliError::Option {
            option: "seed",
            message: "must be below 2^63".into(),
        });
    }
    let mut controllers: Vec<ControllerKind> = Vec::new();
    for &c in &args.controller {
        let kind = ControllerKind::from(c);
        if !controllers.contains(&kind) {
            controllers.push(kind);
        }
    }
    if controllers.is_empty() {
        controllers = ControllerKind::ALL.to_vec();
    }
    if args.shard.is_some() && controllers != ControllerKind::ALL {
        return Err(CliError::ShardControllers);
    }
    let opts = SweepOptions {
        runs: args.runs,
        duration: args.duration,
        seed: args.seed,
        base,
        shard: args.shard,
        controllers,
        ..SweepOptions::default()
    };
    let draws = match args.shard {
        Some(s) => (0..args.runs).filter(|&i| s.contains(i)).count(),
        None => args.runs,
    };
    let total = (opts.controllers.len() * draws) as u64;
    let terminal = std::io::stderr().is_terminal();
    let lines = ProgressLines::new(total, progress_interval());
    if !terminal {
        eprintln!(
            "sweep: {draws} draws{} × {} controllers of {} s each",
            args.shard.map_or(String::new(), |s| format!(
                " (shard {s} of {} draws)",
                args.runs
            )),
            opts.controllers.len(),
            args.duration
        );
    }
    let bar = if terminal {
        let b = ProgressBar::new(total);
        if let Ok(style) = ProgressStyle::with_template(
            "{spinner} [{elapsed_precise}] {bar:40} {pos}/{len} runs (eta {eta})",
        ) {
            b.set_style(style);
        }
        b
    } else {
        ProgressBar::hidden()
    };
    let start = Instant::now();
    let rows = run_sweep(&opts, &|| {
        if terminal {
            bar.inc(1);
        } else if let Some(line) = lines.tick(Instant::now()) {
            eprintln!("{line}");
        }
    })?;
    bar.finish_and_clear();
    let wall = start.elapsed();
    std::fs::create_dir_all(&args.out).map_err(|source| CliError::CreateDir {
        path: args.out.clone(),
        source,
    })?;
    let csv = args.out.join("sweep.csv");
    write_sweep_csv(&csv, &rows)?;
    let figs = write_sweep_plot(&args.out, &rows)?;
    match args.shard {
        Some(s) => write_shard_info(
            &args.out,
            &ShardInfo {
                shard: s.index(),
                of: s.count(),
                runs: args.runs,
                seed: args.seed,
                duration: args.duration,
            },
        )?,
        // a whole sweep: an earlier shard's record no longer describes the folder
        None => match std::fs::remove_file(args.out.join(SHARD_FILE)) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
                return Err(CliError::CreateDir {
                    path: args.out.join(SHARD_FILE),
                    source: e,
                })
            }
            _ => {}
        },
    }
    print_text(&format!(
        "{}{} simulations of {} s in {:.1} s of wall time; wrote {} and {}\n",
        sweep_table(&rows),
        rows.len(),
        args.duration,
        wall.as_secs_f64(),
        csv.display(),
        figs.iter()
            .map(|p| p.display().to_string())
            .collect::<Vec<_>>()
            .join(", ")
    ))
}

fn run_links(args: &LinksArgs) -> Result<(), CliError> {
    let tree = link_tree(&args.urdf).map_err(CliError::Urdf)?;
    let leaves = tree.iter().filter(|e| e.leaf).count();
    print_text(&format!(
        "{}{} links, {} leaves (candidate --tool links are marked [leaf]; any link may be the tool)\n",
        render_link_tree(&tree),
        tree.len(),
        leaves
    ))
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() {
                ExitCode::from(EXIT_FAILURE)
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    let result = match &cli.command {
        Command::Eval(args) => run_eval(args),
        Command::Simulate(args) => run_simulate(args),
        Command::Sweep(args) => run_sweep_cmd(args),
        Command::Links(args) => run_links(args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("cga-arm: error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
