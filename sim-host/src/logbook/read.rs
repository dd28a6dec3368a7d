use tether_controller::log::{
    Damage, DecodeError, HEADER_LEN, Header, RECORD_LEN, Record, RecordReader,
};

/// A log in memory (a run's own log, before it is written; files are read by [`Stream`]):
/// every valid record, and every damaged span by byte range.
#[derive(Debug, Clone)]
pub struct Log {
    /// The header.
    pub header: Header,
    /// The valid records, in file order.
    pub records: Vec<Record>,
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
        let (mut records, mut damage) = (Vec::new(), Vec::new());
        for item in reader {
            match item {
                Ok(record) => records.push(record),
                Err(span) => damage.push(span),
            }
        }
        Ok(Self {
            header,
            records,
            damage,
            bytes: bytes.to_vec(),
        })
    }

    /// Whether every byte after the header belongs to a valid record.
    pub fn is_complete(&self) -> bool {
        self.damage.is_empty()
    }

    /// Tick period, s.
    pub fn tick_s(&self) -> f64 {
        f64::from(self.header.tick_period_us) * 1e-6
    }
}

/// Bytes read from a file at a time by [`Stream`]'s users (`log inspect`, `export`,
/// `plot`, `diff`).
pub const CHUNK: usize = 1 << 20;

/// What a [`Stream`] read: the header, the count of valid records and every damaged
/// span, as [`Log::parse`] finds them.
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

/// One item of a log read by a [`Stream`], in file order.
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    /// A valid record.
    Record {
        /// Its byte offset in the file.
        at: usize,
        /// The record.
        record: Record,
        /// Its bytes as written.
        bytes: [u8; RECORD_LEN],
    },
    /// A damaged span (adjacent pieces joined: the spans of [`Log::parse`]).
    Damage(Damage),
}

/// A log read a chunk at a time: memory is flat in the log's length. The items are
/// those of [`Log::parse`]: a damaged span the chunk's end cuts is carried into the
/// next chunk and joined.
#[derive(Debug)]
pub struct Stream<R> {
    source: R,
    name: String,
    header: Header,
    /// The header's bytes, then the file's bytes from offset `base` on not yet taken.
    buf: Vec<u8>,
    base: usize,
    chunk: Vec<u8>,
    /// Items of the last chunk not yet handed out.
    ready: std::collections::VecDeque<Item>,
    /// A damaged span that the next bytes may continue.
    open: Option<Damage>,
    file_bytes: usize,
    at_end: bool,
}

impl Stream<std::io::BufReader<std::fs::File>> {
    /// Opens a log file to read it `chunk` bytes at a time.
    ///
    /// # Errors
    /// [`LogError`] when the file cannot be read or its header is damaged.
    pub fn open(path: &std::path::Path, chunk: usize) -> Result<Self, LogError> {
        let name = path.display().to_string();
        let file = std::fs::File::open(path).map_err(|source| LogError::Io {
            path: name.clone(),
            source,
        })?;
        Self::new(std::io::BufReader::new(file), name, chunk)
    }
}

impl<R: std::io::Read> Stream<R> {
    /// Reads the header of the log in `source` (named `name` in errors), to read its
    /// records `chunk` bytes at a time.
    ///
    /// # Errors
    /// [`LogError`] when the bytes cannot be read or the header is damaged.
    pub fn new(mut source: R, name: String, chunk: usize) -> Result<Self, LogError> {
        use std::io::Read;
        let mut head = Vec::with_capacity(HEADER_LEN);
        (&mut source)
            .take(HEADER_LEN as u64)
            .read_to_end(&mut head)
            .map_err(|source| LogError::Io {
                path: name.clone(),
                source,
            })?;
        let header = Header::decode(&head).map_err(|error| LogError::Header {
            path: name.clone(),
            error,
        })?;
        Ok(Self {
            source,
            name,
            header,
            file_bytes: head.len(),
            buf: head,
            base: HEADER_LEN,
            chunk: vec![0u8; chunk.max(1)],
            ready: std::collections::VecDeque::new(),
            open: None,
            at_end: false,
        })
    }

    /// The header.
    pub fn header(&self) -> &Header {
        &self.header
    }

    /// The header's bytes.
    pub fn header_bytes(&self) -> &[u8] {
        self.buf.get(..HEADER_LEN).unwrap_or_default()
    }

