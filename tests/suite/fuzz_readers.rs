//! Fuzzed readers (issue 20 item 3): every file reader of railwear is fed arbitrary bytes and
//! structure-aware mutations of a bundled valid file, and must, for every input,
//!
//! 1. not panic (caught with `catch_unwind` in a worker thread);
//! 2. return within [`TIME_BOUND`] (the worker is abandoned and the case fails after it);
//! 3. either accept the input or reject it with a typed error whose message names the file
//!    read (its path as displayed); readers that follow references (a scenario names its
//!    network and fleet) may instead name the referenced file.
//!
//! The readers: profiles (two-column text, SIMPACK `.prw`/`.prr`, MiniProf `.whl`/`.ban`),
//! network, fleet (which reads vehicle models and wheel profiles), scenario (which reads
//! network and fleet), vehicle, track section, simulate case, validation spec, contact
//! history (`wear replay --history`), measured irregularity CSV and shard `partial.json`.
//! Each reader's string entry point is used where it has one; path-only readers (scenario,
//! case, validation) read a temporary file.
//!
//! Inputs (one proptest strategy per reader, fixed seed): a sixth arbitrary bytes (any byte
//! values, invalid UTF-8 included), a sixth "token soup" (random sequences of the seed files'
//! own words and punctuation) and two thirds mutated seed files — one to six edits of: a bit
//! flip, a byte set, truncation, a block of lines duplicated up to 200 times or deleted, two
//! lines swapped, a number replaced by an extreme (0, −0, −1, ±1e300, NaN, ±inf, 5e-324,
//! 2³²…, 2⁶⁴, 10¹² …), random bytes inserted, or up to 20 000 nested `[`/`{` inserted.
//! Relative file names in the seeds are made absolute first, so a mutated file still finds
//! what it names wherever it is read from.
//!
//! Engine: proptest. Coverage-guided fuzzing (cargo-fuzz / libFuzzer) needs a nightly
//! toolchain; the machine this was written on has one stable toolchain and no way to fetch
//! another, so the fuzzing here is blind but structure-aware, and long runs make up for the
//! missing guidance (`scripts/fuzz-readers`).
//!
//! Case counts: `RAILWEAR_FUZZ_CASES` inputs per reader (default [`CI_CASES`]), or with
//! `RAILWEAR_FUZZ_SECONDS` as many batches of that size as fit in that many seconds per
//! reader; `RAILWEAR_FUZZ_SEED` changes the fixed seed (default 20). Each test prints
//! `fuzz_readers: <reader>: <n> inputs …`; the script sums those lines.
//!
//! Absurd sizes are tested directly below the fuzz properties (a profile claiming 10⁹ points,
//! an arc of 1e300 m, a transition cut into 10¹² pieces, a vehicle series of 4·10⁹ vehicles,
//! a horizon of 10¹⁹ days, 10¹² virtual-track classes …): each must be refused with an error
//! naming the file and key, never an allocation abort or an endless loop.

use std::cell::Cell;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};
use std::sync::{mpsc, Arc};
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestCaseError, TestRng, TestRunner};

use railwear::fleet::Fleet;
use railwear::network::Network;
use railwear::planner::partial::parse_partial;
use railwear::profile::io::{read_profile_str, ProfileFormat, ReadOptions};
use railwear::profile::ProfileKind;
use railwear::scenario::Scenario;
use railwear::simulate::CaseSpec;
use railwear::track::{parse_irregularity_csv, Section};
use railwear::validate::ValidationSpec;
use railwear::vehicle::VehicleModel;
use railwear::wear::history::parse_history;

use super::common::{repo, temp_dir};

/// Inputs per reader in the test suite's run.
const CI_CASES: u32 = 400;
/// Longest a reader may take on one input (release build). The seeds take milliseconds; an
/// input that takes a second already means work out of proportion to the file.
const TIME_BOUND: Duration = Duration::from_secs(3);
/// Largest mutated input, bytes (duplications stop growing a file beyond it).
const MAX_INPUT_BYTES: usize = 1 << 20;

/// Values a number in a seed file is replaced with: signs, zeros, extremes, non-finite
/// spellings, counts around 2³² and 2⁶⁴, and malformed numbers.
const EXTREMES: &[&str] = &[
    "0",
    "-0",
    "0.0",
    "-1",
    "1",
    "-1e-300",
    "1e-300",
    "5e-324",
    "1e300",
    "-1e300",
    "1e308",
    "1.8e308",
    "nan",
    "NaN",
    "-nan",
    "inf",
    "+inf",
    "-inf",
    "1e9",
    "1000000000",
    "1e12",
    "1000000000000",
    "2147483648",
    "4294967295",
    "4294967296",
    "9223372036854775807",
    "-9223372036854775808",
    "18446744073709551615",
    "18446744073709551616",
    "123456789012345678901234567890",
    "1e-9",
    "0x10",
    "1_000",
    "00",
    ".",
    "-",
    "e5",
];

type ReadFn = Arc<dyn Fn(&[u8]) -> Result<(), String> + Send + Sync>;

/// One reader under test.
struct Reader {
    name: &'static str,
    /// An error message must contain one of these (the file's displayed path).
    names: Vec<String>,
    /// Valid files the mutations start from (each must be accepted as it is).
    seeds: Vec<Vec<u8>>,
    read: ReadFn,
    /// The reader reads the files the input names: an error may name one of those instead
    /// (its message starts with a file name that the input holds).
    follows: bool,
}

/// One generated input.
#[derive(Debug, Clone)]
enum Input {
    Bytes(Vec<u8>),
    /// Tokens of the seeds (indices into the reader's token list).
    Soup(Vec<usize>),
    Mutated {
        seed: usize,
        edits: Vec<Edit>,
    },
}

