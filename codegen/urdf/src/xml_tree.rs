//! A minimal element tree built by walking quick-xml events, keeping the line of every
//! element so that validation errors can point at the source.

use quick_xml::events::{BytesStart, Event};
use quick_xml::Reader;

use crate::error::UrdfError;

/// One XML element: name, attributes (unescaped), children and its 1-based line.
#[derive(Clone, Debug)]
pub(crate) struct Element {
    /// Element name (qualified name as written).
    pub name: String,
    /// Attributes in document order.
    pub attributes: Vec<(String, String)>,
    /// Child elements in document order (text is dropped: URDF keeps data in attributes).
    pub children: Vec<Element>,
    /// 1-based line of the start tag.
    pub line: usize,
}

impl Element {
    /// The value of attribute `name`, if present.
    pub fn attribute(&self, name: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(key, _)| key == name)
            .map(|(_, value)| value.as_str())
    }

    /// The first child element called `name`.
    pub fn child(&self, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == name)
    }

    /// All child elements called `name`.
    pub fn children_named<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }
}

/// Byte offsets of line starts, to turn reader positions into 1-based line numbers.
struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    fn new(text: &str) -> Self {
        let mut starts = vec![0];
        starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        LineIndex { starts }
    }

    /// 1-based line containing byte `offset`.
    fn line(&self, offset: u64) -> usize {
        let offset = usize::try_from(offset).unwrap_or(usize::MAX);
        match self.starts.binary_search(&offset) {
            Ok(i) => i + 1,
            Err(i) => i,
        }
    }
}

/// Deepest element nesting accepted (URDF needs 4); bounds the recursion of dropping
/// the tree, so hostile input cannot overflow the stack.
pub(crate) const MAX_DEPTH: usize = 64;

/// Reads `text` into an element tree rooted at the document element.
pub(crate) fn read_element_tree(text: &str) -> Result<Element, UrdfError> {
    let lines = LineIndex::new(text);
    let mut reader = Reader::from_str(text);
    reader.config_mut().check_end_names = true;
    let mut stack: Vec<Element> = Vec::new();
    let mut root: Option<Element> = None;
    loop {
        let event_start = reader.buffer_position();
        let event = reader.read_event().map_err(|e| UrdfError::Xml {
            line: lines.line(reader.error_position()),
            message: format!("{e}{}", open_context(&stack)),
        })?;
        // Skip leading whitespace so the line is that of the '<'.
        let tag_offset = text
            .get(usize::try_from(event_start).unwrap_or(usize::MAX)..)
            .map_or(0, |rest| rest.len() - rest.trim_start().len());
        let line = lines.line(event_start + tag_offset as u64);
        match event {
            Event::Start(start) => {
                let element = element_from_tag(&start, line)?;
                if root.is_some() && stack.is_empty() {
                    return Err(xml_error(line, "content after the document element"));
                }
                if stack.len() >= MAX_DEPTH {
                    return Err(xml_error(
                        line,
                        &format!(
                            "elements nested deeper than {MAX_DEPTH}{}",
                            open_context(&stack)
                        ),
                    ));
                }
                stack.push(element);
            }
            Event::Empty(start) => {
                let element = element_from_tag(&start, line)?;
                match stack.last_mut() {
                    Some(parent) => parent.children.push(element),
                    None if root.is_none() => root = Some(element),
                    None => return Err(xml_error(line, "content after the document element")),
                }
            }
            Event::End(_) => {
                let Some(element) = stack.pop() else {
                    return Err(xml_error(line, "unexpected end tag"));
                };
                match stack.last_mut() {
                    Some(parent) => parent.children.push(element),
                    None => root = Some(element),
                }
            }
            Event::Eof => {
                if !stack.is_empty() {
                    return Err(xml_error(
                        lines.line(reader.buffer_position()),
                        &format!("document truncated{}", open_context(&stack)),
                    ));
                }
                return root.ok_or_else(|| xml_error(line, "no document element"));
            }
            Event::Text(t) => {
                if stack.is_empty() && !t.iter().all(u8::is_ascii_whitespace) {
                    return Err(xml_error(line, "text outside the document element"));
                }
            }
            Event::CData(_)
            | Event::Comment(_)
            | Event::Decl(_)
            | Event::PI(_)
            | Event::DocType(_)
            | Event::GeneralRef(_) => {}
        }
    }
}

/// " inside <joint name=\"j1\"> (line 12)": the innermost open element, for messages.
fn open_context(stack: &[Element]) -> String {
    stack.last().map_or(String::new(), |open| {
        let name = open
            .attribute("name")
            .map_or(String::new(), |n| format!(" name=\"{n}\""));
        format!(" inside <{}{name}> (line {})", open.name, open.line)
    })
}

fn xml_error(line: usize, message: &str) -> UrdfError {
    UrdfError::Xml {
        line,
        message: message.to_owned(),
    }
}

/// Converts a start tag into an [`Element`] with unescaped attributes.
fn element_from_tag(tag: &BytesStart<'_>, line: usize) -> Result<Element, UrdfError> {
    let name = String::from_utf8_lossy(tag.name().as_ref()).into_owned();
    let mut attributes = Vec::new();
    for attribute in tag.attributes() {
        let attribute = attribute.map_err(|e| xml_error(line, &format!("<{name}>: {e}")))?;
        let key = String::from_utf8_lossy(attribute.key.as_ref()).into_owned();
        let value = attribute
            .unescape_value()
            .map_err(|e| xml_error(line, &format!("<{name}> attribute '{key}': {e}")))?
            .into_owned();
        attributes.push((key, value));
    }
    Ok(Element {
        name,
        attributes,
        children: Vec::new(),
        line,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_those_of_the_start_tags() {
        let tree =
            read_element_tree("<robot>\n  <link name=\"a\"/>\n\n  <joint>\n  </joint>\n</robot>")
                .expect("well-formed");
        assert_eq!(tree.line, 1);
        let lines: Vec<usize> = tree.children.iter().map(|c| c.line).collect();
        assert_eq!(lines, [2, 4]);
    }

    #[test]
    fn hostile_nesting_is_an_error_not_a_stack_overflow() {
        let depth = 100_000;
        let text = format!("{}{}", "<a>".repeat(depth), "</a>".repeat(depth));
        match read_element_tree(&text) {
            Err(UrdfError::Xml { message, .. }) => assert!(message.contains("nested deeper")),
            other => panic!("expected a nesting error, got {other:?}"),
        }
        let text = format!("{}{}", "<a>".repeat(MAX_DEPTH), "</a>".repeat(MAX_DEPTH));
        assert!(read_element_tree(&text).is_ok());
    }
}
