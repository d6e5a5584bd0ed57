//! The `meridian` command-line tool.
#![allow(clippy::print_stdout)]

use clap::{Parser, Subcommand};

/// Meridian geometry processing.
#[derive(Parser)]
#[command(name = "meridian", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Counts of a built-in shape (placeholder until IO lands).
    Demo,
}

fn main() {
    let cli = Cli::parse();
    match cli.command {
        Command::Demo => match meridian_mesh_core::shapes::icosphere(3) {
            Ok(s) => println!("icosphere(3): {} vertices, {} faces", s.n_vertices(), s.n_faces()),
            Err(e) => {
                eprintln!("meridian: {e}");
                std::process::exit(1);
            }
        },
    }
}
