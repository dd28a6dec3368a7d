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

/// The problems a scenario was refused for, as (key, value) pairs; panics on any other
/// error.
fn invalid(err: &ScenarioError) -> Vec<(String, Option<String>)> {
    match err {
        ScenarioError::Invalid(found) => found
            .iter()
            .map(|v| (v.field.clone(), v.value.clone()))
            .collect(),
        other => panic!("not a range error: {other}"),
    }
}

fn keys(err: &ScenarioError) -> Vec<String> {
    invalid(err).into_iter().map(|(k, _)| k).collect()
}

/// An out-of-range value names the field, its line, the value and the allowed range.
#[test]
fn out_of_range_value_names_field_line_and_range() {
    let err = raise_with("lambda1 = 0.5", "lambda1 = 1.5").unwrap_err();
    let expected = ScenarioError::Invalid(vec![InvalidValue {
        field: "tether.lambda1".into(),
        line: Some(line_of_text("lambda1 = 0.5")),
        value: Some("1.5".into()),
        allowed: "(0, 1)".into(),
    }]);
    assert_eq!(err, expected);
    assert!(err.to_string().contains("`tether.lambda1` = 1.5"), "{err}");
}

/// l_max must stay below a tenth of the perigee radius (the plant) and above l_min (the
/// controller), and the initial length inside the range.
#[test]
fn tether_lengths_are_checked_against_each_other_and_the_orbit() {
    let err = raise_with("length_max_m = 180_000.0", "length_max_m = 900_000.0").unwrap_err();
    assert!(
        keys(&err).contains(&"tether.length_max_m".to_owned()),
        "{err}"
    );
    let err = raise_with("length_min_m = 20_000.0", "length_min_m = 200_000.0").unwrap_err();
    assert_eq!(
        keys(&err),
        ["tether.length_m", "tether.length_max_m"],
        "{err}"
    );
    let err = raise_with("length_m = 180_000.0", "length_m = 10_000.0").unwrap_err();
    assert_eq!(keys(&err), ["tether.length_m"], "{err}");
}

/// NaN is refused like any out-of-range value.
#[test]
fn nan_is_refused() {
    let err = raise_with("eccentricity = 0.024", "eccentricity = nan").unwrap_err();
    assert_eq!(
        invalid(&err),
        [("orbit.eccentricity".to_owned(), Some("NaN".to_owned()))],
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
        matches!(&err, ScenarioError::Invalid(v) if v.len() == 1 && v[0].field == "telecommand[0].at_s" && v[0].line.is_some()),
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
        matches!(&err, ScenarioError::Invalid(v) if v[0].field == "telecommand[0].target" && v[0].allowed == "[4000, 10000]"),
        "{err}"
    );
    let err = with("target = 4000.0\n", "").unwrap_err();
    assert_eq!(
        invalid(&err),
        [("telecommand[0].target".to_owned(), None)],
        "{err}"
    );
}

/// An unknown built-in name says how to list them.
#[test]
fn unknown_builtin_points_to_the_listing() {
    let err = builtin("raise-everything").unwrap_err();
    assert!(err.to_string().contains("tether-sim scenarios"), "{err}");
}

/// The controller's ranges, on the value in the controller's f32, with the key that sets
/// the field: each case the controller refused after the scenario had accepted it.
#[test]
fn controller_ranges_are_the_scenarios() {
    let cases = [
        (
            "rate_max_m_s = 400.0",
            "rate_max_m_s = 1.0e5",
            "winch.rate_max_m_s",
            "[0.001, 10000]",
        ),
        (
            "lambda1 = 0.5",
            "lambda1 = 1.0e-300",
            "tether.lambda1",
            "(0, 1)",
        ),
        (
            "length_min_m = 20_000.0",
            "length_min_m = 180_000.0",
            "tether.length_max_m",
            "(180000, 667813.7]",
        ),
        (
            "tension_max_n = 1.0e9",
            "tension_max_n = 1.0e39",
            "controller.tension_max_n",
            "(0, 3.4028235e38]",
        ),
        (
            "seed = 1",
            "seed = 1\n[body]\nmu_m3_s2 = 1.0e300",
            "body.mu_m3_s2",
            "(0, 1e25)",
        ),
        (
            "tension_max_n = 1.0e9",
            "tension_max_n = 1.0e9\naveraging_ratio_min = 1.0e308",
            "controller.averaging_ratio_min",
            "[1, 3.4028235e38]",
        ),
    ];
    for (from, to, key, allowed) in cases {
        let err = raise_with(from, to).unwrap_err();
        let ScenarioError::Invalid(found) = &err else {
            panic!("{err}");
        };
        let hit = found
            .iter()
            .find(|v| v.field == key)
            .unwrap_or_else(|| panic!("{key}: {err}"));
        assert_eq!(hit.allowed, allowed, "{err}");
        assert!(hit.line.is_some(), "{err}");
        assert!(
            controller_config(
                &toml::from_str(&builtin_text("raise-apsides").unwrap().replacen(from, to, 1))
                    .unwrap()
            )
            .validate()
            .is_err()
        );
    }
    // 1e-300 is inside (0, 1) as written: the message says what the controller gets.
    let err = raise_with("lambda1 = 0.5", "lambda1 = 1.0e-300").unwrap_err();
    assert!(
        err.to_string()
            .contains("1e-300 (0 in the controller's f32)"),
        "{err}"
    );
}

