//! `tsd`: the command line of the TSD drive-by bridge damage detection harness. Parsing and
//! the commands live here; crossings, campaigns and co-simulation in `harness_core`, the
//! studies and their reports in `studies`. See `tsd --help`.
#![forbid(unsafe_code)]

use clap::error::ErrorKind;
use host_harness::cli::{error_line, one_line, Command};
use host_harness::commands;
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = match host_harness::cli::parse_from(std::env::args_os()) {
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
        Command::Simulate(a) => commands::simulate(a),
        Command::Paper(a) => commands::paper(a),
        Command::Campaign(a) => commands::campaign(a),
        Command::Merge(a) => commands::merge(a),
        Command::Detectability(a) => commands::detectability(a),
        Command::Cosim(a) => commands::cosim(a),
        Command::Ssp(a) => commands::ssp(a),
        Command::Process(a) => commands::process(a),
        Command::Compare(a) => commands::compare(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", error_line(&e));
            ExitCode::from(e.exit_code())
        }
    }
}
