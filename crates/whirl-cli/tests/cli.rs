//! The command line's contracts: JSON keys, files, and clear errors for bad input.

use serde_json::Value;
use std::process::{Command, Output};

fn whirl(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_whirl"))
        .args(args)
        .output()
        .expect("run whirl")
}

fn json(args: &[&str]) -> Value {
    let out = whirl(args);
    assert!(
        out.status.success(),
        "whirl {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("whirl {args:?}: not JSON ({e})"))
}

fn has(v: &Value, keys: &[&str]) {
    for k in keys {
        assert!(v.get(*k).is_some(), "missing `{k}` in {v}");
    }
}

#[test]
fn equilibrium_and_coefficients_json() {
    let v = json(&["equilibrium", "--speed", "1000,2000rpm", "--json"]);
    let a = v.as_array().unwrap();
    assert_eq!(a.len(), 2);
    has(
        &a[0],
        &[
            "speed_rpm",
            "sommerfeld",
            "eccentricity",
            "attitude_deg",
            "x_m",
            "y_m",
            "h_min_m",
            "p_max_pa",
            "load_n",
        ],
    );
    assert!((a[0]["eccentricity"].as_f64().unwrap() - 0.378).abs() < 0.002);
    let v = json(&["coefficients", "--cavitation", "reynolds", "--json"]);
    has(&v[0], &["K", "C", "K_nd", "C_nd"]);
    assert_eq!(v[0]["K"].as_array().unwrap().len(), 2);
    let v = json(&[
        "equilibrium",
        "--eccentricity",
        "0.2,0.6",
        "--model",
        "short",
        "--cavitation",
        "gumbel",
        "--json",
    ]);
    assert!((v[1]["eccentricity"].as_f64().unwrap() - 0.6).abs() < 1e-9);
}

#[test]
fn simulate_stability_identify_taylor() {
    let dir = std::env::temp_dir().join(format!("whirl-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let orbit = dir.join("orbit.csv");
    let v = json(&[
        "simulate",
        "--cavitation",
        "reynolds",
        "--speed",
        "2000rpm",
        "--tau",
        "200",
        "--out",
        orbit.to_str().unwrap(),
        "--json",
    ]);
    has(
        &v[0],
        &[
            "speed_rpm",
            "steps",
            "film_solves",
            "max_eccentricity",
            "contact",
            "whirl_ratio",
            "verdict",
        ],
    );
    let header = std::fs::read_to_string(&orbit)
        .unwrap()
        .lines()
        .next()
        .unwrap()
        .to_string();
    assert_eq!(
        header,
        "t,tau,x,y,vx,vy,ax,ay,fx,fy,fx_film,fy_film,eccentricity"
    );
    let v = json(&[
        "identify",
        orbit.to_str().unwrap(),
        "--cavitation",
        "reynolds",
        "--speed",
        "2000rpm",
        "--json",
    ]);
    has(
        &v,
        &[
            "basis",
            "order",
            "K_nd",
            "C_nd",
            "stiffness",
            "damping",
            "std_error",
            "r2",
            "nrmse",
            "condition_number",
            "rank",
        ],
    );
    for k in ["x", "y", "xx", "xy", "yy", "xxx", "xxy", "xyy", "yyy"] {
        assert!(
            v["stiffness"]["fx"].get(k).is_some() && v["damping"]["fy"].get(k).is_some(),
            "monomial {k}"
        );
    }
    let v = json(&[
        "identify",
        orbit.to_str().unwrap(),
        "--cavitation",
        "reynolds",
        "--speed",
        "2000rpm",
        "--basis",
        "full",
        "--json",
    ]);
    assert!(v["terms"]["fx"].get("x*vx").is_some());
    let v = json(&["taylor", "--speed", "2000rpm", "--order", "2", "--json"]);
    has(&v, &["K_nd", "C_nd", "stiffness", "damping", "terms"]);
    let v = json(&["stability", "--speed", "1000,3000rpm", "--json"]);
    has(&v, &["threshold_rpm", "whirl_ratio", "verdict", "points"]);
    assert!(
        v["threshold_rpm"].is_null(),
        "the 2π film is unstable everywhere"
    );
    assert_eq!(v["verdict"], "unstable everywhere");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn bad_input_names_the_field() {
    for (args, needle) in [
        (
            vec!["equilibrium", "--clearance=-1mil"],
            "bearing.clearance",
        ),
        (vec!["equilibrium", "--speed", "1000 furlongs"], "--speed"),
        (
            vec!["equilibrium", "--eccentricity", "1.2"],
            "--eccentricity",
        ),
        (vec!["simulate", "--tau", "-5"], "tau_end"),
        (vec!["simulate", "--dtau", "0"], "dtau"),
        (
            vec!["simulate", "--excitation", "wobble"],
            "unknown excitation",
        ),
        (vec!["identify", "/nonexistent/orbit.csv"], "cannot open"),
        (
            vec!["equilibrium", "--case", "/nonexistent/case.toml"],
            "cannot read case file",
        ),
    ] {
        let out = whirl(&args);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?} should fail with exit code 2"
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains(needle),
            "{args:?}: `{err}` should mention {needle}"
        );
        assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    }
}
