use super::layout::{Field, header_fields, record_fields, value};
use super::{CHUNK, Item, LogError, Stream, Streamed, mode_name, reason_name, seconds};
use serde::Serialize;
use std::collections::BTreeMap;
use std::io::{BufReader, Read, Seek, SeekFrom};
use std::path::Path;
use tether_controller::log::{Damage, HEADER_LEN, RECORD_LEN, Record};

/// Record differences listed in full by default; the rest are counted (`-v` lists all).
const SHOWN: usize = 20;

/// One field that differs.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct FieldDifference {
    /// Field name (`rate_m_s`, `reserved`, `crc`, …).
    pub field: String,
    /// The value in the first log (`-` where it has no such bytes).
    pub a: String,
    /// The value in the second.
    pub b: String,
}

/// How a record differs between the two logs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Change {
    /// The same sequence number in both, different bytes.
    Changed,
    /// A valid record of the first log whose sequence number the second lacks.
    OnlyInA,
    /// A valid record of the second log whose sequence number the first lacks.
    OnlyInB,
    /// Bytes of the first log that hold no valid record (where the second has other
    /// bytes, or none).
    DamagedInA,
    /// Bytes of the second log that hold no valid record.
    DamagedInB,
}

impl Change {
    /// The name the text output uses.
    pub fn name(self) -> &'static str {
        match self {
            Self::Changed => "changed",
            Self::OnlyInA => "only in a",
            Self::OnlyInB => "only in b",
            Self::DamagedInA => "damaged in a",
            Self::DamagedInB => "damaged in b",
        }
    }
}

/// One record (or damaged span) that differs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RecordDifference {
    /// How it differs.
    pub change: Change,
    /// Its sequence number (of the valid record; `None` for damage with no record of the
    /// other log at its place).
    pub sequence: Option<u32>,
    /// Byte offset in the first log, where it has it.
    pub a_offset: Option<usize>,
    /// Byte offset in the second log.
    pub b_offset: Option<usize>,
    /// The record as the log tool reads it (tick, time, mode, reason, command, length),
    /// or the damaged span and why it was refused.
    pub what: String,
    /// The fields that differ: every field of a changed record, and of a damaged span
    /// of one record's length against the record of the other log at its offset.
    pub fields: Vec<FieldDifference>,
}

/// Two logs compared: the header field by field, the records aligned by their sequence
/// numbers (one inserted or lost record shifts nothing after it), the damaged spans.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Comparison {
    /// Whether the files are identical byte for byte.
    pub identical: bool,
    /// Length of the first file, bytes.
    pub a_bytes: usize,
    /// Length of the second.
    pub b_bytes: usize,
    /// Valid records of the first.
    pub a_records: usize,
    /// Valid records of the second.
    pub b_records: usize,
    /// Header fields that differ.
    pub header: Vec<FieldDifference>,
    /// Records of the same sequence number and the same bytes in both.
    pub records_same: usize,
    /// Records of the same sequence number and different bytes.
    pub changed: usize,
    /// Records of the first log the second lacks.
    pub only_in_a: usize,
    /// Records of the second log the first lacks.
    pub only_in_b: usize,
    /// Damaged spans of either log without a byte-identical one in the other.
    pub damaged: usize,
    /// The differing records and spans in the order of the logs (the first 20 unless
    /// every one is asked for).
    pub records: Vec<RecordDifference>,
}

/// Compares the fields of `fields` in `a` and `b` (each the bytes of one header or
/// record, or `None` where that log has none).
fn compare_fields(a: Option<&[u8]>, b: Option<&[u8]>, fields: &[Field]) -> Vec<FieldDifference> {
    let mut out = Vec::new();
    for (name, range, kind) in fields {
        let (x, y) = (
            a.and_then(|a| a.get(range.clone())),
            b.and_then(|b| b.get(range.clone())),
        );
        if x == y {
            continue;
        }
        let show = |bytes: Option<&[u8]>| bytes.map_or_else(|| "-".to_owned(), |v| value(*kind, v));
        out.push(FieldDifference {
            field: (*name).to_owned(),
            a: show(x),
            b: show(y),
        });
    }
    out
}

/// A record as the diff names it.
fn describe(r: &Record, tick_period_us: u32) -> String {
    format!(
        "tick {} ({} s), {}, {}, {} {} m/s, l {} m",
        r.tick.count(),
        seconds(r.tick.count(), tick_period_us),
        mode_name(r.mode_code),
        reason_name(&r.reason),
        r.command.name(),
        r.command.signed_rate_m_s(),
        r.length_m
    )
}

