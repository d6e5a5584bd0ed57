//! `cargo xtask`: reference dumps, validation and benchmark reports.
//!
//! - `refs`: makes the peers' venv, exports Meridian's meshes, writes `testdata/reference/`.
//! - `validate`: compares Meridian with the committed references (no Python needed).
//! - `bench`: runs our and the peers' benchmark cases side by side, writes `docs/benchmarks.md`.
//! - `layers`: checks the crate graph against the layer table of `docs/ARCHITECTURE.md`.
//! - `python-test`: builds the Python module, installs it in a venv, runs its pytest suite.
//! - `geodesic-errors`: the accuracy table of the approximate geodesic methods (no dumps needed).
#![allow(clippy::print_stdout)]

use std::process::ExitCode;

use xtask::{bench, layers, python, refs, validate};

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(name = "cargo xtask", about = "Meridian's developer tasks")]
struct Cli {
    #[command(subcommand)]
    task: Task,
}

#[derive(Subcommand)]
enum Task {
    /// Write the reference dumps of testdata/reference (needs python3; makes target/peers-venv).
    Refs(refs::Args),
    /// Compare Meridian with the committed reference dumps.
    Validate(validate::Args),
    /// Run the benchmark cases, ours and the peers', and write docs/benchmarks.md.
    Bench(bench::Args),
    /// Print the accuracy table of heat, fast marching and Dijkstra against exact geodesics.
    GeodesicErrors(validate::geodesic_table::Args),
    /// Check that every crate depends only on the layers below it (docs/ARCHITECTURE.md).
    Layers(layers::Args),
    /// Build the Python module, install it into target/python-venv and run its pytest suite.
    PythonTest(python::Args),
    /// Internal: time one of our benchmark cases in this process and print JSON.
    BenchCase(bench::CaseArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match &cli.task {
        Task::Refs(a) => refs::run(a).map(|()| true),
        Task::Validate(a) => validate::run(a),
        Task::Bench(a) => bench::run(a).map(|()| true),
        Task::GeodesicErrors(a) => validate::geodesic_table::run(a).map(|()| true),
        Task::Layers(a) => layers::run(a),
        Task::BenchCase(a) => bench::run_case(a).map(|()| true),
        Task::PythonTest(a) => python::run(a),
    };
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            eprintln!("xtask: {e:#}");
            ExitCode::FAILURE
        }
    }
}
