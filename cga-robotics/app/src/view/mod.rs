//! `view.html`: one self-contained page showing a run in 3-D in the browser.
//!
//! The page holds everything it needs and fetches nothing: the vendored three.js
//! (`assets/three/`, MIT, inlined), the page's own script and style, and the run's samples as
//! JSON. It opens from `file://` and shows the robot's links as capsules between the joint
//! origins, the joint axes, the tool frame and the tool's z line (the line the controller
//! tracks), the reference trajectory and the tool's path; play/pause, a timeline, the playback
//! speed, orbit (left drag), pan (right or shift drag), zoom (wheel) and a view reset; and
//! under the view the tracking-error and torque plots with a cursor at the timeline's time.
//! `view.html?t=5` (or `#t=5`) opens paused at `t = 5 s`.
//!
//! The poses are computed here, with the library's forward kinematics of each shown sample
//! ([`ViewData::from_record`], [`ViewData::from_states`]); the page only draws them. Frames
//! are thinned to at most [`MAX_FRAMES`] at no more than 100 per second, the plots to at most
//! [`MAX_PLOT_POINTS`] points, so a 10 s run at 1 kHz gives a page of about 1.2 MB.

use cga_robotics::chain::JointKind;
use cga_robotics::forward_kinematics::forward_kinematics_full;
use cga_robotics::model::Model;
use cga_robotics::record::RunRecord;
use std::fmt::Write as _;
use std::path::Path;

mod json;

use json::JsonOut;

/// The three.js build inlined into the page (npm `three` 0.170.0, `build/three.module.min.js`).
static THREE_JS: &str = include_str!("../../assets/three/three.module.min.js");
/// The page's shell: style, layout, and the markers the data and scripts replace.
static PAGE_HTML: &str = include_str!("page.html");
/// The page's script: the scene, the playback and the plots.
static VIEW_JS: &str = include_str!("view.js");

/// The most frames a page holds (longer runs are thinned further).
pub const MAX_FRAMES: usize = 4000;
/// The most points of each plot series.
pub const MAX_PLOT_POINTS: usize = 4000;
/// The highest frame rate kept (frames per second of simulated time).
pub const MAX_FRAME_RATE: f64 = 100.0;
/// The colour the tool point is drawn in, unlit, on top of everything (the browser test
/// looks for it at the tool's projected pixel).
pub const TOOL_COLOUR: [u8; 3] = [255, 0, 255];

/// Why a view could not be made or written.
#[derive(Debug, thiserror::Error)]
pub enum ViewError {
    /// There is nothing to show.
    #[error("the view has no samples to show")]
    Empty,
    /// A joint vector has the wrong length for the model.
    #[error("sample {index}: {len} joint positions, the model `{model}` has {nq} coordinates")]
    Length {
        /// The sample.
        index: usize,
        /// Its length.
        len: usize,
        /// The model's coordinates.
        nq: usize,
        /// The model's name.
        model: String,
    },
    /// The vendored three.js does not end in the one `export{…}` clause the page rewrites.
    #[error("the vendored assets/three/three.module.min.js is not a single ES module: {0}")]
    Three(String),
    /// The page template (`src/view/page.html`) has a marker without a value.
    #[error("the view's page template: {0}")]
    Template(String),
    /// The file could not be written.
    #[error("cannot write `{}`: {source}", path.display())]
    Io {
        /// The file.
        path: std::path::PathBuf,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
}

/// The time-series under the view: the tracking errors and the torques.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Plots {
    /// Time (s) of each point.
    pub t: Vec<f64>,
    /// Position error (cm).
    pub e_pos: Vec<f64>,
    /// Orientation error (degrees).
    pub e_ang: Vec<f64>,
    /// Torques (N·m), one series per coordinate.
    pub tau: Vec<Vec<f64>>,
}

