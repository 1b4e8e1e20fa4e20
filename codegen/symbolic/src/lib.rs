//! Hash-consed scalar expression graph (to be written).
