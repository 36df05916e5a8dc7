//! Reading the URDF elements the model uses, with [`roxmltree`] (which keeps positions).
//!
//! Only `<robot>`, `<link>`, `<inertial>` (`<origin>`, `<mass>`, `<inertia>`), `<joint>`
//! (`<parent>`, `<child>`, `<origin>`, `<axis>`, `<limit>`, `<mimic>`) are read; everything
//! else (`<visual>`, `<collision>`, `<material>`, `<gazebo>`, `<transmission>`, `<dynamics>`,
//! …) is skipped unread, so nothing in it can refuse a file. Every number the model uses is
//! parsed strictly: the exact count of whitespace-separated tokens, each a finite number; a
//! problem is an [`UrdfError`] naming the element, the attribute and the line.

use super::UrdfError;
use roxmltree::{Document, Node, ParsingOptions};

/// A URDF joint type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum JointType {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
    Floating,
    Planar,
    Spherical,
}

impl JointType {
    pub(crate) fn name(self) -> &'static str {
        match self {
            JointType::Revolute => "revolute",
            JointType::Continuous => "continuous",
            JointType::Prismatic => "prismatic",
            JointType::Fixed => "fixed",
            JointType::Floating => "floating",
            JointType::Planar => "planar",
            JointType::Spherical => "spherical",
        }
    }

    /// Revolute, continuous or prismatic.
    pub(crate) fn is_movable(self) -> bool {
        matches!(
            self,
            JointType::Revolute | JointType::Continuous | JointType::Prismatic
        )
    }

    /// A type the chain can hold (movable or fixed).
    pub(crate) fn is_supported(self) -> bool {
        self.is_movable() || self == JointType::Fixed
    }
}

/// An `<origin>`: `xyz` and `rpy`, with the line of the element (0 when absent).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Origin {
    pub(crate) xyz: [f64; 3],
    pub(crate) rpy: [f64; 3],
}

/// A link's `<inertial>`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Inertial {
    pub(crate) line: u32,
    pub(crate) origin: Origin,
    pub(crate) mass: f64,
    /// `ixx, ixy, ixz, iyy, iyz, izz`.
    pub(crate) inertia: [f64; 6],
}

/// A `<link>`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Link {
    pub(crate) name: String,
    pub(crate) line: u32,
    pub(crate) inertial: Option<Inertial>,
}

/// A `<limit>`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Limit {
    pub(crate) lower: f64,
    pub(crate) upper: f64,
    pub(crate) effort: f64,
    pub(crate) velocity: f64,
}

/// A `<mimic>`: this joint's position is `multiplier * q(joint) + offset`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct MimicTag {
    pub(crate) line: u32,
    pub(crate) joint: String,
    pub(crate) multiplier: f64,
    pub(crate) offset: f64,
}

/// A `<joint>`.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct JointTag {
    pub(crate) name: String,
    pub(crate) line: u32,
    pub(crate) kind: JointType,
    pub(crate) parent: String,
    pub(crate) child: String,
    pub(crate) origin: Origin,
    /// The axis as written (default `1 0 0`), not normalised.
    pub(crate) axis: [f64; 3],
    pub(crate) axis_line: u32,
    pub(crate) limit: Option<Limit>,
    pub(crate) mimic: Option<MimicTag>,
}

/// The parts of a `<robot>` the model uses.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Robot {
    pub(crate) name: String,
    pub(crate) links: Vec<Link>,
    pub(crate) joints: Vec<JointTag>,
}

/// The advice for a value that contains xacro syntax.
pub(crate) const XACRO_HINT: &str =
    "this looks like xacro: expand it first (`xacro file.xacro > file.urdf`)";

struct Reader<'a, 'input> {
    /// The document's nodes are read with this lifetime.
    nodes: std::marker::PhantomData<Node<'a, 'input>>,
    input: &'a str,
    /// The byte offset where each line starts (line numbers by binary search: linear import).
    line_starts: Vec<usize>,
}

/// Parses URDF text; `input` names it in errors (the file, or "(from a string)").
pub(crate) fn parse_robot(xml: &str, input: &str) -> Result<Robot, UrdfError> {
    let options = ParsingOptions {
        allow_dtd: true,
        ..ParsingOptions::default()
    };
    let doc = Document::parse_with_options(xml, options).map_err(|e| xml_error(xml, input, &e))?;
    let line_starts = std::iter::once(0)
        .chain(xml.match_indices('\n').map(|(i, _)| i + 1))
        .collect();
    let r = Reader {
        nodes: std::marker::PhantomData,
        input,
        line_starts,
    };
    let root = doc.root_element();
    r.check_xacro(root)?;
    if root.tag_name().name() != "robot" || root.tag_name().namespace().is_some() {
        return Err(UrdfError::NotUrdf {
            input: input.to_owned(),
            line: r.line(root),
            root: root.tag_name().name().to_owned(),
        });
    }
    let name = root.attribute("name").unwrap_or_default().to_owned();
    let mut links = Vec::new();
    let mut joints = Vec::new();
    for child in root.children().filter(Node::is_element) {
        r.check_xacro(child)?;
        if child.tag_name().namespace().is_some() {
            continue;
        }
        match child.tag_name().name() {
            "link" => links.push(r.link(child)?),
            "joint" => joints.push(r.joint(child)?),
            _ => {}
        }
    }
    Ok(Robot {
        name,
        links,
        joints,
    })
}

