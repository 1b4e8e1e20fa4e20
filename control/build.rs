//! Sets `cfg(example_robot_data)` when `EXAMPLE_ROBOT_DATA_DIR` is set, as the `robots`
//! crate does, so that the benchmarks and tests can use the robots it then generates
//! (Baxter's whole tree for the task-hierarchy benchmark).

fn main() {
    println!("cargo::rustc-check-cfg=cfg(example_robot_data)");
    println!("cargo:rerun-if-env-changed=EXAMPLE_ROBOT_DATA_DIR");
    if std::env::var_os("EXAMPLE_ROBOT_DATA_DIR").is_some() {
        println!("cargo:rustc-cfg=example_robot_data");
    }
}
