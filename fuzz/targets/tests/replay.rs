//! The seed corpus reaches past every parser's front door (each seed is accepted), every input
//! the fuzzer ever crashed or hung on (`fuzz/regressions/<target>/`) now passes cleanly, and
//! plain garbage is refused with a message.

use std::path::Path;

use gensim_fuzz_targets::{Outcome, TARGETS, target, write_seed_corpus};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

#[test]
fn every_seed_is_accepted() {
    let dir = std::env::temp_dir().join(format!("gensim-fuzz-seeds-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let assets = root().join("assets");
    write_seed_corpus(&dir, Some(&assets)).expect("seed corpus");
    for (name, run) in TARGETS {
        let seeds: Vec<_> = std::fs::read_dir(dir.join(name)).expect("a seed folder per target").flatten().collect();
        assert!(!seeds.is_empty(), "{name}: no seeds");
        for seed in seeds {
            let bytes = std::fs::read(seed.path()).expect("seed");
            assert_eq!(run(&bytes), Outcome::Accepted, "{name}: seed {:?} is refused", seed.file_name());
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn past_crashes_pass_cleanly() {
    let Ok(folders) = std::fs::read_dir(root().join("fuzz/regressions")) else { return };
    for folder in folders.flatten() {
        let name = folder.file_name().to_string_lossy().into_owned();
        let run = target(&name).unwrap_or_else(|| panic!("fuzz/regressions/{name}: no such target"));
        for case in std::fs::read_dir(folder.path()).expect("regression folder").flatten() {
            let bytes = std::fs::read(case.path()).expect("case");
            // Accepted or refused, but never a panic (which fails this test).
            let _ = run(&bytes);
        }
    }
}

#[test]
fn garbage_is_refused_with_a_message() {
    let mut rng = ChaCha8Rng::seed_from_u64(28);
    for (name, run) in TARGETS {
        for len in [0usize, 1, 64, 4096] {
            let bytes: Vec<u8> = (0..len).map(|_| rng.random()).collect();
            match run(&bytes) {
                Outcome::Refused(message) => assert!(!message.trim().is_empty(), "{name}: empty message"),
                // An empty config is all defaults; an empty pins file pins nothing.
                Outcome::Accepted if len == 0 && (name.ends_with("_config") || *name == "pins") => {}
                Outcome::Accepted => panic!("{name}: {len} random bytes accepted"),
            }
        }
    }
}
