//! Property tests of the readers that take sizes from their input: RPC III files (header
//! records mutated: counts near 2^64, negative, wrong keywords, the file cut or padded)
//! and study part files (JSON values mutated: counts, indices, hashes). Every mutation
//! either parses or is refused with its place (the header block and record or keyword,
//! the channel; the part's file name), never panics, and never allocates more than the
//! format allows for a file of its size: a counting allocator in this test binary holds
//! the largest single allocation of each parse.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::Path;

use proptest::prelude::*;
use truckride::excitation::PlateSamples;
use truckride::rpc3::{DataType, Rpc3};
use truckride::study::design::Part;

/// The system allocator, keeping each thread's largest request since it last asked.
struct Counting;

thread_local! {
    static LARGEST: Cell<usize> = const { Cell::new(0) };
}

fn note(size: usize) {
    let _ = LARGEST.try_with(|l| l.set(l.get().max(size)));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        note(layout.size());
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        note(new_size);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// The largest single allocation `f` made on this thread.
fn largest_allocation<T>(f: impl FnOnce() -> T) -> (T, usize) {
    LARGEST.with(|l| l.set(0));
    let out = f();
    (out, LARGEST.with(|l| l.get()))
}

fn drive(samples: usize, data_type: DataType) -> Vec<u8> {
    let plates = PlateSamples {
        plates: Default::default(),
        step_s: 0.002,
        displacement_m: (0..samples)
            .map(|i| [0.01 * (i as f64 * 0.01).sin(); truckride::vehicle::MAX_PLATES])
            .collect(),
        velocity_m_s: vec![[0.0; truckride::vehicle::MAX_PLATES]; samples],
    };
    truckride::drive::drive_file(&plates)
        .to_bytes(data_type)
        .unwrap()
}

/// The header records (keyword, index) of a file.
fn keywords(bytes: &[u8]) -> Vec<String> {
    (0..bytes.len().min(512 * 16) / 128)
        .map(|i| {
            let r = &bytes[i * 128..i * 128 + 32];
            let end = r.iter().position(|&c| c == 0).unwrap_or(32);
            String::from_utf8_lossy(&r[..end]).into_owned()
        })
        .filter(|k| !k.is_empty())
        .collect()
}

fn set_record(bytes: &mut [u8], index: usize, key: &str, value: &str) {
    let at = index * 128;
    if at + 128 > bytes.len() {
        return;
    }
    for b in &mut bytes[at..at + 128] {
        *b = 0;
    }
    let k = key.as_bytes();
    bytes[at..at + k.len().min(32)].copy_from_slice(&k[..k.len().min(32)]);
    let v = value.as_bytes();
    bytes[at + 32..at + 32 + v.len().min(96)].copy_from_slice(&v[..v.len().min(96)]);
}

#[derive(Debug, Clone)]
enum HeaderMutation {
    /// A record's value replaced.
    Value { record: usize, value: String },
    /// A record's keyword replaced.
    Keyword { record: usize, keyword: String },
    /// The file cut to a fraction of its length.
    Cut { fraction: f64 },
    /// Bytes appended.
    Pad { bytes: usize },
    /// A data byte flipped.
    Flip { at: usize },
}

fn header_mutation() -> impl Strategy<Value = HeaderMutation> {
    let value = prop::sample::select(vec![
        "0",
        "1",
        "-1",
        "3",
        "4",
        "1024",
        "2048",
        "4096",
        "1152921504606846976",
        "9223372036854775807",
        "18446744073709551615",
        "99999999999999999999",
        "4294967296",
        "1e-9",
        "0.002",
        "-0.002",
        "nan",
        "inf",
        "1e308",
        "BINARY_IEEE_BIG_END",
        "BINARY",
        "ASCII",
        "SHORT_INTEGER",
        "FLOATING_POINT",
        "DRIVE",
        "front_left",
        "",
        "x",
    ]);
    let keyword = prop::sample::select(vec![
        "FORMAT",
        "NUM_HEADER_BLOCKS",
        "NUM_PARAMS",
        "FRAMES",
        "CHANNELS",
        "PTS_PER_FRAME",
        "PTS_PER_GROUP",
        "SAMPLES",
        "DATA_TYPE",
        "DESC.CHAN_1",
        "SCALE.CHAN_2",
        "",
        "ZZZ",
    ]);
    prop_oneof![
        4 => (0usize..48, value).prop_map(|(record, v)| HeaderMutation::Value { record, value: v.into() }),
        1 => (0usize..48, keyword).prop_map(|(record, k)| HeaderMutation::Keyword { record, keyword: k.into() }),
        1 => (0.0f64..1.0).prop_map(|fraction| HeaderMutation::Cut { fraction }),
        1 => (1usize..3000).prop_map(|bytes| HeaderMutation::Pad { bytes }),
        1 => any::<usize>().prop_map(|at| HeaderMutation::Flip { at }),
    ]
}

fn apply(bytes: &[u8], m: &HeaderMutation) -> Vec<u8> {
    let mut b = bytes.to_vec();
    let keys = keywords(bytes);
    match m {
        HeaderMutation::Value { record, value } => {
            let index = record % keys.len().max(1);
            let key = keys.get(index).cloned().unwrap_or_default();
            set_record(&mut b, index, &key, value);
        }
        HeaderMutation::Keyword { record, keyword } => {
            let index = record % keys.len().max(1);
            let value_at = index * 128 + 32;
            let value = String::from_utf8_lossy(&b[value_at..value_at + 96])
                .trim_end_matches('\0')
                .to_string();
            set_record(&mut b, index, keyword, &value);
        }
        HeaderMutation::Cut { fraction } => b.truncate((b.len() as f64 * fraction) as usize),
        HeaderMutation::Pad { bytes } => b.extend(std::iter::repeat_n(0u8, *bytes)),
        HeaderMutation::Flip { at } => {
            let n = b.len();
            if n > 0 {
                b[at % n] ^= 0xff;
            }
        }
    }
    b
}

/// An RPC III error names the file and where in it: a header block and record, a
/// keyword, a channel, or the file's size against what its header says.
fn located_rpc3(msg: &str) -> bool {
    msg.starts_with("bad.drv: RPC III ")
        && ["header block", "keyword", "channel", "bytes"]
            .iter()
            .any(|w| msg.contains(w))
}

fn reproducible_seed() -> proptest::test_runner::RngSeed {
    match ProptestConfig::default().rng_seed {
        proptest::test_runner::RngSeed::Random => {
            proptest::test_runner::RngSeed::Fixed(0x7270_6333)
        }
        chosen => chosen,
    }
}

/// A part file of a small study (shard 0 of 2), made once by the binary.
fn part_text() -> String {
    static PART: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    PART.get_or_init(|| {
        let dir = std::env::temp_dir().join(format!("truckride-prop-part-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_truckride"))
            .args([
                "sweep",
                "--param",
                "seat.k=30000:90000:5",
                "--shard",
                "0/2",
                "--part-out",
            ])
            .arg(dir.join("part.json"))
            .current_dir(root)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        std::fs::read_to_string(dir.join("part.json")).unwrap()
    })
    .clone()
}

/// Every JSON number's path in a value (`["shard", "count"]`, `["designs", 0, "index"]`).
fn number_paths(
    v: &serde_json::Value,
    at: &mut Vec<serde_json::Value>,
    out: &mut Vec<Vec<serde_json::Value>>,
) {
    match v {
        serde_json::Value::Number(_) => out.push(at.clone()),
        serde_json::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                at.push(serde_json::json!(i));
                number_paths(x, at, out);
                at.pop();
            }
        }
        serde_json::Value::Object(o) => {
            for (k, x) in o {
                at.push(serde_json::json!(k));
                number_paths(x, at, out);
                at.pop();
            }
        }
        _ => {}
    }
}

