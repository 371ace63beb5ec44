//! URDF -> [`Model`]: parsed by `urdf-rs`, converted with our own validation and errors.
//!
//! Fixed joints are merged into their parent body the way rigid-body libraries do: the child's
//! inertia is added to the parent body and the child link becomes a frame on it.

use crate::model::{Frame, Friction, Joint, JointKind, JointLimits, Model};
use crate::spatial::{Inertia, Se3};
use crate::RobotError;
use nalgebra::{Matrix3, Vector3};
use std::collections::HashMap;
use std::path::Path;

impl Model {
    /// Builds a model from a URDF file.
    pub fn from_urdf_file(path: impl AsRef<Path>) -> Result<Model, RobotError> {
        let path = path.as_ref();
        let xml = std::fs::read_to_string(path).map_err(|e| RobotError::Io {
            path: path.to_path_buf(),
            source: e.into(),
        })?;
        Model::from_urdf_str(&xml)
    }

    /// Builds a model from URDF text.
    pub fn from_urdf_str(xml: &str) -> Result<Model, RobotError> {
        let robot = urdf_rs::read_from_string(xml).map_err(|e| RobotError::Parse(e.to_string()))?;
        Model::try_from(&robot)
    }
}

/// A link's inertia in its own frame, validated.
fn link_inertia(link: &urdf_rs::Link) -> Result<Inertia, RobotError> {
    let inertial = &link.inertial;
    let m = inertial.mass.value;
    if !m.is_finite() || m < 0.0 {
        return Err(RobotError::NonPositiveMass {
            link: link.name.clone(),
            mass: m,
        });
    }
    let i = &inertial.inertia;
    let vals = [i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz];
    if vals.iter().any(|x| !x.is_finite()) {
        return Err(RobotError::NonPhysicalInertia {
            link: link.name.clone(),
            why: "non-finite entry",
        });
    }
    let i_frame = Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    );
    let eig = i_frame.symmetric_eigenvalues();
    let scale = eig.amax().max(1e-12);
    if eig.min() < -1e-9 * scale {
        return Err(RobotError::NonPhysicalInertia {
            link: link.name.clone(),
            why: "not positive semidefinite",
        });
    }
    let (a, b, c) = (eig[0], eig[1], eig[2]);
    let tol = 1e-9 * scale;
    if a + b < c - tol || a + c < b - tol || b + c < a - tol {
        return Err(RobotError::NonPhysicalInertia {
            link: link.name.clone(),
            why: "principal moments violate the triangle inequality",
        });
    }
    if m == 0.0 && scale > 1e-12 {
        return Err(RobotError::NonPositiveMass {
            link: link.name.clone(),
            mass: m,
        });
    }
    let origin = Se3::from_rpy_xyz(*inertial.origin.rpy, *inertial.origin.xyz);
    let i_c = origin.rotation * i_frame * origin.rotation.transpose();
    Ok(Inertia::from_com(m, origin.translation, i_c))
}

fn joint_limits(j: &urdf_rs::Joint, kind: JointKind) -> Result<JointLimits, RobotError> {
    let l = &j.limit;
    let inf_if_zero = |x: f64| {
        if x > 0.0 && x.is_finite() {
            x
        } else {
            f64::INFINITY
        }
    };
    let (lower, upper) = match kind {
        JointKind::Continuous => (f64::NEG_INFINITY, f64::INFINITY),
        _ => (l.lower, l.upper),
    };
    if !(lower <= upper) {
        return Err(RobotError::BadLimits {
            joint: j.name.clone(),
            lower,
            upper,
        });
    }
    Ok(JointLimits {
        lower,
        upper,
        velocity: inf_if_zero(l.velocity),
        effort: inf_if_zero(l.effort),
    })
}

impl TryFrom<&urdf_rs::Robot> for Model {
    type Error = RobotError;

