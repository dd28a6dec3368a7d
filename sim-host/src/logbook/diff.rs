use super::Log;

/// The first difference between two logs, described; `None` when they are identical.
/// Headers and records are compared by their bytes, so a NaN field equals itself.
pub fn diff(a: &Log, b: &Log) -> Option<String> {
    if a.header.encode() != b.header.encode() {
        return Some(format!(
            "headers differ:\n  a: {:?}\n  b: {:?}",
            a.header, b.header
        ));
    }
    for (i, (x, y)) in a.records.iter().zip(&b.records).enumerate() {
        if x.encode() != y.encode() {
            return Some(format!(
                "first divergence at record {i} (tick {} / {}):\n  a: {x:?}\n  b: {y:?}",
                x.tick.count(),
                y.tick.count()
            ));
        }
    }
    match a.records.len().cmp(&b.records.len()) {
        std::cmp::Ordering::Equal if a.completeness == b.completeness => None,
        std::cmp::Ordering::Equal => Some(format!(
            "same records; a is {:?}, b is {:?}",
            a.completeness, b.completeness
        )),
        _ => Some(format!(
            "identical for {} records; a has {}, b has {}",
            a.records.len().min(b.records.len()),
            a.records.len(),
            b.records.len()
        )),
    }
}
