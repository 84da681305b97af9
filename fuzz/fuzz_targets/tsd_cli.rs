//! The `tsd` argument parser (`cli::parse_from`, the command `tsd` runs) with arbitrary argument vectors (NUL
//! separates arguments; bytes need not be UTF-8): never panics, errors render as one line, and
//! accepted model options apply to `Params`.
#![no_main]
use fmu::model::Params;
use host_harness::cli::{one_line, parse_from, Command};
use libfuzzer_sys::fuzz_target;
use std::ffi::OsString;
use std::os::unix::ffi::OsStringExt;

fuzz_target!(|data: &[u8]| {
    let args = std::iter::once(OsString::from("tsd")).chain(
        data.split(|&b| b == 0)
            .take(32)
            .map(|a| OsString::from_vec(a.to_vec())),
    );
    match parse_from(args) {
        Ok(cli) => {
            let base = Params::default();
            match cli.command {
                Command::Simulate(a) => drop(a.model.apply(&base)),
                Command::Cosim(a) => drop(a.chain.model.apply(&base)),
                Command::Ssp(a) => drop(a.chain.model.apply(&base)),
                Command::Paper(_)
                | Command::Campaign(_)
                | Command::Merge(_)
                | Command::Detectability(_)
                | Command::Process(_)
                | Command::Compare(_) => {}
            }
        }
        Err(e) => {
            let line = one_line(&e);
            assert!(!line.contains('\n'), "multi-line error: {line:?}");
            let _ = e.render().to_string();
        }
    }
});
