//! `cga_robotics.Model`: the robot model, one state or a stack of states per call.

use crate::arrays::{
    check_batch, check_finite, leading_batch, new_output, output_slice, shape_str, Batch, Input,
};
use crate::errors::{model_error, urdf_error, ItemError, ModelError};
use cga_robotics::aba::{aba, aba_with_external};
use cga_robotics::center_of_mass::{center_of_mass, com_jacobian};
use cga_robotics::cga::Motor;
use cga_robotics::chain::Chain;
use cga_robotics::coriolis::coriolis_matrix;
use cga_robotics::crba::crba;
use cga_robotics::forward_dynamics::forward_dynamics;
use cga_robotics::forward_kinematics::placements;
use cga_robotics::frames::{frame_jacobian, frame_placement, ReferenceFrame};
use cga_robotics::gravity::generalized_gravity;
use cga_robotics::ik::{IkConfig, IkSolver, IkTarget};
use cga_robotics::jacobian::compute_jacobians;
use cga_robotics::model::{Data, Model};
use cga_robotics::rnea::rnea;
use cga_robotics::rnea::{nonlinear_effects_from_kinematics, rnea_with_external};
use cga_robotics::urdf::{UrdfError, UrdfOptions};
use nalgebra::{DMatrix, DVector, Unit, Vector3, Vector6};
use numpy::{PyArray1, PyArray2, PyArrayDyn, PyArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rayon::prelude::*;
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, TryLockError};

/// States per rayon task at least: below this a stack is not split further.
const MIN_STATES_PER_TASK: usize = 16;

/// One state's computation: the model, a workspace, up to three inputs of `nq` values each
/// (unused ones empty) and the output to fill.
type Kernel<'k> =
    &'k (dyn Fn(&Model, &mut Data, [&[f64]; 3], &mut [f64]) -> Result<(), ItemError> + Sync);

/// Writes the column-major `m` into the row-major `out`.
#[inline]
fn write_matrix(m: &DMatrix<f64>, out: &mut [f64]) {
    let cols = m.ncols();
    for (c, col) in m.column_iter().enumerate() {
        for (r, x) in col.iter().enumerate() {
            out[r * cols + c] = *x;
        }
    }
}

/// The tool pose: the placements (motor products down the tree) and the tool frame.
fn k_tool_pose(
    model: &Model,
    data: &mut Data,
    x: [&[f64]; 3],
    out: &mut [f64],
) -> Result<(), ItemError> {
    placements(model, data, x[0]);
    let tool = match data.placements().get(model.tool_body()) {
        Some(p) => *p * model.tool_frame(),
        None => model.tool_frame(),
    };
    write_pose(&tool, out);
    Ok(())
}

/// A motor as a row-major 4×4 homogeneous transform.
fn write_pose(m: &Motor, out: &mut [f64]) {
    let a = m.action();
    for r in 0..3 {
        for c in 0..3 {
            out[r * 4 + c] = a.rotation[(r, c)];
        }
        out[r * 4 + 3] = a.translation[r];
    }
    out[12..].copy_from_slice(&[0.0, 0.0, 0.0, 1.0]);
}

/// A joint-space matrix (columns per joint) reduced to the coordinates (mimic joints).
fn write_reduced(model: &Model, m: &DMatrix<f64>, out: &mut [f64]) {
    match model.mimic() {
        None => write_matrix(m, out),
        Some(map) => {
            let mut r = DMatrix::zeros(m.nrows(), model.nq());
            map.reduce_columns(m, &mut r);
            write_matrix(&r, out);
        }
    }
}

fn k_jacobian(
    model: &Model,
    data: &mut Data,
    x: [&[f64]; 3],
    out: &mut [f64],
) -> Result<(), ItemError> {
    write_matrix(compute_jacobians(model, data, x[0]), out);
    Ok(())
}

fn k_mass_matrix(
    model: &Model,
    data: &mut Data,
    x: [&[f64]; 3],
    out: &mut [f64],
) -> Result<(), ItemError> {
    write_matrix(crba(model, data, x[0]), out);
    Ok(())
}

