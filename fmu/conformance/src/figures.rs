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

/// A JSON string literal of `text` (quotes, backslashes and control characters escaped).
fn json_string(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 2);
    out.push('"');
    for c in text.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            c if (c as u32) < 0x20 => out.push_str(&format!("\\u{:04x}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// Print the figures and append them as one record (one `write` call per line, so tests
/// running in parallel do not interleave). Panics on a non-finite figure or when the file
/// cannot be written: a figure the docs are checked against must not go missing silently.
pub fn record_figures(scenario: &str, robot: &str, figures: &[(&str, f64)]) {
    let mut line = format!(
        "{{\"scenario\": {}, \"robot\": {}",
        json_string(scenario),
        json_string(robot)
    );
    for (name, value) in figures {
        assert!(
            value.is_finite(),
            "{scenario} / {robot}: {name} = {value} is not finite"
        );
        // `{:?}` is the shortest representation that reads back exactly, valid JSON for finite values.
        line.push_str(&format!(", {}: {value:?}", json_string(name)));
    }
    line.push_str("}\n");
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
    use super::*;

    #[test]
    fn strings_are_escaped_and_numbers_read_back() {
        assert_eq!(json_string("a \"b\" \\ c"), "\"a \\\"b\\\" \\\\ c\"");
        assert_eq!(json_string("x\ny"), "\"x\\u000ay\"");
        for value in [8.706e-4, 1e-300, 0.0, -3.5e-3, 14.7] {
            let text = format!("{value:?}");
            assert_eq!(text.parse::<f64>().ok(), Some(value), "{text}");
        }
    }
}
