//! Random and mutated bytes fed to every reader of untrusted input (scenario files and
//! `--set`, sweep files, demonstrations, MVNX recordings, URDFs): none panics, and every
//! error names the input's file (`tests/entry_points`). The stable counterpart of the
//! cargo-fuzz targets in `fuzz/`, seeded from the shipped files.

use crate::entry_points;

use std::path::{Path, PathBuf};

use mantra::human::DemonstratedTask;
use mantra::human::mvnx::mvnx_document;
use mantra::human::synthetic::{FRAME_RATE, Participant, demonstrate, trials};
use proptest::prelude::*;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(path: &str) -> Vec<u8> {
    std::fs::read(root().join(path)).unwrap()
}

/// The first `frames` frames of a synthetic MVNX recording, closed properly.
fn small_mvnx(frames: usize) -> Vec<u8> {
    let p = Participant {
        task: DemonstratedTask::SM,
        stature: 1.75,
        trials: 1,
        seed: 2,
    };
    let text = mvnx_document(trials(&p).unwrap()[0].frames(FRAME_RATE), FRAME_RATE);
    let cut = text.find(&format!("index=\"{frames}\"")).unwrap();
    let start = text[..cut].rfind("<frame ").unwrap();
    format!("{}</frames>\n</subject>\n</mvnx>\n", &text[..start]).into_bytes()
}

fn small_demonstrations() -> Vec<u8> {
    let p = Participant {
        task: DemonstratedTask::SM,
        stature: 1.75,
        trials: 2,
        seed: 2,
    };
    demonstrate(&p, 2).unwrap().to_csv().into_bytes()
}

/// Tokens worth inserting: YAML and XML structure, non-finite and huge numbers.
const TOKENS: [&str; 16] = [
    ".nan", "-.inf", "1e9", "-1", "0", "\n", ": ", "[", "]", "{", "}", "<", "/>", "\"", "&a ", "*a",
];

/// One edit of a seed: replace, insert or delete a byte, insert a token, or truncate.
#[derive(Debug, Clone)]
enum Edit {
    Replace(usize, u8),
    Insert(usize, u8),
    Delete(usize),
    Token(usize, usize),
    Truncate(usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Edit::Replace(i, b)),
        (any::<usize>(), any::<u8>()).prop_map(|(i, b)| Edit::Insert(i, b)),
        any::<usize>().prop_map(Edit::Delete),
        (any::<usize>(), 0..TOKENS.len()).prop_map(|(i, t)| Edit::Token(i, t)),
        any::<usize>().prop_map(Edit::Truncate),
    ]
}

fn mutate(seed: &[u8], edits: &[Edit]) -> Vec<u8> {
    let mut out = seed.to_vec();
    for e in edits {
        let at = |i: usize, len: usize| if len == 0 { 0 } else { i % (len + 1) };
        match *e {
            Edit::Replace(i, b) if !out.is_empty() => {
                let k = i % out.len();
                out[k] = b;
            }
            Edit::Insert(i, b) => {
                let k = at(i, out.len());
                out.insert(k, b);
            }
            Edit::Delete(i) if !out.is_empty() => {
                let k = i % out.len();
                out.remove(k);
            }
            Edit::Token(i, t) => {
                let k = at(i, out.len());
                out.splice(k..k, TOKENS[t].bytes());
            }
            Edit::Truncate(i) => {
                let k = at(i, out.len());
                out.truncate(k);
            }
            _ => {}
        }
    }
    out
}

/// Random bytes, or one of `seeds` with a few edits.
fn input(seeds: Vec<Vec<u8>>) -> impl Strategy<Value = Vec<u8>> {
    let n = seeds.len();
    prop_oneof![
        1 => prop::collection::vec(any::<u8>(), 0..512),
        4 => (0..n, prop::collection::vec(edit(), 1..6))
            .prop_map(move |(s, edits)| mutate(&seeds[s], &edits)),
    ]
}

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

fn scenario_seeds() -> Vec<Vec<u8>> {
    [
        "sm_prescrewing",
        "sm_position_first",
        "sm_manipulability_first",
        "c5_carrying",
    ]
    .iter()
    .map(|n| read(&format!("scenarios/{n}.yaml")))
    .collect()
}

proptest! {
    #![proptest_config(config(256))]

    #[test]
    fn scenario_files(bytes in input(scenario_seeds())) {
        entry_points::scenario(&root(), &bytes);
    }

    #[test]
    fn scenario_set_overrides(
        set in input(vec![
            b"control.duration=2.0".to_vec(),
            b"control.target=[0.6,-0.25,1.15]\tlearning.states=3".to_vec(),
            b"demonstrations.synthetic.seed=7".to_vec(),
        ]),
        file in 0..4usize,
    ) {
        let set: Vec<u8> = set.into_iter().filter(|&b| b != b'\n').collect();
        let mut bytes = set;
        bytes.push(b'\n');
        bytes.extend(&scenario_seeds()[file]);
        entry_points::scenario_set(&root(), &bytes);
    }

    #[test]
    fn sweep_files(bytes in input(
        ["switch_time", "hierarchies", "sm_targets"]
            .iter()
            .map(|n| read(&format!("scenarios/sweeps/{n}.yaml")))
            .collect(),
    )) {
        entry_points::sweep(&root(), &bytes);
    }

    #[test]
    fn demonstrations(bytes in input(vec![small_demonstrations()])) {
        entry_points::demonstrations(&bytes);
    }

    #[test]
    fn mvnx_recordings(bytes in input(vec![small_mvnx(45)])) {
        entry_points::mvnx(&bytes);
    }

    #[test]
    fn urdfs(bytes in input(vec![read("robots/centauro/centauro.urdf")])) {
        entry_points::urdf(&bytes);
    }
}

#[test]
fn the_seeds_themselves_are_accepted() {
    // The mutations start from valid inputs: a seed that fails would test nothing.
    let root = root();
    let file = root.join("scenarios/fuzz.yaml");
    for seed in scenario_seeds() {
        mantra::scenario::Scenario::from_yaml(std::str::from_utf8(&seed).unwrap(), &file).unwrap();
    }
    let demos = small_demonstrations();
    mantra::human::Demonstrations::parse(std::str::from_utf8(&demos).unwrap(), Path::new("d.csv"))
        .unwrap();
    let wanted = (0..=40).collect();
    let rec = mantra::human::mvnx::read_capture(
        small_mvnx(45).as_slice(),
        Path::new("r.mvnx"),
        &wanted,
        mantra::human::motion::ArmSelection::Right,
    )
    .unwrap();
    assert_eq!(rec.last_frame, Some(44));
}