/// Everything the page draws, in metres in the model's world frame.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ViewData {
    /// The page's title.
    pub title: String,
    /// The robot's name.
    pub robot: String,
    /// The chain joints' names, base to tool.
    pub joint_names: Vec<String>,
    /// Whether each chain joint is prismatic.
    pub prismatic: Vec<bool>,
    /// The coordinates' names (the plots' torque series).
    pub coordinate_names: Vec<String>,
    /// Per joint: the joint it is mounted on (its index), −1 on the base: the tree.
    pub parents: Vec<f64>,
    /// The joint whose body carries the tool.
    pub tool_body: f64,
    /// The world's up direction (against gravity; `z` without gravity).
    pub up: [f64; 3],
    /// The time (s) of each frame (the state index for a list of states).
    pub t: Vec<f64>,
    /// Per frame, the chain joints' origins (`joints × 3` values).
    pub joints: Vec<f64>,
    /// Per frame, the chain joints' unit axis directions (`joints × 3`).
    pub axes: Vec<f64>,
    /// Per frame, the tool point.
    pub tool: Vec<f64>,
    /// Per frame, the tool frame's rotation as a quaternion `(x, y, z, w)`.
    pub tool_rotation: Vec<f64>,
    /// Per frame, the reference tool point (empty without a reference).
    pub reference: Vec<f64>,
    /// Per frame, the reference z-axis direction (empty without a reference).
    pub reference_dir: Vec<f64>,
    /// The plots, when the frames are a run in time.
    pub plots: Option<Plots>,
    /// Why the run stopped early, if it did.
    pub stopped: Option<String>,
}

/// The indices `0, s, 2s, …` (and the last one) thinning `len` items to at most `max`, with
/// the stride at least `min_stride`.
fn thin(len: usize, max: usize, min_stride: usize) -> Vec<usize> {
    if len == 0 {
        return Vec::new();
    }
    let stride = len.div_ceil(max.max(1)).max(min_stride).max(1);
    let mut idx: Vec<usize> = (0..len).step_by(stride).collect();
    if idx.last() != Some(&(len - 1)) {
        idx.push(len - 1);
    }
    if idx.len() > max.max(2) {
        idx.truncate(max.max(2) - 1);
        idx.push(len - 1);
    }
    idx
}

impl ViewData {
    /// An empty view of `model` (no frames yet).
    fn of_model(model: &Model, title: &str) -> ViewData {
        let g = model.gravity();
        let up = if g.norm() > 0.0 && g.iter().all(|x| x.is_finite()) {
            let u = -g / g.norm();
            [u.x, u.y, u.z]
        } else {
            [0.0, 0.0, 1.0]
        };
        ViewData {
            title: title.to_string(),
            robot: model.name().to_string(),
            joint_names: model.joint_names().to_vec(),
            prismatic: model
                .joint_kinds()
                .iter()
                .map(|k| *k == JointKind::Prismatic)
                .collect(),
            coordinate_names: model
                .coordinate_names()
                .into_iter()
                .map(str::to_string)
                .collect(),
            parents: model
                .parents()
                .iter()
                .map(|p| p.map_or(-1.0, |p| p as f64))
                .collect(),
            tool_body: model.tool_body() as f64,
            up,
            ..ViewData::default()
        }
    }

    /// Appends the pose of `q` at time `t` (forward kinematics of `model`).
    fn push_pose(
        &mut self,
        model: &Model,
        data: &mut cga_robotics::model::Data,
        index: usize,
        t: f64,
        q: &[f64],
    ) -> Result<(), ViewError> {
        if q.len() != model.nq() {
            return Err(ViewError::Length {
                index,
                len: q.len(),
                nq: model.nq(),
                model: model.name().to_string(),
            });
        }
        forward_kinematics_full(model, data, q);
        self.t.push(t);
        for j in 0..model.njoints() {
            let origin = data.link_isometry(model, j).translation.vector;
            self.joints
                .extend_from_slice(&[origin.x, origin.y, origin.z]);
            let line = data.axes()[j];
            // a prismatic joint's axis `n ∧ e∞` has no direction part: its moment is `n`
            let mut d = line.direction();
            if d.norm() < 1e-12 {
                d = line.moment();
            }
            let d = if d.norm() > 0.0 { d / d.norm() } else { d };
            self.axes.extend_from_slice(&[d.x, d.y, d.z]);
        }
        let tool = data.tool_isometry();
        let p = tool.translation.vector;
        self.tool.extend_from_slice(&[p.x, p.y, p.z]);
        let r = tool.rotation.coords; // (i, j, k, w)
        self.tool_rotation.extend_from_slice(&[r.x, r.y, r.z, r.w]);
        Ok(())
    }

