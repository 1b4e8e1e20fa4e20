//! Layout of array literals the way rustfmt (default configuration) lays them out,
//! so the emitted module passes `rustfmt --check` unchanged.

/// rustfmt's `max_width`.
pub(crate) const MAX_WIDTH: usize = 100;
/// rustfmt's `short_array_element_width_threshold`: arrays of items this short are
/// packed several per line ("mixed" layout) when they do not fit on one line.
const SHORT_ITEM_WIDTH: usize = 10;

/// `{prefix}[items…];` at top level: one line if it fits, else packed ("mixed") when
/// every item is short, else one item per line (multi-line items indented).
/// [`array_statement`] for items that are not literals (`Some(3)`): rustfmt moves such
/// an array to the next line when it fits there on one line, else puts one item per line.
pub(crate) fn array_statement_next_line(prefix: &str, items: &[String]) -> String {
    let one_line = format!("{prefix}[{}];", items.join(", "));
    let next_line = format!("    [{}];", items.join(", "));
    if one_line.len() > MAX_WIDTH
        && next_line.len() <= MAX_WIDTH
        && !items.iter().any(|item| item.contains('\n'))
    {
        return format!("{}\n{next_line}", prefix.trim_end());
    }
    if one_line.len() <= MAX_WIDTH {
        return one_line;
    }
    // Non-literal items are never packed several to a line.
    let mut text = format!("{prefix}[\n");
    for item in items {
        text.push_str("    ");
        text.push_str(item);
        text.push_str(",\n");
    }
    text.push_str("];");
    text
}

pub(crate) fn array_statement(prefix: &str, items: &[String]) -> String {
    let multi_line = items.iter().any(|item| item.contains('\n'));
    let one_line = format!("{prefix}[{}];", items.join(", "));
    if !multi_line && one_line.len() <= MAX_WIDTH {
        return one_line;
    }
    let mut text = format!("{prefix}[\n");
    if !multi_line && items.iter().all(|item| item.len() <= SHORT_ITEM_WIDTH) {
        let mut line = String::from("   ");
        for item in items {
            if line.len() + 1 + item.len() + 1 > MAX_WIDTH {
                text.push_str(&line);
                text.push('\n');
                line = String::from("   ");
            }
            line.push(' ');
            line.push_str(item);
            line.push(',');
        }
        text.push_str(&line);
        text.push('\n');
    } else {
        for item in items {
            for (index, line) in item.lines().enumerate() {
                text.push_str("    ");
                text.push_str(line);
                let last = index + 1 == item.lines().count();
                if last {
                    text.push(',');
                }
                text.push('\n');
            }
        }
    }
    text.push_str("];");
    text
}
