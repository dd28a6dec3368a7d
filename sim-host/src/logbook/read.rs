use tether_controller::log::{
    Damage, DecodeError, HEADER_LEN, Header, RECORD_LEN, Record, RecordReader,
};

/// A log read into memory: every valid record, and every damaged span by byte range.
#[derive(Debug, Clone)]
pub struct Log {
    /// The header.
    pub header: Header,
    /// The valid records, in file order.
    pub records: Vec<Record>,
    /// The byte offset of each record in the file (parallel to `records`).
    pub offsets: Vec<usize>,
    /// The damaged spans, in file order: bytes that hold no valid record (a record that
    /// failed its sync word, CRC or a field check, up to the next valid record; a file
    /// that ends inside a record).
    pub damage: Vec<Damage>,
    /// The file's bytes.
    pub bytes: Vec<u8>,
}

/// Why a log could not be read, or was read with damage.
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
    #[error("{path}: bad header in bytes 0..{HEADER_LEN}: {error}")]
    Header {
        /// The file.
        path: String,
        /// What was wrong.
        error: DecodeError,
    },
    /// Some records are damaged: what was valid was used, these spans were skipped.
    #[error("{path}: {} damaged, records there skipped: {}", damaged_bytes(.damage), describe_damage(.damage))]
    Damaged {
        /// The file.
        path: String,
        /// The damaged spans.
        damage: Vec<Damage>,
    },
}

/// Bytes in damaged spans, as text (`52 bytes in 1 span`).
fn damaged_bytes(damage: &[Damage]) -> String {
    let bytes: usize = damage.iter().map(|d| d.end - d.start).sum();
    let spans = damage.len();
    format!(
        "{bytes} bytes in {spans} span{}",
        if spans == 1 { "" } else { "s" }
    )
}

/// Every damaged span as `bytes A..B (why)`, comma separated (the first 10, then a count).
pub fn describe_damage(damage: &[Damage]) -> String {
    let mut parts: Vec<String> = damage
        .iter()
        .take(10)
        .map(|d| format!("bytes {}..{} ({})", d.start, d.end, d.error))
        .collect();
    if damage.len() > 10 {
        parts.push(format!("and {} more", damage.len() - 10));
    }
    parts.join(", ")
}

impl Log {
    /// Decodes a log from its bytes, skipping damaged records (see [`Log::damage`]).
    ///
    /// # Errors
    /// The header's decode error (a damaged record is not an error here).
    pub fn parse(bytes: &[u8]) -> Result<Self, DecodeError> {
        let (header, reader) = RecordReader::new(bytes)?;
        let (mut records, mut offsets, mut damage) = (Vec::new(), Vec::new(), Vec::new());
        // The reader takes a valid record at the current offset and moves on by its
        // length, or skips a damaged span to its end.
        let mut at = HEADER_LEN;
        for item in reader {
            match item {
                Ok(record) => {
                    records.push(record);
                    offsets.push(at);
                    at += RECORD_LEN;
                }
                Err(span) => {
                    at = span.end;
                    damage.push(span);
                }
            }
        }
        Ok(Self {
            header,
            records,
            offsets,
            damage,
            bytes: bytes.to_vec(),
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

    /// Whether every byte after the header belongs to a valid record.
    pub fn is_complete(&self) -> bool {
        self.damage.is_empty()
    }

    /// [`LogError::Damaged`] for this log read from `path`, if it has damage.
    pub fn damaged(&self, path: &std::path::Path) -> Option<LogError> {
        (!self.is_complete()).then(|| LogError::Damaged {
            path: path.display().to_string(),
            damage: self.damage.clone(),
        })
    }

    /// Tick period, s.
    pub fn tick_s(&self) -> f64 {
        f64::from(self.header.tick_period_us) * 1e-6
    }
}
