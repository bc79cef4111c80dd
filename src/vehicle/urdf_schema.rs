//! Strict reading of a URDF, in front of urdf-rs (which silently drops an element it does
//! not know, skips a bad number and takes the last of two same-named links): every element
//! and attribute must be one the URDF specification has in that place, every number
//! well-formed and finite, names unique, exactly one root link. Each problem is reported
//! with its line, column and element. Elements of the specification that truckride does
//! not use (`transmission`, `gazebo`, `calibration`, ...) are skipped with a warning.

use std::collections::{HashMap, HashSet};
use std::path::Path;

use roxmltree::{Document, Node, ParsingOptions};

use super::error::ModelError;
use crate::source::{closest, line_column};

/// Most XML nodes a URDF may have (the truck has about 300).
const MAX_NODES: u32 = 1_000_000;

/// An attribute's kind.
#[derive(Clone, Copy)]
enum Value {
    /// Any text.
    Text,
    /// `n` finite numbers separated by white space.
    Numbers(usize),
    /// One of these words.
    OneOf(&'static [&'static str]),
}

/// An element of the URDF specification: its attributes (name, kind, required) and the
/// elements it may hold (name, most allowed, at least required).
struct Element {
    attributes: &'static [(&'static str, Value, bool)],
    children: &'static [(&'static str, usize, usize)],
}

const ONE: usize = 1;
const MANY: usize = usize::MAX;

const JOINT_TYPES: &[&str] = &[
    "revolute",
    "continuous",
    "prismatic",
    "fixed",
    "floating",
    "planar",
    "spherical",
];

/// URDF elements that truckride does not use: skipped whole, with a warning.
const IGNORED: &[&str] = &[
    "transmission",
    "gazebo",
    "calibration",
    "mimic",
    "safety_controller",
    "dynamics",
    "texture",
];

fn schema(name: &str) -> Option<Element> {
    use Value::{Numbers, OneOf, Text};
    Some(match name {
        "robot" => Element {
            attributes: &[("name", Text, true), ("version", Text, false)],
            children: &[
                ("link", MANY, 1),
                ("joint", MANY, 0),
                ("material", MANY, 0),
                ("transmission", MANY, 0),
                ("gazebo", MANY, 0),
            ],
        },
        "link" => Element {
            attributes: &[("name", Text, true)],
            children: &[
                ("inertial", ONE, 0),
                ("visual", MANY, 0),
                ("collision", MANY, 0),
            ],
        },
        "inertial" => Element {
            attributes: &[],
            children: &[("origin", ONE, 0), ("mass", ONE, 1), ("inertia", ONE, 1)],
        },
        "mass" => Element {
            attributes: &[("value", Numbers(1), true)],
            children: &[],
        },
        "inertia" => Element {
            attributes: &[
                ("ixx", Numbers(1), true),
                ("ixy", Numbers(1), true),
                ("ixz", Numbers(1), true),
                ("iyy", Numbers(1), true),
                ("iyz", Numbers(1), true),
                ("izz", Numbers(1), true),
            ],
            children: &[],
        },
        "visual" => Element {
            attributes: &[("name", Text, false)],
            children: &[
                ("origin", ONE, 0),
                ("geometry", ONE, 1),
                ("material", ONE, 0),
            ],
        },
        "collision" => Element {
            attributes: &[("name", Text, false)],
            children: &[("origin", ONE, 0), ("geometry", ONE, 1)],
        },
        "origin" => Element {
            attributes: &[("xyz", Numbers(3), false), ("rpy", Numbers(3), false)],
            children: &[],
        },
        "geometry" => Element {
            attributes: &[],
            children: &[
                ("box", ONE, 0),
                ("cylinder", ONE, 0),
                ("sphere", ONE, 0),
                ("mesh", ONE, 0),
                ("capsule", ONE, 0),
            ],
        },
        "box" => Element {
            attributes: &[("size", Numbers(3), true)],
            children: &[],
        },
        "cylinder" | "capsule" => Element {
            attributes: &[("radius", Numbers(1), true), ("length", Numbers(1), true)],
            children: &[],
        },
        "sphere" => Element {
            attributes: &[("radius", Numbers(1), true)],
            children: &[],
        },
        "mesh" => Element {
            attributes: &[("filename", Text, true), ("scale", Numbers(3), false)],
            children: &[],
        },
        "material" => Element {
            attributes: &[("name", Text, true)],
            children: &[("color", ONE, 0), ("texture", ONE, 0)],
        },
        "color" => Element {
            attributes: &[("rgba", Numbers(4), true)],
            children: &[],
        },
        "joint" => Element {
            attributes: &[("name", Text, true), ("type", OneOf(JOINT_TYPES), true)],
            children: &[
                ("origin", ONE, 0),
                ("parent", ONE, 1),
                ("child", ONE, 1),
                ("axis", ONE, 0),
                ("limit", ONE, 0),
                ("dynamics", ONE, 0),
                ("calibration", ONE, 0),
                ("mimic", ONE, 0),
                ("safety_controller", ONE, 0),
            ],
        },
        "parent" | "child" => Element {
            attributes: &[("link", Text, true)],
            children: &[],
        },
        "axis" => Element {
            attributes: &[("xyz", Numbers(3), true)],
            children: &[],
        },
        "limit" => Element {
            attributes: &[
                ("lower", Numbers(1), false),
                ("upper", Numbers(1), false),
                ("effort", Numbers(1), true),
                ("velocity", Numbers(1), true),
            ],
            children: &[],
        },
        _ => return None,
    })
}