fn k_coriolis(
    model: &Model,
    data: &mut Data,
    x: [&[f64]; 3],
    out: &mut [f64],
) -> Result<(), ItemError> {
    write_matrix(coriolis_matrix(model, data, x[0], x[1]), out);
    Ok(())
}

fn k_gravity(
    model: &Model,
    data: &mut Data,
    x: [&[f64]; 3],
    out: &mut [f64],
) -> Result<(), ItemError> {
    out.copy_from_slice(generalized_gravity(model, data, x[0]).as_slice());
    Ok(())
}

fn k_rnea(
    model: &Model,
    data: &mut Data,
    x: [&[f64]; 3],
    out: &mut [f64],
) -> Result<(), ItemError> {
    out.copy_from_slice(rnea(model, data, x[0], x[1], x[2]).as_slice());
    Ok(())
}

fn k_forward_dynamics(
    model: &Model,
    data: &mut Data,
    x: [&[f64]; 3],
    out: &mut [f64],
) -> Result<(), ItemError> {
    let qdd = forward_dynamics(model, data, x[0], x[1], x[2]).map_err(ItemError::Dynamics)?;
    out.copy_from_slice(qdd.as_slice());
    Ok(())
}

/// Imports the chain from root to `tool`; with `lock_others`, every movable joint off the
/// root→tool chain that `options` does not lock is locked at 0 (the library's
/// [`UrdfOptions::lock_others`]).
fn import_chain(
    path: &Path,
    tool: &str,
    mut options: UrdfOptions,
    lock_others: bool,
) -> Result<Chain, UrdfError> {
    options.lock_others = lock_others;
    Chain::from_urdf_file_with(path, tool, &options)
}

/// Reads a gravity vector argument.
fn gravity_arg(g: &Bound<'_, PyAny>) -> PyResult<Vector3<f64>> {
    let input = Input::new(g, "gravity")?;
    if input.shape() != [3] {
        return Err(PyValueError::new_err(format!(
            "gravity: expected shape (3,), got {}",
            shape_str(input.shape())
        )));
    }
    let v = input.values();
    check_finite("gravity", &v, Batch::Single, 3)?;
    Ok(Vector3::new(v[0], v[1], v[2]))
}

/// The kinematic and dynamic model of a serial arm, from a URDF or the paper's 5-DOF arm.
///
/// Every method takes one state (``q`` of shape ``(nq,)``) or a stack of ``N`` states
/// (``q`` of shape ``(N, nq)``, and ``qd``, ``qdd``, ``tau`` likewise) and returns one
/// result or the stack of results, computed in parallel with the GIL released. Inputs may be
/// float64 arrays in any memory order, other numeric arrays or lists; non-finite values raise
/// ``ValueError``. Units: SI (m, rad, kg, s, N, N·m).
#[pyclass(frozen, module = "cga_robotics", name = "Model")]
pub struct PyModel {
    model: Model,
    /// The description the model was built from (what a pickle carries).
    chain: Chain,
    /// The workspace of single-state calls (a fresh one is made if it is busy).
    scratch: Mutex<Data>,
}

impl PyModel {
    fn new(model: Model, chain: Chain) -> Self {
        let data = Data::new(&model);
        PyModel {
            model,
            chain,
            scratch: Mutex::new(data),
        }
    }

    /// Runs `f` with the single-call workspace (or a fresh one if another thread has it).
    fn with_scratch<R>(&self, f: impl FnOnce(&mut Data) -> R) -> R {
        match self.scratch.try_lock() {
            Ok(mut d) => f(&mut d),
            Err(TryLockError::Poisoned(p)) => f(&mut p.into_inner()),
            Err(TryLockError::WouldBlock) => f(&mut Data::new(&self.model)),
        }
    }

