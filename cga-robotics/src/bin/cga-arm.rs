//! `cga-arm`: the command-line front end of `cga-robotics`.
//!
//! ```text
//! cga-arm eval --urdf FILE --tool LINK [--gravity GX,GY,GZ] --states STATES.json [--pretty]
//! cga-arm eval --paper-arm [--gravity GX,GY,GZ] --states STATES.json
//! ```
//!
//! `eval` reads a JSON list of states `{q, qd, qdd, tau_in}` (or an object with a `states`
//! field holding one, like the reference file `paper_arm.json`; `-` reads standard input) and
//! prints `{"states": [...]}` with every kinematic and dynamic quantity of
//! [`cga_robotics::eval::StateOut`]. Joint limits are ignored.
//!
//! Every error (unreadable or malformed file, wrong vector length, bad option) prints a
//! message naming the file or field and what to fix, and exits with code 2.
//!
//! Adding a subcommand: a variant of [`Command`] with its own `Args` struct (flatten
//! [`RobotArgs`] to select the robot the same way) and a `run_…` function returning
//! `Result<(), CliError>`; `main` dispatches.

use cga_robotics::eval::{eval_states, parse_states, EvalOutput};
use cga_robotics::model::{Model, ModelError};
use clap::{ArgGroup, Args, Parser, Subcommand};
use nalgebra::Vector3;
use std::io::{Read, Write};
use std::path::PathBuf;
use std::process::ExitCode;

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
}

/// Which robot: a URDF chain or the paper's built-in arm.
#[derive(Debug, Args)]
#[command(group(ArgGroup::new("robot").required(true).args(["urdf", "paper_arm"])))]
struct RobotArgs {
    /// URDF file of the robot (with --tool).
    #[arg(long, value_name = "FILE", requires = "tool")]
    urdf: Option<PathBuf>,
    /// The tool (end-effector) link of the URDF: the chain runs from the root link to it.
    #[arg(long, value_name = "LINK", requires = "urdf")]
    tool: Option<String>,
    /// Use the paper's built-in 5-DOF arm instead of a URDF.
    #[arg(long)]
    paper_arm: bool,
    /// Gravity in m/s², world frame, as GX,GY,GZ [default: 0,0,-9.81 for a URDF,
    /// 0,-9.81,0 for --paper-arm].
    #[arg(long, value_name = "GX,GY,GZ", allow_hyphen_values = true, value_parser = parse_gravity)]
    gravity: Option<Gravity>,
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
}

/// A parsed `--gravity` value.
#[derive(Debug, Clone, Copy)]
struct Gravity(Vector3<f64>);

fn parse_gravity(s: &str) -> Result<Gravity, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(format!(
            "expected three comma-separated numbers GX,GY,GZ (e.g. 0,0,-9.81), got `{s}`"
        ));
    }
    let mut g = [0.0; 3];
    for (k, p) in parts.iter().enumerate() {
        let v: f64 = p
            .parse()
            .map_err(|_| format!("`{p}` in `{s}` is not a number (expected GX,GY,GZ)"))?;
        if !v.is_finite() {
            return Err(format!("`{p}` in `{s}` is not a finite number"));
        }
        g[k] = v;
    }
    Ok(Gravity(Vector3::from(g)))
}

/// A failure to report: the message and the exit code.
#[derive(Debug)]
struct CliError(String);

impl CliError {
    fn new(msg: impl Into<String>) -> Self {
        CliError(msg.into())
    }
}

const EXIT_FAILURE: u8 = 2;

fn load_model(robot: &RobotArgs) -> Result<Model, CliError> {
    if robot.paper_arm {
        let mut model = Model::paper_arm();
        if let Some(Gravity(g)) = robot.gravity {
            model.set_gravity(g);
        }
        return Ok(model);
    }
    let (Some(path), Some(tool)) = (&robot.urdf, &robot.tool) else {
        return Err(CliError::new(
            "give either --urdf FILE --tool LINK or --paper-arm",
        ));
    };
    let gravity = robot
        .gravity
        .map_or(Vector3::new(0.0, 0.0, -9.81), |Gravity(g)| g);
    Model::from_urdf_file(path, tool, gravity).map_err(|e| match e {
        ModelError::Urdf(e) => CliError::new(format!("{e}")),
        e => CliError::new(format!("URDF `{}`: {e}", path.display())),
    })
}

fn read_input(path: &PathBuf, what: &str) -> Result<String, CliError> {
    if path.as_os_str() == "-" {
        let mut s = String::new();
        std::io::stdin()
            .read_to_string(&mut s)
            .map_err(|e| CliError::new(format!("cannot read {what} from standard input: {e}")))?;
        return Ok(s);
    }
    std::fs::read_to_string(path)
        .map_err(|e| CliError::new(format!("cannot read {what} file `{}`: {e}", path.display())))
}

fn write_json<T: serde::Serialize>(value: &T, pretty: bool) -> Result<(), CliError> {
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let written = if pretty {
        serde_json::to_writer_pretty(&mut out, value)
    } else {
        serde_json::to_writer(&mut out, value)
    };
    let result = written
        .map_err(std::io::Error::from)
        .and_then(|()| writeln!(out))
        .and_then(|()| out.flush());
    match result {
        Ok(()) => Ok(()),
        // the reader went away (e.g. `| head`): nothing left to say
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
        Err(e) => Err(CliError::new(format!("cannot write the output: {e}"))),
    }
}

fn run_eval(args: &EvalArgs) -> Result<(), CliError> {
    let model = load_model(&args.robot)?;
    let text = read_input(&args.states, "states")?;
    let name = args.states.display();
    let states =
        parse_states(&text).map_err(|e| CliError::new(format!("states file `{name}`: {e}")))?;
    let states = eval_states(&model, &states)
        .map_err(|e| CliError::new(format!("states file `{name}`: {e}")))?;
    write_json(&EvalOutput { states }, args.pretty)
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
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError(msg)) => {
            eprintln!("cga-arm: error: {msg}");
            ExitCode::from(EXIT_FAILURE)
        }
    }
}
