//! Reading the URDF: links become [`Body`]s at their design pose in the vehicle frame,
//! joints become [`Joint`]s. The text is first checked strictly
//! ([`super::urdf_schema`]: elements, attributes, numbers, names, roots, with line and
//! column), then read by urdf-rs; mesh files must exist. Values are checked by
//! [`super::validate`].

use std::collections::HashMap;
use std::path::Path;

use nalgebra::{Isometry3, Matrix3, Point3, Translation3, UnitQuaternion, Vector3};

use super::body::{Body, BodyRole, Joint, JointKind, Shape, Visual};
use super::error::ModelError;
use super::{Plates, links};

/// Bodies and joints read from a URDF.
pub(crate) struct UrdfModel {
    pub robot_name: String,
    pub bodies: Vec<Body>,
    pub joints: Vec<Joint>,
    /// The mesh files the visuals use, resolved.
    pub meshes: Vec<std::path::PathBuf>,
    /// Valid URDF that truckride does not use.
    pub warnings: Vec<String>,
}

fn pose(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = p.xyz.0;
    let [r, pi, ya] = p.rpy.0;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(r, pi, ya),
    )
}

/// The 1-based line of the first occurrence of `needle` in `text`.
pub(crate) fn line_of(text: &str, needle: &str) -> Option<usize> {
    text.find(needle)
        .map(|at| text[..at].bytes().filter(|&b| b == b'\n').count() + 1)
}

pub(crate) fn read(path: &Path, plates: &Plates) -> Result<UrdfModel, ModelError> {
    let text = super::read_text(path)?;
    parse(&text, path, plates)
}

/// A URDF being read: its text (for the lines of messages), its path, what urdf-rs made
/// of it.
struct Reader<'a> {
    text: &'a str,
    path: &'a Path,
    robot: urdf_rs::Robot,
    /// The truck's plates (its axles), by which links are known.
    plates: &'a Plates,
}