/// Three bad values are reported together, in file order, each with its line.
#[test]
fn every_error_is_reported_at_once() {
    let text = builtin_text("raise-apsides")
        .unwrap()
        .replacen("lambda1 = 0.5", "lambda1 = 1.5", 1)
        .replacen("rate_max_m_s = 400.0", "rate_max_m_s = 2.0e4", 1)
        .replacen("tension_max_n = 1.0e9", "tension_max_n = -1.0", 1);
    let err = Scenario::from_toml(&text).unwrap_err();
    assert_eq!(
        keys(&err),
        [
            "tether.lambda1",
            "winch.rate_max_m_s",
            "controller.tension_max_n"
        ],
        "{err}"
    );
    let ScenarioError::Invalid(found) = &err else {
        unreachable!()
    };
    assert!(found.windows(2).all(|w| w[0].line < w[1].line), "{err}");
    assert!(
        err.to_string().starts_with("3 values are invalid:"),
        "{err}"
    );
}

/// A `select` of a mode that takes a target and has none is refused with its line (the
/// line of its `[[telecommand]]`); a target for a mode that takes none is refused too.
#[test]
fn select_without_a_target_is_refused() {
    let text = builtin_text("spin-up").unwrap();
    let err = Scenario::from_toml(&text.replacen("target = 1.0\n", "", 1)).unwrap_err();
    let ScenarioError::Invalid(found) = &err else {
        panic!("{err}");
    };
    assert_eq!(found.len(), 1, "{err}");
    assert_eq!(found[0].field, "telecommand[0].target");
    assert_eq!(found[0].value, None);
    assert_eq!(
        found[0].line,
        Some(line_of(text, text.find("[[telecommand]]").unwrap())),
        "{err}"
    );
    assert!(
        err.to_string()
            .contains("is missing: needs a target spin rate"),
        "{err}"
    );
    let err = raise_with(
        "mode = \"raise-apsides\"",
        "mode = \"raise-apsides\"\ntarget = 1.0",
    )
    .unwrap_err();
    assert_eq!(keys(&err), ["telecommand[0].target"], "{err}");
}

/// Orbits that are not physical: a perigee of 1e120 m (the run never finished), a
/// perigee of 10 km with a 180 km tether (the lower end mass 80 km below the surface),
/// and an apogee beyond 100 body radii.
#[test]
fn unphysical_orbits_are_refused() {
    let perigee = "perigee_altitude_m = 453_863.0";
    for bad in ["1.0e120", "10_000.0", "90_000.0"] {
        let err = raise_with(perigee, &format!("perigee_altitude_m = {bad}")).unwrap_err();
        assert!(
            keys(&err).contains(&"orbit.perigee_altitude_m".to_owned()),
            "{bad}: {err}"
        );
        assert!(err.to_string().contains("(90000, "), "{err}");
    }
    assert!(raise_with(perigee, "perigee_altitude_m = 900_001.0").is_ok());
    // e = 0.024: r_p at most 100 R × 0.976/1.024 = 6.079e8 m.
    let err = raise_with(perigee, "perigee_altitude_m = 6.1e8").unwrap_err();
    assert_eq!(keys(&err), ["orbit.perigee_altitude_m"], "{err}");
    assert!(raise_with(perigee, "perigee_altitude_m = 6.0e8").is_ok());
}

/// The perigee is compared with the surface as radii, as the plant compares them: with a
/// body radius of 3.4e38 m (the largest `f32`) an altitude of 454 km vanishes in the sum
/// and the mass center would start on the surface (found by the parity property test).
#[test]
fn perigee_lost_against_a_huge_radius_is_refused() {
    let err = raise_with("seed = 1", "seed = 1\n[body]\nradius_m = 3.4e38").unwrap_err();
    assert!(
        keys(&err).contains(&"orbit.perigee_altitude_m".to_owned()),
        "{err}"
    );
}