    /// The view of a finished run: its samples thinned to at most [`MAX_FRAME_RATE`] frames
    /// per second and [`MAX_FRAMES`] frames, each posed by `model`'s forward kinematics, with
    /// the reference, and the error and torque plots.
    pub fn from_record(
        model: &Model,
        record: &RunRecord,
        title: &str,
    ) -> Result<ViewData, ViewError> {
        if record.t.is_empty() {
            return Err(ViewError::Empty);
        }
        let mut view = ViewData::of_model(model, title);
        let mut data = model.data();
        let dt = if record.t.len() > 1 {
            (record.t[record.t.len() - 1] - record.t[0]) / (record.t.len() - 1) as f64
        } else {
            0.0
        };
        let min_stride = if dt > 0.0 {
            (1.0 / (MAX_FRAME_RATE * dt)).round().max(1.0) as usize
        } else {
            1
        };
        for k in thin(record.t.len(), MAX_FRAMES, min_stride) {
            view.push_pose(model, &mut data, k, record.t[k], &record.q[k])?;
            let (r, d) = (record.pos_ref[k], record.dir_ref[k]);
            // the record's positions are in cm
            view.reference
                .extend_from_slice(&[r[0] / 100.0, r[1] / 100.0, r[2] / 100.0]);
            view.reference_dir.extend_from_slice(&d);
        }
        let idx = thin(record.t.len(), MAX_PLOT_POINTS, 1);
        view.plots = Some(Plots {
            t: idx.iter().map(|&k| record.t[k]).collect(),
            e_pos: idx.iter().map(|&k| record.e_pos[k]).collect(),
            e_ang: idx.iter().map(|&k| record.e_ang[k]).collect(),
            tau: (0..record.joints)
                .map(|j| idx.iter().map(|&k| record.tau[k][j]).collect())
                .collect(),
        });
        view.stopped = record.stopped.clone();
        Ok(view)
    }