    /// Bytes read so far (the file's length once [`Stream::next_item`] gave `None`).
    pub fn file_bytes(&self) -> usize {
        self.file_bytes
    }

    /// The next item, `None` at the end of the bytes.
    ///
    /// # Errors
    /// [`LogError::Io`] when the bytes cannot be read.
    pub fn next_item(&mut self) -> Result<Option<Item>, LogError> {
        while self.ready.is_empty() && !self.at_end {
            self.fill()?;
        }
        Ok(self.ready.pop_front())
    }

    /// Adds a damaged span: joined to the open one when it continues it.
    fn damage(&mut self, d: Damage) {
        match &mut self.open {
            Some(open) if open.end == d.start => open.end = d.end,
            _ => {
                if let Some(done) = self.open.replace(d) {
                    self.ready.push_back(Item::Damage(done));
                }
            }
        }
    }

    /// Reads one chunk and queues the items it completes.
    fn fill(&mut self) -> Result<(), LogError> {
        let n = self
            .source
            .read(&mut self.chunk)
            .map_err(|source| LogError::Io {
                path: self.name.clone(),
                source,
            })?;
        self.file_bytes += n;
        self.buf.extend_from_slice(&self.chunk[..n]);
        self.at_end = n == 0;
        let buf = std::mem::take(&mut self.buf);
        let (_, reader) = RecordReader::new(&buf).map_err(|error| LogError::Header {
            path: self.name.clone(),
            error,
        })?;
        // Bytes of `buf` taken: the records and spans the reader is sure of.
        let mut taken = HEADER_LEN;
        let base = self.base;
        let file_offset = |rel: usize| base + rel - HEADER_LEN;
        for item in reader {
            match item {
                Ok(record) => {
                    if let Some(done) = self.open.take() {
                        self.ready.push_back(Item::Damage(done));
                    }
                    let mut bytes = [0u8; RECORD_LEN];
                    bytes.copy_from_slice(
                        buf.get(taken..taken + RECORD_LEN)
                            .unwrap_or(&[0; RECORD_LEN]),
                    );
                    self.ready.push_back(Item::Record {
                        at: file_offset(taken),
                        record,
                        bytes,
                    });
                    taken += RECORD_LEN;
                }
                // Cut by the chunk's end: no valid record starts before the last
                // record length of the buffer; the rest waits for more bytes.
                Err(d) if d.end == buf.len() && !self.at_end => {
                    let split = d.start.max(buf.len() + 1 - RECORD_LEN);
                    if split > d.start {
                        self.damage(Damage {
                            start: file_offset(d.start),
                            end: file_offset(split),
                            error: d.error,
                        });
                    }
                    taken = split;
                    break;
                }
                Err(d) => {
                    self.damage(Damage {
                        start: file_offset(d.start),
                        end: file_offset(d.end),
                        error: d.error,
                    });
                    taken = d.end;
                }
            }
        }
        self.buf = buf;
        if self.at_end {
            if let Some(done) = self.open.take() {
                self.ready.push_back(Item::Damage(done));
            }
        } else {
            self.base = file_offset(taken);
            self.buf.drain(HEADER_LEN..taken);
        }
        Ok(())
    }

    /// Reads every item, calling `each` with every valid record in file order.
    ///
    /// # Errors
    /// [`LogError::Io`] when the bytes cannot be read.
    pub fn for_each(mut self, mut each: impl FnMut(&Record)) -> Result<Streamed, LogError> {
        let mut out = Streamed {
            header: self.header,
            records: 0,
            damage: Vec::new(),
            file_bytes: 0,
        };
        while let Some(item) = self.next_item()? {
            match item {
                Item::Record { record, .. } => {
                    each(&record);
                    out.records += 1;
                }
                Item::Damage(d) => out.damage.push(d),
            }
        }
        out.file_bytes = self.file_bytes;
        Ok(out)
    }
}

impl Log {
    /// Reads a log file in chunks of 1 MiB, calling `each` with every valid record in
    /// file order: memory is flat in the log's length. The records and damaged spans
    /// are those of [`Log::parse`].
    ///
    /// # Errors
    /// [`LogError`] when the file cannot be read or its header is damaged.
    pub fn for_each(
        path: &std::path::Path,
        each: impl FnMut(&Record),
    ) -> Result<Streamed, LogError> {
        Stream::open(path, CHUNK)?.for_each(each)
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
