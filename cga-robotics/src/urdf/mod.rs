//! URDF import and export for [`Chain`].
//!
//! # Import
//!
//! [`Chain::from_urdf_file`] and [`Chain::from_urdf_str`] read the serial chain from the root
//! link to a named tool link and express it in the world frame (the root link's frame) at
//! `q = 0`, following URDF semantics:
//!
//! * a joint's `<origin>` places the joint frame (= the child link frame) in the parent link
//!   frame: translation `xyz`, rotation `R = Rz(yaw) Ry(pitch) Rx(roll)` from `rpy`;
//! * the joint `<axis>` is given in the joint frame; it is normalised (with a scaled norm, so
//!   `0 1e300 0` is `+y`; a zero axis is an error);
//! * `revolute` and `continuous` joints become [`JointKind::Revolute`] (a continuous joint has
//!   no limits), `prismatic` joints [`JointKind::Prismatic`]; `fixed` joints are merged;
//!   `floating`, `planar` (and `spherical`) joints are unsupported;
//! * an `<inertial>` gives the mass, the centre of mass and the inertia tensor in a frame
//!   rotated by its `rpy`: the tensor becomes `R I Rᵀ` in world axes. A positive
//!   semi-definite tensor is accepted (a point mass has a zero one); a negative mass, moments
//!   that violate the triangle inequality, or non-finite numbers are errors;
//! * a `<mimic joint="a" multiplier="m" offset="c"/>` on a chain joint makes it follow joint
//!   `a` of the chain: `q = m q_a + c` ([`crate::chain::Mimic`]); the model's coordinates are
//!   then the independent joints (see [`crate::model`]). A mimic whose joint is missing, off
//!   the chain, locked or itself a mimic is an error.
//!
//! Every link attached to the child link of a movable chain joint by fixed joints — further
//! links of the chain up to the next movable joint, and links hanging off the chain such as a
//! hand or a sensor — is merged into that joint's [`Body`] (total mass, combined centre of
//! mass, combined inertia about it by the parallel-axis theorem). A movable joint hanging off
//! a moving body (a branch, e.g. a gripper finger) would change the dynamics and is an error,
//! unless it is listed in [`UrdfOptions::locked_joints`] or [`UrdfOptions::lock_others`] is
//! set: a locked joint is treated as fixed at the given position (0 under `lock_others`,
//! Pinocchio's `buildReducedModel` convention with the neutral configuration) and its subtree
//! is merged. A joint on the chain may be locked too (the chain then loses that degree of
//! freedom). The root link and the links fixed to it form [`Chain::base`], which moves
//! nothing and is kept only for information; subtrees hanging off the base by movable (or
//! unsupported) joints cannot affect the chain and are ignored. Links outside the root link's
//! subtree, or in other trees of the file, are ignored too.
//!
//! A `<limit>` element on a revolute or prismatic joint is kept as [`JointLimits`](crate::chain::JointLimits); one that is
//! absent or all zero is read as no limits.
//!
//! The XML is read with `roxmltree`, and only the elements the model uses (`robot`, `link`,
//! `inertial`, `joint`, `origin`, `axis`, `limit`, `mimic`): nothing in `<visual>`,
//! `<collision>`, `<material>` or any other element can refuse a file. Every number the model
//! uses is parsed strictly (the exact count, each token a finite number), and every parse
//! error names the element, the attribute and the line; xacro syntax gets the advice to
//! expand the file first.
//!
//! Import never panics: every problem in the input is an [`UrdfError`], and the chain is
//! checked with [`Chain::validate`] before it is returned.
//!
//! # Export
//!
//! [`Chain::to_urdf_string`] writes a URDF of the chain that the importer reads back to the
//! same chain (to rounding).

mod import;
mod tree;
mod xml;

pub use tree::{link_tree, render_link_tree, LinkTreeEntry};

