//! The `drbench` command: parses the command line (`drbench::cli`) and hands
//! each subcommand to its printer (`print.rs`), which calls the library and
//! prints what it returns.

use std::process::ExitCode;

use clap::Parser;
use drbench::cli::{Cli, Command, ScenesCommand};

/// Standard output was closed before everything was printed (`drbench ... |
/// head`): the reader wanted no more, so `main` ends quietly, as Unix tools
/// do, instead of panicking in `println!`.
#[derive(Debug)]
struct StdoutClosed;

impl std::fmt::Display for StdoutClosed {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("standard output closed")
    }
}

impl std::error::Error for StdoutClosed {}

/// `println!` that returns an error instead of panicking when standard
/// output cannot be written (`StdoutClosed` for a closed pipe).
macro_rules! out {
    ($($arg:tt)*) => {
        writeln!(std::io::stdout().lock(), $($arg)*).map_err(stdout_error)
    };
}

/// A failed write to standard output: `StdoutClosed` for a closed pipe.
fn stdout_error(e: std::io::Error) -> anyhow::Error {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        StdoutClosed.into()
    } else {
        anyhow::Error::new(e).context("cannot write to standard output")
    }
}

mod print;

use print::*;

fn main() -> ExitCode {
    drbench::heap::keep_freed_memory();
    let outcome = match Cli::parse().command {
        Command::Run(opts) => run_command(opts),
        Command::Dataset(opts) => dataset_command(opts),
        Command::Train(args) => train_command(args),
        Command::Explain { dataset, model, against, against_ranks, ranks_out, out } => {
            explain_command(&dataset, model, &against, &against_ranks, ranks_out.as_deref(), &out)
        }
        Command::DatasetMerge { datasets, out } => dataset_merge_command(&datasets, &out),
        Command::DatasetStats { dataset, json } => dataset_stats_command(&dataset, json),
        Command::Scenes { what: ScenesCommand::Generate { n, seed, frontages, urban, out } } => {
            generate_scenes_command(n, seed, &frontages, urban, &out)
        }
        Command::Validate { scenes } => validate_command(&scenes),
        Command::Report { dirs, out, summary } => report_command(&dirs, out, &summary),
        Command::Oracle(opts) => oracle_command(opts),
        Command::Compare { before, after, json } => compare_command(&before, &after, json),
        Command::Study { options, json } => study_command(&options, json),
        Command::Bench { what } => bench_command(what),
    };
    match outcome {
        Ok(code) => code,
        Err(e) if e.is::<StdoutClosed>() => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