/// One edit of a seed file; positions are taken modulo the current length.
#[derive(Debug, Clone)]
enum Edit {
    FlipBit {
        at: usize,
        bit: u8,
    },
    SetByte {
        at: usize,
        byte: u8,
    },
    Truncate {
        at: usize,
    },
    Duplicate {
        line: usize,
        lines: usize,
        times: usize,
    },
    Delete {
        line: usize,
        lines: usize,
    },
    Swap {
        a: usize,
        b: usize,
    },
    Number {
        which: usize,
        value: usize,
    },
    Insert {
        at: usize,
        bytes: Vec<u8>,
    },
    Nest {
        at: usize,
        depth: usize,
        curly: bool,
    },
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        2 => (any::<usize>(), 0u8..8).prop_map(|(at, bit)| Edit::FlipBit { at, bit }),
        1 => (any::<usize>(), any::<u8>()).prop_map(|(at, byte)| Edit::SetByte { at, byte }),
        1 => any::<usize>().prop_map(|at| Edit::Truncate { at }),
        2 => (any::<usize>(), 1usize..12, prop_oneof![1usize..4, 4usize..201])
            .prop_map(|(line, lines, times)| Edit::Duplicate { line, lines, times }),
        1 => (any::<usize>(), 1usize..6).prop_map(|(line, lines)| Edit::Delete { line, lines }),
        1 => (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::Swap { a, b }),
        5 => (any::<usize>(), 0..EXTREMES.len())
            .prop_map(|(which, value)| Edit::Number { which, value }),
        1 => (any::<usize>(), prop::collection::vec(any::<u8>(), 1..16))
            .prop_map(|(at, bytes)| Edit::Insert { at, bytes }),
        1 => (any::<usize>(), prop_oneof![1usize..200, 200usize..20_000], any::<bool>())
            .prop_map(|(at, depth, curly)| Edit::Nest { at, depth, curly }),
    ]
}

fn input(seeds: usize, tokens: usize) -> impl Strategy<Value = Input> {
    prop_oneof![
        1 => prop::collection::vec(any::<u8>(), 0..600).prop_map(Input::Bytes),
        1 => prop::collection::vec(0..tokens, 0..120).prop_map(Input::Soup),
        4 => (0..seeds, prop::collection::vec(edit(), 1..7))
            .prop_map(|(seed, edits)| Input::Mutated { seed, edits }),
    ]
}

/// Words and punctuation of the seed files, for the token soup.
fn tokens_of(seeds: &[Vec<u8>]) -> Vec<Vec<u8>> {
    let mut out: Vec<Vec<u8>> = [
        "\n", " ", "=", ",", "\"", "[", "]", "[[", "]]", "{", "}", ".", "#", "-", ":", "1", "0",
        "1e300", "nan", "inf", "true",
    ]
    .iter()
    .map(|t| t.as_bytes().to_vec())
    .collect();
    for seed in seeds {
        for word in seed.split(|b| b" \t\r\n=,[]{}\"".contains(b)) {
            if !word.is_empty() && word.len() < 64 && !out.iter().any(|t| t == word) {
                out.push(word.to_vec());
            }
            if out.len() > 4000 {
                return out;
            }
        }
    }
    out
}

/// Byte ranges of the lines of `text` (each with its newline).
fn line_spans(text: &[u8]) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut start = 0;
    for (i, &b) in text.iter().enumerate() {
        if b == b'\n' {
            spans.push((start, i + 1));
            start = i + 1;
        }
    }
    if start < text.len() {
        spans.push((start, text.len()));
    }
    spans
}

/// Byte ranges of the numbers of `text`: a digit (or a sign or point before one) not inside a
/// word, then the characters a number may hold.
fn number_spans(text: &[u8]) -> Vec<(usize, usize)> {
    let is_word = |b: u8| b.is_ascii_alphanumeric() || b == b'_';
    let in_number = |b: u8| b.is_ascii_alphanumeric() || b"+-._".contains(&b);
    let mut spans = Vec::new();
    let mut i = 0;
    while i < text.len() {
        let starts = text[i].is_ascii_digit()
            || (b"+-.".contains(&text[i]) && text.get(i + 1).is_some_and(u8::is_ascii_digit));
        if starts && (i == 0 || !is_word(text[i - 1])) {
            let mut j = i + 1;
            while j < text.len() && in_number(text[j]) {
                j += 1;
            }
            spans.push((i, j));
            i = j;
        } else {
            i += 1;
        }
    }
    spans
}

/// Replaces `text[start..end]` with `bytes`.
fn replace(text: &mut Vec<u8>, start: usize, end: usize, bytes: &[u8]) {
    let tail = text.split_off(end);
    text.truncate(start);
    text.extend_from_slice(bytes);
    text.extend_from_slice(&tail);
}