use crate::chain::{Body, Chain, ChainError, Joint, JointKind};
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use std::collections::{BTreeMap, HashSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The deepest XML element nesting the importer accepts (a URDF needs about 5 levels). Deeper
/// input is rejected as malformed before it is parsed.
pub const MAX_XML_DEPTH: usize = 100;

/// Options for importing a chain from a URDF.
///
/// ```
/// use cga_robotics::urdf::UrdfOptions;
/// let options = UrdfOptions::default().lock("finger_joint", 0.01).root("base_link");
/// assert_eq!(options.locked_joints["finger_joint"], 0.01);
/// assert!(!options.lock_others);
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct UrdfOptions {
    /// Joints treated as fixed at the given position (rad or m): joint name → position.
    /// Lock the movable joints of a branch off the chain (a gripper's fingers), or joints of
    /// the chain itself to remove those degrees of freedom.
    pub locked_joints: BTreeMap<String, f64>,
    /// The link the chain starts from (its frame is the world frame). `None`: the top of the
    /// tool link's tree, the link with no parent.
    pub root_link: Option<String>,
    /// Lock every movable joint off the root→tool chain: at its [`locked_joints`] position
    /// if it has one, else at 0 (Pinocchio's `buildReducedModel` with the neutral
    /// configuration; `cga-arm --lock-others`).
    ///
    /// [`locked_joints`]: UrdfOptions::locked_joints
    pub lock_others: bool,
}

impl UrdfOptions {
    /// Locks `joint` at `position` (builder style).
    #[must_use]
    pub fn lock(mut self, joint: impl Into<String>, position: f64) -> Self {
        self.locked_joints.insert(joint.into(), position);
        self
    }

    /// Starts the chain at `link` (builder style).
    #[must_use]
    pub fn root(mut self, link: impl Into<String>) -> Self {
        self.root_link = Some(link.into());
        self
    }

    /// Sets [`UrdfOptions::lock_others`] (builder style).
    #[must_use]
    pub fn lock_others(mut self, yes: bool) -> Self {
        self.lock_others = yes;
        self
    }
}

/// Why a URDF could not be imported.
#[derive(Debug, thiserror::Error)]
pub enum UrdfError {
    /// The file could not be read.
    #[error("cannot read URDF file `{}`: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The text is not well-formed XML (or is truncated).
    #[error("malformed URDF {input}: {message}")]
    Xml {
        /// Where the XML came from: ``in `file` ``, or "(from a string)".
        input: String,
        /// The line of the problem (the last line for a truncated file).
        line: u32,
        /// What is wrong.
        message: String,
    },
    /// The root element is not `<robot>`.
    #[error("malformed URDF {input}: the root element (line {line}) is <{root}>, not <robot>")]
    NotUrdf {
        /// Where the XML came from.
        input: String,
        /// The root element's line.
        line: u32,
        /// Its name.
        root: String,
    },
    /// An element the model uses is malformed (a missing child element, xacro syntax, …).
    #[error("malformed URDF {input}, line {line}: <{element}>: {problem}")]
    Invalid {
        /// Where the XML came from.
        input: String,
        /// The element's line.
        line: u32,
        /// The element.
        element: String,
        /// What is wrong.
        problem: String,
    },
    /// A required attribute is missing.
    #[error("malformed URDF {input}, line {line}: <{element}> has no `{attribute}` attribute")]
    MissingAttribute {
        /// Where the XML came from.
        input: String,
        /// The element's line.
        line: u32,
        /// The element.
        element: String,
        /// The attribute.
        attribute: String,
    },
    /// An attribute the model uses has a bad value (not exactly the numbers expected, …).
    #[error(
        "malformed URDF {input}, line {line}: attribute `{attribute}` of <{element}> is {problem}"
    )]
    BadAttribute {
        /// Where the XML came from.
        input: String,
        /// The element's line.
        line: u32,
        /// The element.
        element: String,
        /// The attribute.
        attribute: String,
        /// Its value as written, in quotes, and what is wrong with it.
        problem: String,
    },
    /// Two links share a name.
    #[error("two links are named `{0}`")]
    DuplicateLink(String),
    /// Two joints share a name.
    #[error("two joints are named `{0}`")]
    DuplicateJoint(String),
    /// A joint names a parent or child link that is not defined.
    #[error("joint `{joint}` refers to link `{link}`, which is not defined")]
    UnknownLink {
        /// The joint.
        joint: String,
        /// The missing link.
        link: String,
    },
    /// A link is the child of more than one joint.
    #[error("link `{link}` has more than one parent joint: {}", joints.join(", "))]
    MultipleParents {
        /// The link.
        link: String,
        /// Its parent joints.
        joints: Vec<String>,
    },
    /// The links form a cycle (found walking from the tool towards the root); the list ends
    /// with the link where it closes, which is also its first.
    #[error("the links form a cycle: {}", links.join(" -> "))]
    Cycle {
        /// The links on the cycle, the first repeated at the end.
        links: Vec<String>,
    },
    /// The tool link is not in the URDF.
    #[error("tool link `{link}` is not in the URDF ({})", describe_links(known, *total))]
    MissingToolLink {
        /// The requested tool link.
        link: String,
        /// A few of the URDF's link names.
        known: Vec<String>,
        /// How many links the URDF has.
        total: usize,
    },
    /// The requested root link is not in the URDF.
    #[error("root link `{link}` is not in the URDF ({})", describe_links(known, *total))]
    MissingRootLink {
        /// The requested root link.
        link: String,
        /// A few of the URDF's link names.
        known: Vec<String>,
        /// How many links the URDF has.
        total: usize,
    },
    /// The file has more than one link without a parent, and no root was chosen.
    #[error(
        "the URDF has {total} links without a parent ({}): choose the root link",
        links.join(", ")
    )]
    MultipleRoots {
        /// The first of them.
        links: Vec<String>,
        /// How many there are.
        total: usize,
    },
    /// The tool link is not a descendant of the root link.
    #[error("tool link `{tool}` is not below the root link `{root}`")]
    ToolNotBelowRoot {
        /// The tool link.
        tool: String,
        /// The root link.
        root: String,
    },
    /// There is no movable (unlocked) joint between the root and the tool.
    #[error("there is no movable joint between the root link `{root}` and the tool link `{tool}`")]
    NoMovableJoint {
        /// The root link.
        root: String,
        /// The tool link.
        tool: String,
    },
    /// A joint has a type the chain cannot represent.
    #[error(
        "joint `{joint}` has type `{kind}`, which is not supported \
         (only revolute, continuous, prismatic and fixed joints are)"
    )]
    UnsupportedJointType {
        /// The joint.
        joint: String,
        /// Its URDF type.
        kind: String,
    },
    /// A movable joint hangs off a moving body of the chain and is not locked.
    #[error(
        "joint `{joint}` ({kind}) is a movable joint on a branch off the chain (its parent link \
         `{parent_link}` is part of body `{body}`); lock it: `--lock {joint}=POSITION` or \
         `--lock-others` (cga-arm), `lock = {{ {joint} = POSITION }}` or `lock_others = true` \
         (a scenario's robot table), UrdfOptions::lock / lock_others (the library)"
    )]
    MovableBranch {
        /// The joint.
        joint: String,
        /// Its URDF type.
        kind: String,
        /// Its parent link.
        parent_link: String,
        /// The chain body the parent link belongs to.
        body: String,
    },
    /// A joint's axis is zero.
    #[error("joint `{joint}` has a zero axis (line {line})")]
    ZeroAxis {
        /// The joint.
        joint: String,
        /// The line of its `<axis>`.
        line: u32,
    },
    /// A number in the URDF (or a locked position, or a pose composed from finite origins)
    /// is NaN or infinite.
    #[error("{item} is not finite")]
    NonFinite {
        /// What holds it, e.g. ``the origin of joint `joint1` (line 12)``.
        item: String,
    },
    /// A link has a negative mass.
    #[error("link `{link}` (line {line}) has a negative mass ({mass} kg)")]
    NegativeMass {
        /// The link.
        link: String,
        /// The line of its `<inertial>`.
        line: u32,
        /// Its mass.
        mass: f64,
    },
    /// A locked joint is not in the URDF.
    #[error("locked joint `{joint}` is not in the URDF")]
    UnknownLockedJoint {
        /// The joint.
        joint: String,
    },
    /// A `<mimic>` cannot be followed: its joint is missing, off the chain, locked, itself a
    /// mimic, or the joint itself.
    #[error("joint `{joint}` (line {line}) mimics joint `{leader}`, {problem}")]
    BadMimic {
        /// The following joint.
        joint: String,
        /// The line of its `<mimic>`.
        line: u32,
        /// The joint it names.
        leader: String,
        /// What is wrong, e.g. "which is not in the URDF".
        problem: String,
    },
    /// The imported chain does not pass [`Chain::validate`].
    #[error("the imported chain is invalid: {0}")]
    InvalidChain(#[from] ChainError),
}

