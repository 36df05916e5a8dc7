//! `cga-arm eval`'s JSON, one state at a time: each state is evaluated, written and dropped,
//! so memory holds one [`StateOut`] (16 MB at 1000 joints, its mass and Coriolis matrices)
//! whatever the number of states. The text is the same as serde_json's for the whole
//! [`EvalOutput`](cga_robotics::eval::EvalOutput), compact or pretty.

use cga_robotics::eval::{eval_state, EvalError, StateIn, StateOut};
use cga_robotics::model::{Data, Model};
use std::io::Write;

/// Why the stream stopped.
#[derive(Debug, thiserror::Error)]
pub enum EvalStreamError {
    /// A state could not be evaluated (the error names it).
    #[error(transparent)]
    Eval(#[from] EvalError),
    /// The output could not be written.
    #[error("cannot write the output: {0}")]
    Io(#[from] std::io::Error),
}

/// Writes `{"states": [...]}` for `states` to `out` (with a final newline), evaluating one
/// state at a time. Returns the `dynamics_error` of every state that has one (those states
/// are written without `forward_dynamics_qdd`). Stops at the first state that fails.
pub fn stream_eval(
    model: &Model,
    states: &[StateIn],
    pretty: bool,
    out: &mut dyn Write,
) -> Result<Vec<String>, EvalStreamError> {
    let mut data = Data::new(model);
    let mut incomplete = Vec::new();
    if states.is_empty() {
        out.write_all(if pretty {
            b"{\n  \"states\": []\n}\n"
        } else {
            b"{\"states\":[]}\n"
        })?;
        return Ok(incomplete);
    }
    out.write_all(if pretty {
        b"{\n  \"states\": [\n"
    } else {
        b"{\"states\":["
    })?;
    for (i, s) in states.iter().enumerate() {
        let state: StateOut = eval_state(model, &mut data, i, s)?;
        if let Some(e) = &state.dynamics_error {
            incomplete.push(e.clone());
        }
        if i > 0 {
            out.write_all(if pretty { b",\n" } else { b"," })?;
        }
        if pretty {
            let text = serde_json::to_string_pretty(&state).map_err(std::io::Error::from)?;
            for (k, line) in text.lines().enumerate() {
                if k > 0 {
                    out.write_all(b"\n")?;
                }
                out.write_all(b"    ")?;
                out.write_all(line.as_bytes())?;
            }
        } else {
            serde_json::to_writer(&mut *out, &state).map_err(std::io::Error::from)?;
        }
    }
    out.write_all(if pretty { b"\n  ]\n}\n" } else { b"]}\n" })?;
    Ok(incomplete)
}

#[cfg(test)]
mod tests {
    use super::*;
    use cga_robotics::eval::{eval_states, EvalOutput};

    fn states(n: usize) -> Vec<StateIn> {
        (0..n)
            .map(|i| {
                let x = i as f64 * 0.3;
                serde_json::from_value(serde_json::json!({
                    "q": [x, 1.0 - x, 0.2, x * x, -0.5],
                    "qd": [0.1, -0.2, x, 0.0, 0.3],
                }))
                .unwrap()
            })
            .collect()
    }

    #[test]
    fn the_stream_is_serde_json_s_text_of_the_whole_output() {
        let model = Model::paper_arm();
        for n in [0, 1, 3] {
            let input = states(n);
            let whole = EvalOutput {
                states: eval_states(&model, &input).unwrap(),
            };
            for pretty in [false, true] {
                let mut out = Vec::new();
                let incomplete = stream_eval(&model, &input, pretty, &mut out).unwrap();
                assert!(incomplete.is_empty());
                let expected = if pretty {
                    serde_json::to_string_pretty(&whole).unwrap()
                } else {
                    serde_json::to_string(&whole).unwrap()
                } + "\n";
                assert_eq!(
                    String::from_utf8(out).unwrap(),
                    expected,
                    "n = {n}, pretty {pretty}"
                );
            }
        }
    }

    #[test]
    fn a_failing_state_stops_the_stream_naming_it() {
        let model = Model::paper_arm();
        let mut input = states(3);
        input[1].q.push(0.0);
        let mut out = Vec::new();
        match stream_eval(&model, &input, false, &mut out) {
            Err(EvalStreamError::Eval(e)) => assert!(e.to_string().contains("state 1"), "{e}"),
            other => panic!("{other:?}"),
        }
    }
}