fn apply(text: &mut Vec<u8>, edit: &Edit) {
    let len = text.len();
    match edit {
        Edit::FlipBit { at, bit } if len > 0 => text[at % len] ^= 1 << bit,
        Edit::SetByte { at, byte } if len > 0 => text[at % len] = *byte,
        Edit::Truncate { at } => text.truncate(at % (len + 1)),
        Edit::Duplicate { line, lines, times } => {
            let spans = line_spans(text);
            if spans.is_empty() {
                return;
            }
            let first = line % spans.len();
            let last = (first + lines - 1).min(spans.len() - 1);
            let block = text[spans[first].0..spans[last].1].to_vec();
            if len + block.len() * times > MAX_INPUT_BYTES {
                return;
            }
            let at = spans[last].1;
            replace(text, at, at, &block.repeat(*times));
        }
        Edit::Delete { line, lines } => {
            let spans = line_spans(text);
            if spans.is_empty() {
                return;
            }
            let first = line % spans.len();
            let last = (first + lines - 1).min(spans.len() - 1);
            replace(text, spans[first].0, spans[last].1, &[]);
        }
        Edit::Swap { a, b } => {
            let spans = line_spans(text);
            if spans.len() < 2 {
                return;
            }
            let (mut a, mut b) = (a % spans.len(), b % spans.len());
            if a == b {
                return;
            }
            if a > b {
                std::mem::swap(&mut a, &mut b);
            }
            let (sa, sb) = (spans[a], spans[b]);
            let mut out = text[..sa.0].to_vec();
            out.extend_from_slice(&text[sb.0..sb.1]);
            out.extend_from_slice(&text[sa.1..sb.0]);
            out.extend_from_slice(&text[sa.0..sa.1]);
            out.extend_from_slice(&text[sb.1..]);
            *text = out;
        }
        Edit::Number { which, value } => {
            let spans = number_spans(text);
            if spans.is_empty() {
                return;
            }
            let (s, e) = spans[which % spans.len()];
            replace(text, s, e, EXTREMES[*value].as_bytes());
        }
        Edit::Insert { at, bytes } => {
            let at = at % (len + 1);
            replace(text, at, at, bytes);
        }
        Edit::Nest { at, depth, curly } => {
            let at = at % (len + 1);
            let open = if *curly { b'{' } else { b'[' };
            replace(text, at, at, &vec![open; *depth]);
        }
        _ => {}
    }
}

fn materialise(input: &Input, seeds: &[Vec<u8>], tokens: &[Vec<u8>]) -> Vec<u8> {
    match input {
        Input::Bytes(b) => b.clone(),
        Input::Soup(picks) => picks.iter().flat_map(|&i| tokens[i].clone()).collect(),
        Input::Mutated { seed, edits } => {
            let mut text = seeds[*seed].clone();
            for e in edits {
                apply(&mut text, e);
            }
            text
        }
    }
}

fn panic_message(p: Box<dyn std::any::Any + Send>) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "(no message)".into())
}

/// Runs one input in a worker thread: `Ok(true)` accepted, `Ok(false)` rejected with an
/// error naming the file, `Err` for a panic, a timeout or an error that names no file.
fn check(reader: &Reader, bytes: Vec<u8>) -> Result<bool, TestCaseError> {
    let read = reader.read.clone();
    let len = bytes.len();
    // The input as written and with TOML's escapes decoded (a mutation may write `\t` into
    // a file name, which the error then shows as a tab).
    let input_text = if reader.follows {
        let raw = String::from_utf8_lossy(&bytes).into_owned();
        let decoded = decode_toml_escapes(&raw);
        raw + "\n" + &decoded
    } else {
        String::new()
    };
    let (tx, rx) = mpsc::channel();
    std::thread::Builder::new()
        .name(format!("fuzz-{}", reader.name))
        .spawn(move || {
            let outcome = catch_unwind(AssertUnwindSafe(|| read(&bytes)));
            let _ = tx.send(outcome.map_err(panic_message));
        })
        .map_err(|e| TestCaseError::fail(format!("cannot start a worker: {e}")))?;
    match rx.recv_timeout(TIME_BOUND) {
        Err(_) => Err(TestCaseError::fail(format!(
            "{}: no answer within {TIME_BOUND:?} on a {len}-byte input",
            reader.name
        ))),
        Ok(Err(panic)) => Err(TestCaseError::fail(format!(
            "{}: panicked on a {len}-byte input: {panic}",
            reader.name
        ))),
        Ok(Ok(Ok(()))) => Ok(true),
        Ok(Ok(Err(message))) => {
            // A followed reference: the message starts with a file name the input holds.
            let head = message.split(": ").next().unwrap_or("");
            let referenced = reader.follows && head.contains('/') && input_text.contains(head);
            if reader.names.iter().any(|n| message.contains(n.as_str())) || referenced {
                Ok(false)
            } else {
                Err(TestCaseError::fail(format!(
                    "{}: the error names none of {:?}: {message}",
                    reader.name, reader.names
                )))
            }
        }
    }
}

/// `text` with TOML's basic-string escapes decoded wherever they stand (`\b \t \n \f \r \e
/// \" \\`, `\xHH`, `\uXXXX`, `\UXXXXXXXX`; TOML 1.1's `\e` and `\x` included, which the
/// `toml` crate reads): a mutation that inserts a backslash into a file name turns the next
/// characters into one, and the reader's error then shows the decoded name. An escape that
/// does not decode is kept as written. Written here rather than left to the `toml` crate: a
/// mutated input is mostly not valid TOML, and its strings must be decoded all the same.
fn decode_toml_escapes(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if c != '\\' {
            out.push(c);
            continue;
        }
        let simple = match chars.peek() {
            Some('b') => Some('\u{8}'),
            Some('t') => Some('\t'),
            Some('n') => Some('\n'),
            Some('f') => Some('\u{c}'),
            Some('r') => Some('\r'),
            Some('e') => Some('\u{1b}'),
            Some('"') => Some('"'),
            Some('\\') => Some('\\'),
            _ => None,
        };
        if let Some(d) = simple {
            chars.next();
            out.push(d);
            continue;
        }
        let digits = match chars.peek() {
            Some('x') => 2,
            Some('u') => 4,
            Some('U') => 8,
            _ => {
                out.push(c);
                continue;
            }
        };
        let mut ahead = chars.clone();
        let marker = ahead.next().unwrap_or('x');
        let hex: String = ahead.by_ref().take(digits).collect();
        match u32::from_str_radix(&hex, 16).ok().and_then(char::from_u32) {
            Some(d) if hex.len() == digits => {
                out.push(d);
                chars = ahead;
            }
            _ => {
                out.push(c);
                out.push(marker);
                chars.next();
            }
        }
    }
    out
}

