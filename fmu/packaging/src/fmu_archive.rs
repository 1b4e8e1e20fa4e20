//! Writing an `.fmu` (a ZIP archive): entries sorted by name, fixed timestamps and
//! permissions, no directory or `./` entries, so that equal inputs give equal bytes.

use std::io::{Cursor, Write};
use thiserror::Error;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// Why the archive could not be written.
#[derive(Debug, Error)]
pub enum ArchiveError {
    /// ZIP library failure.
    #[error("zip: {0}")]
    Zip(#[from] zip::result::ZipError),
    /// I/O failure.
    #[error("i/o: {0}")]
    Io(#[from] std::io::Error),
    /// An entry name that is absolute, has `.`/`..` components or is duplicated.
    #[error("invalid archive entry name {0:?}")]
    BadEntryName(String),
}

/// The bytes of a ZIP archive holding `entries` (name, content), deterministic.
pub fn write_fmu_archive(entries: &[(String, Vec<u8>)]) -> Result<Vec<u8>, ArchiveError> {
    let mut sorted: Vec<&(String, Vec<u8>)> = entries.iter().collect();
    sorted.sort_by(|a, b| a.0.cmp(&b.0));
    for pair in sorted.windows(2) {
        if pair[0].0 == pair[1].0 {
            return Err(ArchiveError::BadEntryName(pair[0].0.clone()));
        }
    }
    let timestamp = DateTime::from_date_and_time(1980, 1, 1, 0, 0, 0)
        .map_err(|_| ArchiveError::BadEntryName(String::from("timestamp")))?;
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Stored)
        .last_modified_time(timestamp)
        .unix_permissions(0o644);
    let mut writer = ZipWriter::new(Cursor::new(Vec::new()));
    for (name, content) in sorted {
        if name.is_empty()
            || name.starts_with('/')
            || name.ends_with('/')
            || name
                .split('/')
                .any(|c| c.is_empty() || c == "." || c == "..")
        {
            return Err(ArchiveError::BadEntryName(name.clone()));
        }
        writer.start_file(name.as_str(), options)?;
        writer.write_all(content)?;
    }
    Ok(writer.finish()?.into_inner())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn is_reproducible_and_order_independent() {
        let a = vec![
            ("modelDescription.xml".to_owned(), b"<x/>".to_vec()),
            ("binaries/linux64/m.so".to_owned(), vec![1, 2, 3]),
        ];
        let mut b = a.clone();
        b.reverse();
        let first = write_fmu_archive(&a).unwrap();
        assert_eq!(first, write_fmu_archive(&b).unwrap());
        let mut archive = zip::ZipArchive::new(Cursor::new(first)).unwrap();
        let names: Vec<String> = (0..archive.len())
            .map(|i| archive.by_index(i).unwrap().name().unwrap().into_owned())
            .collect();
        assert_eq!(names, ["binaries/linux64/m.so", "modelDescription.xml"]);
    }

    #[test]
    fn rejects_dot_and_absolute_entries() {
        for bad in ["./modelDescription.xml", "/abs", "a/../b", "dir/"] {
            assert!(
                matches!(
                    write_fmu_archive(&[(bad.to_owned(), vec![])]),
                    Err(ArchiveError::BadEntryName(_))
                ),
                "{bad}"
            );
        }
    }
}
