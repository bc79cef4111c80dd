//! Shards of a study: the `I`-th of `N` deterministic slices of its designs (every
//! `N`-th design from `I`, so each shard gets a fair share of cheap and costly corners),
//! written as a part file that carries the study's header and its hash; [`merge`] puts
//! the parts back into exactly the unsharded result, refusing a missing, duplicate or
//! foreign part by its name.

use serde::{Deserialize, Serialize};

use super::{Design, StudyHeader, StudyResult, assemble};
use crate::study::StudyError;

/// The version of the part format.
pub const PART_FORMAT: u32 = 1;

/// Most shards a study may be cut into (a Slurm job array of this many tasks; beyond it
/// the merge job's command line of every part would pass the system's ARG_MAX).
pub const MAX_SHARDS: usize = 10_000;

/// Largest part file read, bytes (ten million designs' metrics).
pub const MAX_PART_BYTES: u64 = crate::source::MAX_BINARY_BYTES;

/// One slice of a study: shard `index` of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 0 to `count - 1`.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// The whole study.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Parses `I/N` (0 <= I < N).
    pub fn parse(text: &str) -> Result<Self, StudyError> {
        let bad = |why: &str| StudyError::Argument(format!("--shard '{text}': {why}"));
        let (i, n) = text
            .split_once('/')
            .ok_or_else(|| bad("expected I/N, e.g. 0/4 (the first of four shards)"))?;
        let parse = |s: &str| {
            s.trim()
                .parse::<usize>()
                .map_err(|_| bad("I and N must be whole numbers"))
        };
        let (index, count) = (parse(i)?, parse(n)?);
        if count == 0 || index >= count {
            return Err(bad("needs N >= 1 and 0 <= I < N"));
        }
        Self::check_count(count).map_err(|why| bad(&why))?;
        Ok(Shard { index, count })
    }

    /// Refuses a number of shards beyond [`MAX_SHARDS`].
    pub fn check_count(count: usize) -> Result<(), String> {
        if count > MAX_SHARDS {
            return Err(format!(
                "{count} shards are more than the {MAX_SHARDS} a study may be cut into"
            ));
        }
        Ok(())
    }

    /// Whether design `i` belongs to this shard.
    pub fn holds(&self, i: usize) -> bool {
        i % self.count == self.index
    }

    /// `I/N`.
    pub fn text(&self) -> String {
        format!("{}/{}", self.index, self.count)
    }
}

/// A part file: one shard's designs with the study they belong to.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Part {
    /// The part format's version ([`PART_FORMAT`]).
    pub truckride_part: u32,
    /// The hash of the study's header ([`study_hash`]).
    pub study_hash: String,
    /// Which shard.
    pub shard: Shard,
    /// The study.
    pub header: StudyHeader,
    /// FNV-1a (64 bit) of the designs' JSON: a damaged or edited part is refused.
    pub designs_checksum: String,
    /// The shard's designs.
    pub designs: Vec<Design>,
}

impl Part {
    /// The part of `shard` with its `designs`.
    pub fn new(header: StudyHeader, shard: Shard, designs: Vec<Design>) -> Self {
        Part {
            truckride_part: PART_FORMAT,
            study_hash: study_hash(&header),
            shard,
            header,
            designs_checksum: fnv1a(&serde_json::to_string(&designs).unwrap_or_default()),
            designs,
        }
    }

    /// Reads a part from its JSON text (`name`: the file, for messages).
    pub fn parse(text: &str, name: &str) -> Result<Self, StudyError> {
        let p: Part = serde_json::from_str(text)
            .map_err(|e| StudyError::Argument(format!("{name}: not a truckride part file: {e}")))?;
        if p.truckride_part != PART_FORMAT {
            return Err(StudyError::Argument(format!(
                "{name}: part format {} (this truckride reads {PART_FORMAT})",
                p.truckride_part
            )));
        }
        // The counts a part carries, checked before anything is sized by them.
        if p.shard.count == 0 || p.shard.index >= p.shard.count {
            return Err(StudyError::Argument(format!(
                "{name}: shard {}: needs N >= 1 and 0 <= I < N",
                p.shard.text()
            )));
        }
        if let Err(why) = Shard::check_count(p.shard.count) {
            return Err(StudyError::Argument(format!(
                "{name}: shard {}: {why}",
                p.shard.text()
            )));
        }
        if p.header.designs_total > super::sampling::MAX_DESIGNS {
            return Err(StudyError::Argument(format!(
                "{name}: designs_total {} is more than the {} designs a study may have",
                p.header.designs_total,
                super::sampling::MAX_DESIGNS
            )));
        }
        if study_hash(&p.header) != p.study_hash {
            return Err(StudyError::Argument(format!(
                "{name}: its study does not match its hash {} (the file was edited or damaged)",
                p.study_hash
            )));
        }
        let checksum = fnv1a(&serde_json::to_string(&p.designs).unwrap_or_default());
        if checksum != p.designs_checksum {
            return Err(StudyError::Argument(format!(
                "{name}: its designs do not match their checksum {} (the file was edited or damaged)",
                p.designs_checksum
            )));
        }
        if let Some(d) = p
            .designs
            .iter()
            .find(|d| !p.shard.holds(d.index) || d.index >= p.header.designs_total)
        {
            return Err(StudyError::Argument(format!(
                "{name}: design {} does not belong to shard {}",
                d.index,
                p.shard.text()
            )));
        }
        Ok(p)
    }