#[test]
fn the_harness_decodes_tomls_escapes_as_the_reader_does() {
    assert_eq!(
        decode_toml_escapes(r#"/a/t\ests\x41\u00e9\U0001F600\q\u12\"\\"#),
        "/a/t\u{1b}stsA\u{e9}\u{1F600}\\q\\u12\"\\"
    );
}

fn env_number(key: &str) -> Option<u64> {
    std::env::var(key).ok().and_then(|v| v.trim().parse().ok())
}

/// A 32-byte ChaCha seed from the run's seed, the reader's name and the batch.
fn rng_seed(seed: u64, name: &str, batch: u64) -> [u8; 32] {
    let mut out = [0u8; 32];
    out[..8].copy_from_slice(&seed.to_le_bytes());
    out[8..16].copy_from_slice(&batch.to_le_bytes());
    for (i, b) in name.bytes().enumerate() {
        out[16 + i % 16] ^= b.rotate_left(i as u32 / 16);
    }
    out
}

/// Fuzzes one reader: its seeds first (each must be accepted), then the generated inputs.
fn fuzz(reader: Reader) {
    for (i, s) in reader.seeds.iter().enumerate() {
        if let Err(e) = (reader.read)(s) {
            panic!(
                "{}: seed {i} (a bundled valid file) is refused: {e}",
                reader.name
            );
        }
    }
    let cases =
        env_number("RAILWEAR_FUZZ_CASES").map_or(CI_CASES, |n| n.clamp(1, u32::MAX as u64) as u32);
    let seconds = env_number("RAILWEAR_FUZZ_SECONDS");
    let seed = env_number("RAILWEAR_FUZZ_SEED").unwrap_or(20);
    let tokens = tokens_of(&reader.seeds);
    let strategy = input(reader.seeds.len(), tokens.len());
    let (inputs, accepted) = (Cell::new(0u64), Cell::new(0u64));
    let start = Instant::now();
    let mut batch = 0u64;
    loop {
        let config = Config {
            cases,
            max_shrink_iters: 200,
            max_shrink_time: 60_000,
            failure_persistence: None,
            ..Config::default()
        };
        let rng = TestRng::from_seed(RngAlgorithm::ChaCha, &rng_seed(seed, reader.name, batch));
        let mut runner = TestRunner::new_with_rng(config, rng);
        let result = runner.run(&strategy, |inp| {
            let bytes = materialise(&inp, &reader.seeds, &tokens);
            inputs.set(inputs.get() + 1);
            let ok = check(&reader, bytes)?;
            accepted.set(accepted.get() + u64::from(ok));
            Ok(())
        });
        if let Err(e) = result {
            panic!(
                "fuzz_readers: {}: failed (seed {seed}, batch {batch}): {e}",
                reader.name
            );
        }
        batch += 1;
        match seconds {
            Some(s) if start.elapsed().as_secs_f64() < s as f64 => continue,
            _ => break,
        }
    }
    let elapsed = start.elapsed().as_secs_f64();
    println!(
        "fuzz_readers: {}: {} inputs ({} accepted, {} rejected with the file named), {:.1} s, \
         {:.0} inputs/s, seed {seed}",
        reader.name,
        inputs.get(),
        accepted.get(),
        inputs.get() - accepted.get(),
        elapsed,
        inputs.get() as f64 / elapsed.max(1e-9)
    );
}

/// `text` with every quoted relative file name (ending in a data extension) joined to `dir`.
fn absolutise(text: &str, dir: &Path) -> String {
    const EXTENSIONS: [&str; 8] = [
        ".toml", ".csv", ".prr", ".prw", ".whl", ".ban", ".json", ".txt",
    ];
    let mut out = String::with_capacity(text.len() + 256);
    let mut rest = text;
    while let Some(open) = rest.find('"') {
        out.push_str(&rest[..=open]);
        rest = &rest[open + 1..];
        let Some(close) = rest.find(['"', '\n']) else {
            break;
        };
        let content = &rest[..close];
        if EXTENSIONS.iter().any(|e| content.ends_with(e)) && !content.starts_with('/') {
            out.push_str(&dir.join(content).display().to_string());
        } else {
            out.push_str(content);
        }
        out.push_str(&rest[close..close + 1]);
        rest = &rest[close + 1..];
    }
    out.push_str(rest);
    out
}

/// A bundled file, its relative names made absolute.
fn seed_file(relative: &str) -> Vec<u8> {
    let path = repo().join(relative);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{relative}: {e}"));
    absolutise(&text, path.parent().unwrap()).into_bytes()
}

fn text_of(bytes: &[u8]) -> std::borrow::Cow<'_, str> {
    String::from_utf8_lossy(bytes)
}

/// A profile reader on its string entry point.
fn profile_reader(
    name: &'static str,
    label: &'static str,
    format: ProfileFormat,
    kind: Option<ProfileKind>,
    seeds: &[&str],
) -> Reader {
    let read: ReadFn = Arc::new(move |bytes| {
        read_profile_str(
            Path::new(label),
            &text_of(bytes),
            format,
            kind,
            ReadOptions::default(),
        )
        .map(drop)
        .map_err(|e| e.to_string())
    });
    Reader {
        name,
        names: vec![label.to_string()],
        seeds: seeds.iter().map(|s| seed_file(s)).collect(),
        read,
        follows: false,
    }
}