/// Whether sequence `x` comes before `y` (wrapping: ahead by less than half the range).
fn before(x: u32, y: u32) -> bool {
    x != y && y.wrapping_sub(x) < 1 << 31
}

/// Bytes read at a time where the diff reads spans back.
const PIECE: usize = 64 * 1024;

/// One log being compared: its bytes (read back where the damaged spans are) and name.
struct Side<R> {
    source: R,
    name: String,
}

impl<R: Read + Seek> Side<R> {
    fn io(&self) -> impl Fn(std::io::Error) -> LogError + '_ {
        |source| LogError::Io {
            path: self.name.clone(),
            source,
        }
    }

    /// Reads up to `buf.len()` bytes from `at` (fewer only at the end).
    fn read_at(&mut self, at: usize, buf: &mut [u8]) -> Result<usize, LogError> {
        self.source
            .seek(SeekFrom::Start(at as u64))
            .map_err(self.io())?;
        let mut n = 0;
        while n < buf.len() {
            match self.source.read(&mut buf[n..]) {
                Ok(0) => break,
                Ok(k) => n += k,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(e) => return Err((self.io())(e)),
            }
        }
        Ok(n)
    }

    /// The FNV-1a digest of the bytes of `d` (equal spans have equal digests; equal
    /// digests are checked byte for byte by [`same_bytes`]).
    fn digest(&mut self, d: &Damage) -> Result<u64, LogError> {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        let mut buf = vec![0u8; PIECE.min(d.end - d.start)];
        let mut at = d.start;
        while at < d.end {
            let want = (d.end - at).min(buf.len());
            let n = self.read_at(at, &mut buf[..want])?;
            for &b in &buf[..n] {
                h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
            }
            if n < want {
                break;
            }
            at += n;
        }
        Ok(h)
    }

    /// The bytes of `d`, a span of one record's length.
    fn record_bytes(&mut self, d: &Damage) -> Result<Vec<u8>, LogError> {
        let mut buf = vec![0u8; d.end - d.start];
        let n = self.read_at(d.start, &mut buf)?;
        buf.truncate(n);
        Ok(buf)
    }
}

/// Whether span `x` of `a` holds the bytes of span `y` of `b`.
fn same_bytes<R: Read + Seek>(
    a: &mut Side<R>,
    x: &Damage,
    b: &mut Side<R>,
    y: &Damage,
) -> Result<bool, LogError> {
    if x.end - x.start != y.end - y.start {
        return Ok(false);
    }
    let (mut p, mut q) = (vec![0u8; PIECE], vec![0u8; PIECE]);
    let mut done = 0;
    while done < x.end - x.start {
        let want = (x.end - x.start - done).min(PIECE);
        let n = a.read_at(x.start + done, &mut p[..want])?;
        let m = b.read_at(y.start + done, &mut q[..want])?;
        if n != m || p[..n] != q[..m] {
            return Ok(false);
        }
        if n < want {
            break;
        }
        done += n;
    }
    Ok(true)
}

/// Whether two logs are identical byte for byte.
fn identical<R: Read + Seek>(a: &mut Side<R>, b: &mut Side<R>) -> Result<bool, LogError> {
    let (mut p, mut q) = (vec![0u8; PIECE], vec![0u8; PIECE]);
    let mut at = 0;
    loop {
        let n = a.read_at(at, &mut p)?;
        let m = b.read_at(at, &mut q)?;
        if n != m || p[..n] != q[..m] {
            return Ok(false);
        }
        if n < PIECE {
            return Ok(true);
        }
        at += n;
    }
}

/// The bytes of damaged spans of one record's length, by offset.
type SpanBytes = BTreeMap<usize, Vec<u8>>;

/// A damaged span and the digest of its bytes.
type Spans = Vec<(Damage, u64)>;

/// The damaged spans of `mine` without a byte-identical span (in order) in `theirs`,
/// and the bytes of each of those spans of one record's length, by offset.
fn unmatched_spans<R: Read + Seek>(
    mine: &Spans,
    me: &mut Side<R>,
    theirs: &Spans,
    them: &mut Side<R>,
) -> Result<(Vec<Damage>, SpanBytes), LogError> {
    let mut left: Vec<&(Damage, u64)> = theirs.iter().collect();
    let (mut out, mut records) = (Vec::new(), BTreeMap::new());
    'spans: for (d, digest) in mine {
        for k in 0..left.len() {
            let (t, their_digest) = left[k];
            if their_digest == digest && same_bytes(me, d, them, t)? {
                left.remove(k);
                continue 'spans;
            }
        }
        if d.end - d.start == RECORD_LEN {
            records.insert(d.start, me.record_bytes(d)?);
        }
        out.push(*d);
    }
    Ok((out, records))
}