struct Checker<'a> {
    path: &'a Path,
    text: &'a str,
    warnings: Vec<String>,
}

impl Checker<'_> {
    fn error(&self, node: Node, problem: String) -> ModelError {
        let (line, column) = line_column(self.text, node.range().start);
        // The named element it is in (`link 'cabin'`, `joint 'cabin_free'`), if any.
        let within = node
            .ancestors()
            .skip(1)
            .find(|a| a.is_element() && a.tag_name().name() != "robot" && a.has_attribute("name"))
            .map(|a| {
                format!(
                    " in {} '{}'",
                    a.tag_name().name(),
                    a.attribute("name").unwrap_or_default()
                )
            })
            .unwrap_or_default();
        // The element itself, by its name when it has one (`joint 'cabin_free'`).
        let this = match node.attribute("name") {
            Some(n) if node.tag_name().name() != "robot" => {
                format!("{} '{n}'", node.tag_name().name())
            }
            _ => format!("<{}>{within}", node.tag_name().name()),
        };
        ModelError::At {
            path: self.path.to_path_buf(),
            line,
            column,
            problem: format!("{this}: {problem}"),
        }
    }

    fn element(&mut self, node: Node, spec: &Element) -> Result<(), ModelError> {
        for a in node.attributes() {
            if a.namespace().is_some() || a.name() == "xmlns" {
                continue;
            }
            let Some((_, kind, _)) = spec.attributes.iter().find(|(n, _, _)| *n == a.name()) else {
                let known: Vec<&str> = spec.attributes.iter().map(|(n, _, _)| *n).collect();
                let hint = closest(a.name(), known.iter().copied())
                    .map(|k| format!(" (did you mean '{k}'?)"))
                    .unwrap_or_default();
                return Err(self.error(
                    node,
                    format!(
                        "unknown attribute '{}'{hint}; its attributes are: {}",
                        a.name(),
                        if known.is_empty() {
                            "none".to_string()
                        } else {
                            known.join(", ")
                        }
                    ),
                ));
            };
            match kind {
                Value::Text => {
                    if a.value().trim().is_empty() {
                        return Err(self.error(node, format!("attribute '{}' is empty", a.name())));
                    }
                }
                Value::Numbers(n) => {
                    let parts: Vec<&str> = a.value().split_whitespace().collect();
                    if parts.len() != *n {
                        return Err(self.error(
                            node,
                            format!(
                                "attribute {}=\"{}\" needs {n} number{}, not {}",
                                a.name(),
                                a.value(),
                                if *n == 1 { "" } else { "s" },
                                parts.len()
                            ),
                        ));
                    }
                    for p in parts {
                        match p.parse::<f64>() {
                            Ok(v) if v.is_finite() => {}
                            Ok(_) => {
                                return Err(self.error(
                                    node,
                                    format!(
                                        "attribute {}=\"{}\": '{p}' is not a finite number",
                                        a.name(),
                                        a.value()
                                    ),
                                ));
                            }
                            Err(_) => {
                                return Err(self.error(
                                    node,
                                    format!(
                                        "attribute {}=\"{}\": '{p}' is not a number",
                                        a.name(),
                                        a.value()
                                    ),
                                ));
                            }
                        }
                    }
                }
                Value::OneOf(words) => {
                    if !words.contains(&a.value()) {
                        return Err(self.error(
                            node,
                            format!(
                                "{}=\"{}\" is not one of: {}",
                                a.name(),
                                a.value(),
                                words.join(", ")
                            ),
                        ));
                    }
                }
            }
        }
        for (name, _, required) in spec.attributes {
            if *required && node.attribute(*name).is_none() {
                return Err(self.error(node, format!("the attribute '{name}' is missing")));
            }
        }
        let mut counts: HashMap<&str, usize> = HashMap::new();
        for child in node.children() {
            if child.is_text() {
                let t = child.text().unwrap_or_default();
                if !t.trim().is_empty() {
                    return Err(
                        self.error(node, format!("unexpected text '{}' inside it", t.trim()))
                    );
                }
                continue;
            }
            if !child.is_element() {
                continue;
            }
            let name = child.tag_name().name();
            let Some((_, most, _)) = spec.children.iter().find(|(n, _, _)| *n == name) else {
                let known: Vec<&str> = spec.children.iter().map(|(n, _, _)| *n).collect();
                let hint = closest(name, known.iter().copied())
                    .map(|k| format!(" (did you mean <{k}>?)"))
                    .unwrap_or_default();
                return Err(self.error(
                    child,
                    format!(
                        "is not a URDF element inside <{}>{hint}; the elements there are: {}",
                        node.tag_name().name(),
                        if known.is_empty() {
                            "none".to_string()
                        } else {
                            known
                                .iter()
                                .map(|k| format!("<{k}>"))
                                .collect::<Vec<_>>()
                                .join(", ")
                        }
                    ),
                ));
            };
            let n = counts.entry(name).or_insert(0);
            *n += 1;
            if *n > *most {
                return Err(self.error(
                    child,
                    format!("<{}> may hold only one <{name}>", node.tag_name().name()),
                ));
            }
            if IGNORED.contains(&name) {
                let (line, _) = line_column(self.text, child.range().start);
                self.warnings.push(format!(
                    "{}:{line}: <{name}> is valid URDF but truckride does not use it: ignored",
                    self.path.display()
                ));
                continue;
            }
            let spec = schema(name).expect("every allowed child has a schema");
            self.element(child, &spec)?;
        }
        for (name, _, least) in spec.children {
            if counts.get(name).copied().unwrap_or(0) < *least {
                return Err(self.error(node, format!("it needs a <{name}>")));
            }
        }
        if node.tag_name().name() == "geometry" && counts.values().sum::<usize>() != 1 {
            return Err(self.error(
                node,
                "it needs exactly one shape: <box>, <cylinder>, <sphere>, <mesh> or <capsule>"
                    .into(),
            ));
        }
        Ok(())
    }
}

