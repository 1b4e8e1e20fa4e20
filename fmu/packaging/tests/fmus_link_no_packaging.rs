//! What an FMU links (its normal dependencies, not its build script's) contains none of the
//! packaging tools' crates: the FMI runtime `fmu` is split from `fmu-packaging`.

use std::process::Command;

#[test]
fn fmu_crates_link_neither_clap_nor_zip_nor_sha2() {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".to_owned());
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .nth(2)
        .expect("workspace root");
    let mut linked = Vec::new();
    for package in ["fmu", "fmu-controller", "fmu-plant", "fmu-hierarchy"] {
        let output = Command::new(&cargo)
            .current_dir(root)
            .args([
                "tree",
                "--offline",
                "-p",
                package,
                "-e",
                "normal",
                "--prefix",
                "none",
            ])
            .output()
            .expect("cargo tree runs");
        assert!(
            output.status.success(),
            "cargo tree -p {package}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        let tree = String::from_utf8_lossy(&output.stdout).into_owned();
        assert!(tree.contains("fmu v"), "{package}: no runtime in\n{tree}");
        for line in tree.lines() {
            let name = line.split_whitespace().next().unwrap_or_default();
            if [
                "clap",
                "zip",
                "sha2",
                "fmu-packaging",
                "fmu-conformance",
                "libloading",
            ]
            .contains(&name)
            {
                linked.push(format!("{package} links {line}"));
            }
        }
    }
    assert!(linked.is_empty(), "{}", linked.join("\n"));
}
