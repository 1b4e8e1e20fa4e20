//! Generated models of models/*.urdf (to be wired).
