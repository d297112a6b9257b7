//! Drapes a scene folder with the default pipeline and prints the report:
//! `cargo run --release -p gensim --example drape_files -- SCENE_DIR [OUT.obj]`
//! (make a scene folder with `gensim scene --out SCENE_DIR`).

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let dir = args.next().ok_or_else(|| anyhow::anyhow!("usage: drape_files SCENE_DIR [OUT.obj]"))?;
    let out = args.next().map(std::path::PathBuf::from);
    let opts = gensim::DrapeOptions::new(gensim::Stages::DEFAULT, None);
    let input = gensim::DrapeInput::SceneDir(dir.into());
    let (report, _) = gensim::drape(&input, &gensim::FabricLibrary::embedded(), &opts, out.as_deref())?;
    println!("{}", serde_json::to_string_pretty(&report)?);
    Ok(())
}
