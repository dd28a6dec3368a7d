use super::Log;
use super::layout::{Field, header_fields, record_fields, value};
use super::{mode_name, reason_name, seconds};
use serde::Serialize;
use std::collections::VecDeque;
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

/// The bytes of record `i` of `log`.
fn record_bytes(log: &Log, i: usize) -> &[u8] {
    let at = log.offsets[i];
    log.bytes.get(at..at + RECORD_LEN).unwrap_or(&[])
}

/// The bytes of a damaged span.
fn span_bytes<'l>(log: &'l Log, d: &Damage) -> &'l [u8] {
    log.bytes.get(d.start..d.end).unwrap_or(&[])
}

/// The records aligned by sequence number: merged in the order of the logs, a record
/// whose sequence the other log reaches later is only in its own log.
fn align_records(a: &Log, b: &Log, out: &mut Vec<RecordDifference>) -> usize {
    let (mut i, mut j, mut same) = (0, 0, 0);
    let period = a.header.tick_period_us;
    let only = |log: &Log, k: usize, change| {
        let r = &log.records[k];
        let at = Some(log.offsets[k]);
        let in_a = change == Change::OnlyInA;
        RecordDifference {
            change,
            sequence: Some(r.sequence),
            a_offset: at.filter(|_| in_a),
            b_offset: at.filter(|_| !in_a),
            what: describe(r, log.header.tick_period_us),
            fields: Vec::new(),
        }
    };
    while i < a.records.len() || j < b.records.len() {
        let (x, y) = (a.records.get(i), b.records.get(j));
        match (x, y) {
            (Some(x), Some(y)) if x.sequence == y.sequence => {
                let (bx, by) = (record_bytes(a, i), record_bytes(b, j));
                if bx == by {
                    same += 1;
                } else {
                    out.push(RecordDifference {
                        change: Change::Changed,
                        sequence: Some(x.sequence),
                        a_offset: Some(a.offsets[i]),
                        b_offset: Some(b.offsets[j]),
                        what: describe(x, period),
                        fields: compare_fields(Some(bx), Some(by), &record_fields()),
                    });
                }
                (i, j) = (i + 1, j + 1);
            }
            (Some(x), Some(y)) if before(x.sequence, y.sequence) => {
                out.push(only(a, i, Change::OnlyInA));
                i += 1;
            }
            (Some(_), None) => {
                out.push(only(a, i, Change::OnlyInA));
                i += 1;
            }
            (_, Some(_)) => {
                out.push(only(b, j, Change::OnlyInB));
                j += 1;
            }
            (None, None) => break,
        }
    }
    same
}

/// The damaged spans of `log` without a byte-identical span (in order) in `other`; a
/// span of one record's length is compared field by field with the record `other` has
/// only there (same offset), so a flipped bit reads as the field it changed.
fn damage_differences(
    log: &Log,
    other: &Log,
    in_a: bool,
    records: &mut [RecordDifference],
) -> Vec<RecordDifference> {
    let mut theirs: VecDeque<&[u8]> = other.damage.iter().map(|d| span_bytes(other, d)).collect();
    let mut out = Vec::new();
    for d in &log.damage {
        let bytes = span_bytes(log, d);
        if let Some(k) = theirs.iter().position(|t| *t == bytes) {
            theirs.remove(k);
            continue;
        }
        let what = format!("bytes {}..{} ({})", d.start, d.end, d.error);
        let (change, counterpart) = if in_a {
            (Change::DamagedInA, Change::OnlyInB)
        } else {
            (Change::DamagedInB, Change::OnlyInA)
        };
        // The record the other log has in this span's place, if it is only there.
        let paired = (d.end - d.start == RECORD_LEN)
            .then(|| {
                records.iter_mut().find(|r| {
                    r.change == counterpart
                        && (if in_a { r.b_offset } else { r.a_offset }) == Some(d.start)
                })
            })
            .flatten();
        let Some(record) = paired else {
            out.push(RecordDifference {
                change,
                sequence: None,
                a_offset: in_a.then_some(d.start),
                b_offset: (!in_a).then_some(d.start),
                what,
                fields: Vec::new(),
            });
            continue;
        };
        let theirs = other.bytes.get(d.start..d.end);
        let fields = if in_a {
            compare_fields(Some(bytes), theirs, &record_fields())
        } else {
            compare_fields(theirs, Some(bytes), &record_fields())
        };
        record.change = change;
        record.what = format!(
            "{what}; {} has {}",
            if in_a { "b" } else { "a" },
            record.what
        );
        if in_a {
            record.a_offset = Some(d.start);
        } else {
            record.b_offset = Some(d.start);
        }
        record.fields = fields;
    }
    out
}

/// Compares two logs: the header field by field, the records by sequence number (a
/// record only in one log is named once, not as a shift of every later one), the
/// damaged spans by their bytes.
pub fn compare(a: &Log, b: &Log) -> Comparison {
    compare_listing(a, b, SHOWN)
}

/// [`compare`], listing the first `shown` record differences.
fn compare_listing(a: &Log, b: &Log, shown: usize) -> Comparison {
    let header = compare_fields(
        a.bytes.get(..HEADER_LEN),
        b.bytes.get(..HEADER_LEN),
        &header_fields(),
    );
    let mut records = Vec::new();
    let records_same = align_records(a, b, &mut records);
    let mut damaged = damage_differences(a, b, true, &mut records);
    damaged.extend(damage_differences(b, a, false, &mut records));
    records.extend(damaged);
    let count = |c: Change| records.iter().filter(|r| r.change == c).count();
    let (changed, only_in_a, only_in_b) = (
        count(Change::Changed),
        count(Change::OnlyInA),
        count(Change::OnlyInB),
    );
    let damaged = count(Change::DamagedInA) + count(Change::DamagedInB);
    // In the order of the logs: by the first offset either log has.
    records.sort_by_key(|r| r.a_offset.or(r.b_offset));
    records.truncate(shown);
    Comparison {
        identical: a.bytes == b.bytes,
        a_bytes: a.bytes.len(),
        b_bytes: b.bytes.len(),
        a_records: a.records.len(),
        b_records: b.records.len(),
        header,
        records_same,
        changed,
        only_in_a,
        only_in_b,
        damaged,
        records,
    }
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

/// The differences between two logs as text (the first 20 records, or every one when
/// `all`); `None` when they are identical byte for byte.
pub fn diff(a: &Log, b: &Log, all: bool) -> Option<String> {
    let c = compare_listing(a, b, if all { usize::MAX } else { SHOWN });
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

/// The comparison as JSON (every record difference).
pub fn diff_json(a: &Log, b: &Log) -> String {
    serde_json::to_string_pretty(&compare_listing(a, b, usize::MAX)).unwrap_or_default() + "\n"
}
