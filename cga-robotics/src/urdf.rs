//! URDF import and export for [`Chain`], with [`urdf_rs`].
//!
//! # Import
//!
//! [`Chain::from_urdf_file`] and [`Chain::from_urdf_str`] read the serial chain from the root
//! link to a named tool link and express it in the world frame (the root link's frame) at
//! `q = 0`, following URDF semantics:
//!
//! * a joint's `<origin>` places the joint frame (= the child link frame) in the parent link
//!   frame: translation `xyz`, rotation `R = Rz(yaw) Ry(pitch) Rx(roll)` from `rpy`;
//! * the joint `<axis>` is given in the joint frame; it is normalised (a zero axis is an error);
//! * `revolute` and `continuous` joints become [`JointKind::Revolute`] (a continuous joint has
//!   no limits), `prismatic` joints [`JointKind::Prismatic`]; `fixed` joints are merged;
//!   `floating`, `planar` (and `spherical`) joints are unsupported;
//! * an `<inertial>` gives the mass, the centre of mass and the inertia tensor in a frame
//!   rotated by its `rpy`: the tensor becomes `R I Rᵀ` in world axes.
//!
//! Every link attached to the child link of a movable chain joint by fixed joints — further
//! links of the chain up to the next movable joint, and links hanging off the chain such as a
//! hand or a sensor — is merged into that joint's [`Body`] (total mass, combined centre of
//! mass, combined inertia about it by the parallel-axis theorem). A movable joint hanging off
//! a moving body (a branch, e.g. a gripper finger) would change the dynamics and is an error,
//! unless it is listed in [`UrdfOptions::locked_joints`]: a locked joint is treated as fixed at
//! the given position and its subtree is merged. A joint on the chain may be locked too (the
//! chain then loses that degree of freedom). The root link and the links fixed to it form
//! [`Chain::base`], which moves nothing and is kept only for information; subtrees hanging off
//! the base by movable (or unsupported) joints cannot affect the chain and are ignored. Links
//! outside the root link's subtree, or in other trees of the file, are ignored too.
//!
//! A `<limit>` element on a revolute or prismatic joint is kept as [`JointLimits`]; one that is
//! absent or all zero (which `urdf-rs` cannot tell apart) is read as no limits.
//!
//! Import never panics: every problem in the input is an [`UrdfError`], and the chain is
//! checked with [`Chain::validate`] before it is returned.
//!
//! # Export
//!
//! [`Chain::to_urdf_string`] writes a URDF of the chain that the importer reads back to the
//! same chain (to rounding).

use crate::chain::{Body, Chain, ChainError, Joint, JointKind, JointLimits, ToolFrame};
use nalgebra::{Isometry3, Matrix3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use std::collections::{BTreeMap, HashMap, HashSet};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The deepest XML element nesting the importer accepts (a URDF needs about 5 levels). Deeper
/// input is rejected as malformed before it reaches the recursive XML parser.
pub const MAX_XML_DEPTH: usize = 100;

/// Options for importing a chain from a URDF.
///
/// ```
/// use cga_robotics::urdf::UrdfOptions;
/// let options = UrdfOptions::default().lock("finger_joint", 0.01).root("base_link");
/// assert_eq!(options.locked_joints["finger_joint"], 0.01);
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
}

impl UrdfOptions {
    /// Locks `joint` at `position` (builder style).
    pub fn lock(mut self, joint: impl Into<String>, position: f64) -> Self {
        self.locked_joints.insert(joint.into(), position);
        self
    }

