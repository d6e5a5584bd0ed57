//! Command-line parsing shared by every subcommand: negative numbers after a space, one-line
//! usage errors.
//!
//! clap's defaults read `--nu -0.6` as the flag `-0` and answer a usage error with the whole
//! usage block. Here every argument that takes a value accepts a leading `-` followed by a
//! number (no flag of ours is a digit, so nothing is shadowed), and a usage error is printed as
//! one line plus a pointer to the subcommand's `--help`, with exit status 2 (clap's convention for
//! usage errors; failures of a command itself exit with 1).

use clap::error::ErrorKind;
use clap::{ArgMatches, Command, CommandFactory, FromArgMatches};

/// Parses the process arguments into `T`, or prints a one-line usage error and exits with 2.
///
/// `--help` and `--version` print as usual and exit with 0.
pub fn parse<T: CommandFactory + FromArgMatches>() -> T {
    let args: Vec<std::ffi::OsString> = std::env::args_os().collect();
    match try_parse::<T>(&args) {
        Ok(t) => t,
        Err(Failure::Display(e)) => e.exit(),
        Err(Failure::Usage(line)) => {
            eprintln!("{line}");
            std::process::exit(2);
        }
    }
}

/// Why parsing stopped.
pub enum Failure {
    /// Help or version text was asked for: clap prints it.
    Display(clap::Error),
    /// A usage error, already formatted as the one line to print.
    Usage(String),
}

/// Parses `args` (program name first) into `T`.
///
/// # Errors
/// [`Failure::Usage`] with the one-line message when the arguments are not valid.
pub fn try_parse<T: CommandFactory + FromArgMatches>(
    args: &[std::ffi::OsString],
) -> Result<T, Failure> {
    let command = with_negative_numbers(T::command());
    let matches: ArgMatches =
        command.clone().try_get_matches_from(args).map_err(|e| failure(&command, args, e))?;
    T::from_arg_matches(&matches).map_err(|e| failure(&command, args, e))
}

/// `cmd` and all its subcommands with negative numbers accepted by every value-taking argument.
fn with_negative_numbers(cmd: Command) -> Command {
    cmd.mut_args(|a| if a.get_action().takes_values() { a.allow_negative_numbers(true) } else { a })
        .mut_subcommands(with_negative_numbers)
}

fn failure(root: &Command, args: &[std::ffi::OsString], e: clap::Error) -> Failure {
    match e.kind() {
        ErrorKind::DisplayHelp
        | ErrorKind::DisplayVersion
        | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => Failure::Display(e),
        _ => Failure::Usage(one_line(root, args, &e)),
    }
}

/// `meridian: CLAP'S FIRST PARAGRAPH (see meridian VERB --help)`: clap's first paragraph joined
/// on one line, without its `error: ` prefix.
///
/// The first paragraph is the message proper (a list of missing arguments continues it on
/// indented lines); clap's tips and usage block follow after a blank line and are dropped.
fn one_line(root: &Command, args: &[std::ffi::OsString], e: &clap::Error) -> String {
    let text = e.render().to_string();
    let paragraph: Vec<&str> = text
        .lines()
        .skip_while(|l| l.trim().is_empty())
        .take_while(|l| !l.trim().is_empty())
        .map(str::trim)
        .collect();
    let joined = paragraph.join(" ");
    let message = joined.strip_prefix("error:").unwrap_or(&joined).trim();
    let message = if message.is_empty() { "invalid arguments" } else { message };
    format!("meridian: {message} (see `{} --help`)", command_path(root, args))
}

/// The subcommand chain the user typed (`meridian sdf train`), for the `--help` pointer.
fn command_path(root: &Command, args: &[std::ffi::OsString]) -> String {
    let mut path = String::from(root.get_name());
    let mut current = root;
    for arg in args.iter().skip(1) {
        let Some(arg) = arg.to_str() else { continue };
        if let Some(sub) = current.find_subcommand(arg) {
            path.push(' ');
            path.push_str(sub.get_name());
            current = sub;
        }
    }
    path
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use clap::Parser;

    #[derive(Parser, Debug)]
    #[command(name = "meridian")]
    struct Top {
        #[command(subcommand)]
        sub: Sub,
    }

    #[derive(clap::Subcommand, Debug)]
    enum Sub {
        Fair {
            input: String,
            #[arg(long)]
            nu: f64,
        },
    }

    fn os(args: &[&str]) -> Vec<std::ffi::OsString> {
        args.iter().map(Into::into).collect()
    }

    #[test]
    fn negative_numbers_after_a_space_are_values() {
        let Ok(Top { sub: Sub::Fair { input, nu } }) =
            try_parse::<Top>(&os(&["meridian", "fair", "in.obj", "--nu", "-0.6"]))
        else {
            panic!("`--nu -0.6` did not parse");
        };
        assert_eq!((input.as_str(), nu), ("in.obj", -0.6));
        // A negative positional too (the command then judges the value).
        assert!(try_parse::<Top>(&os(&["meridian", "fair", "-1", "--nu", "-1e3"])).is_ok());
    }

    #[test]
    fn usage_errors_are_one_line_with_a_help_pointer() {
        for bad in [
            &["meridian", "fair", "in.obj", "--nu", "x"][..],
            &["meridian", "fair", "in.obj", "--nope"],
            &["meridian", "fair"],
        ] {
            let Err(Failure::Usage(line)) = try_parse::<Top>(&os(bad)) else {
                panic!("{bad:?} parsed");
            };
            assert!(!line.contains('\n'), "{line}");
            assert!(line.ends_with("(see `meridian fair --help`)"), "{line}");
            assert!(!line.contains("Usage"), "{line}");
        }
        // Missing arguments are named on the same line.
        let Err(Failure::Usage(line)) = try_parse::<Top>(&os(&["meridian", "fair"])) else {
            panic!("parsed");
        };
        assert!(line.contains("<INPUT>") && line.contains("--nu"), "{line}");
    }
}
