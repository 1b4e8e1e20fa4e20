//! Runs the algorithms on symbolic scalars to fill [`crate::ModelExprs`] (to be written).