    /// Starts the chain at `link` (builder style).
    pub fn root(mut self, link: impl Into<String>) -> Self {
        self.root_link = Some(link.into());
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
    /// The XML is malformed or is not a URDF `urdf-rs` can read.
    #[error("malformed URDF {input}: {source}")]
    Parse {
        /// Where the XML came from: the file name, or "(from a string)".
        input: String,
        /// The parser's error.
        source: urdf_rs::UrdfError,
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
    /// The links form a cycle (found walking from the tool towards the root).
    #[error("the links form a cycle: {}", links.join(" -> "))]
    Cycle {
        /// The links on the cycle.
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
         `{parent_link}` is part of body `{body}`); lock it with UrdfOptions::locked_joints"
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
    /// A joint's axis is zero (or too short to normalise).
    #[error("joint `{joint}` has a zero axis")]
    ZeroAxis {
        /// The joint.
        joint: String,
    },
    /// A number in the URDF (or a locked position) is NaN or infinite.
    #[error("{item} is not finite")]
    NonFinite {
        /// What holds it, e.g. ``the origin of joint `joint1` ``.
        item: String,
    },
    /// A link has a negative mass.
    #[error("link `{link}` has a negative mass ({mass} kg)")]
    NegativeMass {
        /// The link.
        link: String,
        /// Its mass.
        mass: f64,
    },
    /// A locked joint is not in the URDF.
    #[error("locked joint `{joint}` is not in the URDF")]
    UnknownLockedJoint {
        /// The joint.
        joint: String,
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
        Self::from_urdf_robot(&robot, tool_link, options)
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
        Self::from_urdf_robot(&robot, tool_link, options)
    }

    /// Reads the chain from the root link to `tool_link` from a URDF already parsed by
    /// `urdf-rs`.
    pub fn from_urdf_robot(
        robot: &urdf_rs::Robot,
        tool_link: &str,
        options: &UrdfOptions,
    ) -> Result<Chain, UrdfError> {
        Importer::new(robot, options)?.build(tool_link)
    }

    /// Writes the chain as a URDF that [`Chain::from_urdf_str`] reads back to the same chain
    /// (to rounding; the tool link is [`ToolFrame::name`]).
    ///
    /// The root link is the base (named after [`Chain::base`], or `base`), each body is a link
    /// whose frame has the orientation of [`Joint::frame`] and its origin at [`Joint::point`]
    /// (so a revolute joint's axis passes through it), with an inertial in those axes; each
    /// joint carries its origin relative to the previous link, its axis in its own frame and
    /// its limits (a revolute joint without limits is written as `continuous`); the tool is a
    /// link fixed to the last body, unless it is named like the last body.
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
        let mut parent_name = base_name.as_str();
        let mut parent_frame = identity;
        for (joint, body) in self.joints.iter().zip(&self.bodies) {
            let frame =
                Isometry3::from_parts(Translation3::from(joint.point.coords), joint.frame.rotation);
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
            out.push_str("  </joint>\n");
            write_link(&mut out, &body.name, Some(body), &frame);
            parent_name = &body.name;
            parent_frame = frame;
        }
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

/// Parses URDF text, refusing absurdly deep nesting (the XML parser recurses).
fn parse(xml: &str, input: &str) -> Result<urdf_rs::Robot, UrdfError> {
    if xml_depth_exceeds(xml, MAX_XML_DEPTH) {
        return Err(UrdfError::Parse {
            input: input.to_owned(),
            source: urdf_rs::UrdfError::from(format!(
                "XML elements are nested more than {MAX_XML_DEPTH} levels deep"
            )),
        });
    }
    urdf_rs::read_from_string(xml).map_err(|source| UrdfError::Parse {
        input: input.to_owned(),
        source,
    })
}

/// Whether the element nesting of `xml` goes deeper than `limit` (a conservative scan:
/// comments, CDATA, declarations and processing instructions are skipped, quoted attribute
/// values are respected, self-closing tags do not nest).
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

/// Who a link belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Owner {
    Base,
    Body(usize),
}

/// One link's mass properties in the world frame.
struct Part {
    mass: f64,
    com: Point3<f64>,
    inertia: Matrix3<f64>,
}

struct Importer<'a> {
    robot: &'a urdf_rs::Robot,
    options: &'a UrdfOptions,
    link_index: HashMap<&'a str, usize>,
    /// The parent joint (index into robot.joints) of each link that has one.
    parent_joint: HashMap<&'a str, usize>,
    /// The child joints of each link, in file order.
    child_joints: HashMap<&'a str, Vec<usize>>,
}

impl<'a> Importer<'a> {
    fn new(robot: &'a urdf_rs::Robot, options: &'a UrdfOptions) -> Result<Self, UrdfError> {
        let mut link_index = HashMap::new();
        for (i, l) in robot.links.iter().enumerate() {
            if link_index.insert(l.name.as_str(), i).is_some() {
                return Err(UrdfError::DuplicateLink(l.name.clone()));
            }
        }
        let mut joint_names = HashSet::new();
        let mut parent_joint: HashMap<&str, usize> = HashMap::new();
        let mut child_joints: HashMap<&str, Vec<usize>> = HashMap::new();
        for (i, j) in robot.joints.iter().enumerate() {
            if !joint_names.insert(j.name.as_str()) {
                return Err(UrdfError::DuplicateJoint(j.name.clone()));
            }
            for link in [&j.parent.link, &j.child.link] {
                if !link_index.contains_key(link.as_str()) {
                    return Err(UrdfError::UnknownLink {
                        joint: j.name.clone(),
                        link: link.clone(),
                    });
                }
            }
            if j.parent.link == j.child.link {
                return Err(UrdfError::Cycle {
                    links: vec![j.parent.link.clone(), j.child.link.clone()],
                });
            }
            if let Some(&other) = parent_joint.get(j.child.link.as_str()) {
                return Err(UrdfError::MultipleParents {
                    link: j.child.link.clone(),
                    joints: vec![robot.joints[other].name.clone(), j.name.clone()],
                });
            }
            parent_joint.insert(j.child.link.as_str(), i);
            child_joints
                .entry(j.parent.link.as_str())
                .or_default()
                .push(i);
        }
        for (name, &q) in &options.locked_joints {
            if !joint_names.contains(name.as_str()) {
                return Err(UrdfError::UnknownLockedJoint {
                    joint: name.clone(),
                });
            }
            if !q.is_finite() {
                return Err(UrdfError::NonFinite {
                    item: format!("the locked position of joint `{name}`"),
                });
            }
        }
        Ok(Importer {
            robot,
            options,
            link_index,
            parent_joint,
            child_joints,
        })
    }

