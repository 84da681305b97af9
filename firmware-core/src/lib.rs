//! no_std TSD processing for the on-vehicle processor (issue 3). Placeholder.
#![no_std]