    /// The fast path of [`PyModel::evaluate`]: one state, every input a contiguous float64
    /// array of shape `(nq,)`, read in place (no borrow bookkeeping, no allocation but the
    /// output). `None` for any other input, which the general path then reads or rejects.
    fn evaluate_plain_single<'py>(
        &self,
        py: Python<'py>,
        args: &[(&Bound<'py, PyAny>, &'static str)],
        out_item: &[usize],
        kernel: Kernel,
    ) -> PyResult<Option<Bound<'py, PyArrayDyn<f64>>>> {
        let nq = self.model.nq();
        let mut x: [&[f64]; 3] = [&[], &[], &[]];
        for (slot, (obj, name)) in x.iter_mut().zip(args) {
            let Ok(a) = obj.cast::<PyArray1<f64>>() else {
                return Ok(None);
            };
            // SAFETY: the slice lives only during this call, which holds the GIL throughout
            // (the module does not declare free-threading support), so no Python code can
            // write to the array meanwhile; `as_slice` checks contiguity.
            let Ok(v) = (unsafe { a.as_slice() }) else {
                return Ok(None);
            };
            if v.len() != nq {
                return Ok(None);
            }
            check_finite(name, v, Batch::Single, nq)?;
            *slot = v;
        }
        let out = new_output(py, out_item);
        // SAFETY: `out` was just made and is not shared yet.
        let out_values = unsafe { output_slice(&out) };
        self.with_scratch(|data| kernel(&self.model, data, x, out_values))
            .map_err(|e| e.into_pyerr(py, None))?;
        Ok(Some(out))
    }

    /// Evaluates `kernel` on one state or a stack: `args` are the inputs (each `(nq,)` or
    /// `(N, nq)`, all alike), `out_item` the shape of one result.
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        args: &[(&Bound<'py, PyAny>, &'static str)],
        out_item: &[usize],
        kernel: Kernel,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        if let Some(out) = self.evaluate_plain_single(py, args, out_item, kernel)? {
            return Ok(out);
        }
        let nq = self.model.nq();
        let item = [nq];
        let mut inputs = Vec::with_capacity(args.len());
        for (obj, name) in args {
            inputs.push(Input::new(obj, name)?);
        }
        let batch = leading_batch(&inputs[0], &item)?;
        for input in &inputs[1..] {
            check_batch(input, &item, batch, inputs[0].name())?;
        }
        let values: Vec<_> = inputs.iter().map(|i| i.values()).collect();
        let out = new_output(py, &batch.shape(out_item));
        // SAFETY: `out` was just made and is not shared yet.
        let out_values = unsafe { output_slice(&out) };
        match batch {
            Batch::Single => {
                for (input, v) in inputs.iter().zip(&values) {
                    check_finite(input.name(), v, batch, nq)?;
                }
                let mut x: [&[f64]; 3] = [&[], &[], &[]];
                for (slot, v) in x.iter_mut().zip(&values) {
                    *slot = v;
                }
                self.with_scratch(|data| kernel(&self.model, data, x, out_values))
                    .map_err(|e| e.into_pyerr(py, None))?;
            }
            Batch::Stacked(_) => {
                let names: Vec<&'static str> = inputs.iter().map(|i| i.name()).collect();
                let columns: Vec<&[f64]> = values.iter().map(|v| &v[..]).collect();
                let model = &self.model;
                let out_len: usize = out_item.iter().product();
                let state = |data: &mut Data, i: usize, out: &mut [f64]| {
                    let mut x: [&[f64]; 3] = [&[], &[], &[]];
                    for (slot, c) in x.iter_mut().zip(&columns) {
                        *slot = &c[i * nq..(i + 1) * nq];
                    }
                    kernel(model, data, x, out).err().map(|e| (i, e))
                };
                for (name, v) in names.iter().zip(&columns) {
                    check_finite(name, v, batch, nq)?;
                }
                let failed = if out_values.len() <= MIN_STATES_PER_TASK * out_len {
                    // too few states to be worth waking the thread pool
                    self.with_scratch(|data| {
                        out_values
                            .chunks_mut(out_len)
                            .enumerate()
                            .find_map(|(i, out)| state(data, i, out))
                    })
                } else {
                    py.detach(|| {
                        out_values
                            .par_chunks_mut(out_len)
                            .with_min_len(MIN_STATES_PER_TASK)
                            .enumerate()
                            .map_init(|| Data::new(model), |data, (i, out)| state(data, i, out))
                            .flatten()
                            .min_by_key(|(i, _)| *i)
                    })
                };
                if let Some((i, e)) = failed {
                    return Err(e.into_pyerr(py, Some(i)));
                }
            }
        }
        Ok(out)
    }

    /// The index of the frame `name`, or a `ValueError` naming some frames.
    fn frame_index(&self, name: &str) -> PyResult<usize> {
        self.model.frame_id(name).ok_or_else(|| {
            let some: Vec<&str> = self
                .model
                .frames()
                .iter()
                .take(8)
                .map(|f| f.name.as_str())
                .collect();
            PyValueError::new_err(format!(
                "no frame `{name}` in the model (it has {} frames: {}, …)",
                self.model.frames().len(),
                some.join(", ")
            ))
        })
    }

    /// `{link: wrench in the link's frame}` as one wrench per body in its joint's frame.
    fn body_wrenches(&self, f_ext: &HashMap<String, [f64; 6]>) -> PyResult<Vec<Vector6<f64>>> {
        let model = &self.model;
        let mut out = vec![Vector6::zeros(); model.njoints()];
        for (link, w) in f_ext {
            if !w.iter().all(|x| x.is_finite()) {
                return Err(PyValueError::new_err(format!(
                    "f_ext[{link:?}]: the wrench is not finite"
                )));
            }
            let frame = self.frame_index(link)?;
            let f = &model.frames()[frame];
            let Some(body) = f.body else {
                continue; // a wrench on the fixed base moves nothing
            };
            // the link frame relative to the body's joint frame (constant)
            let rel = (model.joint_frames()[body].reverse() * f.pose).action();
            let force = rel.rotation * Vector3::new(w[0], w[1], w[2]);
            let torque =
                rel.rotation * Vector3::new(w[3], w[4], w[5]) + rel.translation.cross(&force);
            out[body] += Vector6::new(force.x, force.y, force.z, torque.x, torque.y, torque.z);
        }
        Ok(out)
    }

    fn kernel_by_name(name: &str) -> PyResult<(Kernel<'static>, usize)> {
        Ok(match name {
            "tool_pose" => (&k_tool_pose, 1),
            "jacobian" => (&k_jacobian, 1),
            "mass_matrix" => (&k_mass_matrix, 1),
            "coriolis_matrix" => (&k_coriolis, 2),
            "gravity" => (&k_gravity, 1),
            "rnea" => (&k_rnea, 3),
            "forward_dynamics" => (&k_forward_dynamics, 3),
            other => return Err(PyValueError::new_err(format!("unknown method `{other}`"))),
        })
    }
}