/// The next valid record of a stream (its offset, the record and its bytes), counted
/// in `read` with the damaged spans before it.
fn next_record<R: Read>(
    stream: &mut Stream<R>,
    read: &mut Streamed,
) -> Result<Option<(usize, Record, [u8; RECORD_LEN])>, LogError> {
    while let Some(item) = stream.next_item()? {
        match item {
            Item::Record { at, record, bytes } => {
                read.records += 1;
                return Ok(Some((at, record, bytes)));
            }
            Item::Damage(d) => read.damage.push(d),
        }
    }
    Ok(None)
}

/// The record differences kept: the first `shown` in the order of the logs (by the
/// first offset either log has, then in the order they were found), and the count of
/// each kind.
struct Listing {
    shown: usize,
    found: u64,
    kept: BTreeMap<(Option<usize>, u64), RecordDifference>,
    counts: [usize; 5],
}

impl Listing {
    fn add(&mut self, r: RecordDifference) {
        self.counts[r.change as usize] += 1;
        self.kept.insert((r.a_offset.or(r.b_offset), self.found), r);
        self.found += 1;
        if self.kept.len() > self.shown {
            self.kept.pop_last();
        }
    }

    fn count(&self, c: Change) -> usize {
        self.counts[c as usize]
    }
}

/// A damaged span as the diff names it.
fn span_text(d: &Damage) -> String {
    format!("bytes {}..{} ({})", d.start, d.end, d.error)
}

/// The damaged spans of each log that no byte-identical span of the other matches, and
/// the bytes of those of one record's length by offset (taken out as the records of
/// the other log at their offsets are paired with them).
#[derive(Default)]
struct Unmatched {
    a: Vec<Damage>,
    b: Vec<Damage>,
    a_records: SpanBytes,
    b_records: SpanBytes,
}

/// What a pass over both logs found besides the record differences.
struct Pass {
    records_same: usize,
    a: Streamed,
    b: Streamed,
    a_head: Vec<u8>,
    b_head: Vec<u8>,
}