/// A reader that only takes a path: each input is written to `file` first.
fn path_reader(
    name: &'static str,
    file: PathBuf,
    follows: bool,
    seeds: &[&str],
    load: fn(&Path) -> Result<(), String>,
) -> Reader {
    // Its folder: the file itself, and the relative names of a mutated file, lie there.
    let names = vec![file.parent().unwrap().display().to_string()];
    let read: ReadFn = Arc::new(move |bytes| {
        std::fs::write(&file, bytes).map_err(|e| format!("test harness: {e}"))?;
        load(&file)
    });
    Reader {
        name,
        names,
        seeds: seeds.iter().map(|s| seed_file(s)).collect(),
        read,
        follows,
    }
}

#[test]
fn profile_text_files() {
    fuzz(profile_reader(
        "profile_text",
        "fuzz-input.csv",
        ProfileFormat::Text,
        None,
        &[
            "fleets/wheels/s1002.csv",
            "networks/rails/uic60_1in40.csv",
            "fleets/wheels/a32_28000km.csv",
        ],
    ));
}

#[test]
fn profile_simpack_wheel_files() {
    fuzz(profile_reader(
        "profile_simpack_wheel",
        "fuzz-input.prw",
        ProfileFormat::Simpack,
        Some(ProfileKind::Wheel),
        &[
            "tests/data/profiles/MBench_S1002_v3.prw",
            "tests/data/profiles/worn/worn_high_mileage.prw",
        ],
    ));
}

#[test]
fn profile_simpack_rail_files() {
    fuzz(profile_reader(
        "profile_simpack_rail",
        "fuzz-input.prr",
        ProfileFormat::Simpack,
        Some(ProfileKind::Rail),
        &["tests/data/profiles/MBench_UIC60_v3.prr"],
    ));
}

#[test]
fn profile_miniprof_wheel_files() {
    fuzz(profile_reader(
        "profile_miniprof_wheel",
        "fuzz-input.whl",
        ProfileFormat::MiniProf,
        Some(ProfileKind::Wheel),
        &[
            "tests/data/profiles/worn/whl_left_iter288.whl",
            "tests/data/profiles/worn/whl_left_iter795.whl",
        ],
    ));
}

#[test]
fn profile_miniprof_rail_files() {
    fuzz(profile_reader(
        "profile_miniprof_rail",
        "fuzz-input.ban",
        ProfileFormat::MiniProf,
        Some(ProfileKind::Rail),
        &[
            "tests/data/profiles/worn/rail_left_iter288.ban",
            "tests/data/profiles/worn/rail_left_iter795.ban",
        ],
    ));
}

#[test]
fn network_files() {
    // The label lies in networks/ (it need not exist): relative names of a mutated file
    // resolve there.
    let label = repo().join("networks/fuzz-input.toml");
    let base = repo().join("networks");
    let names = vec![label.display().to_string()];
    let read: ReadFn = Arc::new(move |bytes| {
        Network::from_toml_str(&text_of(bytes), &base, &label)
            .map(drop)
            .map_err(|e| e.to_string())
    });
    fuzz(Reader {
        name: "network",
        names,
        seeds: vec![
            seed_file("networks/florence_t1.toml"),
            seed_file("tests/data/planner/network.toml"),
        ],
        read,
        follows: false,
    });
}

#[test]
fn fleet_files() {
    let label = repo().join("fleets/fuzz-input.toml");
    let base = repo().join("fleets");
    let names = vec![label.display().to_string()];
    let read: ReadFn = Arc::new(move |bytes| {
        Fleet::from_toml_str(&text_of(bytes), &base, &label)
            .map(drop)
            .map_err(|e| e.to_string())
    });
    fuzz(Reader {
        name: "fleet",
        names,
        seeds: vec![
            seed_file("fleets/sirio.toml"),
            seed_file("tests/data/planner/fleet.toml"),
        ],
        read,
        follows: false,
    });
}

#[test]
fn vehicle_files() {
    let label = repo().join("fleets/vehicles/fuzz-input.toml");
    let names = vec![label.display().to_string()];
    let read: ReadFn = Arc::new(move |bytes| {
        VehicleModel::from_toml_str(&text_of(bytes), &label)
            .map(drop)
            .map_err(|e| e.to_string())
    });
    fuzz(Reader {
        name: "vehicle",
        names,
        seeds: vec![
            seed_file("fleets/vehicles/manchester.toml"),
            seed_file("fleets/vehicles/sirio.toml"),
        ],
        read,
        follows: false,
    });
}

#[test]
fn track_section_files() {
    let label = repo().join("networks/sections/fuzz-input.toml");
    let names = vec![label.display().to_string()];
    let read: ReadFn = Arc::new(move |bytes| {
        Section::from_toml_str_named(&text_of(bytes), &label)
            .map(drop)
            .map_err(|e| e.to_string())
    });
    fuzz(Reader {
        name: "track_section",
        names,
        seeds: vec![
            seed_file("networks/sections/manchester_r600.toml"),
            seed_file("networks/sections/florence_av08.toml"),
            seed_file("tests/data/track_curve.toml"),
        ],
        read,
        follows: false,
    });
}

#[test]
fn scenario_files() {
    // The scenario follows its references: an error in the network or fleet it names names
    // that file.
    let dir = temp_dir("fuzz-scenario");
    fuzz(path_reader(
        "scenario",
        dir.join("scenario.toml"),
        true,
        &[
            "tests/data/planner/scenario.toml",
            "tests/data/vt_wear/scenario.toml",
        ],
        |p| Scenario::load(p).map(drop).map_err(|e| e.to_string()),
    ));
}

#[test]
fn simulate_case_files() {
    let dir = temp_dir("fuzz-case");
    fuzz(path_reader(
        "simulate_case",
        dir.join("case.toml"),
        false,
        &[
            "networks/cases/manchester_r600.toml",
            "networks/cases/florence_av08.toml",
        ],
        |p| CaseSpec::load(p).map(drop).map_err(|e| e.to_string()),
    ));
}

