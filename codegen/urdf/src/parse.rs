//! URDF text → [`Urdf`]: reads links and joints from the element tree, checks every
//! number, then validates the tree topology and the inertias.

use crate::error::UrdfError;
use crate::inertia_validation::validate_mass;
use crate::model::{Inertial, Joint, JointType, Limit, Link, Mimic, Origin, Urdf};
use crate::topology::build_topology;
use crate::xml_tree::{read_element_tree, Element};

/// Parses and validates a URDF document (links, joints, inertias, tree topology).
pub fn parse_urdf(text: &str) -> Result<Urdf, UrdfError> {
    let root = read_element_tree(text)?;
    if root.name != "robot" {
        return Err(UrdfError::NotARobot {
            line: root.line,
            found: root.name,
        });
    }
    // A missing robot name is a warning (ur3.urdf has none): the robot is called "robot".
    let missing_name = required_attribute(&root, "robot", "name").err();
    let name = root.attribute("name").unwrap_or("robot").to_owned();
    let links = root
        .children_named("link")
        .map(read_link)
        .collect::<Result<Vec<_>, _>>()?;
    let joints = root
        .children_named("joint")
        .map(read_joint)
        .collect::<Result<Vec<_>, _>>()?;
    if links.is_empty() {
        return Err(UrdfError::NoLinks { robot: name });
    }
    // Masses are checked everywhere; inertia tensors only where they enter a model
    // (`Urdf::chain`, `Urdf::tree`), since links lumped into the base never move.
    for link in &links {
        if let Some(inertial) = &link.inertial {
            validate_mass(&link.name, link.line, inertial)?;
        }
    }
    let mut urdf = build_topology(name, links, joints)?;
    urdf.warnings.extend(missing_name);
    Ok(urdf)
}

fn required_attribute<'a>(
    element: &'a Element,
    description: &str,
    attribute: &str,
) -> Result<&'a str, UrdfError> {
    element
        .attribute(attribute)
        .ok_or_else(|| UrdfError::MissingAttribute {
            element: description.to_owned(),
            attribute: attribute.to_owned(),
            line: element.line,
        })
}

fn required_child<'a>(
    element: &'a Element,
    description: &str,
    child: &str,
) -> Result<&'a Element, UrdfError> {
    element
        .child(child)
        .ok_or_else(|| UrdfError::MissingElement {
            element: description.to_owned(),
            child: child.to_owned(),
            line: element.line,
        })
}

/// Parses exactly `N` whitespace-separated finite numbers.
fn parse_numbers<const N: usize>(
    text: &str,
    description: &str,
    attribute: &str,
    line: usize,
) -> Result<[f64; N], UrdfError> {
    let mut out = [0.0; N];
    let mut found = 0;
    for token in text.split_whitespace() {
        let value: f64 = token.parse().map_err(|_| UrdfError::InvalidNumber {
            element: description.to_owned(),
            attribute: attribute.to_owned(),
            value: text.to_owned(),
            line,
        })?;
        if !value.is_finite() {
            return Err(UrdfError::NonFinite {
                element: description.to_owned(),
                attribute: attribute.to_owned(),
                value: text.to_owned(),
                line,
            });
        }
        if let Some(slot) = out.get_mut(found) {
            *slot = value;
        }
        found += 1;
    }
    if found != N {
        return Err(UrdfError::WrongNumberCount {
            element: description.to_owned(),
            attribute: attribute.to_owned(),
            value: text.to_owned(),
            expected: N,
            found,
            line,
        });
    }
    Ok(out)
}

/// Parses a single finite number.
fn parse_number(
    text: &str,
    description: &str,
    attribute: &str,
    line: usize,
) -> Result<f64, UrdfError> {
    parse_numbers::<1>(text, description, attribute, line).map(|[v]| v)
}

/// An optional numeric attribute with a default.
fn number_or(
    element: &Element,
    description: &str,
    attribute: &str,
    default: f64,
) -> Result<f64, UrdfError> {
    element.attribute(attribute).map_or(Ok(default), |text| {
        parse_number(text, description, attribute, element.line)
    })
}

/// A required numeric attribute.
fn required_number(
    element: &Element,
    description: &str,
    attribute: &str,
) -> Result<f64, UrdfError> {
    let text = required_attribute(element, description, attribute)?;
    parse_number(text, description, attribute, element.line)
}

/// `<origin xyz rpy>` (both optional, default 0); a missing element is the identity.
fn read_origin(parent: &Element, owner: &str) -> Result<Origin, UrdfError> {
    let Some(origin) = parent.child("origin") else {
        return Ok(Origin::default());
    };
    let description = format!("{owner} <origin>");
    let mut out = Origin::default();
    if let Some(text) = origin.attribute("xyz") {
        out.xyz = parse_numbers(text, &description, "xyz", origin.line)?;
    }
    if let Some(text) = origin.attribute("rpy") {
        out.rpy = parse_numbers(text, &description, "rpy", origin.line)?;
    }
    Ok(out)
}

fn read_link(element: &Element) -> Result<Link, UrdfError> {
    let name = required_attribute(element, "link", "name")?.to_owned();
    let owner = format!("link '{name}'");
    let inertial = element
        .child("inertial")
        .map(|inertial| read_inertial(inertial, &owner))
        .transpose()?;
    Ok(Link {
        name,
        inertial,
        line: element.line,
    })
}

