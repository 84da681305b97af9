//! `tsd`: see `tsd --help` and the crate docs of host_harness.
#![forbid(unsafe_code)]
use clap::error::ErrorKind;
use clap::Parser;
use host_harness::cli::{one_line, Cli, Command};
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            return match e.kind() {
                ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => {
                    let _ = e.print();
                    ExitCode::SUCCESS
                }
                ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand => {
                    let _ = e.print();
                    ExitCode::from(2)
                }
                _ => {
                    eprintln!("{}", one_line(&e));
                    ExitCode::from(2)
                }
            };
        }
    };
    let result = match &cli.command {
        Command::Simulate(a) => host_harness::simulate::run(a),
        Command::Paper(a) => host_harness::paper::run(a),
        Command::Campaign(a) => host_harness::campaign::run(a),
        Command::Merge(a) => host_harness::campaign::merge(a),
        Command::Detectability(a) => host_harness::detectability::run(a),
        Command::Cosim(a) => host_harness::cosim::run(a),
        Command::Ssp(a) => host_harness::ssp::run(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
