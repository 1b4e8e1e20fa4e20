//! Mutated valid URDFs (byte flips, truncation, attribute deletion, numbers replaced by
//! garbage or NaN) never panic: parsing returns Ok or Err, and so does chain selection.

use proptest::prelude::*;
use urdf_model::{parse_urdf, spatial_chain_urdf, ChainOptions};

fn seeds() -> Vec<String> {
    let models = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/");
    let mut texts: Vec<String> = ["arm7.urdf", "two_link.urdf", "planar_4dof.urdf"]
        .iter()
        .map(|f| std::fs::read_to_string(format!("{models}{f}")).expect("model file"))
        .collect();
    texts.push(spatial_chain_urdf(5));
    texts
}

/// Parses and, on success, selects the default chain (and a chain to the first link):
/// neither may panic.
fn exercise(text: &str) {
    if let Ok(urdf) = parse_urdf(text) {
        let _ = urdf.chain(&ChainOptions::default());
        let first = urdf.links().first().map(|l| l.name.clone());
        let _ = urdf.chain(&ChainOptions {
            tip: first,
            canonicalize_axes: false,
            ..ChainOptions::default()
        });
    }
}

/// Spans of every attribute `key="value"` in `text`.
fn attribute_spans(text: &str) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    for (eq, _) in text.match_indices("=\"") {
        let start = text[..eq].rfind(' ').map_or(eq, |s| s + 1);
        if let Some(len) = text[eq + 2..].find('"') {
            spans.push((start, eq + 2 + len + 1));
        }
    }
    spans
}

/// Spans of every number token inside attribute values.
fn number_spans(text: &str) -> Vec<(usize, usize)> {
    let mut spans = Vec::new();
    let mut start = None;
    for (i, c) in text.char_indices() {
        let numeric = c.is_ascii_digit() || c == '.' || c == '-' || c == 'e';
        match (numeric, start) {
            (true, None) if c.is_ascii_digit() || c == '-' || c == '.' => start = Some(i),
            (false, Some(s)) => {
                spans.push((s, i));
                start = None;
            }
            _ => {}
        }
    }
    spans
}

const GARBAGE: &[&str] = &[
    "nan", "NaN", "inf", "-inf", "1e999", "abc", "", "1 2", "--1", "0x10", "1e", ".", "-", "1,5",
    "  ", "1e-400", "-0", "\u{fffd}", "&amp;", "<", "\"",
];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    #[test]
    fn byte_flips_never_panic(seed in 0usize..4, flips in prop::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..8)) {
        let mut bytes = seeds()[seed].clone().into_bytes();
        for (index, value) in flips {
            let i = index.index(bytes.len());
            bytes[i] = value;
        }
        exercise(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn truncation_never_panics(seed in 0usize..4, cut in any::<prop::sample::Index>()) {
        let text = &seeds()[seed];
        let mut end = cut.index(text.len() + 1);
        while !text.is_char_boundary(end) {
            end -= 1;
        }
        let truncated = &text[..end];
        let result = parse_urdf(truncated);
        if end < text.trim_end().len() {
            prop_assert!(result.is_err(), "truncated at {end} of {} parsed", text.len());
        }
        exercise(truncated);
    }

    #[test]
    fn attribute_deletion_never_panics(seed in 0usize..4, picks in prop::collection::vec(any::<prop::sample::Index>(), 1..4)) {
        let mut text = seeds()[seed].clone();
        for pick in picks {
            let spans = attribute_spans(&text);
            if spans.is_empty() {
                break;
            }
            let (start, end) = spans[pick.index(spans.len())];
            text.replace_range(start..end, "");
        }
        exercise(&text);
    }

    #[test]
    fn number_replacement_never_panics(seed in 0usize..4, picks in prop::collection::vec((any::<prop::sample::Index>(), 0..GARBAGE.len()), 1..4)) {
        let mut text = seeds()[seed].clone();
        for (pick, garbage) in picks {
            let spans = number_spans(&text);
            if spans.is_empty() {
                break;
            }
            let (start, end) = spans[pick.index(spans.len())];
            text.replace_range(start..end, GARBAGE[garbage]);
        }
        exercise(&text);
    }
}

#[test]
fn nan_in_an_inertia_is_rejected() {
    let text = seeds()[1].replacen("ixx=\"0.00045\"", "ixx=\"NaN\"", 1);
    assert_ne!(text, seeds()[1]);
    assert!(matches!(
        parse_urdf(&text),
        Err(urdf_model::UrdfError::NonFinite { .. })
    ));
}
