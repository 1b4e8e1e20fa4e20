//! Plant FMU (being written).