fn describe_links(known: &[String], total: usize) -> String {
    if total == 0 {
        return "it has no links".to_owned();
    }
    let mut s = format!("its {total} links include: {}", known.join(", "));
    if known.len() < total {
        s.push_str(", …");
    }
    s
}

impl Chain {
    /// Reads the chain from the root link to `tool_link` from a URDF file. See the
    /// [module documentation](crate::urdf) for the rules.
    pub fn from_urdf_file(path: impl AsRef<Path>, tool_link: &str) -> Result<Chain, UrdfError> {
        Self::from_urdf_file_with(path, tool_link, &UrdfOptions::default())
    }

    /// [`Chain::from_urdf_file`] with options (locked joints, root link).
    pub fn from_urdf_file_with(
        path: impl AsRef<Path>,
        tool_link: &str,
        options: &UrdfOptions,
    ) -> Result<Chain, UrdfError> {
        let path = path.as_ref();
        let xml = std::fs::read_to_string(path).map_err(|source| UrdfError::Io {
            path: path.to_owned(),
            source,
        })?;
        let robot = parse(&xml, &format!("in `{}`", path.display()))?;
        import::Importer::new(&robot, options)?.build(tool_link)
    }

    /// Reads the whole tree of a URDF file: every movable joint not locked by `options` a
    /// body (depth-first from the root, children in file order), fixed and locked joints
    /// merged into the body they hang from, every link and joint a named [`crate::chain::Frame`].
    /// The tool is `tool_link` when given, else the last body's link.
    pub fn from_urdf_tree_file(
        path: impl AsRef<Path>,
        tool_link: Option<&str>,
        options: &UrdfOptions,
    ) -> Result<Chain, UrdfError> {
        let path = path.as_ref();
        let xml = std::fs::read_to_string(path).map_err(|source| UrdfError::Io {
            path: path.to_owned(),
            source,
        })?;
        let robot = parse(&xml, &format!("in `{}`", path.display()))?;
        import::Importer::new(&robot, options)?.build_tree(tool_link)
    }