fn xml_error(xml: &str, input: &str, e: &roxmltree::Error) -> UrdfError {
    use roxmltree::Error as E;
    let last_line = u32::try_from(xml.lines().count().max(1)).unwrap_or(u32::MAX);
    match e {
        E::UnexpectedEndOfStream | E::UnclosedRootNode | E::NoRootNode => UrdfError::Xml {
            input: input.to_owned(),
            line: last_line,
            message: format!(
                "the file is truncated or is not XML: it ends at line {last_line} before its \
                 root element is closed ({e})"
            ),
        },
        _ => {
            let pos = e.pos();
            UrdfError::Xml {
                input: input.to_owned(),
                line: pos.row,
                message: format!(
                    "not well-formed XML at line {}, column {} (is the file truncated or not \
                     XML?): {e}",
                    pos.row, pos.col
                ),
            }
        }
    }
}

impl<'a, 'input> Reader<'a, 'input> {
    /// The 1-based line of `node`'s start (as `Document::text_pos_at`, which scans the text
    /// from its start at every call).
    fn line(&self, node: Node) -> u32 {
        let pos = node.range().start;
        let line = self.line_starts.partition_point(|&s| s <= pos);
        u32::try_from(line).unwrap_or(u32::MAX)
    }

    /// Refuses xacro elements (`<xacro:…>`) with the advice to expand the file.
    fn check_xacro(&self, node: Node) -> Result<(), UrdfError> {
        let ns = node.tag_name().namespace().unwrap_or_default();
        if ns.contains("xacro") {
            return Err(self.invalid(
                node,
                format!(
                    "the element <xacro:{}>: {XACRO_HINT}",
                    node.tag_name().name()
                ),
            ));
        }
        Ok(())
    }

    fn invalid(&self, node: Node, problem: String) -> UrdfError {
        UrdfError::Invalid {
            input: self.input.to_owned(),
            line: self.line(node),
            element: node.tag_name().name().to_owned(),
            problem,
        }
    }

    fn required<'n>(&self, node: Node<'n, 'input>, attr: &str) -> Result<&'n str, UrdfError> {
        node.attribute(attr)
            .ok_or_else(|| UrdfError::MissingAttribute {
                input: self.input.to_owned(),
                line: self.line(node),
                element: node.tag_name().name().to_owned(),
                attribute: attr.to_owned(),
            })
    }

    /// The value of a name attribute, refusing xacro syntax.
    fn name_attr(&self, node: Node, attr: &str) -> Result<String, UrdfError> {
        let v = self.required(node, attr)?;
        if v.contains("${") || v.contains("$(") {
            return Err(self.bad_attr(node, attr, v, XACRO_HINT.to_owned()));
        }
        Ok(v.to_owned())
    }

    fn bad_attr(&self, node: Node, attr: &str, value: &str, problem: String) -> UrdfError {
        UrdfError::BadAttribute {
            input: self.input.to_owned(),
            line: self.line(node),
            element: node.tag_name().name().to_owned(),
            attribute: attr.to_owned(),
            problem: format!("\"{value}\": {problem}"),
        }
    }

    /// `N` numbers from an attribute, `default` when it is absent.
    fn numbers<const N: usize>(
        &self,
        node: Node,
        attr: &str,
        default: Option<[f64; N]>,
    ) -> Result<[f64; N], UrdfError> {
        let Some(v) = node.attribute(attr) else {
            return match default {
                Some(d) => Ok(d),
                None => Err(UrdfError::MissingAttribute {
                    input: self.input.to_owned(),
                    line: self.line(node),
                    element: node.tag_name().name().to_owned(),
                    attribute: attr.to_owned(),
                }),
            };
        };
        parse_numbers::<N>(v).map_err(|problem| self.bad_attr(node, attr, v, problem))
    }

    fn number(&self, node: Node, attr: &str, default: Option<f64>) -> Result<f64, UrdfError> {
        Ok(self.numbers::<1>(node, attr, default.map(|d| [d]))?[0])
    }

