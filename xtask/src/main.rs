//! `cargo xtask`: reference dumps, validation and benchmark reports.
#![allow(clippy::print_stdout)]

fn main() -> anyhow::Result<()> {
    let task = std::env::args().nth(1).unwrap_or_default();
    anyhow::bail!("unknown task `{task}`; expected refs, validate or bench")
}
