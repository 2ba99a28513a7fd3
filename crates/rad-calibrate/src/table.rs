//! The `table` front end's input: a CSV file with a header line, read into observed,
//! predicted and candidate columns, every refusal naming the file and the line.

use std::path::Path;

use crate::engine::{Candidate, Dataset};
use crate::forms::units_of;
use crate::measured::MeasuredError;

fn format_err(file: &str, line: usize, what: impl Into<String>) -> MeasuredError {
    MeasuredError::Format {
        file: file.to_string(),
        line,
        what: what.into(),
    }
}

/// Parse CSV text (the file's name for messages) into a dataset: `observed` and
/// `predicted` by column name, `explain` the candidate names (empty: every other column
/// whose values are all numbers).
pub fn parse_table(
    text: &str,
    file: &str,
    observed: &str,
    predicted: &str,
    explain: &[String],
) -> Result<Dataset, MeasuredError> {
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let header: Vec<String> = reader
        .headers()
        .map_err(|e| format_err(file, 1, e.to_string()))?
        .iter()
        .map(str::to_string)
        .collect();
    if header.iter().all(|h| h.is_empty()) {
        return Err(format_err(
            file,
            1,
            "expected a header line of column names",
        ));
    }
    let column = |name: &str| {
        header.iter().position(|h| h == name).ok_or_else(|| {
            format_err(
                file,
                1,
                format!(
                    "no column \"{name}\" (the columns are {})",
                    header.join(", ")
                ),
            )
        })
    };
    let (io, ip) = (column(observed)?, column(predicted)?);
    let wanted: Vec<usize> = if explain.is_empty() {
        (0..header.len()).filter(|&c| c != io && c != ip).collect()
    } else {
        explain
            .iter()
            .map(|n| column(n))
            .collect::<Result<_, _>>()?
    };
    let mut cells: Vec<Vec<Option<f64>>> = vec![Vec::new(); header.len()];
    let mut lines = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| {
            let line = e.position().map_or(0, |p| p.line() as usize);
            let what = match e.kind() {
                csv::ErrorKind::UnequalLengths {
                    expected_len, len, ..
                } => format!("expected {expected_len} fields as in the header, got {len}"),
                _ => e.to_string(),
            };
            format_err(file, line, what)
        })?;
        let line = record.position().map_or(0, |p| p.line() as usize);
        lines.push(line);
        for (c, cell) in record.iter().enumerate() {
            cells[c].push(cell.parse::<f64>().ok());
        }
    }
    if lines.is_empty() {
        return Err(format_err(
            file,
            2,
            "expected rows of values after the header",
        ));
    }
    let numeric = |c: usize| -> Result<Vec<f64>, MeasuredError> {
        cells[c]
            .iter()
            .zip(&lines)
            .map(|(v, &line)| {
                v.ok_or_else(|| {
                    format_err(
                        file,
                        line,
                        format!("expected a number in column \"{}\"", header[c]),
                    )
                })
            })
            .collect()
    };
    let mut candidates = Vec::new();
    for c in wanted {
        // Without --explain, a column that is not all numbers is not a candidate.
        let values = match numeric(c) {
            Ok(v) => v,
            Err(_) if explain.is_empty() => continue,
            Err(e) => return Err(e),
        };
        candidates.push(Candidate {
            units: units_of(&header[c], &values),
            name: header[c].clone(),
            values,
        });
    }
    Ok(Dataset {
        observed: numeric(io)?,
        predicted: numeric(ip)?,
        candidates,
    })
}

/// [`parse_table`] on a file.
pub fn read_table(
    path: &Path,
    observed: &str,
    predicted: &str,
    explain: &[String],
) -> Result<Dataset, MeasuredError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| MeasuredError::Io {
        file: file.clone(),
        source,
    })?;
    parse_table(&text, &file, observed, predicted, explain)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ragged_rows_and_words_are_refused_with_the_line() {
        let e = parse_table("o,p,x\n1,2,3\n1,2\n", "t.csv", "o", "p", &[]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.csv:3: expected 3 fields as in the header, got 2"
        );
        let e = parse_table("o,p,x\n1,2,3\n1,two,3\n", "t.csv", "o", "p", &[]).unwrap_err();
        assert_eq!(e.to_string(), "t.csv:3: expected a number in column \"p\"");
        let e = parse_table("o,p,x\n1,2,3\n", "t.csv", "o", "q", &[]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "t.csv:1: no column \"q\" (the columns are o, p, x)"
        );
    }

    #[test]
    fn word_columns_are_skipped_unless_named() {
        let d = parse_table("o,p,site,x\n1,2,a,3\n", "t.csv", "o", "p", &[]).unwrap();
        assert_eq!(d.candidates.len(), 1);
        assert_eq!(d.candidates[0].name, "x");
        let e = parse_table("o,p,site\n1,2,a\n", "t.csv", "o", "p", &["site".into()]);
        assert_eq!(
            e.unwrap_err().to_string(),
            "t.csv:2: expected a number in column \"site\""
        );
    }
}
