//! C API (the only module allowed `unsafe`).
#![allow(unsafe_code)]