fn read_inertial(element: &Element, owner: &str) -> Result<Inertial, UrdfError> {
    let origin = read_origin(element, owner)?;
    let mass_description = format!("{owner} <mass>");
    let mass = required_child(element, owner, "mass")?;
    let mass = required_number(mass, &mass_description, "value")?;
    let inertia_description = format!("{owner} <inertia>");
    let inertia = required_child(element, owner, "inertia")?;
    let mut moments = [0.0; 6];
    for (slot, key) in moments
        .iter_mut()
        .zip(["ixx", "ixy", "ixz", "iyy", "iyz", "izz"])
    {
        *slot = required_number(inertia, &inertia_description, key)?;
    }
    let [ixx, ixy, ixz, iyy, iyz, izz] = moments;
    Ok(Inertial {
        origin,
        mass,
        inertia: [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]],
    })
}

fn read_joint(element: &Element) -> Result<Joint, UrdfError> {
    let name = required_attribute(element, "joint", "name")?.to_owned();
    let owner = format!("joint '{name}'");
    let kind_text = required_attribute(element, &owner, "type")?;
    let kind = match kind_text {
        "revolute" => JointType::Revolute,
        "continuous" => JointType::Continuous,
        "prismatic" => JointType::Prismatic,
        "fixed" => JointType::Fixed,
        "floating" | "planar" => {
            return Err(UrdfError::UnsupportedJointType {
                joint: name,
                kind: kind_text.to_owned(),
                line: element.line,
            })
        }
        other => {
            return Err(UrdfError::UnknownJointType {
                joint: name,
                kind: other.to_owned(),
                line: element.line,
            })
        }
    };
    let parent_description = format!("{owner} <parent>");
    let parent = required_child(element, &owner, "parent")?;
    let parent = required_attribute(parent, &parent_description, "link")?.to_owned();
    let child_description = format!("{owner} <child>");
    let child = required_child(element, &owner, "child")?;
    let child = required_attribute(child, &child_description, "link")?.to_owned();
    let origin = read_origin(element, &owner)?;
    let axis = read_axis(element, &owner, &name, kind)?;
    let limit = element
        .child("limit")
        .map(|limit| read_limit(limit, &owner, &name, kind))
        .transpose()?;
    let mimic = element
        .child("mimic")
        .map(|mimic| read_mimic(mimic, &owner))
        .transpose()?;
    Ok(Joint {
        name,
        kind,
        parent,
        child,
        origin,
        axis,
        limit,
        mimic,
        line: element.line,
    })
}

/// `<axis xyz>` normalised (default x); a zero axis on a movable joint is an error.
fn read_axis(
    element: &Element,
    owner: &str,
    name: &str,
    kind: JointType,
) -> Result<[f64; 3], UrdfError> {
    let Some(axis) = element.child("axis") else {
        return Ok([1.0, 0.0, 0.0]);
    };
    let description = format!("{owner} <axis>");
    let text = required_attribute(axis, &description, "xyz")?;
    let xyz: [f64; 3] = parse_numbers(text, &description, "xyz", axis.line)?;
    let norm = xyz.iter().map(|v| v * v).sum::<f64>().sqrt();
    if norm > 0.0 && norm.is_finite() {
        Ok(xyz.map(|v| v / norm))
    } else if kind == JointType::Fixed {
        Ok([1.0, 0.0, 0.0])
    } else {
        Err(UrdfError::ZeroAxis {
            joint: name.to_owned(),
            line: axis.line,
        })
    }
}

fn read_limit(
    element: &Element,
    owner: &str,
    name: &str,
    kind: JointType,
) -> Result<Limit, UrdfError> {
    let description = format!("{owner} <limit>");
    let limit = Limit {
        lower: number_or(element, &description, "lower", 0.0)?,
        upper: number_or(element, &description, "upper", 0.0)?,
        effort: number_or(element, &description, "effort", f64::INFINITY)?,
        velocity: number_or(element, &description, "velocity", f64::INFINITY)?,
    };
    let invalid = |problem: String| UrdfError::InvalidLimit {
        joint: name.to_owned(),
        problem,
        line: element.line,
    };
    let bounded = matches!(kind, JointType::Revolute | JointType::Prismatic);
    if bounded && limit.lower > limit.upper {
        return Err(invalid(format!(
            "lower {} > upper {}",
            limit.lower, limit.upper
        )));
    }
    if limit.effort < 0.0 {
        return Err(invalid(format!("negative effort {}", limit.effort)));
    }
    if limit.velocity < 0.0 {
        return Err(invalid(format!("negative velocity {}", limit.velocity)));
    }
    Ok(limit)
}

fn read_mimic(element: &Element, owner: &str) -> Result<Mimic, UrdfError> {
    let description = format!("{owner} <mimic>");
    Ok(Mimic {
        joint: required_attribute(element, &description, "joint")?.to_owned(),
        multiplier: number_or(element, &description, "multiplier", 1.0)?,
        offset: number_or(element, &description, "offset", 0.0)?,
    })
}