/// One IK target from a row-major 4×4 pose: the position and the unit z axis.
fn ik_target(pose: &[f64]) -> Result<IkTarget, ItemError> {
    let position = Vector3::new(pose[3], pose[7], pose[11]);
    let z = Vector3::new(pose[2], pose[6], pose[10]);
    let z = Unit::try_new(z, 1e-12).ok_or_else(|| {
        ItemError::Value("pose: the tool z axis (third column) is zero".to_owned())
    })?;
    Ok(IkTarget::pose(position, z))
}

#[pymethods]
impl PyModel {
    /// The model of a URDF file: without ``tool``, the whole tree (every movable joint a
    /// coordinate, depth-first from the root; fixed links merged into the body they hang
    /// from, every link and joint a named frame); with ``tool``, the chain from its root
    /// link (or ``root``) to the link ``tool``, for the serial methods (``tool_pose``,
    /// ``jacobian``, ``inverse_kinematics``).
    ///
    /// ``gravity``: m/s², world frame. ``lock``: joint name → position (rad or m) at which the
    /// joint is held fixed (a gripper finger, or a joint of the chain to remove). With
    /// ``lock_others``, every other movable joint off the root→tool chain is held at 0.
    /// Raises ``UrdfError`` (unreadable or invalid file, unknown link or joint, a movable
    /// branch that is not locked) or ``ModelError``.
    #[staticmethod]
    #[pyo3(signature = (path, tool = None, gravity = None, lock = None, lock_others = false, root = None))]
    fn from_urdf(
        py: Python<'_>,
        path: PathBuf,
        tool: Option<&str>,
        gravity: Option<&Bound<'_, PyAny>>,
        lock: Option<HashMap<String, f64>>,
        lock_others: bool,
        root: Option<String>,
    ) -> PyResult<Self> {
        let gravity = match gravity {
            Some(g) => gravity_arg(g)?,
            None => Vector3::new(0.0, 0.0, -cga_robotics::model::STANDARD_GRAVITY),
        };
        let mut options = UrdfOptions::default();
        for (joint, q) in lock.unwrap_or_default() {
            options = options.lock(joint, q);
        }
        options.root_link = root;
        let tool = tool.map(str::to_owned);
        let chain = py
            .detach(|| match &tool {
                Some(tool) => import_chain(&path, tool, options, lock_others),
                None => Chain::from_urdf_tree_file(&path, None, &options),
            })
            .map_err(urdf_error)?;
        let model = Model::from_chain(&chain, gravity).map_err(model_error)?;
        Ok(PyModel::new(model, chain))
    }

