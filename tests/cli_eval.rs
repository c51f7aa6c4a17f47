//! `hilight eval`, run as a binary: its JSON against the library and
//! hand-worked cases, and its error exits.

use glam::Vec3;
use hilight::brdf::{
    Geometry, Material, ModelKind, ModelSpec, Shader, fresnel_dielectric, intensity, lambert,
};
use serde_json::Value;
use std::process::{Command, Output};

fn hilight(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_hilight"))
        .args(args)
        .output()
        .expect("the binary runs")
}

/// Run `hilight eval ARGS`, expect success, and parse its single line of JSON.
fn eval(args: &[&str]) -> Value {
    let mut all = vec!["eval"];
    all.extend_from_slice(args);
    let out = hilight(&all);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{args:?}: {stderr}");
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert_eq!(stdout.lines().count(), 1, "{stdout}");
    serde_json::from_str(&stdout).unwrap()
}

fn number(json: &Value, key: &str) -> f32 {
    json[key]
        .as_f64()
        .unwrap_or_else(|| panic!("{key} in {json}")) as f32
}

fn failure(args: &[&str]) -> (i32, String) {
    let out = hilight(args);
    assert!(out.stdout.is_empty(), "nothing on stdout on failure");
    (
        out.status.code().unwrap(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn normal_incidence_aluminum_torrance_sparrow_is_f() {
    let json = eval(&[]);
    let f = fresnel_dielectric(1.0, 200.0);
    assert_eq!(json["model"], "torrance-sparrow");
    assert_eq!((number(&json, "d"), number(&json, "g")), (1.0, 1.0));
    assert_eq!(number(&json, "f"), f);
    assert_eq!(number(&json, "specular"), f);
    assert_eq!(number(&json, "diffuse"), 1.0);
    assert!((number(&json, "intensity") - (0.6 + 0.4 * f)).abs() < 1e-6);
    // F(1, 200) = ((n − 1)/(n + 1))² = (199/201)².
    assert!((f64::from(f) - (199.0f64 / 201.0).powi(2)).abs() < 1e-6);
}

#[test]
fn every_model_matches_the_library() {
    let (n, l, e) = (
        Vec3::new(0.1, 0.0, 2.0),
        Vec3::new(-1.0, 0.3, 1.0),
        Vec3::new(0.8, 0.0, 1.0),
    );
    let mut material = Material::preset("mgo").unwrap();
    material.pa = 0.05;
    let geometry = Geometry::new(n, l, e).unwrap();
    for kind in ModelKind::ALL {
        let json = eval(&[
            "--model",
            kind.name(),
            "--material",
            "mgo",
            "--pa",
            "0.05",
            "--normal",
            "0.1,0,2",
            "--light",
            "-1,0.3,1",
            "--eye",
            "0.8,0,1",
        ]);
        let shader = Shader::new(ModelSpec::new(kind), material).unwrap();
        let terms = shader.lobe.eval(&geometry);
        let diffuse = lambert(geometry.n_dot_l);
        assert_eq!(json["model"], kind.name());
        assert_eq!(number(&json, "diffuse"), diffuse);
        assert_eq!(number(&json, "specular"), terms.s, "{kind:?}");
        let expected = intensity(0.05, material.pd, material.ps, diffuse, terms.s);
        assert_eq!(number(&json, "intensity"), expected, "{kind:?}");
        for (key, value) in [("d", terms.d), ("g", terms.g), ("f", terms.f)] {
            match value {
                Some(v) => assert_eq!(number(&json, key), v, "{kind:?} {key}"),
                None => assert!(json[key].is_null(), "{kind:?} {key}"),
            }
        }
    }
}

#[test]
fn lambert_has_no_specular_part() {
    let json = eval(&["--model", "lambert", "--light", "1,0,1", "--pa", "0.1"]);
    let cos = std::f32::consts::FRAC_1_SQRT_2;
    assert!((number(&json, "diffuse") - cos).abs() < 1e-6);
    assert_eq!(number(&json, "specular"), 0.0);
    assert!((number(&json, "intensity") - (0.1 + 0.6 * cos)).abs() < 1e-6);
}

#[test]
fn blinn_phong_hand_worked() {
    // L at 60° and E along N: H at 30°; with c1 = 4, s = cos(30°)^4 = 9/16.
    let json = eval(&[
        "--model",
        "blinn-phong",
        "--c1",
        "4",
        "--light",
        "0.8660254,0,0.5",
    ]);
    assert!((number(&json, "specular") - 0.5625).abs() < 1e-5);
}

#[test]
fn opposite_light_and_eye_are_a_finite_zero() {
    let out = hilight(&["eval", "--light", "1,0,0.5", "--eye", "-1,0,-0.5"]);
    assert!(out.status.success());
    let json: Value = serde_json::from_slice(&out.stdout).unwrap();
    for key in ["specular", "d", "g", "f"] {
        assert_eq!(number(&json, key), 0.0, "{key}");
    }
    assert!((number(&json, "intensity") - 0.6 * 0.5 / 1.25f32.sqrt()).abs() < 1e-6);
    assert!(String::from_utf8_lossy(&out.stderr).contains("opposite"));
}

/// The note on L = −E said "H is undefined" for every model, Lambert's
/// (with no specular term) and Phong's (whose R·E needs no H) too.
#[test]
fn the_note_on_opposite_light_and_eye_fits_the_model() {
    for (model, note) in [
        ("lambert", None),
        ("phong", Some("no normal sees both above its surface")),
        ("blinn-phong", Some("so H is undefined")),
        ("torrance-sparrow", Some("so H is undefined")),
    ] {
        let args = [
            "eval",
            "--model",
            model,
            "--light",
            "1,0,0.5",
            "--eye",
            "-1,0,-0.5",
        ];
        let out = hilight(&args);
        assert!(out.status.success(), "{model}");
        let stderr = String::from_utf8_lossy(&out.stderr);
        match note {
            None => assert!(stderr.is_empty(), "{model}: {stderr}"),
            Some(note) => assert!(stderr.contains(note), "{model}: {stderr}"),
        }
        if model == "phong" {
            assert!(!stderr.contains('H'), "{stderr}");
        }
    }
}

#[test]
fn zero_vectors_exit_2_naming_the_vector() {
    for name in ["normal", "light", "eye"] {
        let flag = format!("--{name}");
        let (code, stderr) = failure(&["eval", &flag, "0,0,0"]);
        assert_eq!(code, 2);
        assert!(stderr.starts_with("error: "), "{stderr}");
        assert!(stderr.contains(&format!("the {name} vector")), "{stderr}");
    }
}

#[test]
fn bad_vector_syntax_exits_2() {
    for bad in ["1,2", "1,2,3,4", "a,b,c", "1,nan,0", "1,inf,0", "1;2;3"] {
        let (code, stderr) = failure(&["eval", "--light", bad]);
        assert_eq!(code, 2, "{bad}");
        assert!(stderr.contains("--light"), "{bad}: {stderr}");
    }
}

#[test]
fn conflicting_shininess_exits_2() {
    let (code, stderr) = failure(&["eval", "--c1", "50", "--c3", "0.3"]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("--c1") && stderr.contains("--c3"),
        "{stderr}"
    );
}

#[test]
fn out_of_range_materials_exit_2() {
    let (code, stderr) = failure(&["eval", "--pd", "-1"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("pd"), "{stderr}");
    let (code, stderr) = failure(&["eval", "--model", "phong", "--beta", "50"]);
    assert_eq!(code, 2);
    assert!(stderr.contains("phong"), "{stderr}");
}

#[test]
fn the_resolved_parameters_are_printed() {
    use hilight::brdf::{beta_from_c1, c1_from_beta, c2_from_beta, c3_from_beta};
    // --c1 10 is D1's and Blinn-Phong's exponent; Phong uses the exponent of
    // half falloff 2β, 2.31.
    let beta = beta_from_c1(10.0);
    let phong = eval(&["--model", "phong", "--c1", "10"]);
    assert_eq!(number(&phong, "exponent"), c1_from_beta(2.0 * beta));
    assert!((number(&phong, "exponent") - 2.31).abs() < 0.005, "{phong}");
    assert_eq!(number(&phong, "c1"), 10.0);
    assert_eq!(number(&phong, "c2"), c2_from_beta(beta));
    assert_eq!(number(&phong, "c3"), c3_from_beta(beta));
    assert_eq!(number(&phong, "beta_deg"), beta.to_degrees());
    let blinn = eval(&["--model", "blinn-phong", "--c1", "10"]);
    assert_eq!(number(&blinn, "exponent"), 10.0);
    for model in ["lambert", "torrance-sparrow"] {
        let json = eval(&["--model", model, "--c1", "10"]);
        assert!(json["exponent"].is_null(), "{json}");
        assert_eq!(number(&json, "c1"), 10.0);
    }
    // c3 = 0.9 has no half-falloff angle: nothing to convert it to.
    let dull = eval(&["--model", "torrance-sparrow", "--c3", "0.9"]);
    assert_eq!(number(&dull, "c3"), 0.9);
    for key in ["c1", "c2", "beta_deg"] {
        assert!(dull[key].is_null(), "{key}: {dull}");
    }
}

#[test]
fn the_help_says_what_c1_means() {
    let out = hilight(&["eval", "--help"]);
    let help = String::from_utf8(out.stdout).unwrap();
    assert!(!help.contains("D1 / Phong exponent"), "{help}");
    assert!(help.contains("half falloff is 2β"), "{help}");
    assert!(help.contains("\"exponent\""), "{help}");
}

#[test]
fn torrance_sparrow_flags_without_it_exit_2() {
    for flag in [
        ["--distribution", "d1"],
        ["--fresnel", "schlick"],
        ["--ior", "2"],
    ] {
        let (code, stderr) = failure(&["eval", "--model", "phong", flag[0], flag[1]]);
        assert_eq!(code, 2, "{flag:?}");
        assert!(
            stderr.contains(flag[0]) && stderr.contains("no effect"),
            "{stderr}"
        );
    }
    eval(&[
        "--model",
        "torrance-sparrow",
        "--distribution",
        "d1",
        "--ior",
        "2",
    ]);
}
