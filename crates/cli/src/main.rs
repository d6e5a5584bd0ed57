//! The `meridian` command-line tool.
//!
//! Conventions every subcommand follows: a failure exits non-zero with one line on stderr naming
//! the file and what is wrong; point inputs come from mesh vertices or N×3 `.txt`/`.csv`/`.npy`;
//! per-element results go to `--out FILE` (`.txt`, `.csv`, `.npy`, `.ply`, `.glb`).
#![allow(clippy::print_stdout)]

mod cmd;
mod error;

use clap::{Parser, Subcommand};

/// Meridian geometry processing.
#[derive(Parser)]
#[command(name = "meridian", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// One variant per subcommand; each lives in `cmd/<name>.rs` with its `Args` and `run`.
#[derive(Subcommand)]
enum Command {
    /// Run the built-in demo on procedural shapes and write its results to a folder.
    Demo(cmd::demo::Args),
    /// Geodesic distance from source vertices (heat, exact, hybrid, dijkstra or fmm).
    Geodesic(cmd::geodesic::Args),
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Demo(args) => cmd::demo::run(&args),
        Command::Geodesic(args) => cmd::geodesic::run(&args),
    };
    if let Err(e) = result {
        eprintln!("meridian: {e}");
        std::process::exit(1);
    }
}
