//! The XML writing both emitters share: elements with attributes through quick-xml's writer
//! (escaping and nesting by the crate, not by string gluing), numbers in Rust's shortest
//! round-trip form so that a parser recovers every bit.

use std::io;

use quick_xml::Writer;

/// The document being written.
pub type Doc = Writer<Vec<u8>>;

/// A new document with the XML declaration, indented by two spaces.
pub fn document() -> io::Result<Doc> {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(quick_xml::events::Event::Decl(
        quick_xml::events::BytesDecl::new("1.0", Some("utf-8"), None),
    ))?;
    Ok(w)
}

/// `<name attrs/>`.
pub fn empty(w: &mut Doc, name: &str, attrs: &[(&str, String)]) -> io::Result<()> {
    w.create_element(name)
        .with_attributes(attrs.iter().map(|(k, v)| (*k, v.as_str())))
        .write_empty()?;
    Ok(())
}

/// `<name attrs>…</name>` with the content written by `inner`.
pub fn element(
    w: &mut Doc,
    name: &str,
    attrs: &[(&str, String)],
    inner: impl FnOnce(&mut Doc) -> io::Result<()>,
) -> io::Result<()> {
    w.create_element(name)
        .with_attributes(attrs.iter().map(|(k, v)| (*k, v.as_str())))
        .write_inner_content(inner)?;
    Ok(())
}

/// Numbers separated by spaces, each in the shortest form that parses back to itself.
pub fn numbers(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| format!("{v:?}"))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The document's text.
pub fn finish(w: Doc) -> String {
    let mut bytes = w.into_inner();
    bytes.push(b'\n');
    String::from_utf8(bytes).expect("the writer writes UTF-8")
}
