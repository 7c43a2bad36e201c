//! Every bad model file ends in a message that names the file, the field and the problem.
//! (Parsing only: no Symbolica here.)

use biped_codegen::Model;

const GOOD: &str = include_str!("../../models/paper.toml");

fn check(text: &str, expect: &[&str]) {
    let err = Model::from_toml(text, Some(std::path::Path::new("models/bad.toml")))
        .expect_err("must be rejected")
        .to_string();
    assert!(err.starts_with("models/bad.toml: "), "{err}");
    // a number is at most an f64's 17 significant digits and a few zeros, never 1e300 spelt out
    let digits = err.split(|c: char| !c.is_ascii_digit()).map(str::len).max();
    assert!(digits < Some(24), "a number spelt out in {err}");
    for e in expect {
        assert!(err.contains(e), "message {err:?} should mention {e:?}");
    }
}

#[test]
fn the_paper_model_is_valid() {
    let m = Model::from_toml(GOOD, None).unwrap();
    assert_eq!(m.name, "paper");
    assert!((m.total_mass() - 70.4).abs() < 1e-12);
}

#[test]
fn bad_model_files_are_named_in_the_message() {
    let cases: &[(&str, &str, &[&str])] = &[
        (
            "mass = 5.0\nlength = 0.5\nradius = 0.05",
            "mass = -5.0\nlength = 0.5\nradius = 0.05",
            &["shank.mass", "-5", "greater than zero"],
        ),
        (
            "mass = 5.0\nlength = 0.5\nradius = 0.05",
            "mass = 5.0\nlength = 0.0\nradius = 0.05",
            &["shank.length", "greater than zero"],
        ),
        (
            "mass = 5.0\nlength = 0.5\nradius = 0.05",
            "mass = 5.0\nlength = 0.5\nradius = 0.05\nmas = 1.0",
            &["unknown field", "mas"],
        ),
        (
            "mass = 5.0\nlength = 0.5\nradius = 0.05",
            "mass = 5.0\nlength = 0.5",
            &["shank.radius", "inertia"],
        ),
        (
            "mass = 5.0\nlength = 0.5\nradius = 0.05",
            "mass = nan\nlength = 0.5\nradius = 0.05",
            &["shank.mass", "finite"],
        ),
        (
            "mass = 5.0\nlength = 0.5\nradius = 0.05",
            "mass = 5.0\nlength = 0.5\nradius = 0.05\ncom = 0.7",
            &["shank.com", "between 0 and"],
        ),
        (
            "x_min = -0.05\nx_max = 0.2",
            "x_min = 0.3\nx_max = 0.2",
            &["footprint", "x_min must be smaller"],
        ),
        ("gravity = 9.81", "gravity = inf", &["gravity", "finite"]),
        // a huge number is shown as 1e300, not as its 301 digits
        (
            "mass = 5.0\nlength = 0.5\nradius = 0.05",
            "mass = 1e300\nlength = 0.5\nradius = 0.05",
            &["shank.mass` = 1e300 is invalid"],
        ),
        ("gravity = 9.81", "gravity = 9.81 9", &["line", "column"]),
        (
            "name = \"paper\"",
            "name = \"Paper Model\"",
            &["name", "identifier"],
        ),
        (
            "inertia = 0.0010833333333333333",
            "inertia = -1.0",
            &["foot.inertia"],
        ),
    ];
    for (from, to, expect) in cases {
        assert!(GOOD.contains(from), "case text {from:?} not in the model");
        check(&GOOD.replacen(from, to, 1), expect);
    }
    check(
        &GOOD.replace("[trunk]", "[torso]"),
        &["unknown field", "torso"],
    );
}
