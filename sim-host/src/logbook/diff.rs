use super::Log;
use super::layout::{Field, Kind, header_fields, record_fields, value};
use serde::Serialize;
use tether_controller::log::{HEADER_LEN, RECORD_LEN};

/// Differences listed in full; the rest are counted.
const SHOWN: usize = 20;

/// One field that differs between two logs.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Difference {
    /// `header`, or `record N` (the N-th record-length slot after the header).
    pub place: String,
    /// Byte offset of the field in the files.
    pub offset: usize,
    /// Field name (`rate_m_s`, `reserved`, `crc`, …).
    pub field: String,
    /// The value in the first log (`-` where it has no such bytes).
    pub a: String,
    /// The value in the second.
    pub b: String,
}

/// Two logs compared byte for byte, every byte by the field it belongs to.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Comparison {
    /// Whether the files are identical byte for byte.
    pub identical: bool,
    /// Length of the first file, bytes.
    pub a_bytes: usize,
    /// Length of the second.
    pub b_bytes: usize,
    /// Fields that differ, in file order (the first 20, `SHOWN`).
    pub differences: Vec<Difference>,
    /// Fields that differ in all.
    pub fields_differing: usize,
    /// Record slots with at least one differing byte.
    pub records_differing: usize,
}

/// Compares every byte of the fields of `fields` at `base` in both files.
fn compare_fields(
    a: &[u8],
    b: &[u8],
    base: usize,
    place: &str,
    fields: &[Field],
) -> Vec<Difference> {
    let mut out = Vec::new();
    for (name, range, kind) in fields {
        let at = base + range.start..base + range.end;
        let (x, y) = (a.get(at.clone()), b.get(at.clone()));
        if x == y {
            continue;
        }
        let show = |bytes: Option<&[u8]>| bytes.map_or_else(|| "-".to_owned(), |v| value(*kind, v));
        out.push(Difference {
            place: place.to_owned(),
            offset: at.start,
            field: (*name).to_owned(),
            a: show(x),
            b: show(y),
        });
    }
    out
}

/// Compares two logs' bytes: the header field by field, then each record-length slot
/// field by field (reserved bytes, sync words and CRCs included), then any bytes one file
/// has beyond the other's last whole slot.
pub fn compare(a: &Log, b: &Log) -> Comparison {
    compare_listing(a, b, SHOWN)
}

/// [`compare`], listing the first `shown` differences.
fn compare_listing(a: &Log, b: &Log, shown: usize) -> Comparison {
    let (x, y) = (&a.bytes[..], &b.bytes[..]);
    let mut all = compare_fields(x, y, 0, "header", &header_fields());
    let mut records_differing = 0;
    let longest = x.len().max(y.len());
    let slots = longest.saturating_sub(HEADER_LEN).div_ceil(RECORD_LEN);
    for i in 0..slots {
        let base = HEADER_LEN + i * RECORD_LEN;
        if x.get(base..(base + RECORD_LEN).min(x.len()))
            == y.get(base..(base + RECORD_LEN).min(y.len()))
        {
            continue;
        }
        let found = compare_fields(x, y, base, &format!("record {i}"), &record_fields());
        records_differing += 1;
        if found.is_empty() {
            // A partial slot at the end of one file: its bytes, as raw bytes.
            let tail = |f: &[u8]| {
                f.get(base..)
                    .map(|t| value(Kind::Bytes, t))
                    .unwrap_or_else(|| "-".to_owned())
            };
            all.push(Difference {
                place: format!("record {i}"),
                offset: base,
                field: "partial record".to_owned(),
                a: tail(x),
                b: tail(y),
            });
        } else {
            all.extend(found);
        }
    }
    let fields_differing = all.len();
    all.truncate(shown);
    Comparison {
        identical: x == y,
        a_bytes: x.len(),
        b_bytes: y.len(),
        differences: all,
        fields_differing,
        records_differing,
    }
}

/// The differences between two logs as text (the first 20, or every one when `all`);
/// `None` when they are identical byte for byte.
pub fn diff(a: &Log, b: &Log, all: bool) -> Option<String> {
    let c = compare_listing(a, b, if all { usize::MAX } else { SHOWN });
    if c.identical {
        return None;
    }
    let mut s = format!(
        "logs differ: {} fields in the header and {} records ({} and {} bytes)\n",
        c.differences.iter().filter(|d| d.place == "header").count(),
        c.records_differing,
        c.a_bytes,
        c.b_bytes
    );
    for d in &c.differences {
        s += &format!(
            "  {} {} (byte {}): a {}, b {}\n",
            d.place, d.field, d.offset, d.a, d.b
        );
    }
    if c.fields_differing > c.differences.len() {
        s += &format!(
            "  … and {} more fields\n",
            c.fields_differing - c.differences.len()
        );
    }
    Some(s.trim_end().to_owned())
}

/// The comparison as JSON.
pub fn diff_json(a: &Log, b: &Log) -> String {
    serde_json::to_string_pretty(&compare(a, b)).unwrap_or_default() + "\n"
}
