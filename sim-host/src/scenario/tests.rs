use super::check::line_of;
use super::*;

/// Every built-in scenario parses, validates and round-trips through its resolved TOML.
#[test]
fn builtins_parse_and_round_trip() {
    for (name, text) in BUILTIN {
        let s = Scenario::from_toml(text).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(&s.name, name);
        let again = Scenario::from_toml(&s.to_toml().unwrap()).unwrap();
        assert_eq!(again, s, "{name}");
    }
}

fn raise_with(from: &str, to: &str) -> Result<Scenario, ScenarioError> {
    let text = builtin_text("raise-apsides").unwrap();
    assert!(text.contains(from), "fixture line `{from}` missing");
    Scenario::from_toml(&text.replacen(from, to, 1))
}

fn line_of_text(needle: &str) -> usize {
    let text = builtin_text("raise-apsides").unwrap();
    line_of(text, text.find(needle).unwrap())
}

/// An out-of-range value names the field, its line, the value and the allowed range.
#[test]
fn out_of_range_value_names_field_line_and_range() {
    let err = raise_with("lambda1 = 0.5", "lambda1 = 1.5").unwrap_err();
    let expected = ScenarioError::Invalid {
        field: "tether.lambda1".into(),
        line: Some(line_of_text("lambda1 = 0.5")),
        value: "1.5".into(),
        allowed: "(0, 1)".into(),
    };
    assert_eq!(err, expected);
    assert!(err.to_string().contains("`tether.lambda1` = 1.5"), "{err}");
}

/// l_max must stay below a tenth of the perigee radius, l_min below l_max, and the
/// initial length inside the range.
#[test]
fn tether_lengths_are_checked_against_each_other_and_the_orbit() {
    let err = raise_with("length_max_m = 180_000.0", "length_max_m = 900_000.0").unwrap_err();
    assert!(
        matches!(&err, ScenarioError::Invalid { field, .. } if field == "tether.length_max_m"),
        "{err}"
    );
    let err = raise_with("length_min_m = 20_000.0", "length_min_m = 200_000.0").unwrap_err();
    assert!(
        matches!(&err, ScenarioError::Invalid { field, .. } if field == "tether.length_max_m"),
        "{err}"
    );
    let err = raise_with("length_m = 180_000.0", "length_m = 10_000.0").unwrap_err();
    assert!(
        matches!(&err, ScenarioError::Invalid { field, .. } if field == "tether.length_m"),
        "{err}"
    );
}

/// NaN is refused like any out-of-range value.
#[test]
fn nan_is_refused() {
    let err = raise_with("eccentricity = 0.024", "eccentricity = nan").unwrap_err();
    assert!(
        matches!(&err, ScenarioError::Invalid { field, value, .. } if field == "orbit.eccentricity" && value == "NaN"),
        "{err}"
    );
}

/// Wrong types and unknown keys are parse errors with the line.
#[test]
fn wrong_type_and_unknown_key_are_parse_errors_with_line() {
    let err = raise_with("lambda1 = 0.5", "lambda1 = \"half\"").unwrap_err();
    assert!(
        matches!(err, ScenarioError::Parse { line: Some(l), .. } if l == line_of_text("lambda1 = 0.5")),
        "{err}"
    );
    let err = raise_with("seed = 1", "seed = 1\ncolour = 3").unwrap_err();
    assert!(
        matches!(&err, ScenarioError::Parse { message, .. } if message.contains("colour")),
        "{err}"
    );
}

/// Timeline entries are checked one by one and named by index.
#[test]
fn telecommand_after_the_end_is_named_by_index() {
    let err = raise_with("at_s = 10.0", "at_s = 1.0e6").unwrap_err();
    assert!(
        matches!(&err, ScenarioError::Invalid { field, line: Some(_), .. } if field == "telecommand[0].at_s"),
        "{err}"
    );
}

/// A `reel-to` target is a length checked against the tether's range (4–10 km in
/// `retrieval-energy`), not the ±100 of the other targets, and it is required.
#[test]
fn reel_to_target_is_a_length_in_the_tether_range() {
    let text = builtin_text("retrieval-energy").unwrap();
    let with = |from: &str, to: &str| {
        assert!(text.contains(from), "fixture line `{from}` missing");
        Scenario::from_toml(&text.replacen(from, to, 1))
    };
    assert!(with("target = 4000.0", "target = 9000.0").is_ok());
    let err = with("target = 4000.0", "target = 3000.0").unwrap_err();
    assert!(
        matches!(&err, ScenarioError::Invalid { field, allowed, .. } if field == "telecommand[0].target" && allowed == "[4000, 10000]"),
        "{err}"
    );
    let err = with("target = 4000.0\n", "").unwrap_err();
    assert!(
        matches!(&err, ScenarioError::Invalid { field, value, .. } if field == "telecommand[0].target" && value == "missing"),
        "{err}"
    );
}

/// An unknown built-in name says how to list them.
#[test]
fn unknown_builtin_points_to_the_listing() {
    let err = builtin("raise-everything").unwrap_err();
    assert!(err.to_string().contains("tether-sim scenarios"), "{err}");
}