    fn known_links(&self) -> Vec<String> {
        self.robot
            .links
            .iter()
            .take(8)
            .map(|l| l.name.clone())
            .collect()
    }

    fn build(&self, tool_link: &str) -> Result<Chain, UrdfError> {
        let robot = self.robot;
        if !self.link_index.contains_key(tool_link) {
            return Err(UrdfError::MissingToolLink {
                link: tool_link.to_owned(),
                known: self.known_links(),
                total: robot.links.len(),
            });
        }
        if let Some(root) = &self.options.root_link {
            if !self.link_index.contains_key(root.as_str()) {
                return Err(UrdfError::MissingRootLink {
                    link: root.clone(),
                    known: self.known_links(),
                    total: robot.links.len(),
                });
            }
        }

        // Walk from the tool up to the root: the joints of the chain, tool to root.
        let mut path = Vec::new();
        let mut visited = vec![tool_link];
        let mut seen: HashMap<&str, usize> = HashMap::from([(tool_link, 0)]);
        let mut link = tool_link;
        let root = loop {
            if self.options.root_link.as_deref() == Some(link) {
                break link;
            }
            let Some(&j) = self.parent_joint.get(link) else {
                match &self.options.root_link {
                    None => break link,
                    Some(root) => {
                        return Err(UrdfError::ToolNotBelowRoot {
                            tool: tool_link.to_owned(),
                            root: root.clone(),
                        })
                    }
                }
            };
            path.push(j);
            link = robot.joints[j].parent.link.as_str();
            if let Some(&start) = seen.get(link) {
                let mut links: Vec<String> = visited[start..]
                    .iter()
                    .rev()
                    .map(|s| s.to_string())
                    .collect();
                links.push(link.to_owned());
                return Err(UrdfError::Cycle { links });
            }
            seen.insert(link, visited.len());
            visited.push(link);
        };
        path.reverse();

        // The body index of each unlocked movable joint of the chain.
        let mut body_of_joint: HashMap<usize, usize> = HashMap::new();
        for &j in &path {
            let joint = &robot.joints[j];
            let movable = matches!(
                joint.joint_type,
                urdf_rs::JointType::Revolute
                    | urdf_rs::JointType::Continuous
                    | urdf_rs::JointType::Prismatic
            );
            if movable && !self.options.locked_joints.contains_key(&joint.name) {
                let k = body_of_joint.len();
                body_of_joint.insert(j, k);
            }
        }
        if body_of_joint.is_empty() {
            // an unsupported joint on the path is the better message
            for &j in &path {
                check_supported(&robot.joints[j])?;
            }
            return Err(UrdfError::NoMovableJoint {
                root: root.to_owned(),
                tool: tool_link.to_owned(),
            });
        }
        let n = body_of_joint.len();

        // Depth-first from the root: world poses at q = 0 and owners of all relevant links.
        let mut joints: Vec<Option<Joint>> = vec![None; n];
        let mut body_links: Vec<&str> = vec![""; n];
        let mut parts: Vec<Vec<Part>> = (0..=n).map(|_| Vec::new()).collect(); // index n: base
        let mut poses: HashMap<&str, Isometry3<f64>> = HashMap::new();
        let mut stack: Vec<(&str, Isometry3<f64>, Owner)> =
            vec![(root, Isometry3::identity(), Owner::Base)];
        while let Some((link, pose, owner)) = stack.pop() {
            poses.insert(link, pose);
            let slot = match owner {
                Owner::Base => n,
                Owner::Body(k) => k,
            };
            if let Some(part) = self.link_part(link, &pose)? {
                parts[slot].push(part);
            }
            let children = self
                .child_joints
                .get(link)
                .map_or(&[][..], |v| v.as_slice());
            // reversed so that the stack visits children in file order
            for &j in children.iter().rev() {
                let joint = &robot.joints[j];
                let child = joint.child.link.as_str();
                let on_path = body_of_joint.get(&j).copied();
                let locked = self.options.locked_joints.get(&joint.name).copied();
                let kind = &joint.joint_type;
                let movable = matches!(
                    kind,
                    urdf_rs::JointType::Revolute
                        | urdf_rs::JointType::Continuous
                        | urdf_rs::JointType::Prismatic
                );
                let supported = movable || *kind == urdf_rs::JointType::Fixed;
                let off_base_branch =
                    owner == Owner::Base && on_path.is_none() && !path.contains(&j);
                // Movable or unsupported subtrees off the fixed base cannot affect the chain.
                if off_base_branch && (!supported || (movable && locked.is_none())) {
                    continue;
                }
                check_supported(joint)?;
                let origin = pose_of(&joint.origin, || {
                    format!("the origin of joint `{}`", joint.name)
                })?;
                let frame = pose * origin;
                if let Some(k) = on_path {
                    let axis = joint_axis(joint)?;
                    let kind = if *kind == urdf_rs::JointType::Prismatic {
                        JointKind::Prismatic
                    } else {
                        JointKind::Revolute
                    };
                    joints[k] = Some(Joint {
                        name: joint.name.clone(),
                        kind,
                        point: Point3::from(frame.translation.vector),
                        direction: Unit::new_normalize(frame.rotation * axis.into_inner()),
                        limits: limits_of(joint),
                        frame,
                    });
                    body_links[k] = child;
                    stack.push((child, frame, Owner::Body(k)));
                } else if !movable {
                    stack.push((child, frame, owner));
                } else if let Some(q) = locked {
                    let axis = joint_axis(joint)?;
                    let motion = if *kind == urdf_rs::JointType::Prismatic {
                        Isometry3::from_parts(
                            Translation3::from(axis.into_inner() * q),
                            UnitQuaternion::identity(),
                        )
                    } else {
                        Isometry3::from_parts(
                            Translation3::identity(),
                            UnitQuaternion::from_axis_angle(&axis, q),
                        )
                    };
                    stack.push((child, frame * motion, owner));
                } else {
                    let body = match owner {
                        Owner::Body(k) => body_links[k].to_owned(),
                        Owner::Base => root.to_owned(),
                    };
                    return Err(UrdfError::MovableBranch {
                        joint: joint.name.clone(),
                        kind: joint_type_name(kind).to_owned(),
                        parent_link: link.to_owned(),
                        body,
                    });
                }
            }
        }

        let joints: Vec<Joint> = joints.into_iter().flatten().collect();
        if joints.len() != n {
            // cannot happen: every path joint is below the root; kept as an error, not a panic
            return Err(UrdfError::ToolNotBelowRoot {
                tool: tool_link.to_owned(),
                root: root.to_owned(),
            });
        }
        let bodies: Vec<Body> = (0..n)
            .map(|k| {
                combine(
                    body_links[k],
                    &parts[k],
                    Point3::from(joints[k].frame.translation.vector),
                )
            })
            .collect();
        let base = combine(root, &parts[n], Point3::origin());
        let tool_pose = poses
            .get(tool_link)
            .copied()
            .unwrap_or_else(Isometry3::identity);
        let chain = Chain {
            name: robot.name.clone(),
            joints,
            bodies,
            tool: ToolFrame {
                name: tool_link.to_owned(),
                pose: tool_pose,
            },
            base: if base.is_massless() { None } else { Some(base) },
        };
        chain.validate()?;
        Ok(chain)
    }

