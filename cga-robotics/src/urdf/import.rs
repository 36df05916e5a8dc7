//! The walk from the root link to the tool: chain joints, merged bodies, locked branches and
//! mimic joints (see the [module documentation](super)).

use super::xml::{JointTag, JointType, Origin, Robot};
use super::{rpy_to_rotation, UrdfError, UrdfOptions};
use crate::chain::{
    Body, Chain, Frame, FrameKind, Joint, JointKind, JointLimits, Mimic, ToolFrame,
};
use nalgebra::{Isometry3, Matrix3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use std::collections::{HashMap, HashSet};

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

pub(super) struct Importer<'a> {
    robot: &'a Robot,
    options: &'a UrdfOptions,
    link_index: HashMap<&'a str, usize>,
    joint_index: HashMap<&'a str, usize>,
    /// The parent joint (index into robot.joints) of each link that has one.
    parent_joint: HashMap<&'a str, usize>,
    /// The child joints of each link, in file order.
    child_joints: HashMap<&'a str, Vec<usize>>,
}

impl<'a> Importer<'a> {
    pub(super) fn new(robot: &'a Robot, options: &'a UrdfOptions) -> Result<Self, UrdfError> {
        let mut link_index = HashMap::new();
        for (i, l) in robot.links.iter().enumerate() {
            if link_index.insert(l.name.as_str(), i).is_some() {
                return Err(UrdfError::DuplicateLink(l.name.clone()));
            }
        }
        let mut joint_index = HashMap::new();
        let mut parent_joint: HashMap<&str, usize> = HashMap::new();
        let mut child_joints: HashMap<&str, Vec<usize>> = HashMap::new();
        for (i, j) in robot.joints.iter().enumerate() {
            if joint_index.insert(j.name.as_str(), i).is_some() {
                return Err(UrdfError::DuplicateJoint(j.name.clone()));
            }
            for link in [&j.parent, &j.child] {
                if !link_index.contains_key(link.as_str()) {
                    return Err(UrdfError::UnknownLink {
                        joint: j.name.clone(),
                        link: link.clone(),
                    });
                }
            }
            if j.parent == j.child {
                return Err(UrdfError::Cycle {
                    links: vec![j.parent.clone(), j.child.clone()],
                });
            }
            if let Some(&other) = parent_joint.get(j.child.as_str()) {
                return Err(UrdfError::MultipleParents {
                    link: j.child.clone(),
                    joints: vec![robot.joints[other].name.clone(), j.name.clone()],
                });
            }
            parent_joint.insert(j.child.as_str(), i);
            child_joints.entry(j.parent.as_str()).or_default().push(i);
        }
        // every <mimic> must name a joint of the file (wherever it is)
        for j in &robot.joints {
            if let Some(m) = &j.mimic {
                let problem = if !joint_index.contains_key(m.joint.as_str()) {
                    Some("which is not in the URDF")
                } else if m.joint == j.name {
                    Some("itself")
                } else {
                    None
                };
                if let Some(problem) = problem {
                    return Err(UrdfError::BadMimic {
                        joint: j.name.clone(),
                        line: m.line,
                        leader: m.joint.clone(),
                        problem: problem.to_owned(),
                    });
                }
            }
        }
        for (name, &q) in &options.locked_joints {
            if !joint_index.contains_key(name.as_str()) {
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
            joint_index,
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

    /// The joints from the root to `tool_link` (root first) and the root link.
    fn path_to(&self, tool_link: &'a str) -> Result<(Vec<usize>, &'a str), UrdfError> {
        let robot = self.robot;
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
            link = robot.joints[j].parent.as_str();
            if let Some(&start) = seen.get(link) {
                // visited[start] == link: the cycle runs link -> … -> link (parent first)
                let mut links: Vec<String> = visited[start..]
                    .iter()
                    .rev()
                    .map(|s| s.to_string())
                    .collect();
                links.insert(0, link.to_owned());
                return Err(UrdfError::Cycle { links });
            }
            seen.insert(link, visited.len());
            visited.push(link);
        };
        path.reverse();
        Ok((path, root))
    }

    pub(super) fn build(&self, tool_link: &str) -> Result<Chain, UrdfError> {
        let robot = self.robot;
        let Some((&tool_link, _)) = self.link_index.get_key_value(tool_link) else {
            return Err(UrdfError::MissingToolLink {
                link: tool_link.to_owned(),
                known: self.known_links(),
                total: robot.links.len(),
            });
        };
        if let Some(root) = &self.options.root_link {
            if !self.link_index.contains_key(root.as_str()) {
                return Err(UrdfError::MissingRootLink {
                    link: root.clone(),
                    known: self.known_links(),
                    total: robot.links.len(),
                });
            }
        }
        let (path, root) = self.path_to(tool_link)?;

        // The body index of each unlocked movable joint of the chain.
        let mut body_of_joint: HashMap<usize, usize> = HashMap::new();
        for &j in &path {
            let joint = &robot.joints[j];
            if joint.kind.is_movable() && !self.options.locked_joints.contains_key(&joint.name) {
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
        let on_chain: HashSet<&str> = body_of_joint
            .keys()
            .map(|&j| robot.joints[j].name.as_str())
            .collect();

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
                let child = joint.child.as_str();
                let on_path = body_of_joint.get(&j).copied();
                let mut locked = self.options.locked_joints.get(&joint.name).copied();
                let kind = joint.kind;
                let movable = kind.is_movable();
                let off_base_branch =
                    owner == Owner::Base && on_path.is_none() && !path.contains(&j);
                // Movable or unsupported subtrees off the fixed base cannot affect the chain.
                if off_base_branch && (!kind.is_supported() || (movable && locked.is_none())) {
                    continue;
                }
                check_supported(joint)?;
                let origin = pose_of(&joint.origin);
                let frame = pose * origin;
                if !isometry_finite(&frame) {
                    return Err(UrdfError::NonFinite {
                        item: format!(
                            "the pose of link `{child}` (the origin of joint `{}`, line {}, \
                             composed with those before it)",
                            joint.name, joint.line
                        ),
                    });
                }
                if let Some(k) = on_path {
                    let axis = joint_axis(joint)?;
                    let kind = if kind == JointType::Prismatic {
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
                        mimic: self.mimic_of(joint, &on_chain)?,
                    });
                    body_links[k] = child;
                    stack.push((child, frame, Owner::Body(k)));
                    continue;
                }
                if !movable {
                    stack.push((child, frame, owner));
                    continue;
                }
                if locked.is_none() && self.options.lock_others && !path.contains(&j) {
                    if let Some(m) = joint
                        .mimic
                        .as_ref()
                        .filter(|m| on_chain.contains(m.joint.as_str()))
                    {
                        // the branch would move with the chain: not a serial chain
                        return Err(UrdfError::BadMimic {
                            joint: joint.name.clone(),
                            line: m.line,
                            leader: m.joint.clone(),
                            problem: format!(
                                "a joint of the chain, but `{}` is on a branch off the chain: \
                                 the branch would move with the chain, which a serial chain \
                                 cannot represent; hold it still explicitly with `--lock {}=VALUE`",
                                joint.name, joint.name
                            ),
                        });
                    }
                    locked = Some(0.0);
                }
                if let Some(q) = locked {
                    let axis = joint_axis(joint)?;
                    let motion = if kind == JointType::Prismatic {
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
                        kind: kind.name().to_owned(),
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
                body: None,
            },
            parents: Vec::new(),
            frames: Vec::new(),
            base: if base.is_massless() { None } else { Some(base) },
        };
        chain.validate()?;
        Ok(chain)
    }

    /// The root link of the whole tree: the option's, or the one link without a parent.
    fn tree_root(&self) -> Result<&'a str, UrdfError> {
        let robot = self.robot;
        if let Some(root) = &self.options.root_link {
            return match self.link_index.get_key_value(root.as_str()) {
                Some((&name, _)) => Ok(name),
                None => Err(UrdfError::MissingRootLink {
                    link: root.clone(),
                    known: self.known_links(),
                    total: robot.links.len(),
                }),
            };
        }
        let roots: Vec<&str> = robot
            .links
            .iter()
            .map(|l| l.name.as_str())
            .filter(|l| !self.parent_joint.contains_key(l))
            .collect();
        match roots.as_slice() {
            [root] => Ok(root),
            [] => Err(UrdfError::Cycle {
                links: robot.links.iter().take(8).map(|l| l.name.clone()).collect(),
            }),
            _ => Err(UrdfError::MultipleRoots {
                links: roots.iter().take(8).map(|s| s.to_string()).collect(),
                total: roots.len(),
            }),
        }
    }

    /// The whole tree below the root: every unlocked movable joint a body, depth-first in file
    /// order, fixed and locked joints merged into the body they hang from, every link and
    /// joint a named frame; the tool (`tool_link`, or the last body's link) one of them.
    /// Linear in the size of the file.
    pub(super) fn build_tree(&self, tool_link: Option<&str>) -> Result<Chain, UrdfError> {
        let robot = self.robot;
        let root = self.tree_root()?;
        let movable: HashSet<&str> = robot
            .joints
            .iter()
            .filter(|j| j.kind.is_movable() && !self.options.locked_joints.contains_key(&j.name))
            .map(|j| j.name.as_str())
            .collect();
        let mut joints: Vec<Joint> = Vec::new();
        let mut parents: Vec<Option<usize>> = Vec::new();
        let mut body_links: Vec<&str> = Vec::new();
        let mut parts: Vec<Vec<Part>> = Vec::new();
        let mut base_parts: Vec<Part> = Vec::new();
        let mut frames: Vec<Frame> = Vec::new();
        let mut owner_of: HashMap<&str, (Option<usize>, Isometry3<f64>)> = HashMap::new();
        let mut stack: Vec<Visit<'_>> = vec![(root, Isometry3::identity(), None, None)];
        while let Some((link, pose, parent_owner, via)) = stack.pop() {
            if owner_of.contains_key(link) {
                return Err(UrdfError::Cycle {
                    links: vec![link.to_owned()],
                });
            }
            let mut owner = parent_owner;
            if let Some(j) = via {
                let joint = &robot.joints[j];
                if movable.contains(joint.name.as_str()) {
                    let axis = joint_axis(joint)?;
                    let kind = if joint.kind == JointType::Prismatic {
                        JointKind::Prismatic
                    } else {
                        JointKind::Revolute
                    };
                    let k = joints.len();
                    joints.push(Joint {
                        name: joint.name.clone(),
                        kind,
                        point: Point3::from(pose.translation.vector),
                        direction: Unit::new_normalize(pose.rotation * axis.into_inner()),
                        limits: limits_of(joint),
                        frame: pose,
                        mimic: self.mimic_of(joint, &movable)?,
                    });
                    parents.push(parent_owner);
                    body_links.push(link);
                    parts.push(Vec::new());
                    owner = Some(k);
                }
                frames.push(Frame {
                    name: joint.name.clone(),
                    kind: FrameKind::Joint,
                    body: owner,
                    pose,
                });
            }
            owner_of.insert(link, (owner, pose));
            frames.push(Frame {
                name: link.to_owned(),
                kind: FrameKind::Link,
                body: owner,
                pose,
            });
            if let Some(part) = self.link_part(link, &pose)? {
                match owner {
                    Some(k) => parts[k].push(part),
                    None => base_parts.push(part),
                }
            }
            let children = self
                .child_joints
                .get(link)
                .map_or(&[][..], |v| v.as_slice());
            for &j in children.iter().rev() {
                let joint = &robot.joints[j];
                check_supported(joint)?;
                let mut frame = pose * pose_of(&joint.origin);
                if let Some(&q) = self.options.locked_joints.get(&joint.name) {
                    if joint.kind.is_movable() {
                        frame *= joint_motion(joint, q)?;
                    }
                }
                if !isometry_finite(&frame) {
                    return Err(UrdfError::NonFinite {
                        item: format!(
                            "the pose of link `{}` (the origin of joint `{}`, line {}, \
                             composed with those before it)",
                            joint.child, joint.name, joint.line
                        ),
                    });
                }
                stack.push((joint.child.as_str(), frame, owner, Some(j)));
            }
        }
        if joints.is_empty() {
            return Err(UrdfError::NoMovableJoint {
                root: root.to_owned(),
                tool: tool_link.unwrap_or(root).to_owned(),
            });
        }
        let n = joints.len();
        let tool = match tool_link {
            None => ToolFrame {
                name: body_links[n - 1].to_owned(),
                pose: joints[n - 1].frame,
                body: Some(n - 1),
            },
            Some(name) => {
                let Some(&(owner, pose)) = owner_of.get(name) else {
                    return Err(if self.link_index.contains_key(name) {
                        UrdfError::ToolNotBelowRoot {
                            tool: name.to_owned(),
                            root: root.to_owned(),
                        }
                    } else {
                        UrdfError::MissingToolLink {
                            link: name.to_owned(),
                            known: self.known_links(),
                            total: robot.links.len(),
                        }
                    });
                };
                let Some(body) = owner else {
                    return Err(UrdfError::NoMovableJoint {
                        root: root.to_owned(),
                        tool: name.to_owned(),
                    });
                };
                ToolFrame {
                    name: name.to_owned(),
                    pose,
                    body: Some(body),
                }
            }
        };
        let bodies: Vec<Body> = (0..n)
            .map(|k| {
                combine(
                    body_links[k],
                    &parts[k],
                    Point3::from(joints[k].frame.translation.vector),
                )
            })
            .collect();
        let base = combine(root, &base_parts, Point3::origin());
        let chain = Chain {
            name: robot.name.clone(),
            joints,
            bodies,
            parents,
            frames,
            tool,
            base: if base.is_massless() { None } else { Some(base) },
        };
        chain.validate()?;
        Ok(chain)
    }

    /// The [`Mimic`] of a chain joint: its leader must be an unlocked chain joint that is not
    /// itself a mimic.
    fn mimic_of(
        &self,
        joint: &JointTag,
        on_chain: &HashSet<&str>,
    ) -> Result<Option<Mimic>, UrdfError> {
        let Some(m) = &joint.mimic else {
            return Ok(None);
        };
        let bad = |problem: String| UrdfError::BadMimic {
            joint: joint.name.clone(),
            line: m.line,
            leader: m.joint.clone(),
            problem,
        };
        if let Some(q) = self.options.locked_joints.get(&m.joint) {
            return Err(bad(format!(
                "which is locked (at {q}): lock `{}` too, or unlock `{}`",
                joint.name, m.joint
            )));
        }
        if !on_chain.contains(m.joint.as_str()) {
            return Err(bad(format!(
                "which is not a movable joint of the chain from the root to the tool (a mimic \
                 on the chain must follow a joint of the chain; lock `{}` to hold it still)",
                joint.name
            )));
        }
        let leader = &self.robot.joints[self.joint_index[m.joint.as_str()]];
        if leader.mimic.is_some() {
            return Err(bad("which is itself a mimic joint".to_owned()));
        }
        Ok(Some(Mimic {
            joint: m.joint.clone(),
            multiplier: m.multiplier,
            offset: m.offset,
        }))
    }

    /// The mass properties of `link` (world), `None` if it has no mass and no inertia.
    fn link_part(&self, link: &str, pose: &Isometry3<f64>) -> Result<Option<Part>, UrdfError> {
        let Some(&i) = self.link_index.get(link) else {
            return Ok(None);
        };
        let Some(inertial) = &self.robot.links[i].inertial else {
            return Ok(None);
        };
        let mass = inertial.mass;
        let t = &inertial.inertia;
        let local = Matrix3::new(t[0], t[1], t[2], t[1], t[3], t[4], t[2], t[4], t[5]);
        if mass < 0.0 {
            return Err(UrdfError::NegativeMass {
                link: link.to_owned(),
                line: inertial.line,
                mass,
            });
        }
        if mass == 0.0 && local.iter().all(|&x| x == 0.0) {
            return Ok(None);
        }
        let frame = pose * pose_of(&inertial.origin);
        let r = frame.rotation.to_rotation_matrix().into_inner();
        let part = Part {
            mass,
            com: Point3::from(frame.translation.vector),
            inertia: r * local * r.transpose(),
        };
        let d = part.com.coords;
        let moment = mass * d.norm_squared();
        if !(isometry_finite(&frame)
            && moment.is_finite()
            && part.inertia.iter().all(|x| x.is_finite()))
        {
            return Err(UrdfError::NonFinite {
                item: format!(
                    "the mass properties of link `{link}` (inertial at line {}: mass × distance² \
                     from the root overflows)",
                    inertial.line
                ),
            });
        }
        Ok(Some(part))
    }
}

fn isometry_finite(iso: &Isometry3<f64>) -> bool {
    iso.translation.vector.iter().all(|x| x.is_finite())
        && iso.rotation.coords.iter().all(|x| x.is_finite())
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

/// A link to visit in the tree walk: its name, its pose, the body that carries its parent
/// link (`None`: the base), the joint it hangs from.
type Visit<'a> = (&'a str, Isometry3<f64>, Option<usize>, Option<usize>);

/// The motion of a movable joint at position `q` in its own frame.
fn joint_motion(joint: &JointTag, q: f64) -> Result<Isometry3<f64>, UrdfError> {
    let axis = joint_axis(joint)?;
    Ok(if joint.kind == JointType::Prismatic {
        Isometry3::from_parts(
            Translation3::from(axis.into_inner() * q),
            UnitQuaternion::identity(),
        )
    } else {
        Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&axis, q),
        )
    })
}

fn check_supported(joint: &JointTag) -> Result<(), UrdfError> {
    if joint.kind.is_supported() {
        Ok(())
    } else {
        Err(UrdfError::UnsupportedJointType {
            joint: joint.name.clone(),
            kind: joint.kind.name().to_owned(),
        })
    }
}

/// The unit axis, normalised with a scaled norm (`0 1e300 0` is `+y`, `1e-300 0 0` is `+x`).
fn joint_axis(joint: &JointTag) -> Result<Unit<Vector3<f64>>, UrdfError> {
    let v = Vector3::from(joint.axis);
    let scale = v.amax();
    if scale == 0.0 {
        return Err(UrdfError::ZeroAxis {
            joint: joint.name.clone(),
            line: joint.axis_line,
        });
    }
    Ok(Unit::new_normalize(v / scale))
}

fn limits_of(joint: &JointTag) -> Option<JointLimits> {
    if joint.kind == JointType::Continuous {
        return None;
    }
    let l = joint.limit?;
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
fn pose_of(p: &Origin) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]),
        rpy_to_rotation(p.rpy[0], p.rpy[1], p.rpy[2]),
    )
}
