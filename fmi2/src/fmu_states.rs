//! The FMU states one instance has handed out (fmi2GetFMUstate, fmi2DeSerializeFMUstate),
//! keyed by the address given to the importer; independent of what a state holds.

use crate::error::{CallError, CallResult};
use crate::ffi::FmuState;
use std::collections::HashMap;

/// An importer's `fmi2FMUstate` is only ever compared with these keys, never dereferenced, so
/// a pointer that is NULL, forged, already freed or issued by another instance is an error,
/// not undefined behaviour. Dropping the instance (fmi2FreeInstance) frees the states still
/// held. (A freed address may be reused by a later state of the same instance; the stale
/// pointer then names that live state, which is importer misuse but memory-safe.)
pub struct FmuStates<S> {
    by_address: HashMap<usize, Box<S>>,
}

impl<S> Default for FmuStates<S> {
    fn default() -> Self {
        FmuStates {
            by_address: HashMap::new(),
        }
    }
}

impl<S> FmuStates<S> {
    /// Stores `snapshot` in a new state and returns its handle.
    pub fn insert(&mut self, snapshot: S) -> FmuState {
        let boxed = Box::new(snapshot);
        let handle = &*boxed as *const S as FmuState;
        self.by_address.insert(handle as usize, boxed);
        handle
    }

    fn unknown(handle: FmuState, what: &str) -> CallError {
        CallError::error(format!(
            "{what} = {handle:p} is not an FMU state of this instance (never issued by it, \
             already freed, or issued by another instance)"
        ))
    }

    /// The snapshot behind `handle`, if this instance issued it and it is not freed.
    pub fn get(&self, handle: FmuState, what: &str) -> CallResult<&S> {
        if handle.is_null() {
            return Err(CallError::error(format!("{what} is NULL")));
        }
        self.by_address
            .get(&(handle as usize))
            .map(|b| &**b)
            .ok_or_else(|| Self::unknown(handle, what))
    }

    /// Overwrites the snapshot behind `handle` (fmi2GetFMUstate with a non-NULL `*FMUstate`).
    pub fn replace(&mut self, handle: FmuState, what: &str, snapshot: S) -> CallResult {
        if handle.is_null() {
            return Err(CallError::error(format!("{what} is NULL")));
        }
        let slot = self
            .by_address
            .get_mut(&(handle as usize))
            .ok_or_else(|| Self::unknown(handle, what))?;
        **slot = snapshot;
        Ok(())
    }

    /// Frees the state behind `handle`; a second free of the same handle is an error.
    pub fn remove(&mut self, handle: FmuState, what: &str) -> CallResult {
        self.by_address
            .remove(&(handle as usize))
            .map(drop)
            .ok_or_else(|| Self::unknown(handle, what))
    }

    /// Number of states not yet freed.
    pub fn len(&self) -> usize {
        self.by_address.len()
    }

    pub fn is_empty(&self) -> bool {
        self.by_address.is_empty()
    }
}
