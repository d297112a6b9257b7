//! `gensim-fuzz TARGET` is the AFL++ harness of one target (input on stdin, persistent mode);
//! `gensim-fuzz --seeds DIR [ASSETS]` writes the seed corpus; `gensim-fuzz --list` names the
//! targets.

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("--list") => {
            for (name, _) in gensim_fuzz_targets::TARGETS {
                println!("{name}");
            }
        }
        Some("--seeds") if args.len() >= 2 => {
            let assets = args.get(2).map(std::path::Path::new);
            if let Err(e) = gensim_fuzz_targets::write_seed_corpus(std::path::Path::new(&args[1]), assets) {
                eprintln!("error: {e}");
                std::process::exit(1);
            }
        }
        Some(name) => match gensim_fuzz_targets::target(name) {
            Some(run) => afl::fuzz!(|data: &[u8]| {
                let _ = run(data);
            }),
            None => {
                eprintln!("error: no fuzz target '{name}' (gensim-fuzz --list)");
                std::process::exit(2);
            }
        },
        None => {
            eprintln!("usage: gensim-fuzz TARGET | --seeds DIR [ASSETS] | --list");
            std::process::exit(2);
        }
    }
}
