//! Measured figures of the Rust tests, appended to `build/validation/figures.jsonl` as the
//! Python tests' `tracking_metrics.report` does: one JSON object per line,
//! {"scenario": …, "robot": …, <figure>: value, …}. tests/figures_table.py renders the docs
//! tables from that file and `--check` (tests/run_all.sh, after every test) fails the run
//! unless each documented figure is within 10× of the fresh measurement.

use std::io::Write;
use std::path::PathBuf;

/// `build/validation/figures.jsonl` of this repository.
pub fn figures_path() -> PathBuf {
    // fmu/conformance → the repository root.
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../build/validation/figures.jsonl")
}

/// Print the figures and append them as one record (one `write` call per line, so tests
/// running in parallel do not interleave). Panics on a non-finite figure or when the file
/// cannot be written: a figure the docs are checked against must not go missing silently.
pub fn record_figures(scenario: &str, robot: &str, figures: &[(&str, f64)]) {
    let mut record = serde_json::Map::new();
    record.insert("scenario".into(), scenario.into());
    record.insert("robot".into(), robot.into());
    for (name, value) in figures {
        assert!(
            value.is_finite(),
            "{scenario} / {robot}: {name} = {value} is not finite"
        );
        record.insert((*name).into(), (*value).into());
    }
    // serde_json writes the shortest representation that reads back exactly.
    let line = format!("{}\n", serde_json::Value::Object(record));
    println!("[{scenario} / {robot}] {}", line.trim_end());
    let path = figures_path();
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent)
            .unwrap_or_else(|error| panic!("cannot create {}: {error}", parent.display()));
    }
    let mut file = std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(&path)
        .unwrap_or_else(|error| panic!("cannot open {}: {error}", path.display()));
    file.write_all(line.as_bytes())
        .unwrap_or_else(|error| panic!("cannot write {}: {error}", path.display()));
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_record_is_one_json_line_that_reads_back_exactly() {
        let mut record = serde_json::Map::new();
        record.insert("scenario".into(), "a \"b\" \\ c\nd".into());
        for value in [8.706e-4, 1e-300, 0.0, -3.5e-3, 14.7] {
            record.insert("x".into(), value.into());
            let line = serde_json::Value::Object(record.clone()).to_string();
            assert!(!line.contains('\n'), "{line}");
            let back: serde_json::Value = serde_json::from_str(&line).unwrap_or_default();
            assert_eq!(back["x"].as_f64(), Some(value), "{line}");
            assert_eq!(back["scenario"], "a \"b\" \\ c\nd");
        }
    }
}