    /// The mass properties of `link` (world), `None` if it has no mass and no inertia.
    fn link_part(&self, link: &str, pose: &Isometry3<f64>) -> Result<Option<Part>, UrdfError> {
        let Some(&i) = self.link_index.get(link) else {
            return Ok(None);
        };
        let inertial = &self.robot.links[i].inertial;
        let mass = inertial.mass.value;
        let t = &inertial.inertia;
        let local = Matrix3::new(
            t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz,
        );
        if !mass.is_finite() {
            return Err(UrdfError::NonFinite {
                item: format!("the mass of link `{link}`"),
            });
        }
        if !local.iter().all(|x| x.is_finite()) {
            return Err(UrdfError::NonFinite {
                item: format!("the inertia of link `{link}`"),
            });
        }
        if mass < 0.0 {
            return Err(UrdfError::NegativeMass {
                link: link.to_owned(),
                mass,
            });
        }
        if mass == 0.0 && local.iter().all(|&x| x == 0.0) {
            return Ok(None);
        }
        let origin = pose_of(&inertial.origin, || {
            format!("the inertial origin of link `{link}`")
        })?;
        let frame = pose * origin;
        let r = frame.rotation.to_rotation_matrix().into_inner();
        Ok(Some(Part {
            mass,
            com: Point3::from(frame.translation.vector),
            inertia: r * local * r.transpose(),
        }))
    }
}

/// Combines link parts into one body; a massless body keeps its centre of mass at `origin`.
fn combine(name: &str, parts: &[Part], origin: Point3<f64>) -> Body {
    let mass: f64 = parts.iter().map(|p| p.mass).sum();
    let com = if mass > 0.0 {
        Point3::from(
            parts
                .iter()
                .map(|p| p.com.coords * p.mass)
                .sum::<Vector3<f64>>()
                / mass,
        )
    } else {
        origin
    };
    let mut inertia = Matrix3::zeros();
    for p in parts {
        let d = p.com - com;
        inertia +=
            p.inertia + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * p.mass;
    }
    // symmetrise away rounding
    inertia = (inertia + inertia.transpose()) * 0.5;
    Body {
        name: name.to_owned(),
        mass,
        com,
        inertia,
    }
}

fn joint_type_name(kind: &urdf_rs::JointType) -> &'static str {
    match kind {
        urdf_rs::JointType::Revolute => "revolute",
        urdf_rs::JointType::Continuous => "continuous",
        urdf_rs::JointType::Prismatic => "prismatic",
        urdf_rs::JointType::Fixed => "fixed",
        urdf_rs::JointType::Floating => "floating",
        urdf_rs::JointType::Planar => "planar",
        urdf_rs::JointType::Spherical => "spherical",
    }
}

