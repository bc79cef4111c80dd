//! A replay of plate motions from a file: a CSV table, or an MTS RPC III drive file whose
//! channels map onto the plates.

use std::path::PathBuf;

use serde::Deserialize;

use super::{BuildContext, BuiltSource, Check, ExcitationError, PlateSelection, SourceSpec};
use crate::excitation::replay::{ChannelRef, Replay};
use crate::excitation::Signal;

/// Replay of plate motions from a CSV or an RPC III file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReplaySpec {
    /// The file, relative to the scene file.
    pub file: PathBuf,
    /// `csv` or `rpc3` (default: by the extension, `.rsp`, `.drv`, `.tim`, `.rpc` for RPC
    /// III, else CSV).
    pub format: Option<ReplayFormat>,
    /// RPC III: which channel drives which plate (by the plate's name), by description
    /// or number from 1 (default: the channels whose descriptions are the plates' names).
    #[serde(default)]
    pub channels: std::collections::BTreeMap<String, ChannelRef>,
}

/// A replay file's format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReplayFormat {
    /// A CSV table (`t`, `front_left`, ...).
    Csv,
    /// An MTS RPC III time history.
    Rpc3,
}

impl SourceSpec for ReplaySpec {
    fn kind(&self) -> &'static str {
        "replay"
    }

    fn file(&self) -> Option<&std::path::Path> {
        Some(&self.file)
    }

    fn build(&self, c: &Check, ctx: BuildContext<'_>) -> Result<BuiltSource, ExcitationError> {
        let path = ctx.base_dir.join(&self.file);
        let rpc3 = match self.format {
            Some(ReplayFormat::Rpc3) => true,
            Some(ReplayFormat::Csv) => false,
            None => crate::rpc3::Rpc3::is_rpc3_path(&path),
        };
        if !rpc3 && !self.channels.is_empty() {
            return Err(c.bad(
                "channels",
                "a channel map applies to an RPC III file (format = \"rpc3\")".into(),
            ));
        }
        if let Some(name) = self.channels.keys().find(|n| ctx.plates.by_name(n).is_none()) {
            return Err(c.bad(
                "channels",
                format!(
                    "'{name}' is not a plate of this truck (its plates: {})",
                    ctx.plates.names().join(", ")
                ),
            ));
        }
        let r = if rpc3 {
            Replay::read_rpc3(&path, &self.channels, ctx.plates)?
        } else {
            Replay::read(&path, ctx.plates)?
        };
        let dt = r.min_interval_s();
        let what = format!(
            "the rows of the replay file {} (every {dt:.4e} s{})",
            path.display(),
            if rpc3 { ", its DELTA_T" } else { " at the closest" }
        );
        Ok(BuiltSource {
            plates: PlateSelection::all(),
            signal: Signal::Replay(r),
            shortest_feature: Some((dt * 10.0, what)),
        })
    }
}
