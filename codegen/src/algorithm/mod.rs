//! Rigid-body algorithms, generic over [`crate::Scalar`] (to be written).
