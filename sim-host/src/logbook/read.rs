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

/// Bytes read from the file at a time by [`Log::for_each`].
const CHUNK: usize = 1 << 20;

/// What [`Log::for_each`] read: the header, the count of valid records and every
/// damaged span (adjacent pieces joined), as [`Log::parse`] finds them.
#[derive(Debug, Clone)]
pub struct Streamed {
    /// The header.
    pub header: Header,
    /// Valid records.
    pub records: usize,
    /// The damaged spans, in file order.
    pub damage: Vec<Damage>,
    /// File length, bytes.
    pub file_bytes: usize,
}

/// Adds a damaged span, joined to the last one when it continues it.
fn push_damage(damage: &mut Vec<Damage>, d: Damage) {
    match damage.last_mut() {
        Some(last) if last.end == d.start => last.end = d.end,
        _ => damage.push(d),
    }
}

impl Log {
    /// Reads a log file in chunks of 1 MiB, calling `each` with every valid record in
    /// file order: memory is flat in the log's length (`Log::read` holds every record
    /// and the file's bytes). The records and damaged spans are those of [`Log::parse`]:
    /// a damaged span the chunk's end cuts is carried into the next chunk.
    ///
    /// # Errors
    /// [`LogError`] when the file cannot be read or its header is damaged.
    pub fn for_each(
        path: &std::path::Path,
        each: impl FnMut(&Record),
    ) -> Result<Streamed, LogError> {
        Self::for_each_in_chunks(path, CHUNK, each)
    }

    /// [`Log::for_each`] reading `chunk` bytes at a time.
    pub(super) fn for_each_in_chunks(
        path: &std::path::Path,
        chunk: usize,
        mut each: impl FnMut(&Record),
    ) -> Result<Streamed, LogError> {
        use std::io::Read;
        let name = path.display().to_string();
        let io = |source| LogError::Io {
            path: name.clone(),
            source,
        };
        let mut file = std::fs::File::open(path).map_err(io)?;
        let mut head = Vec::with_capacity(HEADER_LEN);
        (&mut file)
            .take(HEADER_LEN as u64)
            .read_to_end(&mut head)
            .map_err(io)?;
        let header = Header::decode(&head).map_err(|error| LogError::Header {
            path: name.clone(),
            error,
        })?;
        let mut out = Streamed {
            header,
            records: 0,
            damage: Vec::new(),
            file_bytes: head.len(),
        };
        // `buf` is the header followed by the file's bytes from offset `base` on.
        let (mut buf, mut base) = (head, HEADER_LEN);
        let mut chunk = vec![0u8; chunk.max(1)];
        loop {
            let n = file.read(&mut chunk).map_err(io)?;
            out.file_bytes += n;
            buf.extend_from_slice(&chunk[..n]);
            let at_end = n == 0;
            let (_, reader) = RecordReader::new(&buf).map_err(|error| LogError::Header {
                path: name.clone(),
                error,
            })?;
            // Bytes of `buf` taken: the records and spans the reader is sure of.
            let mut taken = HEADER_LEN;
            let file_offset = |rel: usize| base + rel - HEADER_LEN;
            for item in reader {
                match item {
                    Ok(record) => {
                        each(&record);
                        out.records += 1;
                        taken += RECORD_LEN;
                    }
                    // Cut by the chunk's end: no valid record starts before the last
                    // record length of the buffer; the rest waits for more bytes.
                    Err(d) if d.end == buf.len() && !at_end => {
                        let split = d.start.max(buf.len() + 1 - RECORD_LEN);
                        if split > d.start {
                            let piece = Damage {
                                start: file_offset(d.start),
                                end: file_offset(split),
                                error: d.error,
                            };
                            push_damage(&mut out.damage, piece);
                        }
                        taken = split;
                        break;
                    }
                    Err(d) => {
                        let span = Damage {
                            start: file_offset(d.start),
                            end: file_offset(d.end),
                            error: d.error,
                        };
                        push_damage(&mut out.damage, span);
                        taken = d.end;
                    }
                }
            }
            if at_end {
                return Ok(out);
            }
            base = file_offset(taken);
            buf.drain(HEADER_LEN..taken);
        }
    }
}

/// Bytes at each end of a file in which [`Log::tick_span`] looks for the first and the
/// last record.
const END_BYTES: u64 = 64 * 1024;

impl Log {
    /// The header of a log file and the ticks of its first and last valid records, read
    /// from its first and last 64 KiB (the reader resynchronises on the first whole
    /// record of the last); from the whole file when those bytes hold no valid record.
    /// `None` for a log without one.
    ///
    /// # Errors
    /// [`LogError`] when the file cannot be read or its header is damaged.
    pub fn tick_span(path: &std::path::Path) -> Result<(Header, Option<(u64, u64)>), LogError> {
        use std::io::{Read, Seek, SeekFrom};
        let name = path.display().to_string();
        let io = |source| LogError::Io {
            path: name.clone(),
            source,
        };
        let header_error = |error| LogError::Header {
            path: name.clone(),
            error,
        };
        let mut file = std::fs::File::open(path).map_err(io)?;
        let mut head = Vec::new();
        (&mut file)
            .take(END_BYTES)
            .read_to_end(&mut head)
            .map_err(io)?;
        let (header, reader) = RecordReader::new(&head).map_err(header_error)?;
        let first = reader.filter_map(Result::ok).next().map(|r| r.tick.count());
        let len = file.metadata().map_err(io)?.len();
        let from = len.saturating_sub(END_BYTES).max(HEADER_LEN as u64);
        let mut tail = head.get(..HEADER_LEN).unwrap_or_default().to_vec();
        file.seek(SeekFrom::Start(from)).map_err(io)?;
        file.read_to_end(&mut tail).map_err(io)?;
        let (_, reader) = RecordReader::new(&tail).map_err(header_error)?;
        let last = reader.filter_map(Result::ok).last().map(|r| r.tick.count());
        if let (Some(first), Some(last)) = (first, last) {
            return Ok((header, Some((first, last))));
        }
        let mut span: Option<(u64, u64)> = None;
        Self::for_each(path, |r| {
            let k = r.tick.count();
            span = Some(span.map_or((k, k), |(first, _)| (first, k)));
        })?;
        Ok((header, span))
    }
}
