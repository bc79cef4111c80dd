//! The model description (`modelDescription.xml`) of the truck's FMU, FMI 2.0 or 3.0
//! co-simulation: the variables with their units, the capabilities (rollback, variable
//! communication steps), and a token that ties the description to its resources.

use std::fmt::Write;

use super::config::CoSimConfig;
use super::units::{UNITS, Unit};
use super::variables::{Causality, Kind, Variable, Variables};

/// The FMU's model identifier: the shared library's name without `lib` and `.so`.
pub const MODEL_IDENTIFIER: &str = "truckride_fmu";

/// FMI 2.0 or 3.0.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum FmiVersion {
    /// FMI 2.0.
    Two,
    /// FMI 3.0.
    Three,
}

impl FmiVersion {
    /// The folder of the Linux x86-64 binary.
    pub fn platform_folder(self) -> &'static str {
        match self {
            FmiVersion::Two => "linux64",
            FmiVersion::Three => "x86_64-linux",
        }
    }

    /// `2.0` or `3.0`.
    pub fn as_str(self) -> &'static str {
        match self {
            FmiVersion::Two => "2.0",
            FmiVersion::Three => "3.0",
        }
    }
}

/// The token of an FMU's description (FMI 2's GUID, FMI 3's instantiation token): a hash
/// of its configuration and of its variables, so that an instance refuses resources that
/// are not its description's.
pub fn token(config: &CoSimConfig, variables: &Variables) -> String {
    let mut h = crate::fingerprint::Fnv1a::default();
    h.write(config.to_toml().as_bytes());
    for v in variables.all() {
        h.write(v.name.as_bytes());
        h.write(&[0xff]);
        if let Kind::Real { start: Some(x), .. } = v.kind {
            h.write(&x.to_le_bytes());
        }
    }
    let hex = h.hex();
    format!("{{truckride-{hex}}}")
}

/// The XML text for `version`; `can_get_and_set_state` where every FMU inside the truck
/// (its `fmu` elements') can give its state too (a capability is declared only where it
/// works).
pub fn xml(
    version: FmiVersion,
    config: &CoSimConfig,
    variables: &Variables,
    about: &str,
    can_get_and_set_state: bool,
) -> String {
    let token = token(config, variables);
    let mut s = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let tool = concat!("truckride ", env!("CARGO_PKG_VERSION"));
    let about = escape(about);
    let dt = config.time_step_s;
    let state = can_get_and_set_state;
    match version {
        FmiVersion::Two => {
            let _ = writeln!(
                s,
                "<fmiModelDescription fmiVersion=\"2.0\" modelName=\"truckride\" guid=\"{token}\" description=\"{about}\" generationTool=\"{tool}\" variableNamingConvention=\"flat\" numberOfEventIndicators=\"0\">\n  <CoSimulation modelIdentifier=\"{MODEL_IDENTIFIER}\" needsExecutionTool=\"false\" canHandleVariableCommunicationStepSize=\"true\" canInterpolateInputs=\"false\" canRunAsynchronuously=\"false\" canBeInstantiatedOnlyOncePerProcess=\"false\" canNotUseMemoryManagementFunctions=\"true\" canGetAndSetFMUstate=\"{state}\" canSerializeFMUstate=\"false\" providesDirectionalDerivative=\"false\"/>"
            );
        }
        FmiVersion::Three => {
            let _ = writeln!(
                s,
                "<fmiModelDescription fmiVersion=\"3.0\" modelName=\"truckride\" instantiationToken=\"{token}\" description=\"{about}\" generationTool=\"{tool}\" variableNamingConvention=\"flat\">\n  <CoSimulation modelIdentifier=\"{MODEL_IDENTIFIER}\" canHandleVariableCommunicationStepSize=\"true\" canGetAndSetFMUState=\"{state}\" canSerializeFMUState=\"false\" providesIntermediateUpdate=\"false\" canReturnEarlyAfterIntermediateUpdate=\"false\" hasEventMode=\"false\" fixedInternalStepSize=\"{dt}\"/>"
            );
        }
    }
    unit_definitions(&mut s, variables);
    let _ = writeln!(
        s,
        "  <DefaultExperiment startTime=\"0\" stopTime=\"10\" stepSize=\"{dt}\"/>\n  <ModelVariables>"
    );
    for (vr, v) in variables.all().iter().enumerate() {
        match version {
            FmiVersion::Two => variable_2(&mut s, vr, v),
            FmiVersion::Three => variable_3(&mut s, vr, v),
        }
    }
    s.push_str("  </ModelVariables>\n  <ModelStructure>\n");
    let outputs: Vec<usize> = variables
        .all()
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, _)| i)
        .collect();
    match version {
        FmiVersion::Two => {
            // FMI 2 refers to a variable by its 1-based position.
            s.push_str("    <Outputs>\n");
            for i in &outputs {
                let _ = writeln!(s, "      <Unknown index=\"{}\"/>", i + 1);
            }
            s.push_str("    </Outputs>\n    <InitialUnknowns>\n");
            for i in &outputs {
                let _ = writeln!(s, "      <Unknown index=\"{}\"/>", i + 1);
            }
            s.push_str("    </InitialUnknowns>\n");
        }
        FmiVersion::Three => {
            for i in &outputs {
                let _ = writeln!(s, "    <Output valueReference=\"{i}\"/>");
            }
            for i in &outputs {
                let _ = writeln!(s, "    <InitialUnknown valueReference=\"{i}\"/>");
            }
        }
    }
    s.push_str("  </ModelStructure>\n</fmiModelDescription>\n");
    s
}