/// One pass over both logs, the records aligned by sequence number: merged in the order
/// of the logs, a record whose sequence the other log reaches later is only in its own
/// log; a record only in one log at the offset of an unmatched damaged span of the
/// other of one record's length is that span, compared field by field with it.
fn merge<R: Read + Seek>(
    a: &mut Side<R>,
    b: &mut Side<R>,
    chunk: usize,
    unmatched: &mut Unmatched,
    listing: &mut Listing,
) -> Result<Pass, LogError> {
    a.source.seek(SeekFrom::Start(0)).map_err(a.io())?;
    b.source.seek(SeekFrom::Start(0)).map_err(b.io())?;
    let mut sa = Stream::new(&mut a.source, a.name.clone(), chunk)?;
    let mut sb = Stream::new(&mut b.source, b.name.clone(), chunk)?;
    let (a_period, b_period) = (sa.header().tick_period_us, sb.header().tick_period_us);
    let (a_head, b_head) = (sa.header_bytes().to_vec(), sb.header_bytes().to_vec());
    let mut read_a = Streamed {
        header: *sa.header(),
        records: 0,
        damage: Vec::new(),
        file_bytes: 0,
    };
    let mut read_b = read_a.clone();
    read_b.header = *sb.header();
    let (mut x, mut y) = (
        next_record(&mut sa, &mut read_a)?,
        next_record(&mut sb, &mut read_b)?,
    );
    let mut records_same = 0;
    let Unmatched {
        a: a_damaged,
        b: b_damaged,
        a_records,
        b_records,
    } = unmatched;
    // A record only in one log, or (a damaged span of the other log at its offset, not
    // matched by bytes) that span compared field by field with it.
    let only = |at: usize, r: &Record, bytes: &[u8], in_a: bool, damaged: Option<Vec<u8>>| {
        let (period, holder) = if in_a {
            (a_period, "a")
        } else {
            (b_period, "b")
        };
        let what = describe(r, period);
        let Some(theirs) = damaged else {
            return RecordDifference {
                change: if in_a {
                    Change::OnlyInA
                } else {
                    Change::OnlyInB
                },
                sequence: Some(r.sequence),
                a_offset: in_a.then_some(at),
                b_offset: (!in_a).then_some(at),
                what,
                fields: Vec::new(),
            };
        };
        let (spans, change) = if in_a {
            (&*b_damaged, Change::DamagedInB)
        } else {
            (&*a_damaged, Change::DamagedInA)
        };
        let text = spans
            .iter()
            .find(|d| d.start == at)
            .map_or_else(String::new, span_text);
        let fields = if in_a {
            compare_fields(Some(bytes), Some(&theirs), &record_fields())
        } else {
            compare_fields(Some(&theirs), Some(bytes), &record_fields())
        };
        RecordDifference {
            change,
            sequence: Some(r.sequence),
            a_offset: Some(at),
            b_offset: Some(at),
            what: format!("{text}; {holder} has {what}"),
            fields,
        }
    };
    loop {
        match (&x, &y) {
            (Some((i, p, bp)), Some((j, q, bq))) if p.sequence == q.sequence => {
                if bp == bq {
                    records_same += 1;
                } else {
                    listing.add(RecordDifference {
                        change: Change::Changed,
                        sequence: Some(p.sequence),
                        a_offset: Some(*i),
                        b_offset: Some(*j),
                        what: describe(p, a_period),
                        fields: compare_fields(Some(bp), Some(bq), &record_fields()),
                    });
                }
                (x, y) = (
                    next_record(&mut sa, &mut read_a)?,
                    next_record(&mut sb, &mut read_b)?,
                );
            }
            (Some((i, p, bp)), Some((_, q, _))) if before(p.sequence, q.sequence) => {
                listing.add(only(*i, p, bp, true, b_records.remove(i)));
                x = next_record(&mut sa, &mut read_a)?;
            }
            (Some((i, p, bp)), None) => {
                listing.add(only(*i, p, bp, true, b_records.remove(i)));
                x = next_record(&mut sa, &mut read_a)?;
            }
            (_, Some((j, q, bq))) => {
                listing.add(only(*j, q, bq, false, a_records.remove(j)));
                y = next_record(&mut sb, &mut read_b)?;
            }
            (None, None) => break,
        }
    }
    (read_a.file_bytes, read_b.file_bytes) = (sa.file_bytes(), sb.file_bytes());
    Ok(Pass {
        records_same,
        a: read_a,
        b: read_b,
        a_head,
        b_head,
    })
}

/// Compares two logs, read in chunks of `chunk` bytes: the header field by field, the
/// records by sequence number (a record only in one log is named once, not as a shift
/// of every later one), the damaged spans by their bytes; the first 20 record
/// differences listed, or every one when `all`. Memory is flat in the logs' length:
/// what grows is the list of damaged spans and the differences listed. One pass over
/// both logs, and a second when a damaged span of one record's length is in one log
/// only (the record of the other log at its place is then compared with it).
///
/// # Errors
/// [`LogError`] when a log cannot be read or its header is damaged.
pub fn compare<R: Read + Seek>(
    (a, a_name): (R, String),
    (b, b_name): (R, String),
    all: bool,
    chunk: usize,
) -> Result<Comparison, LogError> {
    let mut a = Side {
        source: a,
        name: a_name,
    };
    let mut b = Side {
        source: b,
        name: b_name,
    };
    let listing = || Listing {
        shown: if all { usize::MAX } else { SHOWN },
        found: 0,
        kept: BTreeMap::new(),
        counts: [0; 5],
    };
    let mut found = listing();
    let mut unmatched = Unmatched::default();
    let mut pass = merge(&mut a, &mut b, chunk, &mut unmatched, &mut found)?;
    let digests = |side: &mut Side<R>, spans: &[Damage]| -> Result<Spans, LogError> {
        spans.iter().map(|d| Ok((*d, side.digest(d)?))).collect()
    };
    let a_spans = digests(&mut a, &pass.a.damage)?;
    let b_spans = digests(&mut b, &pass.b.damage)?;
    let (a_damaged, a_records) = unmatched_spans(&a_spans, &mut a, &b_spans, &mut b)?;
    let (b_damaged, b_records) = unmatched_spans(&b_spans, &mut b, &a_spans, &mut a)?;
    unmatched = Unmatched {
        a: a_damaged,
        b: b_damaged,
        a_records,
        b_records,
    };
    if !unmatched.a_records.is_empty() || !unmatched.b_records.is_empty() {
        found = listing();
        pass = merge(&mut a, &mut b, chunk, &mut unmatched, &mut found)?;
    }
    // The spans no record of the other log was paired with, a's then b's.
    let paired = |d: &Damage, left: &SpanBytes| {
        d.end - d.start == RECORD_LEN && !left.contains_key(&d.start)
    };
    let a_left = unmatched
        .a
        .iter()
        .filter(|d| !paired(d, &unmatched.a_records))
        .map(|d| (d, true));
    let b_left = unmatched
        .b
        .iter()
        .filter(|d| !paired(d, &unmatched.b_records))
        .map(|d| (d, false));
    for (d, in_a) in a_left.chain(b_left) {
        found.add(RecordDifference {
            change: if in_a {
                Change::DamagedInA
            } else {
                Change::DamagedInB
            },
            sequence: None,
            a_offset: in_a.then_some(d.start),
            b_offset: (!in_a).then_some(d.start),
            what: span_text(d),
            fields: Vec::new(),
        });
    }
    Ok(Comparison {
        identical: identical(&mut a, &mut b)?,
        a_bytes: pass.a.file_bytes,
        b_bytes: pass.b.file_bytes,
        a_records: pass.a.records,
        b_records: pass.b.records,
        header: compare_fields(Some(&pass.a_head), Some(&pass.b_head), &header_fields()),
        records_same: pass.records_same,
        changed: found.count(Change::Changed),
        only_in_a: found.count(Change::OnlyInA),
        only_in_b: found.count(Change::OnlyInB),
        damaged: found.count(Change::DamagedInA) + found.count(Change::DamagedInB),
        records: found.kept.into_values().collect(),
    })
}