    fn child<'n>(&self, node: Node<'n, 'input>, name: &str) -> Option<Node<'n, 'input>> {
        node.children().find(|c| {
            c.is_element() && c.tag_name().name() == name && c.tag_name().namespace().is_none()
        })
    }

    fn origin(&self, parent: Node) -> Result<Origin, UrdfError> {
        let Some(o) = self.child(parent, "origin") else {
            return Ok(Origin::default());
        };
        Ok(Origin {
            xyz: self.numbers(o, "xyz", Some([0.0; 3]))?,
            rpy: self.numbers(o, "rpy", Some([0.0; 3]))?,
        })
    }

    fn link(&self, node: Node) -> Result<Link, UrdfError> {
        let name = self.name_attr(node, "name")?;
        let inertial = match self.child(node, "inertial") {
            None => None,
            Some(i) => {
                let mass = self.child(i, "mass").ok_or_else(|| {
                    self.invalid(i, format!("the inertial of link `{name}` has no <mass>"))
                })?;
                let inertia = self.child(i, "inertia").ok_or_else(|| {
                    self.invalid(i, format!("the inertial of link `{name}` has no <inertia>"))
                })?;
                let mut t = [0.0; 6];
                for (k, a) in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"]
                    .iter()
                    .enumerate()
                {
                    t[k] = self.number(inertia, a, None)?;
                }
                Some(Inertial {
                    line: self.line(i),
                    origin: self.origin(i)?,
                    mass: self.number(mass, "value", None)?,
                    inertia: t,
                })
            }
        };
        Ok(Link {
            name,
            line: self.line(node),
            inertial,
        })
    }

    fn joint(&self, node: Node) -> Result<JointTag, UrdfError> {
        let name = self.name_attr(node, "name")?;
        let kind_text = self.required(node, "type")?;
        let kind = match kind_text {
            "revolute" => JointType::Revolute,
            "continuous" => JointType::Continuous,
            "prismatic" => JointType::Prismatic,
            "fixed" => JointType::Fixed,
            "floating" => JointType::Floating,
            "planar" => JointType::Planar,
            "spherical" => JointType::Spherical,
            other => {
                let hint = if other.contains("${") || other.contains("$(") {
                    XACRO_HINT.to_owned()
                } else {
                    "expected revolute, continuous, prismatic, fixed, floating or planar".to_owned()
                };
                return Err(self.bad_attr(node, "type", other, hint));
            }
        };
        let link_of = |tag: &str| -> Result<String, UrdfError> {
            let el = self.child(node, tag).ok_or_else(|| {
                self.invalid(node, format!("joint `{name}` has no <{tag}> element"))
            })?;
            self.name_attr(el, "link")
        };
        let parent = link_of("parent")?;
        let child = link_of("child")?;
        let (axis, axis_line) = match self.child(node, "axis") {
            Some(a) => (self.numbers(a, "xyz", Some([1.0, 0.0, 0.0]))?, self.line(a)),
            None => ([1.0, 0.0, 0.0], self.line(node)),
        };
        let limit = match self.child(node, "limit") {
            Some(l) => Some(Limit {
                lower: self.number(l, "lower", Some(0.0))?,
                upper: self.number(l, "upper", Some(0.0))?,
                effort: self.number(l, "effort", Some(0.0))?,
                velocity: self.number(l, "velocity", Some(0.0))?,
            }),
            None => None,
        };
        let mimic = match self.child(node, "mimic") {
            Some(m) => Some(MimicTag {
                line: self.line(m),
                joint: self.name_attr(m, "joint")?,
                multiplier: self.number(m, "multiplier", Some(1.0))?,
                offset: self.number(m, "offset", Some(0.0))?,
            }),
            None => None,
        };
        Ok(JointTag {
            line: self.line(node),
            origin: self.origin(node)?,
            name,
            kind,
            parent,
            child,
            axis,
            axis_line,
            limit,
            mimic,
        })
    }
}

/// Exactly `N` whitespace-separated finite numbers.
pub(crate) fn parse_numbers<const N: usize>(text: &str) -> Result<[f64; N], String> {
    if text.contains("${") || text.contains("$(") {
        return Err(XACRO_HINT.to_owned());
    }
    let tokens: Vec<&str> = text.split_whitespace().collect();
    if tokens.len() != N {
        let what = if N == 1 {
            "one number".to_owned()
        } else {
            format!("{N} numbers")
        };
        return Err(format!("expected {what}, found {} tokens", tokens.len()));
    }
    let mut out = [0.0; N];
    for (k, t) in tokens.iter().enumerate() {
        let v: f64 = t.parse().map_err(|_| format!("`{t}` is not a number"))?;
        if !v.is_finite() {
            return Err(format!("`{t}` is not a finite number"));
        }
        out[k] = v;
    }
    Ok(out)
}