/// The units the variables use, each with its SI base units.
fn unit_definitions(s: &mut String, variables: &Variables) {
    let used: Vec<Unit> = UNITS
        .iter()
        .copied()
        .filter(|u| {
            variables
                .all()
                .iter()
                .any(|v| matches!(v.kind, Kind::Real { unit: Some(x), .. } if x == *u))
        })
        .collect();
    s.push_str("  <UnitDefinitions>\n");
    for u in used {
        let mut base = String::new();
        for (name, e) in [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)] {
            if e != 0 {
                let _ = write!(base, " {name}=\"{e}\"");
            }
        }
        let _ = writeln!(
            s,
            "    <Unit name=\"{}\"><BaseUnit{base}/></Unit>",
            escape(u.name)
        );
    }
    s.push_str("  </UnitDefinitions>\n");
}

fn causality(c: Causality) -> (&'static str, &'static str) {
    match c {
        Causality::Input => ("input", "continuous"),
        Causality::Output => ("output", "continuous"),
        Causality::Parameter => ("parameter", "fixed"),
        Causality::Independent => ("independent", "continuous"),
    }
}

/// A real's `unit` and `start` attributes, each when it has one; the start in the
/// shortest text that reads back as the same double.
fn real_attributes(unit: &Option<Unit>, start: &Option<f64>) -> String {
    let unit = unit
        .map(|u| format!(" unit=\"{}\"", escape(u.name)))
        .unwrap_or_default();
    let start = start
        .map(|x| format!(" start=\"{x:?}\""))
        .unwrap_or_default();
    unit + &start
}

fn variable_2(s: &mut String, vr: usize, v: &Variable) {
    let (c, variability) = causality(v.causality);
    let _ = write!(
        s,
        "    <ScalarVariable name=\"{}\" valueReference=\"{vr}\" causality=\"{c}\" variability=\"{variability}\" description=\"{}\">",
        escape(&v.name),
        escape(&v.description)
    );
    match &v.kind {
        Kind::Real { unit, start } => {
            let _ = write!(s, "<Real{}/>", real_attributes(unit, start));
        }
        Kind::Boolean { start } => {
            let _ = write!(s, "<Boolean start=\"{start}\"/>");
        }
        Kind::String { start } => {
            let _ = write!(s, "<String start=\"{}\"/>", escape(start));
        }
    }
    s.push_str("</ScalarVariable>\n");
}

fn variable_3(s: &mut String, vr: usize, v: &Variable) {
    let (c, variability) = causality(v.causality);
    let head = format!(
        "name=\"{}\" valueReference=\"{vr}\" causality=\"{c}\" variability=\"{variability}\" description=\"{}\"",
        escape(&v.name),
        escape(&v.description)
    );
    let _ = match &v.kind {
        Kind::Real { unit, start } => {
            writeln!(s, "    <Float64 {head}{}/>", real_attributes(unit, start))
        }
        Kind::Boolean { start } => writeln!(s, "    <Boolean {head} start=\"{start}\"/>"),
        Kind::String { start } => writeln!(
            s,
            "    <String {head}><Start value=\"{}\"/></String>",
            escape(start)
        ),
    };
}

/// Text as an XML attribute holds it.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c if (c as u32) < 0x20 => {
                let _ = write!(out, "&#{};", c as u32);
            }
            c => out.push(c),
        }
    }
    out
}