    /// [`Chain::from_urdf_tree_file`] from URDF text.
    pub fn from_urdf_tree_str(
        xml: &str,
        tool_link: Option<&str>,
        options: &UrdfOptions,
    ) -> Result<Chain, UrdfError> {
        let robot = parse(xml, "(from a string)")?;
        import::Importer::new(&robot, options)?.build_tree(tool_link)
    }

    /// Reads the chain from the root link to `tool_link` from URDF text.
    pub fn from_urdf_str(xml: &str, tool_link: &str) -> Result<Chain, UrdfError> {
        Self::from_urdf_str_with(xml, tool_link, &UrdfOptions::default())
    }

    /// [`Chain::from_urdf_str`] with options (locked joints, root link).
    pub fn from_urdf_str_with(
        xml: &str,
        tool_link: &str,
        options: &UrdfOptions,
    ) -> Result<Chain, UrdfError> {
        let robot = parse(xml, "(from a string)")?;
        import::Importer::new(&robot, options)?.build(tool_link)
    }

    /// Writes the chain as a URDF that [`Chain::from_urdf_str`] reads back to the same chain
    /// (to rounding; the tool link is [`ToolFrame::name`](crate::chain::ToolFrame::name)).
    ///
    /// The root link is the base (named after [`Chain::base`], or `base`), each body is a link
    /// whose frame has the orientation of [`Joint::frame`](crate::chain::Joint::frame) and its origin at [`Joint::point`](crate::chain::Joint::point)
    /// (so a revolute joint's axis passes through it), with an inertial in those axes; each
    /// joint carries its origin relative to its parent link, its axis in its own frame and
    /// its limits (a revolute joint without limits is written as `continuous`); the tool is a
    /// link fixed to its body, unless it is named like that body. The named frames other
    /// than the bodies' links are not written.
    pub fn to_urdf_string(&self) -> String {
        let mut taken: HashSet<&str> = self.bodies.iter().map(|b| b.name.as_str()).collect();
        taken.insert(self.tool.name.as_str());
        let base_name = match &self.base {
            Some(b) => b.name.clone(),
            None => unique_name("base", &taken),
        };
        let mut out = String::new();
        out.push_str("<?xml version=\"1.0\"?>\n");
        out.push_str(
            "<!-- Written by cga-robotics (Chain::to_urdf_string); metres, kilograms, radians. -->\n",
        );
        let _ = writeln!(out, "<robot name=\"{}\">", xml_escape(&self.name));
        let identity = Isometry3::identity();
        write_link(&mut out, &base_name, self.base.as_ref(), &identity);
        let link_frame = |joint: &Joint| {
            Isometry3::from_parts(Translation3::from(joint.point.coords), joint.frame.rotation)
        };
        let parent_of = |i: usize| match self.parent(i) {
            None => (base_name.as_str(), identity),
            Some(p) => (self.bodies[p].name.as_str(), link_frame(&self.joints[p])),
        };
        for (i, (joint, body)) in self.joints.iter().zip(&self.bodies).enumerate() {
            let (parent_name, parent_frame) = parent_of(i);
            let frame = link_frame(joint);
            let origin = parent_frame.inverse() * frame;
            let axis = frame.rotation.inverse() * joint.direction.into_inner();
            let kind = match (joint.kind, joint.limits.is_some()) {
                (JointKind::Revolute, true) => "revolute",
                (JointKind::Revolute, false) => "continuous",
                (JointKind::Prismatic, _) => "prismatic",
            };
            let _ = writeln!(
                out,
                "  <joint name=\"{}\" type=\"{kind}\">",
                xml_escape(&joint.name)
            );
            let _ = writeln!(
                out,
                "    <parent link=\"{}\"/><child link=\"{}\"/>",
                xml_escape(parent_name),
                xml_escape(&body.name)
            );
            let _ = writeln!(out, "    {}", origin_element(&origin));
            let _ = writeln!(
                out,
                "    <axis xyz=\"{} {} {}\"/>",
                num(axis.x),
                num(axis.y),
                num(axis.z)
            );
            if let Some(l) = &joint.limits {
                let _ = writeln!(
                    out,
                    "    <limit lower=\"{}\" upper=\"{}\" effort=\"{}\" velocity=\"{}\"/>",
                    num(l.lower),
                    num(l.upper),
                    num(l.effort),
                    num(l.velocity)
                );
            }
            if let Some(m) = &joint.mimic {
                let _ = writeln!(
                    out,
                    "    <mimic joint=\"{}\" multiplier=\"{}\" offset=\"{}\"/>",
                    xml_escape(&m.joint),
                    num(m.multiplier),
                    num(m.offset)
                );
            }
            out.push_str("  </joint>\n");
            write_link(&mut out, &body.name, Some(body), &frame);
        }
        let (parent_name, parent_frame) = match self.joints.len() {
            0 => (base_name.as_str(), identity),
            _ => {
                let b = self.tool_body();
                (self.bodies[b].name.as_str(), link_frame(&self.joints[b]))
            }
        };
        if self.tool.name != parent_name {
            let joint_names: HashSet<&str> = self.joints.iter().map(|j| j.name.as_str()).collect();
            let tool_joint = unique_name(&format!("{}_joint", self.tool.name), &joint_names);
            let origin = parent_frame.inverse() * self.tool.pose;
            let _ = writeln!(
                out,
                "  <joint name=\"{}\" type=\"fixed\">",
                xml_escape(&tool_joint)
            );
            let _ = writeln!(
                out,
                "    <parent link=\"{}\"/><child link=\"{}\"/>",
                xml_escape(parent_name),
                xml_escape(&self.tool.name)
            );
            let _ = writeln!(out, "    {}", origin_element(&origin));
            out.push_str("  </joint>\n");
            let _ = writeln!(out, "  <link name=\"{}\"/>", xml_escape(&self.tool.name));
        }
        out.push_str("</robot>\n");
        out
    }
}

