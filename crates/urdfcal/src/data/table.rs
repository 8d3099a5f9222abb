//! A numeric CSV table with named columns, read with line numbers for error messages.

use super::DataError;
use crate::show::{fmt_num, short_text};

/// A CSV file read into memory: the header, and each record's cells with its line
/// (the tests' view of [`Records`]).
#[cfg(test)]
pub(crate) struct Table {
    pub file: String,
    pub header: Vec<String>,
    pub rows: Vec<(usize, Vec<String>)>,
}

#[cfg(test)]
impl Table {
    pub fn read<R: std::io::Read>(reader: R, file: &str) -> Result<Table, DataError> {
        let records = Records::read(reader, file)?;
        let mut rows = Vec::new();
        records.for_each(|line, rec| {
            let cells = (0..rec.len())
                .map(|i| String::from_utf8_lossy(cell(rec, i)).into_owned())
                .collect();
            rows.push((line, cells));
            Ok(())
        })?;
        Ok(Table {
            file: file.to_string(),
            header: records.header,
            rows,
        })
    }

    /// The finite number in row `row`, column `col`.
    pub fn number(&self, row: usize, col: usize) -> Result<f64, DataError> {
        let (line, cells) = &self.rows[row];
        parse_number(&self.file, *line, &self.header[col], cells[col].as_bytes())
    }

    pub fn text(&self, row: usize, col: usize) -> &str {
        &self.rows[row].1[col]
    }

    pub fn line(&self, row: usize) -> usize {
        self.rows[row].0
    }
}

/// A CSV file's bytes (line ends made `\n`) and its header, whose records are visited
/// one at a time ([`Records::for_each`]) without storing them: the poses reader keeps
/// only the numbers.
pub(crate) struct Records {
    pub file: String,
    pub header: Vec<String>,
    text: Vec<u8>,
}

impl Records {
    /// Reads everything from `reader`.
    pub fn read<R: std::io::Read>(mut reader: R, file: &str) -> Result<Records, DataError> {
        let mut raw = Vec::new();
        reader.read_to_end(&mut raw).map_err(|e| DataError::Io {
            file: file.to_string(),
            message: e.to_string(),
        })?;
        Records::from_bytes(raw, file)
    }

    /// The file at `path`, read in one allocation of its size.
    pub fn from_path(path: &std::path::Path) -> Result<Records, DataError> {
        let file = path.display().to_string();
        let raw = std::fs::read(path).map_err(|e| DataError::Io {
            file: file.clone(),
            message: e.to_string(),
        })?;
        Records::from_bytes(raw, &file)
    }

    /// `raw`, its line ends made `\n` in place, and its header checked (not empty, no
    /// duplicate names).
    pub fn from_bytes(mut raw: Vec<u8>, file: &str) -> Result<Records, DataError> {
        lf_line_ends_in_place(&mut raw);
        let header: Vec<String> = {
            let mut rdr = reader(&raw, csv::Trim::All);
            rdr.headers()
                .map_err(|e| csv_error(file, e))?
                .iter()
                .map(str::to_string)
                .collect()
        };
        if header.iter().all(|h| h.is_empty()) {
            return Err(DataError::Invalid {
                file: file.into(),
                message: "the file is empty: expected a header row naming the columns".into(),
            });
        }
        for (i, h) in header.iter().enumerate() {
            if header[..i].contains(h) {
                return Err(DataError::DuplicateColumn {
                    file: file.into(),
                    column: h.clone(),
                });
            }
        }
        Ok(Records {
            file: file.to_string(),
            header,
            text: raw,
        })
    }

    /// An upper bound on the number of records (the number of line ends plus one).
    pub fn max_records(&self) -> usize {
        self.text.iter().filter(|&&b| b == b'\n').count() + 1
    }

    /// Calls `f` with each record's file line and cells, in file order, reusing one
    /// record buffer.
    pub fn for_each(
        &self,
        mut f: impl FnMut(usize, &csv::ByteRecord) -> Result<(), DataError>,
    ) -> Result<(), DataError> {
        // Cells are trimmed where they are read ([`cell`]): the csv crate's own trimming
        // allocates a new record for every row.
        let mut rdr = reader(&self.text, csv::Trim::None);
        rdr.byte_headers().map_err(|e| csv_error(&self.file, e))?;
        let mut rec = csv::ByteRecord::new();
        while rdr
            .read_byte_record(&mut rec)
            .map_err(|e| csv_error(&self.file, e))?
        {
            let line = rec
                .position()
                .map(|p| record_line(&self.text, p.byte() as usize, p.line() as usize))
                .unwrap_or(0);
            f(line, &rec)?;
        }
        Ok(())
    }
}

fn reader(text: &[u8], trim: csv::Trim) -> csv::Reader<&[u8]> {
    csv::ReaderBuilder::new()
        .trim(trim)
        .comment(Some(b'#'))
        .flexible(false)
        .from_reader(text)
}

fn csv_error(file: &str, e: csv::Error) -> DataError {
    let line = e.position().map(|p| p.line() as usize);
    DataError::Io {
        file: match line {
            Some(l) => format!("{file}:{l}"),
            None => file.to_string(),
        },
        message: e.to_string(),
    }
}

