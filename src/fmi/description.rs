//! What an FMU's `modelDescription.xml` says that a master needs: the FMI version, the
//! co-simulation model identifier (its library's name), the token it checks at
//! instantiation, whether it can get and set its state, and its real variables by
//! causality (FMI 2.0 section 2.2, FMI 3.0 section 2.4).

use super::FmiError;

/// The FMI version of an FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    /// FMI 2.0.
    Two,
    /// FMI 3.0.
    Three,
}

impl FmiVersion {
    /// `2.0` or `3.0`.
    pub fn as_str(self) -> &'static str {
        match self {
            FmiVersion::Two => "2.0",
            FmiVersion::Three => "3.0",
        }
    }

    /// The folder of `binaries/` its Linux x86-64 library is in.
    pub fn platform(self) -> &'static str {
        match self {
            FmiVersion::Two => "linux64",
            FmiVersion::Three => "x86_64-linux",
        }
    }
}

/// A variable's causality, as the FMU declares it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Set by the master each step.
    Input,
    /// Read by the master.
    Output,
    /// Set before initialisation.
    Parameter,
    /// Anything else (local, calculated parameter, independent, structural parameter).
    Other,
}

/// One real (FMI 2 `Real`, FMI 3 `Float64`) scalar variable.
#[derive(Debug, Clone, PartialEq)]
pub struct RealVariable {
    /// Its name.
    pub name: String,
    /// Its value reference.
    pub value_reference: u32,
    /// Its causality.
    pub causality: Causality,
}

/// What a master reads of a model description.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    /// FMI 2.0 or 3.0.
    pub version: FmiVersion,
    /// The model's name.
    pub model_name: String,
    /// The co-simulation interface's model identifier (the library's file name).
    pub model_identifier: String,
    /// FMI 2's GUID, FMI 3's instantiation token.
    pub token: String,
    /// Whether it can get and set its state (`canGetAndSetFMUstate`).
    pub can_get_and_set_state: bool,
    /// Its real scalar variables (others are not used by a force element).
    pub reals: Vec<RealVariable>,
    /// Every variable's name and causality (to name what an FMU has when it is refused).
    pub all: Vec<(String, Causality)>,
}

impl ModelDescription {
    /// Reads a model description's text (`what` names it in errors).
    pub fn parse(xml: &str, what: &str) -> Result<Self, FmiError> {
        let bad = |problem: String| FmiError::Description {
            fmu: what.to_string(),
            problem,
        };
        let doc = roxmltree::Document::parse(xml).map_err(|e| bad(format!("not XML: {e}")))?;
        let root = doc.root_element();
        if root.tag_name().name() != "fmiModelDescription" {
            return Err(bad(format!(
                "the root element is <{}>, not <fmiModelDescription>",
                root.tag_name().name()
            )));
        }
        let version_text = root.attribute("fmiVersion").unwrap_or("");
        let version = if version_text == "2.0" {
            FmiVersion::Two
        } else if version_text.starts_with("3.") {
            FmiVersion::Three
        } else {
            return Err(bad(format!(
                "fmiVersion = '{version_text}': truckride imports FMI 2.0 and 3.0"
            )));
        };
        let token_key = match version {
            FmiVersion::Two => "guid",
            FmiVersion::Three => "instantiationToken",
        };
        let token = root
            .attribute(token_key)
            .ok_or_else(|| bad(format!("no {token_key}")))?
            .to_string();
        let child = |name: &str| root.children().find(|n| n.has_tag_name(name));
        let Some(cs) = child("CoSimulation") else {
            let kinds: Vec<&str> = ["ModelExchange", "ScheduledExecution"]
                .into_iter()
                .filter(|k| child(k).is_some())
                .collect();
            return Err(bad(format!(
                "it is not a co-simulation FMU (it has {}): a force element steps it as a co-simulation slave",
                if kinds.is_empty() {
                    "no interface".to_string()
                } else {
                    format!("{} only", kinds.join(" and "))
                }
            )));
        };
        let model_identifier = cs
            .attribute("modelIdentifier")
            .ok_or_else(|| bad("<CoSimulation> has no modelIdentifier".into()))?
            .to_string();
        let state_key = match version {
            FmiVersion::Two => "canGetAndSetFMUstate",
            FmiVersion::Three => "canGetAndSetFMUState",
        };
        let can_get_and_set_state = cs.attribute(state_key) == Some("true");
        let variables = child("ModelVariables").ok_or_else(|| bad("no <ModelVariables>".into()))?;
        let mut reals = Vec::new();
        let mut all = Vec::new();
        for v in variables.children().filter(|n| n.is_element()) {
            let (is_real, node) = match version {
                FmiVersion::Two => {
                    if !v.has_tag_name("ScalarVariable") {
                        continue;
                    }
                    (v.children().any(|n| n.has_tag_name("Real")), v)
                }
                FmiVersion::Three => (v.has_tag_name("Float64"), v),
            };
            let name = node
                .attribute("name")
                .ok_or_else(|| bad("a variable has no name".into()))?
                .to_string();
            let causality = match node.attribute("causality").unwrap_or("local") {
                "input" => Causality::Input,
                "output" => Causality::Output,
                "parameter" => Causality::Parameter,
                _ => Causality::Other,
            };
            all.push((name.clone(), causality));
            if !is_real {
                continue;
            }
            let value_reference = node
                .attribute("valueReference")
                .and_then(|r| r.parse::<u32>().ok())
                .ok_or_else(|| bad(format!("variable '{name}' has no valueReference")))?;
            reals.push(RealVariable {
                name,
                value_reference,
                causality,
            });
        }
        Ok(ModelDescription {
            version,
            model_name: root.attribute("modelName").unwrap_or("").to_string(),
            model_identifier,
            token,
            can_get_and_set_state,
            reals,
            all,
        })
    }

    /// The real variable of a name and causality.
    pub fn real(&self, name: &str, causality: Causality) -> Option<&RealVariable> {
        self.reals
            .iter()
            .find(|v| v.name == name && v.causality == causality)
    }

    /// `name (causality), ...` of every variable: what an FMU has, for a message.
    pub fn listed(&self) -> String {
        if self.all.is_empty() {
            return "no variables".into();
        }
        self.all
            .iter()
            .map(|(n, c)| {
                let c = match c {
                    Causality::Input => "input",
                    Causality::Output => "output",
                    Causality::Parameter => "parameter",
                    Causality::Other => "other",
                };
                format!("{n} ({c})")
            })
            .collect::<Vec<_>>()
            .join(", ")
    }
}