/// Parses URDF text, refusing absurdly deep nesting first.
pub(crate) fn parse(xml: &str, input: &str) -> Result<xml::Robot, UrdfError> {
    if xml_depth_exceeds(xml, MAX_XML_DEPTH) {
        return Err(UrdfError::Xml {
            input: input.to_owned(),
            line: 1,
            message: format!("XML elements are nested more than {MAX_XML_DEPTH} levels deep"),
        });
    }
    xml::parse_robot(xml, input)
}

fn xml_depth_exceeds(xml: &str, limit: usize) -> bool {
    let b = xml.as_bytes();
    let mut i = 0;
    let mut depth = 0usize;
    let find = |from: usize, pat: &[u8]| -> Option<usize> {
        b.get(from..)?
            .windows(pat.len())
            .position(|w| w == pat)
            .map(|p| from + p)
    };
    while i < b.len() {
        if b[i] != b'<' {
            i += 1;
            continue;
        }
        let rest = &b[i..];
        if rest.starts_with(b"<!--") {
            i = find(i + 4, b"-->").map_or(b.len(), |p| p + 3);
        } else if rest.starts_with(b"<![CDATA[") {
            i = find(i + 9, b"]]>").map_or(b.len(), |p| p + 3);
        } else if rest.starts_with(b"<?") {
            i = find(i + 2, b"?>").map_or(b.len(), |p| p + 2);
        } else if rest.starts_with(b"<!") {
            i = find(i + 2, b">").map_or(b.len(), |p| p + 1);
        } else if rest.starts_with(b"</") {
            depth = depth.saturating_sub(1);
            i = find(i + 2, b">").map_or(b.len(), |p| p + 1);
        } else {
            // an opening tag: find its end outside quotes
            let mut j = i + 1;
            let mut quote: Option<u8> = None;
            let mut self_closing = false;
            while j < b.len() {
                let c = b[j];
                match quote {
                    Some(q) if c == q => quote = None,
                    Some(_) => {}
                    None if c == b'"' || c == b'\'' => quote = Some(c),
                    None if c == b'>' => {
                        self_closing = b[j - 1] == b'/';
                        break;
                    }
                    None => {}
                }
                j += 1;
            }
            if !self_closing {
                depth += 1;
                if depth > limit {
                    return true;
                }
            }
            i = j + 1;
        }
    }
    false
}

