//! `truckride laws`: the force laws a truck file may name, with their equations, their
//! parameters (meaning, unit, default) and the roles each may take; as text, the
//! README's Markdown table, or JSON. All of it is each law's own declaration.

use anyhow::Result;
use clap::Args;
use serde_json::json;
use truckride::elements::{LAWS, markdown_table};

#[derive(Debug, Args)]
pub struct LawsArgs {
    /// Print the README's Markdown table.
    #[arg(long, conflicts_with = "json")]
    markdown: bool,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(a: LawsArgs) -> Result<()> {
    if a.markdown {
        return super::emit(&markdown_table(LAWS));
    }
    if a.json {
        let laws: Vec<_> = LAWS
            .iter()
            .map(|l| {
                json!({
                    "name": l.name,
                    "equation": l.summary,
                    "parameters": (l.parameters)().iter().map(|p| json!({
                        "name": p.name,
                        "meaning": p.meaning,
                        "unit": p.unit,
                        "note": p.note,
                        "default": p.default.filter(|d| d.is_finite()),
                        "required": p.default.is_none(),
                    })).collect::<Vec<_>>(),
                    "roles": l.roles.iter().map(|r| json!({
                        "role": r.role.as_str(),
                        "requires": r.requires,
                    })).collect::<Vec<_>>(),
                    // Parameters that are not numbers (an FMU file, its parameters).
                    "other_parameters": l.other.iter().map(|(name, meaning)| json!({
                        "name": name,
                        "meaning": meaning,
                        "file": l.files.contains(name),
                    })).collect::<Vec<_>>(),
                })
            })
            .collect();
        return super::print_json(&json!({ "laws": laws }));
    }
    for l in LAWS {
        outln!("{}: {}", l.name, l.summary.replace('`', ""));
        for p in (l.parameters)() {
            let default = match p.default {
                None => "required".to_string(),
                Some(d) if d.is_infinite() => "default none".to_string(),
                Some(d) => format!("default {d}"),
            };
            outln!("  {:<26} {} [{default}]", p.name, p.described());
        }
        for (name, meaning) in l.other {
            outln!("  {name:<26} {meaning}");
        }
        let roles: Vec<&str> = l.roles.iter().map(|r| r.role.as_str()).collect();
        outln!("  roles: {}", roles.join(", "));
    }
    Ok(())
}