    /// The view of a list of joint states (`eval`'s states file): one frame per state (at
    /// most [`MAX_FRAMES`], thinned evenly), the timeline running over the state index; no
    /// reference and no plots.
    pub fn from_states<'a>(
        model: &Model,
        states: impl ExactSizeIterator<Item = &'a [f64]>,
        title: &str,
    ) -> Result<ViewData, ViewError> {
        let n = states.len();
        if n == 0 {
            return Err(ViewError::Empty);
        }
        let keep = thin(n, MAX_FRAMES, 1);
        let mut view = ViewData::of_model(model, title);
        let mut data = model.data();
        let mut next = keep.iter().peekable();
        for (i, q) in states.enumerate() {
            if next.peek() == Some(&&i) {
                next.next();
                view.push_pose(model, &mut data, i, i as f64, q)?;
            }
        }
        Ok(view)
    }

    /// The number of frames.
    pub fn frames(&self) -> usize {
        self.t.len()
    }

    /// The run as the page's JSON (`<` escaped, so it can stand inside a `<script>`).
    pub fn to_json(&self) -> String {
        let mut o = JsonOut::default();
        o.open();
        o.key("title").string(&self.title);
        o.key("robot").string(&self.robot);
        o.key("joint_names").strings(&self.joint_names);
        o.key("prismatic").bools(&self.prismatic);
        o.key("coordinate_names").strings(&self.coordinate_names);
        o.key("parents").numbers(&self.parents, 0);
        o.key("tool_body").numbers(&[self.tool_body], 0);
        o.key("up").numbers(&self.up, 6);
        o.key("tool_colour").string(&format!(
            "#{:02x}{:02x}{:02x}",
            TOOL_COLOUR[0], TOOL_COLOUR[1], TOOL_COLOUR[2]
        ));
        o.key("t").numbers(&self.t, 6);
        o.key("joints").numbers(&self.joints, 5);
        o.key("axes").numbers(&self.axes, 4);
        o.key("tool").numbers(&self.tool, 5);
        o.key("tool_rotation").numbers(&self.tool_rotation, 5);
        o.key("reference").numbers(&self.reference, 5);
        o.key("reference_dir").numbers(&self.reference_dir, 4);
        o.key("plots");
        match &self.plots {
            None => o.null(),
            Some(p) => {
                o.open();
                o.key("t").numbers(&p.t, 6);
                o.key("e_pos").significant(&p.e_pos);
                o.key("e_ang").significant(&p.e_ang);
                o.key("tau");
                o.open_list();
                for s in &p.tau {
                    o.item().significant(s);
                }
                o.close_list();
                o.close();
            }
        }
        o.key("stopped");
        match &self.stopped {
            None => o.null(),
            Some(s) => o.string(s),
        }
        o.close();
        o.finish()
    }

    /// The whole page.
    pub fn to_html(&self) -> Result<String, ViewError> {
        let three = three_as_function_body(THREE_JS)?;
        let mut title = String::new();
        for c in self.title.chars() {
            match c {
                '<' => title.push_str("&lt;"),
                '>' => title.push_str("&gt;"),
                '&' => title.push_str("&amp;"),
                '"' => title.push_str("&quot;"),
                c => title.push(c),
            }
        }
        fill(
            PAGE_HTML,
            &[
                ("@@TITLE@@", &title),
                ("@@THREE_JS@@", &three),
                ("@@VIEW_JS@@", VIEW_JS),
                ("@@DATA@@", &self.to_json()),
            ],
        )
    }

    /// Writes the page to `path` whole (a temporary file renamed into place).
    pub fn write(&self, path: &Path) -> Result<(), ViewError> {
        let html = self.to_html()?;
        let err = |source| ViewError::Io {
            path: path.to_path_buf(),
            source,
        };
        crate::write_atomically(
            path,
            |tmp| std::fs::write(tmp, html.as_bytes()).map_err(err),
            err,
        )
    }
}

/// `template` with every `@@NAME@@` marker replaced by its value, in one pass (a value's own
/// text is never searched for markers); a marker without a value is an error.
fn fill(template: &str, values: &[(&str, &str)]) -> Result<String, ViewError> {
    let mut out =
        String::with_capacity(values.iter().map(|(_, v)| v.len()).sum::<usize>() + template.len());
    let mut rest = template;
    while let Some(at) = rest.find("@@") {
        out.push_str(&rest[..at]);
        let after = &rest[at + 2..];
        let end = after
            .find("@@")
            .ok_or_else(|| ViewError::Template("an unclosed marker".into()))?;
        let marker = &rest[at..at + 2 + end + 2];
        let value = values
            .iter()
            .find(|(m, _)| *m == marker)
            .ok_or_else(|| ViewError::Template(format!("the marker {marker} has no value")))?;
        out.push_str(value.1);
        rest = &after[end + 2..];
    }
    out.push_str(rest);
    Ok(out)
}