fn at_path<'a>(
    v: &'a mut serde_json::Value,
    path: &[serde_json::Value],
) -> &'a mut serde_json::Value {
    path.iter().fold(v, |x, p| match p {
        serde_json::Value::String(k) => &mut x[k.as_str()],
        serde_json::Value::Number(i) => &mut x[i.as_u64().unwrap() as usize],
        _ => x,
    })
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 512,
        failure_persistence: None,
        rng_seed: reproducible_seed(),
        ..ProptestConfig::default()
    })]

    /// RPC III headers mutated: parsed or refused with the place, and no allocation
    /// beyond a few times the file's own size (the samples are made only once the file
    /// holds them).
    #[test]
    fn rpc3_headers_parse_or_fail_with_a_location(
        ms in prop::collection::vec(header_mutation(), 1..4),
        short in any::<bool>(),
        samples in 1usize..3000,
    ) {
        let data_type = if short { DataType::ShortInteger } else { DataType::FloatingPoint };
        let good = drive(samples, data_type);
        let bytes = ms.iter().fold(good, |b, m| apply(&b, m));
        let (parsed, largest) = largest_allocation(|| Rpc3::parse(&bytes, Path::new("bad.drv")));
        // Each sample becomes one f64 (8 bytes) from at least 2 bytes of the file.
        let bound = 4 * bytes.len() + (1 << 16);
        prop_assert!(largest <= bound, "{largest} bytes allocated for a file of {}", bytes.len());
        if let Err(e) = parsed {
            let msg = e.to_string();
            prop_assert!(located_rpc3(&msg), "not located: {msg}");
        }
    }

    /// Part files with a number replaced (counts, indices, values): parsed or refused
    /// with the file's name, never a panic, no allocation sized by a count in it.
    #[test]
    fn part_files_parse_or_fail_with_their_name(
        picks in prop::collection::vec((any::<usize>(), prop::sample::select(vec![
            serde_json::json!(0),
            serde_json::json!(1),
            serde_json::json!(2),
            serde_json::json!(-1),
            serde_json::json!(1_000_000_000_000u64),
            serde_json::json!(u64::MAX),
            serde_json::json!(9_223_372_036_854_775_807u64),
            serde_json::json!(1e300),
            serde_json::json!(0.5),
            serde_json::json!("x"),
            serde_json::Value::Null,
        ])), 1..4),
    ) {
        let mut v: serde_json::Value = serde_json::from_str(&part_text()).unwrap();
        let mut paths = Vec::new();
        number_paths(&v, &mut Vec::new(), &mut paths);
        for (i, with) in &picks {
            let p = &paths[i % paths.len()];
            *at_path(&mut v, p) = with.clone();
        }
        let text = v.to_string();
        let (parsed, largest) = largest_allocation(|| Part::parse(&text, "part-x.json"));
        prop_assert!(largest <= 16 * text.len() + (1 << 16), "{largest} bytes allocated for {} bytes", text.len());
        match parsed {
            Ok(p) => {
                // What parses merges or is refused by name, without sizing by its counts.
                let (merged, largest) = largest_allocation(|| truckride::study::design::merge(vec![("part-x.json".into(), p)]));
                prop_assert!(largest <= 16 * text.len() + (1 << 16), "merge: {largest} bytes");
                if let Err(e) = merged {
                    let msg = e.to_string();
                    prop_assert!(msg.contains("part-x.json") || msg.contains("merge: shard"), "{msg}");
                }
            }
            Err(e) => {
                let msg = e.to_string();
                prop_assert!(msg.starts_with("part-x.json: "), "{msg}");
            }
        }
    }
}
