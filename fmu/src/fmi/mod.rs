//! FMI 2.0 Co-Simulation layer (issue 5). Placeholder until that issue lands.