/// The ES module `src` as the body of a function returning its exports: its one final
/// `export{a as B,…};` clause becomes `return {B:a,…};`, so the page can hold three.js and
/// its own script in one inline module without an import (none works from `file://`).
pub fn three_as_function_body(src: &str) -> Result<String, ViewError> {
    let at = src
        .rfind("export{")
        .ok_or_else(|| ViewError::Three("no `export{` clause".into()))?;
    if src.matches("export{").count() != 1 {
        return Err(ViewError::Three("more than one `export{` clause".into()));
    }
    let tail = &src[at + "export{".len()..];
    let end = tail
        .find('}')
        .ok_or_else(|| ViewError::Three("the `export{` clause is not closed".into()))?;
    if !tail[end + 1..]
        .trim()
        .trim_start_matches(';')
        .trim()
        .is_empty()
    {
        return Err(ViewError::Three("code after the `export{…}` clause".into()));
    }
    let mut out = String::with_capacity(src.len() + 16);
    out.push_str(&src[..at]);
    out.push_str("return {");
    for (i, item) in tail[..end].split(',').enumerate() {
        let item = item.trim();
        let (local, exported) = match item.split_once(" as ") {
            Some((l, e)) => (l.trim(), e.trim()),
            None => (item, item),
        };
        let ident = |s: &str| {
            !s.is_empty()
                && s.chars()
                    .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '$')
        };
        if !ident(local) || !ident(exported) {
            return Err(ViewError::Three(format!("unexpected export item `{item}`")));
        }
        if i > 0 {
            out.push(',');
        }
        let _ = write!(out, "{exported}:{local}");
    }
    out.push_str("};");
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thinning_keeps_the_ends_and_the_bound() {
        assert_eq!(thin(0, 10, 1), Vec::<usize>::new());
        assert_eq!(thin(1, 10, 1), vec![0]);
        assert_eq!(thin(5, 10, 1), vec![0, 1, 2, 3, 4]);
        assert_eq!(thin(10001, 4000, 10).len(), 1001);
        let t = thin(10001, 4000, 1);
        assert!(t.len() <= 4000, "{}", t.len());
        assert_eq!((t[0], *t.last().unwrap()), (0, 10000));
        assert!(t.windows(2).all(|w| w[0] < w[1]));
        let t = thin(7, 3, 1);
        assert!(
            t.len() <= 3 && t[0] == 0 && *t.last().unwrap() == 6,
            "{t:?}"
        );
    }

    #[test]
    fn the_module_becomes_a_function_body_returning_its_exports() {
        let body = three_as_function_body("const a=1,b=2;function c(){}export{a as A,b,c as Cc};")
            .unwrap();
        assert_eq!(body, "const a=1,b=2;function c(){}return {A:a,b:b,Cc:c};");
        assert!(three_as_function_body("const a=1;").is_err());
        assert!(three_as_function_body("export{a};export{b};").is_err());
        assert!(three_as_function_body("export{a};foo()").is_err());
        assert!(three_as_function_body("export{a-b};").is_err());
    }

    #[test]
    fn markers_are_filled_once_and_values_are_not_searched() {
        let page = fill(
            "<t>@@A@@</t><b>@@B@@</b>",
            &[("@@A@@", "@@B@@"), ("@@B@@", "x")],
        )
        .unwrap();
        assert_eq!(page, "<t>@@B@@</t><b>x</b>");
        assert!(fill("@@C@@", &[("@@A@@", "")]).is_err());
        assert!(fill("@@A", &[("@@A@@", "")]).is_err());
    }

    #[test]
    fn the_vendored_three_js_exports_what_the_page_uses() {
        let body = three_as_function_body(THREE_JS).unwrap();
        let exports = &body[body.rfind("return {").unwrap()..];
        for name in [
            "Scene",
            "PerspectiveCamera",
            "WebGLRenderer",
            "Mesh",
            "CylinderGeometry",
            "SphereGeometry",
            "MeshStandardMaterial",
            "MeshBasicMaterial",
            "LineBasicMaterial",
            "BufferGeometry",
            "Float32BufferAttribute",
            "Line",
            "ArrowHelper",
            "GridHelper",
            "Vector3",
            "Quaternion",
            "Color",
            "HemisphereLight",
            "DirectionalLight",
            "Spherical",
            "Group",
        ] {
            assert!(
                exports.contains(&format!("{name}:")),
                "three.js exports no {name}"
            );
        }
        // the page's own script uses only what it names through `THREE.`
        for used in VIEW_JS.split("THREE.").skip(1) {
            let name: String = used
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric())
                .collect();
            assert!(
                exports.contains(&format!("{name}:")),
                "three.js exports no {name}"
            );
        }
    }
}
