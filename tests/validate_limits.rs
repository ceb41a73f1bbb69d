//! `validate` is the check before deploying: the exact controller configuration is simulated
//! and every figure is judged against the servo (2XL430-W250: 57 rpm no-load on a 4.76 mm
//! pulley = 28.4 mm/s of cable, 1.4 N m stall, continuous torque 0.2 of stall). The paper's own
//! settings must not fail: its reference gait in the regular lattice (0.05 Hz) and the top of
//! its omega sweep (0.15 Hz), where the pulling cable, on eq. 3's slack branch at G = 1, is asked
//! for 37.8 mm/s, more than the servo's 28.4: a warning that the joint lags, not a failure. A
//! gait the servos cannot follow, 0.5 Hz at A = 55 deg, asks the pulling cable to reel in at
//! 126 mm/s, more than twice what the servo can: it must FAIL with exit code 1, the failing rows
//! named.
//! The shipped robot file's one-turn position mode cannot hold the gait's 40 mm of cable travel
//! and fails the encoder row. Bad input exits 2.

mod hardware_support;

use std::path::Path;

use hardware_support::{aquamilr, scenario};

fn validate(extra: &[&str]) -> (i32, String, String) {
    let mut args = vec!["validate"];
    args.extend(extra);
    aquamilr(&args, Path::new(env!("CARGO_MANIFEST_DIR")))
}

/// The verdict of each row, by check name.
fn verdicts(stdout: &str) -> Vec<(String, String)> {
    stdout
        .lines()
        .filter(|line| line.ends_with("PASS") || line.ends_with("WARN") || line.ends_with("FAIL"))
        .filter(|line| !line.starts_with("PASS:"))
        .map(|line| {
            let name = line.split("  ").next().unwrap().trim().to_string();
            (name, line[line.len() - 4..].to_string())
        })
        .collect()
}

/// Validates `args`, asserts exit 0 and no FAIL row, and returns the rows.
fn assert_no_failure(args: &[&str]) -> Vec<(String, String)> {
    let (code, stdout, stderr) = validate(args);
    assert_eq!(code, 0, "{args:?}\n{stdout}\n{stderr}");
    let rows = verdicts(&stdout);
    assert_eq!(rows.len(), 9, "{stdout}");
    assert!(rows.iter().all(|(_, verdict)| verdict != "FAIL"), "{stdout}");
    assert!(stdout.contains("PASS: "), "{stdout}");
    rows
}

fn verdict_of<'a>(rows: &'a [(String, String)], name: &str) -> &'a str {
    rows.iter().find(|(row, _)| row == name).map(|(_, verdict)| verdict.as_str()).unwrap_or("missing")
}

#[test]
fn the_papers_reference_gait_passes() {
    let rows = assert_no_failure(&[&scenario("regular_lattice.json")]);
    assert_eq!(verdict_of(&rows, "reel-in speed of a pulling cable"), "PASS");
}

#[test]
fn at_the_top_of_the_papers_omega_sweep_the_servo_lags_but_does_not_fail() {
    let rows = assert_no_failure(&[&scenario("regular_lattice.json"), "--set", "gait.temporal_freq_hz=0.15"]);
    assert_eq!(verdict_of(&rows, "reel-in speed of a pulling cable"), "WARN");
}

#[test]
fn a_gait_the_servos_cannot_follow_fails() {
    let (code, stdout, stderr) =
        validate(&[&scenario("regular_lattice.json"), "--set", "gait.temporal_freq_hz=0.5"]);
    assert_eq!(code, 1, "{stdout}\n{stderr}");
    let failed: Vec<String> = verdicts(&stdout)
        .into_iter()
        .filter(|(_, verdict)| verdict == "FAIL")
        .map(|(name, _)| name)
        .collect();
    assert!(failed.contains(&"reel-in speed of a pulling cable".to_string()), "{stdout}");
    assert!(stderr.contains("FAIL:") && stderr.contains("reel-in speed of a pulling cable"), "{stderr}");
    for name in &failed {
        assert!(stderr.contains(name.as_str()), "stderr names {name}: {stderr}");
    }
    // The figure is eq. 3's slack-branch speed, l0 A 2 pi omega = 126 mm/s at its peak (sampled
    // at the ticks): more than twice the servo's 28.4 mm/s.
    let row = stdout.lines().find(|line| line.starts_with("reel-in speed")).unwrap_or_default();
    let figure: f64 = row.split_whitespace().nth(6).and_then(|v| v.parse().ok()).unwrap_or(0.0);
    assert!(figure > 2.0 * 28.4 && figure <= 126.1, "{row}");
}

#[test]
fn one_turn_position_mode_cannot_hold_the_gait() {
    // The shipped robot file runs the servos in extended position mode (4); in one-turn
    // position mode (3) the gait's cable travel does not fit the encoder's range.
    let shipped = format!("{}/../../scenarios/robot.json", env!("CARGO_MANIFEST_DIR"));
    let (code, stdout, stderr) =
        validate(&[&scenario("regular_lattice.json"), "--robot", &shipped, "--trials", "2"]);
    assert_eq!(code, 0, "the shipped robot file passes: {stdout}\n{stderr}");
    let text = std::fs::read_to_string(&shipped).unwrap();
    assert!(text.contains("\"operating_mode\": 4"), "{text}");
    let dir = tempfile::tempdir().unwrap();
    let one_turn = dir.path().join("robot.json");
    std::fs::write(&one_turn, text.replace("\"operating_mode\": 4", "\"operating_mode\": 3")).unwrap();
    let (code, stdout, stderr) = validate(&[
        &scenario("regular_lattice.json"),
        "--robot",
        one_turn.to_str().unwrap(),
        "--trials",
        "2",
    ]);
    assert_eq!(code, 1, "{stdout}\n{stderr}");
    let failed: Vec<(String, String)> =
        verdicts(&stdout).into_iter().filter(|(_, verdict)| verdict == "FAIL").collect();
    assert_eq!(failed, [("goal positions".to_string(), "FAIL".to_string())], "{stdout}");
    assert!(stdout.contains("within 0..=4095 (operating_mode 3)"), "{stdout}");
}

#[test]
fn bad_input_exits_2() {
    let regular = scenario("regular_lattice.json");
    for (args, words) in [
        (
            vec![regular.as_str(), "--set", "gait.temporal_freq=0.5"],
            vec!["gait.temporal_freq", "unknown field"],
        ),
        (vec![regular.as_str(), "--set", "gait.temporal_freq_hz=9"], vec!["gait.temporal_freq_hz"]),
        (vec![regular.as_str(), "--trials", "0"], vec!["--trials 0"]),
        (vec![regular.as_str(), "--robot", "no-such-robot.json"], vec!["no-such-robot.json"]),
        (vec!["no-such-scenario.json"], vec!["no-such-scenario.json"]),
    ] {
        let (code, stdout, stderr) = validate(&args);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(stdout.is_empty(), "{args:?}: nothing judged: {stdout}");
        for word in words {
            assert!(stderr.contains(word), "{args:?}: stderr lacks {word:?}: {stderr}");
        }
    }
}