    /// The part as JSON.
    pub fn to_json(&self) -> Result<Vec<u8>, serde_json::Error> {
        let mut v = serde_json::to_vec(self)?;
        v.push(b'\n');
        Ok(v)
    }
}

/// The study's identity: FNV-1a (64 bit) of its header's JSON, which holds the scene,
/// the truck's variant, the parameters, the design, the model, the road, the objective,
/// the constraints and the base design's metrics (so a changed truck file changes it).
pub fn study_hash(header: &StudyHeader) -> String {
    fnv1a(&serde_json::to_string(header).unwrap_or_default())
}

fn fnv1a(text: &str) -> String {
    crate::fingerprint::fnv1a_hex(text.as_bytes())
}

/// Merges parts (with their file names) into the study's result: every shard of one
/// study exactly once.
pub fn merge(parts: Vec<(String, Part)>) -> Result<StudyResult, StudyError> {
    let Some((first_name, first)) = parts.first() else {
        return Err(StudyError::Argument("merge: no part given".into()));
    };
    let count = first.shard.count;
    let mut seen: Vec<Option<&str>> = vec![None; count];
    for (name, p) in &parts {
        if p.study_hash != first.study_hash {
            return Err(StudyError::Argument(format!(
                "{name}: a part of another study (hash {}; {first_name} is of study {})",
                p.study_hash, first.study_hash
            )));
        }
        if p.shard.count != count {
            return Err(StudyError::Argument(format!(
                "{name}: shard {} of a study cut into {} shards; {first_name} is one of {count}",
                p.shard.text(),
                p.shard.count
            )));
        }
        if let Some(other) = seen[p.shard.index] {
            return Err(StudyError::Argument(format!(
                "{other} and {name} are both shard {}",
                p.shard.text()
            )));
        }
        seen[p.shard.index] = Some(name);
        // Every design of its shard, once: a part cut short or edited is named here, not
        // found missing in the merged whole.
        let total = p.header.designs_total;
        let (i, n) = (p.shard.index, p.shard.count);
        let holds = if i < total {
            (total - i).div_ceil(n)
        } else {
            0
        };
        let mut indices: Vec<usize> = p.designs.iter().map(|d| d.index).collect();
        indices.sort_unstable();
        indices.dedup();
        if indices.len() != p.designs.len() || p.designs.len() != holds {
            return Err(StudyError::Argument(format!(
                "{name}: shard {} holds {holds} of the study's {total} designs, the part has {} ({} distinct): is it complete?",
                p.shard.text(),
                p.designs.len(),
                indices.len()
            )));
        }
    }
    let missing: Vec<String> = seen
        .iter()
        .enumerate()
        .filter(|(_, s)| s.is_none())
        .map(|(i, _)| format!("{i}/{count}"))
        .collect();
    if !missing.is_empty() {
        return Err(StudyError::Argument(format!(
            "merge: shard{} {} of the study {} missing (run them with --shard, or resubmit)",
            if missing.len() > 1 { "s" } else { "" },
            missing.join(", "),
            if missing.len() > 1 { "are" } else { "is" }
        )));
    }
    let header = first.header.clone();
    let designs = parts.into_iter().flat_map(|(_, p)| p.designs).collect();
    assemble(header, designs)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_cut_the_designs_into_disjoint_slices_that_cover_them() {
        let n = 23;
        for count in [1, 3, 7] {
            let mut owner = vec![0; n];
            for index in 0..count {
                let s = Shard { index, count };
                for (i, o) in owner.iter_mut().enumerate() {
                    if s.holds(i) {
                        *o += 1;
                    }
                }
            }
            assert!(owner.iter().all(|o| *o == 1));
        }
        assert_eq!(Shard::parse("2/4").unwrap(), Shard { index: 2, count: 4 });
        for bad in ["4/4", "1/0", "a/2", "3"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }
}