/// The URDF rotation `R = Rz(yaw) Ry(pitch) Rx(roll)`.
pub fn rpy_to_rotation(roll: f64, pitch: f64, yaw: f64) -> UnitQuaternion<f64> {
    // nalgebra applies roll about x first, then pitch about y, then yaw about z
    UnitQuaternion::from_euler_angles(roll, pitch, yaw)
}

/// Roll, pitch, yaw with `R = Rz(yaw) Ry(pitch) Rx(roll)`, `pitch ∈ [−π/2, π/2]`, accurate to
/// rounding everywhere, including at and near gimbal lock (`|pitch| = π/2`, where only
/// `yaw ∓ roll` is determined and the split chosen reproduces `R`).
pub fn rotation_to_rpy(rotation: &UnitQuaternion<f64>) -> [f64; 3] {
    let r = rotation.to_rotation_matrix().into_inner();
    let yaw = r[(1, 0)].atan2(r[(0, 0)]);
    let pitch = (-r[(2, 0)]).atan2(r[(0, 0)].hypot(r[(1, 0)]));
    // roll from what is left, so that the three angles reproduce R even when yaw is poorly
    // determined (near gimbal lock an error in yaw is then absorbed by roll)
    let rest = (UnitQuaternion::from_euler_angles(0.0, pitch, yaw)
        .to_rotation_matrix()
        .into_inner())
    .transpose()
        * r;
    let roll = (rest[(2, 1)] - rest[(1, 2)]).atan2(rest[(1, 1)] + rest[(2, 2)]);
    [roll, pitch, yaw]
}

fn origin_element(iso: &Isometry3<f64>) -> String {
    let t = iso.translation.vector;
    let [r, p, y] = rotation_to_rpy(&iso.rotation);
    format!(
        "<origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/>",
        num(t.x),
        num(t.y),
        num(t.z),
        num(r),
        num(p),
        num(y)
    )
}