#[test]
fn validation_files() {
    let dir = temp_dir("fuzz-validation");
    fuzz(path_reader(
        "validation",
        dir.join("validation.toml"),
        true,
        &["networks/validation.toml"],
        |p| ValidationSpec::load(p).map(drop).map_err(|e| e.to_string()),
    ));
}

#[test]
fn contact_history_files() {
    let label = Path::new("fuzz-history.csv");
    let read: ReadFn = Arc::new(move |bytes| {
        parse_history(label, &text_of(bytes))
            .map(drop)
            .map_err(|e| e.to_string())
    });
    fuzz(Reader {
        name: "contact_history",
        names: vec![label.display().to_string()],
        seeds: vec![seed_file("tests/data/history_tread.csv")],
        read,
        follows: false,
    });
}

/// A measured irregularity file: the header and 64 rows at 0.25 m (a sinusoid per channel).
fn irregularity_seed() -> Vec<u8> {
    let mut text = String::from("# measured (synthetic)\n");
    text.push_str(railwear::track::measured::CSV_HEADER);
    text.push('\n');
    for k in 0..64 {
        let s = 0.25 * k as f64;
        let a = (0.7 * s).sin();
        text.push_str(&format!(
            "{s:.2},{:.3},{:.3},{:.3},{:.3}\n",
            a,
            -0.5 * a,
            0.2 * a,
            1.1 * a
        ));
    }
    text.into_bytes()
}

#[test]
fn irregularity_files() {
    let label = Path::new("fuzz-irregularity.csv");
    let read: ReadFn = Arc::new(move |bytes| {
        parse_irregularity_csv(&text_of(bytes), label)
            .map(drop)
            .map_err(|e| e.to_string())
    });
    fuzz(Reader {
        name: "irregularity",
        names: vec![label.display().to_string()],
        seeds: vec![irregularity_seed()],
        read,
        follows: false,
    });
}

#[test]
fn partial_files() {
    // The parser and the merge of what it read (`railwear merge`): a file claiming 2³² − 1
    // samples once made the merge allocate its `not_run` list of 17 GB; the parser now
    // bounds the claimed count as a scenario's is (regression test below).
    let label = Path::new("fuzz-partial.json");
    let read: ReadFn = Arc::new(move |bytes| {
        let parsed = parse_partial(label, &text_of(bytes)).map_err(|e| e.to_string())?;
        railwear::planner::merge_results(vec![parsed])
            .map(drop)
            .map_err(|e| format!("{}: {e}", label.display()))
    });
    fuzz(Reader {
        name: "partial",
        names: vec![label.display().to_string()],
        seeds: vec![
            seed_file("tests/data/fuzz/partial_small.json"),
            seed_file("tests/data/fuzz/partial.json"),
        ],
        read,
        follows: false,
    });
}

// ---- Absurd sizes and values found by (or written for) the fuzzing: each must be refused
// quickly with an error naming the file and the key.

/// A partial file claiming 2³² − 1 plan samples: refused by the parser, naming the key,
/// before the merge would list them all as not run.
#[test]
fn a_partial_claiming_four_billion_samples_is_refused() {
    let seed = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz/partial_small.json"),
    )
    .unwrap();
    let forged = seed.replacen("\"samples\": 2,", "\"samples\": 4294967295,", 1);
    assert_ne!(forged, seed, "the seed names its sample count");
    let label = Path::new("forged/partial.json");
    let err = parse_partial(label, &forged).unwrap_err().to_string();
    assert!(err.contains("forged/partial.json"), "{err}");
    assert!(
        err.contains("result.layout.samples") && err.contains("4294967295"),
        "{err}"
    );
}

/// Runs `read` with the fuzz harness's bound and returns its error message, failing the test
/// on a panic, a timeout or an acceptance.
fn refused(what: &str, read: impl FnOnce() -> Result<(), String> + Send + 'static) -> String {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let outcome = catch_unwind(AssertUnwindSafe(read));
        let _ = tx.send(outcome.map_err(panic_message));
    });
    match rx.recv_timeout(TIME_BOUND) {
        Err(_) => panic!("{what}: no answer within {TIME_BOUND:?}"),
        Ok(Err(panic)) => panic!("{what}: panicked: {panic}"),
        Ok(Ok(Ok(()))) => panic!("{what}: accepted"),
        Ok(Ok(Err(message))) => message,
    }
}

fn assert_names(message: &str, parts: &[&str]) {
    for p in parts {
        assert!(message.contains(p), "{message:?} does not name {p:?}");
    }
}

/// `seed` with the first line starting with `key =` replaced by `key = value` (the key
/// must be there).
fn with_value(seed: &str, key: &str, value: &str) -> String {
    let mut found = false;
    let out: Vec<String> = seed
        .lines()
        .map(|l| {
            let t = l.trim_start();
            if !found && t.starts_with(key) && t[key.len()..].trim_start().starts_with('=') {
                found = true;
                format!("{key} = {value}")
            } else {
                l.to_string()
            }
        })
        .collect();
    assert!(found, "{key} is not in the seed");
    out.join("\n") + "\n"
}

#[test]
fn a_miniprof_file_claiming_a_billion_points_is_refused_without_allocating_them() {
    let seed =
        String::from_utf8(seed_file("tests/data/profiles/worn/rail_left_iter288.ban")).unwrap();
    let text = with_value(&seed, "XYPoints", "1000000000").replace("XYPoints = ", "XYPoints=");
    let message = refused("XYPoints=1e9", move || {
        read_profile_str(
            Path::new("claims.ban"),
            &text,
            ProfileFormat::MiniProf,
            Some(ProfileKind::Rail),
            ReadOptions::default(),
        )
        .map(drop)
        .map_err(|e| e.to_string())
    });
    assert_names(
        &message,
        &["claims.ban", "XYPoints=1000000000", "571 points"],
    );
}