/// Cell `i` of `rec`, without surrounding blanks.
pub(crate) fn cell(rec: &csv::ByteRecord, i: usize) -> &[u8] {
    rec[i].trim_ascii()
}

/// The finite number in `cell` of column `column` at `line` of `file`.
pub(crate) fn parse_number(
    file: &str,
    line: usize,
    column: &str,
    cell: &[u8],
) -> Result<f64, DataError> {
    let bad = |message: String| DataError::BadCell {
        file: file.to_string(),
        line,
        column: column.to_string(),
        message,
        hint: None,
    };
    let cell = String::from_utf8_lossy(cell.trim_ascii());
    if cell.is_empty() {
        return Err(bad("empty cell, expected a number".into()));
    }
    let v: f64 = cell
        .parse()
        .map_err(|_| bad(format!("{} is not a number", short_text(&cell))))?;
    if !v.is_finite() {
        return Err(bad(format!("{} is not a finite number", short_text(&cell))));
    }
    Ok(v)
}

/// [`lf_line_ends`] without a copy: the result is never longer than the input.
fn lf_line_ends_in_place(text: &mut Vec<u8>) {
    if !text.contains(&b'\r') {
        return;
    }
    let (mut r, mut w) = (0, 0);
    while r < text.len() {
        let b = text[r];
        if b == b'\r' {
            text[w] = b'\n';
            if text.get(r + 1) == Some(&b'\n') {
                r += 1;
            }
        } else {
            text[w] = b;
        }
        w += 1;
        r += 1;
    }
    text.truncate(w);
}

/// `text` with every `\r\n` and lone `\r` line end replaced by `\n`. The csv crate
/// counts lines at `\n` only and, after a `\r\n` terminator, reports a record's line as
/// the previous one (BurntSushi/rust-csv#395): files written on Windows (or by Python's
/// `csv` module) would otherwise name the wrong line in every message.
#[cfg(test)]
fn lf_line_ends(text: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(text.len());
    let mut i = 0;
    while i < text.len() {
        match text[i] {
            b'\r' => {
                out.push(b'\n');
                if text.get(i + 1) == Some(&b'\n') {
                    i += 1;
                }
            }
            b => out.push(b),
        }
        i += 1;
    }
    out
}

/// The line of the record whose csv position is (`byte`, `line`) in `text` (`\n` line
/// ends): the csv crate puts a record's position before the comment and blank lines
/// that precede it, so those are skipped here.
fn record_line(text: &[u8], mut byte: usize, mut line: usize) -> usize {
    while let Some(&c) = text.get(byte) {
        let skip = match c {
            b'\n' => 1,
            b'#' => text[byte..]
                .iter()
                .position(|&b| b == b'\n')
                .map_or(text.len() - byte, |k| k + 1),
            _ => break,
        };
        byte += skip;
        line += 1;
    }
    line
}

/// Checks that measured coordinates are plausible metres.
pub(crate) fn check_metres(
    file: &str,
    line: usize,
    column: &str,
    value: f64,
) -> Result<(), DataError> {
    if value.abs() > super::MAX_PLAUSIBLE_COORDINATE_M {
        return Err(DataError::BadCell {
            file: file.to_string(),
            line,
            column: column.to_string(),
            message: format!(
                "{} m is implausibly far from the robot (more than {} m): \
                 coordinates must be in metres; were they written in millimetres?",
                fmt_num(value),
                super::MAX_PLAUSIBLE_COORDINATE_M
            ),
            hint: Some("divide by 1000 (files are in metres)".into()),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_file_lines_whatever_the_line_ends() {
        for (text, lines) in [
            ("a,b\n1,2\n3,4\n", vec![2, 3]),
            ("a,b\r\n1,2\r\n3,4\r\n", vec![2, 3]),
            ("a,b\r1,2\r3,4", vec![2, 3]),
            ("a,b\r\n# note\r\n\r\n1,2\r\n3,4", vec![4, 5]),
            ("a,b\n# note\n\n1,2\n# two\n# lines\n3,4\n", vec![4, 7]),
        ] {
            let t = Table::read(text.as_bytes(), "t.csv").unwrap();
            let got: Vec<usize> = (0..t.rows.len()).map(|r| t.line(r)).collect();
            assert_eq!(got, lines, "{text:?}");
            assert_eq!(t.header, ["a", "b"]);
            assert_eq!(t.text(1, 1), "4");
        }
        // A bad cell names its line in a CRLF file too.
        let t = Table::read(&b"a,b\r\n1,2\r\n3,x\r\n"[..], "t.csv").unwrap();
        let e = t.number(1, 1).unwrap_err().to_string();
        assert!(e.contains("t.csv:3"), "{e}");
    }

    #[test]
    fn line_ends_in_place_equal_the_copy() {
        for text in ["", "a\r", "\r\r\n\n", "a,b\r\n1,2\r3\n", "x\r\n\r\ny"] {
            let mut v = text.as_bytes().to_vec();
            lf_line_ends_in_place(&mut v);
            assert_eq!(v, lf_line_ends(text.as_bytes()), "{text:?}");
        }
    }
}