/// [`compare`] of two log files, read in chunks of 1 MiB.
///
/// # Errors
/// [`LogError`] when a file cannot be read or its header is damaged (a's first).
pub fn compare_files(a: &Path, b: &Path, all: bool) -> Result<Comparison, LogError> {
    let open = |path: &Path| -> Result<(BufReader<std::fs::File>, String), LogError> {
        let name = path.display().to_string();
        let io = |source| LogError::Io {
            path: name.clone(),
            source,
        };
        let mut file = BufReader::new(std::fs::File::open(path).map_err(io)?);
        Stream::new(&mut file, name.clone(), HEADER_LEN)?;
        file.rewind().map_err(io)?;
        Ok((file, name))
    };
    let a = open(a)?;
    let b = open(b)?;
    compare(a, b, all, CHUNK)
}

/// Where a record difference is, as text: `byte 228`, `byte 436 in a, 488 in b`.
fn place(r: &RecordDifference) -> String {
    match (r.a_offset, r.b_offset) {
        (Some(x), Some(y)) if x == y => format!("byte {x}"),
        (Some(x), Some(y)) => format!("byte {x} in a, {y} in b"),
        (Some(x), None) | (None, Some(x)) => format!("byte {x}"),
        (None, None) => String::new(),
    }
}

/// The differences between two logs as text (the record differences `c` lists); `None`
/// when they are identical byte for byte.
pub fn diff(c: &Comparison) -> Option<String> {
    if c.identical {
        return None;
    }
    let mut s = format!(
        "logs differ: {} header fields; records by sequence number: {} changed, {} only in a, \
         {} only in b, {} damaged spans, {} the same (a {} bytes, {} records; b {} bytes, {} records)\n",
        c.header.len(),
        c.changed,
        c.only_in_a,
        c.only_in_b,
        c.damaged,
        c.records_same,
        c.a_bytes,
        c.a_records,
        c.b_bytes,
        c.b_records
    );
    for d in &c.header {
        s += &format!("  header {}: a {}, b {}\n", d.field, d.a, d.b);
    }
    for r in &c.records {
        let sequence = r
            .sequence
            .map_or_else(String::new, |n| format!("sequence {n}, "));
        s += &format!(
            "  {}: {sequence}{}: {}\n",
            r.change.name(),
            place(r),
            r.what
        );
        for f in &r.fields {
            s += &format!("      {}: a {}, b {}\n", f.field, f.a, f.b);
        }
    }
    let listed = c.records.len();
    let total = c.changed + c.only_in_a + c.only_in_b + c.damaged;
    if total > listed {
        s += &format!(
            "  … and {} more records (-v lists every one)\n",
            total - listed
        );
    }
    if total == 0 && c.header.is_empty() {
        s += "  the same records, header and damaged bytes, in another order\n";
    }
    Some(s.trim_end().to_owned())
}

/// The comparison as JSON.
pub fn diff_json(c: &Comparison) -> String {
    serde_json::to_string_pretty(c).unwrap_or_default() + "\n"
}