fn check_supported(joint: &urdf_rs::Joint) -> Result<(), UrdfError> {
    match joint.joint_type {
        urdf_rs::JointType::Floating
        | urdf_rs::JointType::Planar
        | urdf_rs::JointType::Spherical => Err(UrdfError::UnsupportedJointType {
            joint: joint.name.clone(),
            kind: joint_type_name(&joint.joint_type).to_owned(),
        }),
        _ => Ok(()),
    }
}

fn joint_axis(joint: &urdf_rs::Joint) -> Result<Unit<Vector3<f64>>, UrdfError> {
    let v = Vector3::from(joint.axis.xyz.0);
    if !v.iter().all(|x| x.is_finite()) {
        return Err(UrdfError::NonFinite {
            item: format!("the axis of joint `{}`", joint.name),
        });
    }
    Unit::try_new(v, 1e-12).ok_or_else(|| UrdfError::ZeroAxis {
        joint: joint.name.clone(),
    })
}

fn limits_of(joint: &urdf_rs::Joint) -> Option<JointLimits> {
    if joint.joint_type == urdf_rs::JointType::Continuous {
        return None;
    }
    let l = &joint.limit;
    if l.lower == 0.0 && l.upper == 0.0 && l.velocity == 0.0 && l.effort == 0.0 {
        return None;
    }
    Some(JointLimits {
        lower: l.lower,
        upper: l.upper,
        velocity: l.velocity,
        effort: l.effort,
    })
}

/// A URDF `<origin>` as an isometry: translation `xyz`, rotation `Rz(yaw) Ry(pitch) Rx(roll)`.
fn pose_of(p: &urdf_rs::Pose, item: impl Fn() -> String) -> Result<Isometry3<f64>, UrdfError> {
    if !p.xyz.iter().chain(p.rpy.iter()).all(|x| x.is_finite()) {
        return Err(UrdfError::NonFinite { item: item() });
    }
    Ok(Isometry3::from_parts(
        Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]),
        rpy_to_rotation(p.rpy[0], p.rpy[1], p.rpy[2]),
    ))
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
    use nalgebra::Rotation3;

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
