//! The motion record inside a JSON document, written as the run goes.
//!
//! A document holding a record (`{"columns": [...], "values": [...]}`, row-major values) is
//! known only at the run's end, when its other fields (the outcome) are; the record's values
//! are many. So the values are written to a side file as they come ([`JsonValues`]), the
//! document is serialized with [`RECORD_SLOT`] where the record goes, and [`splice_record`]
//! writes the document with the record in that slot, byte for byte what serde_json's pretty
//! printer gives for the document holding the whole record.

use std::io::{self, BufRead, Write};

/// The string to serialize where the record goes; [`splice_record`] replaces it.
pub const RECORD_SLOT: &str = "\u{0}ares:motion-record\u{0}";

/// Writes a record's values, one per line without indentation, as serde_json prints numbers
/// (non-finite ones as `null`), holding nothing but the writer's buffer.
pub struct JsonValues<W: Write> {
    out: W,
    /// Whether no value has been written yet (the first has no separator before it).
    first: bool,
}

impl<W: Write> JsonValues<W> {
    /// A writer of values to `out`.
    pub fn new(out: W) -> Self {
        Self { out, first: true }
    }

    /// Writes one row's values.
    pub fn row(&mut self, row: &[f64]) -> io::Result<()> {
        for v in row {
            if !std::mem::take(&mut self.first) {
                self.out.write_all(b",\n")?;
            }
            serde_json::to_writer(&mut self.out, v)?;
        }
        Ok(())
    }

    /// Flushes the writer and gives it back.
    pub fn finish(mut self) -> io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}

/// Writes `doc` (serde_json's pretty text of a document with [`RECORD_SLOT`] as one value) to
/// `out`, the slot replaced by the record of `columns` and `values` (what [`JsonValues`]
/// wrote), indented as the pretty printer indents it.
pub fn splice_record(
    doc: &str,
    columns: &[String],
    mut values: impl BufRead,
    out: &mut impl Write,
) -> io::Result<()> {
    let slot = serde_json::to_string(RECORD_SLOT)?;
    let at = match doc.match_indices(&slot).map(|(i, _)| i).collect::<Vec<_>>()[..] {
        [at] => at,
        _ => {
            return Err(io::Error::new(
                io::ErrorKind::InvalidData,
                "the JSON document has no single place for the motion record",
            ));
        }
    };
    let line = doc[..at].rfind('\n').map_or(0, |i| i + 1);
    let indent: String = doc[line..].chars().take_while(|&c| c == ' ').collect();
    let (inner, item) = (format!("{indent}  "), format!("{indent}    "));
    out.write_all(&doc.as_bytes()[..at])?;
    write!(out, "{{\n{inner}\"columns\": [")?;
    for (i, c) in columns.iter().enumerate() {
        out.write_all(if i == 0 { b"\n" } else { b",\n" })?;
        out.write_all(item.as_bytes())?;
        serde_json::to_writer(&mut *out, c)?;
    }
    if !columns.is_empty() {
        write!(out, "\n{inner}")?;
    }
    write!(out, "],\n{inner}\"values\": [")?;
    let mut line = Vec::new();
    let mut any = false;
    while values.read_until(b'\n', &mut line)? > 0 {
        if !any {
            out.write_all(b"\n")?;
            any = true;
        }
        out.write_all(item.as_bytes())?;
        out.write_all(&line)?;
        line.clear();
    }
    if any {
        write!(out, "\n{inner}")?;
    }
    write!(out, "]\n{indent}}}")?;
    out.write_all(&doc.as_bytes()[at + slot.len()..])
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    fn spliced(doc: &serde_json::Value, columns: &[String], rows: &[Vec<f64>]) -> String {
        let mut values = JsonValues::new(Vec::new());
        for r in rows {
            values.row(r).unwrap();
        }
        let values = values.finish().unwrap();
        let text = serde_json::to_string_pretty(doc).unwrap();
        let mut out = Vec::new();
        splice_record(&text, columns, &values[..], &mut out).unwrap();
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn the_spliced_document_is_the_pretty_printed_whole_at_any_depth() {
        let columns: Vec<String> = ["step", "x", "collided"].map(String::from).into();
        let rows = vec![
            vec![0.0, -0.25, 0.0],
            vec![1.0, 1e-7, 1.0],
            vec![2.0, f64::NAN, 0.0],
        ];
        let flat: Vec<f64> = rows.concat();
        let record = json!({"columns": columns, "values": flat});
        for (with_slot, whole) in [
            (
                json!({"a": 1, "record": RECORD_SLOT, "z": [true]}),
                json!({"a": 1, "record": record, "z": [true]}),
            ),
            (
                json!({"summary": {"steps": 2, "deep": {"record": RECORD_SLOT}}}),
                json!({"summary": {"steps": 2, "deep": {"record": record}}}),
            ),
            (json!(RECORD_SLOT), record.clone()),
        ] {
            assert_eq!(
                spliced(&with_slot, &columns, &rows),
                serde_json::to_string_pretty(&whole).unwrap()
            );
        }
    }

    #[test]
    fn an_empty_record_is_spliced_as_empty_arrays() {
        let doc = json!({"record": RECORD_SLOT});
        let whole = json!({"record": {"columns": [], "values": []}});
        assert_eq!(
            spliced(&doc, &[], &[]),
            serde_json::to_string_pretty(&whole).unwrap()
        );
    }

    #[test]
    fn a_document_without_a_single_slot_is_refused() {
        for doc in [json!({"a": 1}), json!([RECORD_SLOT, RECORD_SLOT])] {
            let text = serde_json::to_string_pretty(&doc).unwrap();
            let e = splice_record(&text, &[], &b""[..], &mut Vec::new()).unwrap_err();
            assert_eq!(e.kind(), io::ErrorKind::InvalidData);
        }
    }
}
