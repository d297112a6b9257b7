//! `gensim`: thin command line over the library crates. Parses arguments, calls one library
//! function per subcommand, prints results. Errors exit non-zero with a readable message.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "gensim",
    version,
    about = "Drape any garment on any body, fast."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Writes the mannequin as OBJ in a shape and pose.
    Body {
        #[arg(long, default_value = "a-pose")]
        pose: String,
        /// `default`, `random`, or a girth factor like `girth:1.3`.
        #[arg(long, default_value = "default")]
        shape: String,
        #[arg(long, default_value_t = 0)]
        seed: u64,
        #[arg(short, long)]
        out: PathBuf,
    },
    /// Renders OBJ files to a PNG (first mesh = garment colour, second = body colour).
    Render {
        garment: PathBuf,
        body: Option<PathBuf>,
        #[arg(short, long)]
        out: PathBuf,
        /// Pixel height of each view.
        #[arg(long, default_value_t = 512)]
        size: usize,
    },
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Body {
            pose,
            shape,
            seed,
            out,
        } => {
            let m = gensim_scene::Mannequin::standard()?;
            let shape = parse_shape(&shape, seed)?;
            let body = m.body(&shape, &gensim_scene::Pose::library(&pose)?)?;
            gensim_mesh::write_obj(&body, &out)?;
            println!("wrote {} ({} vertices)", out.display(), body.n_vertices());
        }
        Command::Render {
            garment,
            body,
            out,
            size,
        } => {
            let g = gensim_mesh::read_obj(&garment)?;
            let b = body.as_deref().map(gensim_mesh::read_obj).transpose()?;
            let mut meshes = vec![(&g, if b.is_some() { GARMENT_RGB } else { BODY_RGB })];
            if let Some(b) = &b {
                meshes.push((b, BODY_RGB));
            }
            let views = [
                gensim_render::View::FRONT,
                gensim_render::View::THREE_QUARTER,
                gensim_render::View::SIDE,
                gensim_render::View::BACK,
            ];
            let img = gensim_render::render_views(&meshes, &views, size)?;
            gensim_render::write_png(&img, &out)
                .with_context(|| format!("writing {}", out.display()))?;
            println!("wrote {}", out.display());
        }
    }
    Ok(())
}

const GARMENT_RGB: [f64; 3] = [0.25, 0.45, 0.85];
const BODY_RGB: [f64; 3] = [0.85, 0.72, 0.62];

fn parse_shape(s: &str, seed: u64) -> Result<gensim_scene::BodyShape> {
    use rand::SeedableRng;
    Ok(match s {
        "default" => gensim_scene::BodyShape::default(),
        "random" => {
            gensim_scene::BodyShape::random(&mut rand_chacha::ChaCha8Rng::seed_from_u64(seed))
        }
        g if g.starts_with("girth:") => {
            let f: f64 = g[6..]
                .parse()
                .with_context(|| format!("bad girth factor in '{g}'"))?;
            gensim_scene::BodyShape::default().with_girth_scale(f)
        }
        other => anyhow::bail!("unknown shape '{other}' (use default, random, or girth:FACTOR)"),
    })
}