    /// The model of a description written by ``__reduce__`` (pickling): the chain as JSON
    /// and gravity.
    #[staticmethod]
    fn _from_json(json: &str, gravity: [f64; 3]) -> PyResult<Self> {
        let chain: Chain = serde_json::from_str(json)
            .map_err(|e| PyValueError::new_err(format!("not a cga_robotics model: {e}")))?;
        let model = Model::from_chain(&chain, Vector3::from(gravity)).map_err(model_error)?;
        Ok(PyModel::new(model, chain))
    }

    /// Pickle support: the model is rebuilt from its description (the whole chain or tree,
    /// locked joints resolved) and gravity, so it can be shipped to worker processes.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let json = serde_json::to_string(&self.chain)
            .map_err(|e| PyValueError::new_err(format!("cannot serialise the model: {e}")))?;
        let g = self.model.gravity();
        let ctor = py.get_type::<PyModel>().getattr("_from_json")?;
        (ctor, (json, [g.x, g.y, g.z])).into_pyobject(py).map(|t| t.into_any())
    }

    /// The paper's 5-DOF arm (e2 up; gravity (0, -9.81, 0) m/s² unless given).
    #[staticmethod]
    #[pyo3(signature = (gravity = None))]
    fn paper_arm(gravity: Option<&Bound<'_, PyAny>>) -> PyResult<Self> {
        let mut model = Model::paper_arm();
        if let Some(g) = gravity {
            model.set_gravity(gravity_arg(g)?);
        }
        Ok(PyModel::new(model, Chain::paper_arm()))
    }

    /// The number of joints (degrees of freedom).
    #[getter]
    fn nq(&self) -> usize {
        self.model.nq()
    }

    /// The robot's name.
    #[getter]
    fn name(&self) -> &str {
        self.model.name()
    }

    /// The names of the coordinates, the order of ``q``: every movable joint that follows no
    /// other (a mimic joint is not one), depth-first from the root.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.model
            .coordinate_names()
            .into_iter()
            .map(str::to_owned)
            .collect()
    }

    /// The tool link's name.
    #[getter]
    fn tool_name(&self) -> &str {
        self.model.tool_name()
    }

    /// Gravity (m/s², world frame), shape (3,).
    #[getter]
    fn gravity_vector<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.model.gravity().as_slice())
    }

    /// The position limits, shape (nq, 2): rows (lower, upper), ±inf where unlimited.
    #[getter]
    fn position_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let rows: Vec<Vec<f64>> = self
            .model
            .position_limits()
            .iter()
            .map(|&(lo, hi)| vec![lo, hi])
            .collect();
        PyArray2::from_vec2(py, &rows).expect("rows of two")
    }

    /// The tool frame in the world: a (4, 4) homogeneous transform, or (N, 4, 4).
    fn tool_pose<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        self.evaluate(py, &[(q, "q")], &[4, 4], &k_tool_pose)
    }

    /// The geometric Jacobian of the tool frame, (6, nq) or (N, 6, nq): rows 0-2 the tool
    /// point's linear velocity, rows 3-5 the angular velocity, world axes (Pinocchio's
    /// LOCAL_WORLD_ALIGNED).
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.model.nq();
        self.evaluate(py, &[(q, "q")], &[6, n], &k_jacobian)
    }

    /// The joint-space mass matrix M(q), (nq, nq) or (N, nq, nq), symmetric.
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.model.nq();
        self.evaluate(py, &[(q, "q")], &[n, n], &k_mass_matrix)
    }

    /// The Coriolis matrix C(q, qd), (nq, nq) or (N, nq, nq): the Christoffel-symbol form, for
    /// which dM/dt - 2C is skew-symmetric.
    fn coriolis_matrix<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.model.nq();
        self.evaluate(py, &[(q, "q"), (qd, "qd")], &[n, n], &k_coriolis)
    }

    /// The generalised gravity g(q): the joint torques (forces) that hold the arm at q, (nq,)
    /// or (N, nq).
    fn gravity<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.model.nq();
        self.evaluate(py, &[(q, "q")], &[n], &k_gravity)
    }

    /// Inverse dynamics tau = M(q) qdd + C(q, qd) qd + g(q) (recursive Newton-Euler), (nq,)
    /// or (N, nq).
    ///
    /// ``f_ext``: ``{"link": [fx, fy, fz, tx, ty, tz]}``, the wrench the environment applies
    /// to each named link, in that link's frame (the torque about its origin; Pinocchio's
    /// sign): ``tau = M qdd + h - sum J_i^T f_i``.
    #[pyo3(signature = (q, qd, qdd, f_ext = None))]
    fn rnea<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        qdd: &Bound<'py, PyAny>,
        f_ext: Option<HashMap<String, [f64; 6]>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.model.nq();
        let args = [(q, "q"), (qd, "qd"), (qdd, "qdd")];
        let Some(f_ext) = f_ext else {
            return self.evaluate(py, &args, &[n], &k_rnea);
        };
        let f = self.body_wrenches(&f_ext)?;
        let kernel = move |m: &Model, d: &mut Data, x: [&[f64]; 3], out: &mut [f64]| {
            out.copy_from_slice(rnea_with_external(m, d, x[0], x[1], x[2], &f).as_slice());
            Ok(())
        };
        self.evaluate(py, &args, &[n], &kernel)
    }

    /// Forward dynamics by the articulated-body algorithm, (nv,) or (N, nv); ``f_ext`` as for
    /// ``rnea``. Raises ``DynamicsError`` if the mass matrix is singular.
    #[pyo3(signature = (q, v, tau, f_ext = None))]
    fn aba<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
        f_ext: Option<HashMap<String, [f64; 6]>>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.model.nq();
        let args = [(q, "q"), (v, "v"), (tau, "tau")];
        let f = match f_ext {
            Some(f) => Some(self.body_wrenches(&f)?),
            None => None,
        };
        let kernel = move |m: &Model, d: &mut Data, x: [&[f64]; 3], out: &mut [f64]| {
            let qdd = match &f {
                None => aba(m, d, x[0], x[1], x[2]),
                Some(f) => aba_with_external(m, d, x[0], x[1], x[2], f),
            }
            .map_err(ItemError::Dynamics)?;
            out.copy_from_slice(qdd.as_slice());
            Ok(())
        };
        self.evaluate(py, &args, &[n], &kernel)
    }

    /// The nonlinear effects ``h(q, v) = C(q, v) v + g(q)``, (nv,) or (N, nv).
    fn nonlinear_effects<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        v: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.model.nq();
        let kernel = |m: &Model, d: &mut Data, x: [&[f64]; 3], out: &mut [f64]| {
            placements(m, d, x[0]);
            let mut h = DVector::zeros(m.nq());
            nonlinear_effects_from_kinematics(m, d, x[1], &mut h);
            out.copy_from_slice(h.as_slice());
            Ok(())
        };
        self.evaluate(py, &[(q, "q"), (v, "v")], &[n], &kernel)
    }

    /// The pose of the frame ``name`` (a URDF link or joint) in the world, (4, 4) or
    /// (N, 4, 4).
    fn frame_pose<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        name: &str,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let frame = self.frame_index(name)?;
        let kernel = move |m: &Model, d: &mut Data, x: [&[f64]; 3], out: &mut [f64]| {
            placements(m, d, x[0]);
            write_pose(&frame_placement(m, d, frame), out);
            Ok(())
        };
        self.evaluate(py, &[(q, "q")], &[4, 4], &kernel)
    }

    /// The Jacobian of the frame ``name``, (6, nv) or (N, 6, nv), rows [linear; angular], in
    /// ``reference``: ``"world"``, ``"local"`` or ``"local_world_aligned"`` (Pinocchio's).
    #[pyo3(signature = (q, name, reference = "local_world_aligned"))]
    fn frame_jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        name: &str,
        reference: &str,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let frame = self.frame_index(name)?;
        let reference: ReferenceFrame = reference.parse().map_err(PyValueError::new_err)?;
        let n = self.model.nq();
        let kernel = move |m: &Model, d: &mut Data, x: [&[f64]; 3], out: &mut [f64]| {
            placements(m, d, x[0]);
            let mut j = DMatrix::zeros(6, m.njoints());
            frame_jacobian(m, d, frame, reference, &mut j);
            write_reduced(m, &j, out);
            Ok(())
        };
        self.evaluate(py, &[(q, "q")], &[6, n], &kernel)
    }

    /// The centre of mass of the moving bodies (m, world), (3,) or (N, 3).
    fn center_of_mass<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let kernel = |m: &Model, d: &mut Data, x: [&[f64]; 3], out: &mut [f64]| {
            placements(m, d, x[0]);
            out.copy_from_slice(center_of_mass(m, d).as_slice());
            Ok(())
        };
        self.evaluate(py, &[(q, "q")], &[3], &kernel)
    }

    /// The Jacobian of the centre of mass (world axes), (3, nv) or (N, 3, nv).
    fn com_jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.model.nq();
        let kernel = |m: &Model, d: &mut Data, x: [&[f64]; 3], out: &mut [f64]| {
            placements(m, d, x[0]);
            let mut j = DMatrix::zeros(3, m.njoints());
            com_jacobian(m, d, &mut j);
            write_reduced(m, &j, out);
            Ok(())
        };
        self.evaluate(py, &[(q, "q")], &[3, n], &kernel)
    }

    /// The size of the velocity vector (= ``nq`` on a fixed base).
    #[getter]
    fn nv(&self) -> usize {
        self.model.nq()
    }

    /// The names of the frames, in order: every URDF link and joint.
    #[getter]
    fn frame_names(&self) -> Vec<String> {
        self.model.frames().iter().map(|f| f.name.clone()).collect()
    }

    /// Forward dynamics qdd = M(q)^-1 (tau - C(q, qd) qd - g(q)), (nq,) or (N, nq). Raises
    /// ``DynamicsError`` if the mass matrix is singular.
    fn forward_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        tau: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let n = self.model.nq();
        self.evaluate(
            py,
            &[(q, "q"), (qd, "qd"), (tau, "tau")],
            &[n],
            &k_forward_dynamics,
        )
    }

    /// Joint positions that put the tool at ``pose`` ((4, 4), or (N, 4, 4)), from the start
    /// ``q0`` ((nq,), or (N, nq); one (nq,) start serves a whole stack).
    ///
    /// The target is the paper's pose: the tool point (the translation) and the tool z axis
    /// (the third column, normalised); the rotation about the z axis is free. Damped least
    /// squares within the joint limits (unless ``respect_limits=False``). Raises ``IkError``
    /// when it does not converge (for a stack: the first state that does not).
    #[pyo3(signature = (pose, q0, *, max_iterations = 200, position_tolerance = 1e-10, direction_tolerance = 1e-10, respect_limits = true))]
    #[allow(clippy::too_many_arguments)]
    fn inverse_kinematics<'py>(
        &self,
        py: Python<'py>,
        pose: &Bound<'py, PyAny>,
        q0: &Bound<'py, PyAny>,
        max_iterations: usize,
        position_tolerance: f64,
        direction_tolerance: f64,
        respect_limits: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        for (name, v) in [
            ("position_tolerance", position_tolerance),
            ("direction_tolerance", direction_tolerance),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(PyValueError::new_err(format!(
                    "{name}: must be a positive finite number, got {v}"
                )));
            }
        }
        let config = IkConfig {
            max_iterations,
            position_tolerance,
            direction_tolerance,
            respect_limits,
            ..IkConfig::default()
        };
        let nq = self.model.nq();
        let pose = Input::new(pose, "pose")?;
        let q0 = Input::new(q0, "q0")?;
        let batch = leading_batch(&pose, &[4, 4])?;
        let broadcast = q0.shape() == [nq];
        if !broadcast {
            check_batch(&q0, &[nq], batch, "pose")?;
        }
        let (poses, starts) = (pose.values(), q0.values());
        check_finite("pose", &poses, batch, 16)?;
        let q0_batch = if broadcast { Batch::Single } else { batch };
        check_finite("q0", &starts, q0_batch, nq)?;
        let out = new_output(py, &batch.shape(&[nq]));
        // SAFETY: `out` was just made and is not shared yet.
        let out_values = unsafe { output_slice(&out) };
        let model = &self.model;
        let start_of = |i: usize| -> &[f64] {
            if broadcast {
                &starts
            } else {
                &starts[i * nq..(i + 1) * nq]
            }
        };
        let solve = |solver: &mut IkSolver<'_>, i: usize, out: &mut [f64]| {
            let target = ik_target(&poses[i * 16..(i + 1) * 16])?;
            let sol = solver.solve(&target, start_of(i)).map_err(ItemError::Ik)?;
            out.copy_from_slice(&sol.q);
            Ok::<(), ItemError>(())
        };
        match batch {
            Batch::Single => {
                let mut solver = IkSolver::new(model, config);
                solve(&mut solver, 0, out_values).map_err(|e| e.into_pyerr(py, None))?;
            }
            Batch::Stacked(_) => {
                let failed = py.detach(|| {
                    out_values
                        .par_chunks_mut(nq)
                        .enumerate()
                        .map_init(
                            || IkSolver::new(model, config),
                            |solver, (i, out)| solve(solver, i, out).err().map(|e| (i, e)),
                        )
                        .flatten()
                        .min_by_key(|(i, _)| *i)
                });
                if let Some((i, e)) = failed {
                    return Err(e.into_pyerr(py, Some(i)));
                }
            }
        }
        Ok(out)
    }

    /// Benchmark helper (not API): the mean seconds per call of the Rust computation behind
    /// ``method`` on one state, without Python (so bench.py can split a call's time into the
    /// computation and the binding's overhead).
    #[pyo3(signature = (method, q, qd = None, x = None, repeat = 10000))]
    fn _time_core(
        &self,
        method: &str,
        q: &Bound<'_, PyAny>,
        qd: Option<&Bound<'_, PyAny>>,
        x: Option<&Bound<'_, PyAny>>,
        repeat: usize,
    ) -> PyResult<f64> {
        let (kernel, arity) = Self::kernel_by_name(method)?;
        let nq = self.model.nq();
        let mut inputs = vec![Input::new(q, "q")?];
        for (obj, name) in [(qd, "qd"), (x, "x")].into_iter().take(arity - 1) {
            let obj = obj
                .ok_or_else(|| PyValueError::new_err(format!("{method}: `{name}` is required")))?;
            inputs.push(Input::new(obj, name)?);
        }
        for i in &inputs {
            if i.shape() != [nq] {
                return Err(PyValueError::new_err(format!(
                    "{}: expected shape ({nq},), got {}",
                    i.name(),
                    shape_str(i.shape())
                )));
            }
        }
        let values: Vec<_> = inputs.iter().map(|i| i.values()).collect();
        let mut xs: [&[f64]; 3] = [&[], &[], &[]];
        for (slot, v) in xs.iter_mut().zip(&values) {
            *slot = v;
        }
        let out_len = match method {
            "tool_pose" => 16,
            "jacobian" => 6 * nq,
            "mass_matrix" | "coriolis_matrix" => nq * nq,
            _ => nq,
        };
        let mut out = vec![0.0; out_len];
        let mut data = Data::new(&self.model);
        let start = std::time::Instant::now();
        for _ in 0..repeat.max(1) {
            kernel(&self.model, &mut data, xs, std::hint::black_box(&mut out))
                .map_err(|_| ModelError::new_err("the computation failed"))?;
        }
        Ok(start.elapsed().as_secs_f64() / repeat.max(1) as f64)
    }

    fn __repr__(&self) -> String {
        format!(
            "Model(name={:?}, nq={}, tool={:?})",
            self.model.name(),
            self.model.nq(),
            self.model.tool_name()
        )
    }
}