/// Writes a link whose frame is `frame` (world), with the inertial of `body` if it has mass.
fn write_link(out: &mut String, name: &str, body: Option<&Body>, frame: &Isometry3<f64>) {
    let body = body.filter(|b| !b.is_massless());
    let Some(b) = body else {
        let _ = writeln!(out, "  <link name=\"{}\"/>", xml_escape(name));
        return;
    };
    let com = frame.inverse_transform_point(&b.com);
    let r = frame.rotation.to_rotation_matrix().into_inner();
    let i = r.transpose() * b.inertia * r;
    let _ = writeln!(out, "  <link name=\"{}\">", xml_escape(name));
    let _ = writeln!(
        out,
        "    <inertial><origin xyz=\"{} {} {}\" rpy=\"0 0 0\"/><mass value=\"{}\"/>",
        num(com.x),
        num(com.y),
        num(com.z),
        num(b.mass)
    );
    let _ = writeln!(
        out,
        "      <inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/></inertial>",
        num(i[(0, 0)]),
        num(0.5 * (i[(0, 1)] + i[(1, 0)])),
        num(0.5 * (i[(0, 2)] + i[(2, 0)])),
        num(i[(1, 1)]),
        num(0.5 * (i[(1, 2)] + i[(2, 1)])),
        num(i[(2, 2)])
    );
    out.push_str("  </link>\n");
}

/// Shortest text that reads back to exactly `x`.
fn num(x: f64) -> String {
    if x == 0.0 {
        "0".to_owned() // also turns -0 into 0
    } else {
        format!("{x:?}")
    }
}

fn xml_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

fn unique_name(want: &str, taken: &HashSet<&str>) -> String {
    if !taken.contains(want) {
        return want.to_owned();
    }
    (0..)
        .map(|k| format!("{want}_{k}"))
        .find(|n| !taken.contains(n.as_str()))
        .unwrap_or_else(|| want.to_owned())
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, Vector3};

    #[test]
    fn rpy_convention_is_urdf() {
        let (r, p, y) = (0.3, -0.7, 1.9);
        let q = rpy_to_rotation(r, p, y).to_rotation_matrix();
        let expected = Rotation3::from_axis_angle(&Vector3::z_axis(), y)
            * Rotation3::from_axis_angle(&Vector3::y_axis(), p)
            * Rotation3::from_axis_angle(&Vector3::x_axis(), r);
        assert!((q.matrix() - expected.matrix()).amax() < 1e-15);
    }

    #[test]
    fn rpy_round_trip_everywhere() {
        let mut seed = 0x9E37_79B9_7F4A_7C15_u64;
        let mut rnd = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let half_pi = std::f64::consts::FRAC_PI_2;
        for k in 0..4000 {
            let roll = (rnd() * 2.0 - 1.0) * std::f64::consts::PI;
            let yaw = (rnd() * 2.0 - 1.0) * std::f64::consts::PI;
            let pitch = match k % 4 {
                0 => (rnd() * 2.0 - 1.0) * half_pi,
                1 => half_pi - 10f64.powf(-16.0 * rnd()),
                2 => -half_pi + 10f64.powf(-16.0 * rnd()),
                _ => {
                    if k % 8 == 3 {
                        half_pi
                    } else {
                        -half_pi
                    }
                }
            };
            let q = rpy_to_rotation(roll, pitch, yaw);
            let [r2, p2, y2] = rotation_to_rpy(&q);
            let q2 = rpy_to_rotation(r2, p2, y2);
            let err = (q.to_rotation_matrix().matrix() - q2.to_rotation_matrix().matrix()).amax();
            assert!(
                err < 1e-14,
                "rpy ({roll}, {pitch}, {yaw}) -> ({r2}, {p2}, {y2}): {err:e}"
            );
        }
    }

    #[test]
    fn depth_scan() {
        assert!(!xml_depth_exceeds(
            "<a><b/><c x='>'><!-- <d><d><d> --></c></a>",
            2
        ));
        assert!(xml_depth_exceeds("<a><b><c></c></b></a>", 2));
        assert!(!xml_depth_exceeds(
            "<?xml version=\"1.0\"?><a><![CDATA[<b><b><b>]]></a>",
            1
        ));
    }
}