    fn try_from(robot: &urdf_rs::Robot) -> Result<Model, RobotError> {
        if robot.links.is_empty() {
            return Err(RobotError::Parse("the robot has no links".into()));
        }
        let mut links: HashMap<&str, usize> = HashMap::new();
        for (k, l) in robot.links.iter().enumerate() {
            if links.insert(l.name.as_str(), k).is_some() {
                return Err(RobotError::DuplicateLink(l.name.clone()));
            }
        }
        let mut seen_joints = HashMap::new();
        let mut parent_of: HashMap<&str, usize> = HashMap::new();
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); robot.links.len()];
        for (k, j) in robot.joints.iter().enumerate() {
            if seen_joints.insert(j.name.as_str(), k).is_some() {
                return Err(RobotError::DuplicateJoint(j.name.clone()));
            }
            for link in [&j.parent.link, &j.child.link] {
                if !links.contains_key(link.as_str()) {
                    return Err(RobotError::UnknownLink {
                        joint: j.name.clone(),
                        link: link.clone(),
                    });
                }
            }
            if parent_of.insert(j.child.link.as_str(), k).is_some() {
                return Err(RobotError::Loop(j.child.link.clone()));
            }
            children[links[j.parent.link.as_str()]].push(k);
        }
        let roots: Vec<&urdf_rs::Link> = robot
            .links
            .iter()
            .filter(|l| !parent_of.contains_key(l.name.as_str()))
            .collect();
        if roots.len() != 1 {
            // No root at all means every link has a parent: the joints form a cycle.
            if roots.is_empty() {
                if let Some(l) = robot.links.first() {
                    return Err(RobotError::Loop(l.name.clone()));
                }
            }
            return Err(RobotError::Roots(
                roots.iter().map(|l| l.name.clone()).collect(),
            ));
        }
        let root = roots[0];

        let mut model = Model {
            name: robot.name.clone(),
            joints: Vec::new(),
            inertias: Vec::new(),
            frames: vec![Frame {
                name: root.name.clone(),
                parent: None,
                placement: Se3::identity(),
            }],
            gravity: Vector3::new(0.0, 0.0, -9.81),
        };
        // Joints are numbered in the order Pinocchio's URDF parser gives them, so a q vector
        // means the same in both: depth-first from the root, and at every link its child joints
        // in name order (urdfdom keeps a link's children in a map keyed by joint name).
        for c in children.iter_mut() {
            c.sort_by(|&a, &b| robot.joints[a].name.cmp(&robot.joints[b].name));
        }
        let root_idx = links[root.name.as_str()];
        let mut visited = vec![false; robot.links.len()];
        visited[root_idx] = true;
        // (URDF joint, the body its parent link belongs to, that link's placement in the body).
        let mut stack: Vec<(usize, Option<usize>, Se3)> = children[root_idx]
            .iter()
            .rev()
            .map(|&j| (j, None, Se3::identity()))
            .collect();
        while let Some((jk, body, link_in_body)) = stack.pop() {
            let j = &robot.joints[jk];
            let child = links[j.child.link.as_str()];
            if std::mem::replace(&mut visited[child], true) {
                return Err(RobotError::Loop(robot.links[child].name.clone()));
            }
            let origin = link_in_body.compose(&Se3::from_rpy_xyz(*j.origin.rpy, *j.origin.xyz));
            let kind = match j.joint_type {
                urdf_rs::JointType::Revolute => JointKind::Revolute,
                urdf_rs::JointType::Continuous => JointKind::Continuous,
                urdf_rs::JointType::Prismatic => JointKind::Prismatic,
                urdf_rs::JointType::Fixed => {
                    let inertia = link_inertia(&robot.links[child])?;
                    if let Some(b) = body {
                        model.inertias[b] = model.inertias[b].add(&inertia.transformed(&origin));
                    }
                    model.frames.push(Frame {
                        name: robot.links[child].name.clone(),
                        parent: body,
                        placement: origin,
                    });
                    model.frames.push(Frame {
                        name: j.name.clone(),
                        parent: body,
                        placement: origin,
                    });
                    for &ck in children[child].iter().rev() {
                        stack.push((ck, body, origin));
                    }
                    continue;
                }
                ref other => {
                    return Err(RobotError::UnsupportedJoint {
                        joint: j.name.clone(),
                        kind: format!("{other:?}").to_lowercase(),
                    })
                }
            };
            let axis = Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]);
            let norm = axis.norm();
            if !(norm.is_finite() && norm > 1e-12) {
                return Err(RobotError::BadAxis(j.name.clone()));
            }
            let index = model.joints.len();
            model.joints.push(Joint {
                name: j.name.clone(),
                kind,
                axis: axis / norm,
                parent: body,
                placement: origin,
                limits: joint_limits(j, kind)?,
                friction: j
                    .dynamics
                    .as_ref()
                    .map(|d| Friction {
                        coulomb: d.friction,
                        viscous: d.damping,
                    })
                    .unwrap_or_default(),
                link: robot.links[child].name.clone(),
            });
            model.inertias.push(link_inertia(&robot.links[child])?);
            model.frames.push(Frame {
                name: j.name.clone(),
                parent: Some(index),
                placement: Se3::identity(),
            });
            model.frames.push(Frame {
                name: robot.links[child].name.clone(),
                parent: Some(index),
                placement: Se3::identity(),
            });
            for &ck in children[child].iter().rev() {
                stack.push((ck, Some(index), Se3::identity()));
            }
        }
        if let Some(k) = visited.iter().position(|v| !v) {
            // Unreachable from the root although it has a parent: it sits on a cycle.
            return Err(RobotError::Loop(robot.links[k].name.clone()));
        }
        // A massless moving link is fine while something it carries has mass (a universal
        // joint built from two revolutes, a virtual link); a moving subtree with no mass at all
        // makes the dynamics singular. Preorder numbering lets children accumulate into parents.
        let mut subtree_mass: Vec<f64> = model.inertias.iter().map(|i| i.mass).collect();
        for k in (0..model.joints.len()).rev() {
            if let Some(p) = model.joints[k].parent {
                subtree_mass[p] += subtree_mass[k];
            }
        }
        for (k, j) in model.joints.iter().enumerate() {
            if !(subtree_mass[k] > 0.0) {
                return Err(RobotError::MissingInertial {
                    link: j.link.clone(),
                    joint: j.name.clone(),
                });
            }
        }
        Ok(model)
    }
}
