//! `aquamilr validate` prints the library's checks as a table and turns the verdict into the exit
//! code: 0 for a PASS (the paper's reference gait, 0.05 Hz in the regular lattice), 1 for a FAIL
//! (0.5 Hz at A = 55 deg asks the pulling cable for 126 mm/s, more than twice the servo's
//! 28.4 mm/s), its failing rows named on standard error, and 2 for bad input, with nothing
//! judged. What each check decides is tested on the library (`validate_servo_limits`).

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

#[test]
fn a_pass_prints_the_table_and_exits_0() {
    let (code, stdout, stderr) = validate(&[&scenario("regular_lattice.json"), "--trials", "2"]);
    assert_eq!(code, 0, "{stdout}\n{stderr}");
    let lines: Vec<&str> = stdout.lines().collect();
    assert!(
        lines[0].starts_with(
            "validate regular_lattice: 2 simulated trials (seeds 1..=2), robot: the lab's defaults"
        ),
        "{stdout}"
    );
    assert!(
        lines[1].starts_with("controller: A 55 deg, xi 0.6, omega 0.05 Hz, fixed G 1, 20 Hz"),
        "{stdout}"
    );
    assert!(lines[3].starts_with("check") && lines[3].ends_with("verdict"), "{stdout}");
    let rows = verdicts(&stdout);
    assert_eq!(rows.len(), 9, "{stdout}");
    assert_eq!(rows[0].0, "reel-in speed of a pulling cable", "{stdout}");
    assert!(rows.iter().all(|(_, verdict)| verdict != "FAIL"), "{stdout}");
    assert!(lines.last().unwrap().starts_with("PASS: "), "{stdout}");
    assert!(stderr.is_empty(), "{stderr}");
}

#[test]
fn a_fail_exits_1_naming_the_failing_rows() {
    let (code, stdout, stderr) =
        validate(&[&scenario("regular_lattice.json"), "--set", "gait.temporal_freq_hz=0.5", "--trials", "2"]);
    assert_eq!(code, 1, "{stdout}\n{stderr}");
    let failed: Vec<String> = verdicts(&stdout)
        .into_iter()
        .filter(|(_, verdict)| verdict == "FAIL")
        .map(|(name, _)| name)
        .collect();
    assert!(failed.contains(&"reel-in speed of a pulling cable".to_string()), "{stdout}");
    assert!(stderr.contains(&format!("FAIL: {} of 9 checks: ", failed.len())), "{stderr}");
    for name in &failed {
        assert!(stderr.contains(name.as_str()), "stderr names {name}: {stderr}");
    }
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
        (vec![regular.as_str(), "--trials", "0"], vec!["trials = 0"]),
        (vec![regular.as_str(), "--set", "control.rate_hz=10"], vec!["control.rate_hz = 10", "rate_hz = 20"]),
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