impl Reader<'_> {
    fn link_line(&self, name: &str) -> Option<usize> {
        line_of(self.text, &format!("<link name=\"{name}\""))
    }

    fn joint_line(&self, name: &str) -> Option<usize> {
        line_of(self.text, &format!("<joint name=\"{name}\""))
    }

    /// Each link declared once, each joint between declared links, each link with one
    /// parent joint at most: the parent joint of each child link.
    fn parent_joints(&self) -> Result<HashMap<&str, &urdf_rs::Joint>, ModelError> {
        let mut names = HashMap::new();
        for (i, l) in self.robot.links.iter().enumerate() {
            if names.insert(l.name.as_str(), i).is_some() {
                return Err(ModelError::BadLink {
                    path: self.path.to_path_buf(),
                    line: self.link_line(&l.name),
                    link: l.name.clone(),
                    problem: "declared twice".into(),
                });
            }
        }
        // Parent of each link, through its joint.
        let mut parent_joint: HashMap<&str, &urdf_rs::Joint> = HashMap::new();
        for j in &self.robot.joints {
            for end in [&j.parent.link, &j.child.link] {
                if !names.contains_key(end.as_str()) {
                    return Err(ModelError::BadJoint {
                        path: self.path.to_path_buf(),
                        line: self.joint_line(&j.name),
                        joint: j.name.clone(),
                        problem: format!("refers to link '{end}', which the URDF does not declare"),
                    });
                }
            }
            if parent_joint.insert(j.child.link.as_str(), j).is_some() {
                return Err(ModelError::BadJoint {
                    path: self.path.to_path_buf(),
                    line: self.joint_line(&j.name),
                    joint: j.name.clone(),
                    problem: format!("link '{}' has a second parent joint", j.child.link),
                });
            }
        }

        Ok(parent_joint)
    }

    /// The design pose of each link in the vehicle frame: the chain of joint origins from
    /// the root.
    fn poses(
        &self,
        parent_joint: &HashMap<&str, &urdf_rs::Joint>,
    ) -> Result<HashMap<&str, Isometry3<f64>>, ModelError> {
        let mut vehicle_from_link: HashMap<&str, Isometry3<f64>> = HashMap::new();
        for l in &self.robot.links {
            let mut chain = Vec::new();
            let mut at = l.name.as_str();
            while let Some(j) = parent_joint.get(at) {
                if chain.len() > self.robot.links.len() {
                    return Err(ModelError::BadJoint {
                        path: self.path.to_path_buf(),
                        line: self.joint_line(&j.name),
                        joint: j.name.clone(),
                        problem: "the joints form a loop".into(),
                    });
                }
                chain.push(pose(&j.origin));
                at = j.parent.link.as_str();
            }
            let mut iso = Isometry3::identity();
            for p in chain.iter().rev() {
                iso *= p;
            }
            vehicle_from_link.insert(l.name.as_str(), iso);
        }

        Ok(vehicle_from_link)
    }

    /// Every link as a body at its design pose, its inertia in the vehicle frame, its
    /// visuals.
    fn bodies(&self, vehicle_from_link: &HashMap<&str, Isometry3<f64>>) -> Vec<Body> {
        let materials: HashMap<&str, [f32; 4]> = self
            .robot
            .materials
            .iter()
            .filter_map(|m| m.color.as_ref().map(|c| (m.name.as_str(), rgba(&c.rgba.0))))
            .collect();

        let mut bodies = Vec::with_capacity(self.robot.links.len());
        for l in &self.robot.links {
            // A link the models do not know by name (an engine, a frame part, a seat's frame)
            // is another body that moves under its elements' forces.
            let role = links::role_of(&l.name, self.plates).unwrap_or(BodyRole::Other);
            let frame = vehicle_from_link[l.name.as_str()];
            let inertial_frame = frame * pose(&l.inertial.origin);
            let i = &l.inertial.inertia;
            let local = Matrix3::new(
                i.ixx, i.ixy, i.ixz, //
                i.ixy, i.iyy, i.iyz, //
                i.ixz, i.iyz, i.izz,
            );
            let r = inertial_frame.rotation.to_rotation_matrix();
            let inertia = r.matrix() * local * r.matrix().transpose();
            let visuals = l
                .visual
                .iter()
                .enumerate()
                .map(|(k, v)| Visual {
                    name: v.name.clone().unwrap_or_else(|| format!("{}_{k}", l.name)),
                    shape: shape(&v.geometry),
                    link_from_visual: pose(&v.origin),
                    rgba: v
                        .material
                        .as_ref()
                        .and_then(|m| {
                            m.color
                                .as_ref()
                                .map(|c| rgba(&c.rgba.0))
                                .or_else(|| materials.get(m.name.as_str()).copied())
                        })
                        .unwrap_or([0.6, 0.6, 0.6, 1.0]),
                })
                .collect();
            bodies.push(Body {
                name: l.name.clone(),
                role,
                mass_kg: l.inertial.mass.value,
                inertia_kg_m2: inertia,
                cg_m: Point3::from(inertial_frame.translation.vector),
                vehicle_from_link: frame,
                visuals,
                urdf_line: self.link_line(&l.name),
            });
        }

        bodies
    }

    /// Every joint, its axis in the vehicle frame; a plate's joint (its actuator) with a
    /// `<limit>` that makes sense.
    fn joints(
        &self,
        vehicle_from_link: &HashMap<&str, Isometry3<f64>>,
    ) -> Result<Vec<Joint>, ModelError> {
        self.robot
        .joints
        .iter()
        .map(|j| {
            let kind = match j.joint_type {
                urdf_rs::JointType::Floating => JointKind::Floating,
                urdf_rs::JointType::Prismatic => JointKind::Prismatic,
                urdf_rs::JointType::Revolute | urdf_rs::JointType::Continuous => {
                    JointKind::Revolute
                }
                urdf_rs::JointType::Fixed => JointKind::Fixed,
                urdf_rs::JointType::Planar => JointKind::Planar,
                urdf_rs::JointType::Spherical => {
                    return Err(ModelError::BadJoint {
                        path: self.path.to_path_buf(),
                        line: self.joint_line(&j.name),
                        joint: j.name.clone(),
                        problem: "spherical joints are not supported".into(),
                    });
                }
            };
            let parent_frame = vehicle_from_link[j.parent.link.as_str()] * pose(&j.origin);
            let axis_local = Vector3::from(j.axis.xyz.0);
            let axis = parent_frame.rotation * axis_local;
            let norm = axis.norm();
            if !(norm.is_finite() && norm > 0.0) {
                return Err(ModelError::BadJoint {
                    path: self.path.to_path_buf(),
                    line: self.joint_line(&j.name),
                    joint: j.name.clone(),
                    problem: "its axis is zero or not finite".into(),
                });
            }
            let moving = matches!(kind, JointKind::Prismatic | JointKind::Revolute);
            // A plate's joint is its actuator: its <limit> is the rig's stroke, velocity and
            // force, so one that is missing or makes no sense is refused, not dropped.
            if let Some(plate) = self.plates.by_link(&j.child.link) {
                let bad = |problem: String| ModelError::BadJoint {
                    path: self.path.to_path_buf(),
                    line: self.joint_line(&j.name),
                    joint: j.name.clone(),
                    problem: format!(
                        "plate '{}' (its actuator): {problem}",
                        self.plates.name(plate)
                    ),
                };
                let element = self.text
                    .find(&format!("<joint name=\"{}\"", j.name))
                    .map(|at| {
                        let rest = &self.text[at..];
                        &rest[..rest.find("</joint>").unwrap_or(rest.len())]
                    })
                    .unwrap_or_default();
                let l = &j.limit;
                if !element.contains("<limit") {
                    return Err(bad(
                        "no <limit>: a plate's actuator has a stroke (lower, upper, m), a velocity (m/s) and a force (effort, N); URDF requires <limit> on a prismatic joint".into(),
                    ));
                }
                if !(l.lower < 0.0 && l.upper > 0.0) {
                    return Err(bad(format!(
                        "<limit> lower = {} m, upper = {} m leaves the plate no stroke about its design height (lower < 0 < upper, e.g. -0.125 and 0.125)",
                        l.lower, l.upper
                    )));
                }
                if l.velocity <= 0.0 {
                    return Err(bad(format!(
                        "<limit> velocity {} m/s: an actuator's velocity limit must be positive",
                        l.velocity
                    )));
                }
                if l.effort <= 0.0 {
                    return Err(bad(format!(
                        "<limit> effort {} N: an actuator's force limit must be positive",
                        l.effort
                    )));
                }
            }
            let limits = moving
                .then_some((j.limit.lower, j.limit.upper))
                .filter(|(lo, hi)| lo < hi);
            let positive = |v: f64| (moving && v.is_finite() && v > 0.0).then_some(v);
            Ok(Joint {
                name: j.name.clone(),
                kind,
                parent: j.parent.link.clone(),
                child: j.child.link.clone(),
                axis: axis / norm,
                limits,
                effort_limit: positive(j.limit.effort),
                velocity_limit: positive(j.limit.velocity),
            })
        })
        .collect::<Result<Vec<_>, _>>()
    }

    /// The mesh files of the visuals, relative to the URDF (or `file://` and absolute):
    /// they must exist now, not when a recording is written.
    fn meshes(&self, bodies: &[Body]) -> Result<Vec<std::path::PathBuf>, ModelError> {
        let dir = self.path.parent().unwrap_or(Path::new("."));
        let mut meshes = Vec::new();
        for b in bodies {
            for v in &b.visuals {
                if let Shape::Mesh { filename, .. } = &v.shape {
                    let file = filename.strip_prefix("file://").unwrap_or(filename);
                    if file.starts_with("package://") {
                        return Err(ModelError::BadLink {
                            path: self.path.to_path_buf(),
                            line: line_of(self.text, filename),
                            link: b.name.clone(),
                            problem: format!(
                                "mesh '{filename}': package:// paths need a ROS package search path; give the file relative to the URDF"
                            ),
                        });
                    }
                    let resolved = dir.join(file);
                    if !resolved.is_file() {
                        return Err(ModelError::BadLink {
                            path: self.path.to_path_buf(),
                            line: line_of(self.text, filename),
                            link: b.name.clone(),
                            problem: format!(
                                "mesh file '{filename}' does not exist ({})",
                                resolved.display()
                            ),
                        });
                    }
                    meshes.push(resolved);
                }
            }
        }
        Ok(meshes)
    }
}

