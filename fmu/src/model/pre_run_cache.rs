//! [`PreRunCache`]: var(D) of the noiseless pre-runs an SNR needs (eq. 13), kept by whoever
//! builds many crossings of one physics ([`Simulation::new_with`]).

use super::noise::CHANNELS;
#[cfg(doc)]
use super::params::Params;
use super::road::Profile;
#[cfg(doc)]
use super::road::ProfileCache;
#[cfg(doc)]
use super::simulation::Simulation;
use std::collections::VecDeque;
use std::sync::Arc;

/// var(D) of SNR pre-runs already run, by the noiseless physics they depend on (the
/// [`Params::noiseless_physics`] of the crossing, by its `Debug` text, so every field and
/// every bit of each f64 is in the key; and the road profile itself, so a changed road file
/// misses). Owned by whoever builds many crossings of one physics with different noise seeds
/// (each FMU instance has one, kept across fmi2Reset; no global state). The pre-run is
/// deterministic, so a cached entry is exactly what the pre-run would give: results never
/// depend on the cache.
#[derive(Clone, Debug, Default)]
pub struct PreRunCache {
    entries: VecDeque<(String, Arc<Profile>, [f64; CHANNELS])>,
    runs: u64,
}

impl PreRunCache {
    /// Most entries kept (the least recently used goes first): more than the default
    /// carpet's 11 tracks, so every track of one physics stays. An entry is its key (about
    /// 1.5 kB), 6 variances and a reference to its road profile (about 0.13 MB for the paper's
    /// crossing, shared with the [`ProfileCache`]): at most about 2 MB.
    pub const CAPACITY: usize = 16;

    /// Number of pre-runs executed through this cache (the misses).
    pub fn runs(&self) -> u64 {
        self.runs
    }

    /// Number of entries held.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether it holds none.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    pub(crate) fn get(&mut self, key: &str, road: &Arc<Profile>) -> Option<[f64; CHANNELS]> {
        let i = self
            .entries
            .iter()
            .position(|(k, r, _)| k == key && (Arc::ptr_eq(r, road) || **r == **road))?;
        let entry = self.entries.remove(i)?;
        let v = entry.2;
        self.entries.push_back(entry);
        Some(v)
    }

    pub(crate) fn insert(&mut self, key: String, road: Arc<Profile>, variances: [f64; CHANNELS]) {
        self.runs += 1;
        if self.entries.len() == Self::CAPACITY {
            self.entries.pop_front();
        }
        self.entries.push_back((key, road, variances));
    }
}
