//! FMI 2.0 Co-Simulation layer (to be written).