pub(crate) fn parse(text: &str, path: &Path, plates: &Plates) -> Result<UrdfModel, ModelError> {
    let warnings = super::urdf_schema::check(text, path)?;
    let robot = urdf_rs::read_from_string(text).map_err(|e| ModelError::Syntax {
        path: path.to_path_buf(),
        message: format!("not a valid URDF: {e}"),
    })?;
    let r = Reader {
        text,
        path,
        robot,
        plates,
    };
    let parent_joint = r.parent_joints()?;
    let vehicle_from_link = r.poses(&parent_joint)?;
    let bodies = r.bodies(&vehicle_from_link);
    let joints = r.joints(&vehicle_from_link)?;
    let meshes = r.meshes(&bodies)?;
    Ok(UrdfModel {
        robot_name: r.robot.name.clone(),
        bodies,
        joints,
        meshes,
        warnings,
    })
}

fn rgba(c: &[f64; 4]) -> [f32; 4] {
    [c[0] as f32, c[1] as f32, c[2] as f32, c[3] as f32]
}

fn shape(g: &urdf_rs::Geometry) -> Shape {
    match g {
        urdf_rs::Geometry::Box { size } => Shape::Box {
            size_m: Vector3::from(size.0),
        },
        urdf_rs::Geometry::Cylinder { radius, length } => Shape::Cylinder {
            radius_m: *radius,
            length_m: *length,
        },
        urdf_rs::Geometry::Capsule { radius, length } => Shape::Capsule {
            radius_m: *radius,
            length_m: *length,
        },
        urdf_rs::Geometry::Sphere { radius } => Shape::Sphere { radius_m: *radius },
        urdf_rs::Geometry::Mesh { filename, scale } => Shape::Mesh {
            filename: filename.clone(),
            scale: scale
                .map(|s| Vector3::from(s.0))
                .unwrap_or(Vector3::repeat(1.0)),
        },
    }
}