#[test]
fn deep_nesting_is_a_syntax_error_not_a_stack_overflow() {
    // 100 000 nested brackets: the TOML and JSON parsers' depth limits must hold, in a
    // worker thread's 2 MB stack as much as in the main thread's.
    let deep = "[".repeat(100_000);
    let toml_text = format!("[network]\nname = {deep}\n");
    let message = refused("nested TOML", move || {
        Network::from_toml_str(&toml_text, Path::new("."), Path::new("deep.toml"))
            .map(drop)
            .map_err(|e| e.to_string())
    });
    assert_names(&message, &["deep.toml"]);
    let json = format!("{{\"format\": \"railwear-partial\", \"format_version\": 1, \"x\": {deep}");
    let message = refused("nested JSON", move || {
        parse_partial(Path::new("deep.json"), &json)
            .map(drop)
            .map_err(|e| e.to_string())
    });
    assert_names(&message, &["deep.json"]);
}

fn section_error(text: String) -> String {
    refused("section", move || {
        Section::from_toml_str_named(&text, Path::new("absurd.toml"))
            .map(drop)
            .map_err(|e| e.to_string())
    })
}

#[test]
fn an_arc_of_1e300_m_is_refused_instead_of_integrated_forever() {
    // Before: the plan-position quadrature asked for 1e300/15/0.25 panels (a usize::MAX loop).
    let message =
        section_error("[[element]]\nkind = \"arc\"\nlength_m = 1e300\nradius_m = 15.0\n".into());
    assert_names(
        &message,
        &[
            "absurd.toml",
            "element 0 (arc)",
            "length_m = 1e300",
            "1000000 m",
        ],
    );
    // 1000 m at R 15 m turns 10.6 times: more than ten turns.
    let message =
        section_error("[[element]]\nkind = \"arc\"\nlength_m = 1000.0\nradius_m = 15.0\n".into());
    assert_names(
        &message,
        &["absurd.toml", "element 0 (arc)", "10.6 full turns"],
    );
    // 900 m at R 15 m (9.5 turns) is still a section.
    Section::from_toml_str("[[element]]\nkind = \"arc\"\nlength_m = 900.0\nradius_m = 15.0\n")
        .unwrap();
}

#[test]
fn a_network_of_a_trillion_transition_pieces_is_refused_before_cutting_them() {
    // Transitions are cut into 1 m pieces: 1e12 m of transition was a 32 TB allocation. One
    // transition is bounded by the element length (1000 km); two of 600 km exceed the
    // network's million pieces.
    let long = "[[element]]\nkind = \"transition\"\nlength_m = 1e12\nradius_start_m = inf\n\
        radius_end_m = 100000.0\n";
    let message = section_error(long.into());
    assert_names(
        &message,
        &["absurd.toml", "element 0 (transition)", "length_m = 1e12"],
    );
    let mut text = super::common::NETWORK_HEAD.to_string();
    for id in ["A", "B", "C"] {
        text.push_str(&super::common::node(id, "station"));
    }
    for (id, from, to) in [("S1", "A", "B"), ("S2", "B", "C")] {
        text.push_str(&format!(
            "[[section]]\nid = \"{id}\"\nfrom = \"{from}\"\nto = \"{to}\"\n[section.geometry]\n\
             [[section.geometry.element]]\nkind = \"transition\"\nlength_m = 600000.0\n\
             radius_start_m = inf\nradius_end_m = 100000.0\n\
             [[section.geometry.element]]\nkind = \"arc\"\nlength_m = 100.0\n\
             radius_m = 100000.0\n"
        ));
    }
    let base = repo().join("networks");
    let message = refused("network pieces", move || {
        Network::from_toml_str(&text, &base, Path::new("pieces.toml"))
            .map(drop)
            .map_err(|e| e.to_string())
    });
    assert_names(&message, &["pieces.toml", "section[1].geometry", "1000000"]);
}

fn fleet_error(key: &str, value: &str) -> String {
    let seed = String::from_utf8(seed_file("tests/data/planner/fleet.toml")).unwrap();
    let text = with_value(&seed, key, value);
    let base = repo().join("fleets");
    refused(key, move || {
        Fleet::from_toml_str(&text, &base, Path::new("series.toml"))
            .map(drop)
            .map_err(|e| e.to_string())
    })
}

#[test]
fn a_vehicle_series_of_four_billion_is_refused_before_building_it() {
    // Before: count = 4294967295 built 4e9 vehicle specs (an allocation abort), digits =
    // 10^18 asked `format!` for an exabyte of padding, and first + k overflowed u32.
    let message = fleet_error("count", "4294967295");
    assert_names(
        &message,
        &["series.toml", "vehicle_series[0].count", "100000"],
    );
    let message = fleet_error("digits", "1000000000000000000");
    assert_names(&message, &["series.toml", "vehicle_series[0].digits"]);
    let message = fleet_error("first", "4294967295");
    assert_names(
        &message,
        &["series.toml", "vehicle_series[0].first", "4294967295"],
    );
}

fn scenario_error(key: &str, value: &str) -> String {
    let seed = String::from_utf8(seed_file("tests/data/planner/scenario.toml")).unwrap();
    let text = if key == "classes" {
        seed + "[virtual_track]\nclasses = " + value + "\n"
    } else {
        with_value(&seed, key, value)
    };
    let dir = temp_dir(&format!("fuzz-absurd-{key}"));
    let path = dir.join("scenario.toml");
    std::fs::write(&path, text).unwrap();
    refused(key, move || {
        Scenario::load(&path).map(drop).map_err(|e| e.to_string())
    })
}

