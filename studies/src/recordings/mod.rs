//! `tsd process` and `tsd compare` as whole jobs: harness-core's recording processing and
//! comparison ([`harness_core::recording`]) plus their figures. Every file is complete when
//! it appears: each is written into the output directory's scratch directory and moved in
//! when the run finishes, the summary (`summary.md`, `compare.md`) last
//! ([`harness_core::recording::OutDir`]).

mod compare;
mod process;

pub use compare::{compare, CompareJob};
pub use process::{process, ProcessJob};

use harness_core::recording::OutDir;
use harness_core::HarnessError;
use report::plot::{self, Figure};

pub(crate) fn write_figure(out: &OutDir, fig: &Figure) -> Result<(), HarnessError> {
    plot::write_figure(fig, out.scratch()).map_err(HarnessError::Runtime)?;
    out.publish(&format!("{}.png", fig.stem))?;
    out.publish(&format!("{}.csv", fig.stem))
}

pub(crate) fn note_ignored_columns(source: &str, ignored_columns: &[String]) {
    if !ignored_columns.is_empty() {
        eprintln!(
            "note: {source}: ignored columns {}",
            ignored_columns.join(", ")
        );
    }
}
