use tether_controller::log::{DecodeError, HEADER_LEN, Header, Record, RecordReader};

/// How much of a log could be read.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Completeness {
    /// Every byte belongs to a valid record.
    Complete,
    /// The file ends inside a record starting at this byte.
    Truncated {
        /// Offset of the partial record.
        at_byte: usize,
    },
    /// A record starting at this byte fails its checksum or holds an impossible field.
    Malformed {
        /// Offset of the bad record.
        at_byte: usize,
        /// What was wrong.
        error: DecodeError,
    },
}

/// A log read into memory.
#[derive(Debug, Clone)]
pub struct Log {
    /// The header.
    pub header: Header,
    /// The valid records, in file order.
    pub records: Vec<Record>,
    /// Whether the whole file was valid.
    pub completeness: Completeness,
}

/// Why a log could not be read at all.
#[derive(Debug, thiserror::Error)]
pub enum LogError {
    /// The file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// The OS error.
        source: std::io::Error,
    },
    /// The header is missing or damaged: nothing can be trusted.
    #[error("{path}: bad header ({error:?}) in bytes 0..{HEADER_LEN}")]
    Header {
        /// The file.
        path: String,
        /// What was wrong.
        error: DecodeError,
    },
}

impl Log {
    /// Decodes a log from its bytes.
    ///
    /// # Errors
    /// The header's decode error (a damaged record is not an error: see
    /// [`Log::completeness`]).
    pub fn parse(bytes: &[u8]) -> Result<Self, DecodeError> {
        let (header, mut reader) = RecordReader::new(bytes)?;
        let records: Vec<Record> = reader.by_ref().collect();
        let completeness = match reader.damage_offset() {
            None => Completeness::Complete,
            Some((at_byte, DecodeError::Truncated)) => Completeness::Truncated { at_byte },
            Some((at_byte, error)) => Completeness::Malformed { at_byte, error },
        };
        Ok(Self {
            header,
            records,
            completeness,
        })
    }

    /// Reads and decodes a log file.
    ///
    /// # Errors
    /// [`LogError`] when the file cannot be read or its header is damaged.
    pub fn read(path: &std::path::Path) -> Result<Self, LogError> {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|source| LogError::Io {
            path: name.clone(),
            source,
        })?;
        Self::parse(&bytes).map_err(|error| LogError::Header { path: name, error })
    }

    /// Tick period, s.
    pub fn tick_s(&self) -> f64 {
        f64::from(self.header.tick_period_us) * 1e-6
    }
}