#[test]
fn absurd_horizons_sample_counts_and_class_counts_are_refused_by_the_scenario() {
    let message = scenario_error("horizon_days", "18446744073709551615");
    assert_names(
        &message,
        &["scenario.toml", "run.horizon_days = 18446744073709551615"],
    );
    let message = scenario_error("samples", "4294967295");
    assert_names(&message, &["scenario.toml", "run.samples = 4294967295"]);
    let message = scenario_error("classes", "1000000000000");
    assert_names(
        &message,
        &["scenario.toml", "virtual_track.classes = 1000000000000"],
    );
    // A horizon of 1e300 days is not even a TOML integer.
    let message = scenario_error("horizon_days", "1e300");
    assert_names(&message, &["scenario.toml", "horizon_days"]);
}

#[test]
fn a_case_asking_for_1e303_samples_or_1e300_km_is_refused() {
    let seed = String::from_utf8(seed_file("networks/cases/manchester_r600.toml")).unwrap();
    for (key, value, named) in [
        ("sample_step_m", "1e-300", "wear.sample_step_m = 0"),
        ("wheel_km", "1e300", "run.wheel_km = 1000000"),
        ("rail_mgt", "1e300", "run.rail_mgt = 1000000"),
    ] {
        let text = with_value(&seed, key, value);
        let dir = temp_dir(&format!("fuzz-case-{key}"));
        let path = dir.join("case.toml");
        std::fs::write(&path, text).unwrap();
        let message = refused(key, move || {
            CaseSpec::load(&path).map(drop).map_err(|e| e.to_string())
        });
        assert_names(&message, &["case.toml", named]);
    }
}

#[test]
fn step_settings_too_small_to_end_are_refused_by_scenarios_and_cases() {
    // A depth threshold of 1e-300 mm passes "positive and finite" but asks for ~1e297 steps.
    for (file, name, refuse) in [
        ("tests/data/planner/scenario.toml", "scenario.toml", true),
        ("networks/cases/manchester_r600.toml", "case.toml", false),
    ] {
        let seed = String::from_utf8(seed_file(file)).unwrap();
        let tiny = seed.replace("wheel_depth_mm = 0.1", "wheel_depth_mm = 1e-300");
        assert_ne!(tiny, seed, "{file}: no wheel_depth_mm = 0.1");
        let dir = temp_dir(&format!("fuzz-step-{name}"));
        let path = dir.join(name);
        std::fs::write(&path, tiny).unwrap();
        let message = if refuse {
            refused("wheel_depth_mm", move || {
                Scenario::load(&path).map(drop).map_err(|e| e.to_string())
            })
        } else {
            refused("wheel_depth_mm", move || {
                CaseSpec::load(&path).map(drop).map_err(|e| e.to_string())
            })
        };
        assert_names(
            &message,
            &[name, "step", "wheel_depth_mm = 1e-300", "at least 0.0001"],
        );
    }
}

#[test]
fn distances_that_overflow_are_refused_by_the_history_and_irregularity_readers() {
    // ±1e308 are finite, their difference is not: the run length and the step overflowed to
    // infinity and were accepted.
    let seed = String::from_utf8(seed_file("tests/data/history_tread.csv")).unwrap();
    let mut lines: Vec<&str> = seed.lines().collect();
    let header = lines
        .iter()
        .position(|l| l.starts_with("distance_m") || l.contains(",distance_m"))
        .unwrap();
    let rows: Vec<String> = lines
        .split_off(header + 1)
        .iter()
        .map(|s| s.to_string())
        .collect();
    let col = lines[header]
        .split(',')
        .position(|c| c.trim() == "distance_m")
        .unwrap();
    let first_distance = rows[0].split(',').nth(col).unwrap().to_string();
    let mut text = lines.join("\n") + "\n";
    for row in &rows {
        let mut fields: Vec<String> = row.split(',').map(str::to_string).collect();
        fields[col] = if fields[col] == first_distance {
            "-1e308".into()
        } else {
            "1e308".into()
        };
        text.push_str(&fields.join(","));
        text.push('\n');
    }
    let message = refused("history", move || {
        parse_history(Path::new("overflow.csv"), &text)
            .map(drop)
            .map_err(|e| e.to_string())
    });
    assert_names(&message, &["overflow.csv", "run length"]);
    let text = format!(
        "{}\n-1e308,0,0,0,0\n1e308,0,0,0,0\n",
        railwear::track::measured::CSV_HEADER
    );
    let message = refused("irregularity", move || {
        parse_irregularity_csv(&text, Path::new("overflow.csv"))
            .map(drop)
            .map_err(|e| e.to_string())
    });
    assert_names(&message, &["overflow.csv:3", "s_m"]);
}

#[test]
fn a_zigzag_profile_of_100_000_points_is_answered_within_the_bound() {
    // Every segment spans the same 10 mm laterally: a lateral sweep for self-intersections
    // meets all n²/2 pairs (5·10⁹), minutes of work for a 1.4 MB file.
    let n = 100_000;
    let mut text = String::from("y_mm,z_mm\n");
    for k in 0..n {
        let y = if k % 2 == 0 { 0.0 } else { 10.0 };
        let z = 1e-3 * k.min(n - k) as f64;
        text.push_str(&format!("{y},{z:.3}\n"));
    }
    let message = refused("zigzag", move || {
        read_profile_str(
            Path::new("zigzag.csv"),
            &text,
            ProfileFormat::Text,
            Some(ProfileKind::Rail),
            ReadOptions::default(),
        )
        .map(drop)
        .map_err(|e| e.to_string())
    });
    assert_names(&message, &["zigzag.csv", "zigzag across each other"]);
}
