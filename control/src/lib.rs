//! Task-space control laws (to be written).