/// Checks a URDF's text strictly; returns the warnings (elements that are valid URDF but
/// not used).
pub(crate) fn check(text: &str, path: &Path) -> Result<Vec<String>, ModelError> {
    let doc = Document::parse_with_options(
        text,
        ParsingOptions {
            allow_dtd: false,
            nodes_limit: MAX_NODES,
            ..ParsingOptions::default()
        },
    )
    .map_err(|e| {
        let (line, column, problem) = match e {
            roxmltree::Error::UnexpectedEndOfStream | roxmltree::Error::UnclosedRootNode => {
                let (l, c) = line_column(text, text.len());
                (
                    l,
                    c,
                    "the file ends before its XML is complete (is it cut short?)".to_string(),
                )
            }
            _ => {
                let p = e.pos();
                (
                    p.row as usize,
                    p.col as usize,
                    format!("not well-formed XML: {e}"),
                )
            }
        };
        ModelError::At {
            path: path.to_path_buf(),
            line,
            column,
            problem,
        }
    })?;
    let root = doc.root_element();
    let mut checker = Checker {
        path,
        text,
        warnings: Vec::new(),
    };
    if root.tag_name().name() != "robot" {
        return Err(checker.error(root, "a URDF's root element must be <robot>".to_string()));
    }
    checker.element(root, &schema("robot").expect("robot"))?;

    // Unique names, and exactly one root link.
    let named = |tag: &'static str| root.children().filter(move |n| n.has_tag_name(tag));
    for tag in ["link", "joint", "material"] {
        let mut seen: HashSet<&str> = HashSet::new();
        for n in named(tag) {
            let name = n.attribute("name").unwrap_or_default();
            if !seen.insert(name) {
                return Err(checker.error(n, format!("a second {tag} named '{name}'")));
            }
        }
    }
    // Every joint's links are declared.
    let links: HashSet<&str> = named("link").filter_map(|l| l.attribute("name")).collect();
    for j in named("joint") {
        for end in j
            .children()
            .filter(|c| c.has_tag_name("parent") || c.has_tag_name("child"))
        {
            let link = end.attribute("link").unwrap_or_default();
            if !links.contains(link) {
                return Err(checker.error(
                    j,
                    format!(
                        "its {} link '{link}' is not declared in the URDF",
                        end.tag_name().name()
                    ),
                ));
            }
        }
    }
    let children: HashSet<&str> = named("joint")
        .flat_map(|j| j.children().filter(|c| c.has_tag_name("child")))
        .filter_map(|c| c.attribute("link"))
        .collect();
    let roots: Vec<Node> = named("link")
        .filter(|l| !children.contains(l.attribute("name").unwrap_or_default()))
        .collect();
    if roots.len() > 1 {
        let names: Vec<&str> = roots
            .iter()
            .map(|r| r.attribute("name").unwrap_or_default())
            .collect();
        return Err(checker.error(
            roots[1],
            format!(
                "the URDF has {} root links ({}): every link but one must be a joint's child",
                roots.len(),
                names.join(", ")
            ),
        ));
    }
    Ok(checker.warnings)
}
