//! The main command runs what is stale and never reports a cost for trials it did not run. A
//! reproduction whose folders were all made by this model runs no trial and writes the same
//! REPORT.md, cost line included (the cost is what producing the results took, as the folders
//! record it). A folder made by another model is cleared and run again, and the claims it gave
//! are kept in `previous.json` and shown beside this model's in REPORT.md (one line when none moved).

mod sweep_support;

use sweep_support::aquamilr;

#[test]
fn a_second_reproduction_runs_nothing_and_a_stale_experiment_runs_again() {
    let dir = tempfile::tempdir().unwrap();
    let sweeps = format!("{}/../../scenarios/sweeps", env!("CARGO_MANIFEST_DIR"));
    let args = ["reproduce", "--trials", "1", "--jobs", "2", "--sweeps", sweeps.as_str(), "--out", "paper"];
    let first = aquamilr(&args, dir.path());
    assert!(first.status.success(), "{}", String::from_utf8_lossy(&first.stderr));
    assert!(
        String::from_utf8_lossy(&first.stdout).contains("29 trials run"),
        "{}",
        String::from_utf8_lossy(&first.stdout)
    );
    let report = std::fs::read_to_string(dir.path().join("paper/REPORT.md")).unwrap();
    assert!(report.contains("**Cost:** 29 trials"), "{report}");

    let second = aquamilr(&args, dir.path());
    assert!(second.status.success());
    let stdout = String::from_utf8_lossy(&second.stdout);
    assert!(stdout.contains("no trial run"), "{stdout}");
    assert_eq!(
        std::fs::read_to_string(dir.path().join("paper/REPORT.md")).unwrap(),
        report,
        "the same report"
    );

    // The controller experiment as made by another model: stale, so it runs again.
    let definition = dir.path().join("paper/controller/definition.json");
    let mut stored: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&definition).unwrap()).unwrap();
    stored["model_fingerprint"] = serde_json::json!("00000000deadbeef");
    std::fs::write(&definition, serde_json::to_string(&stored).unwrap()).unwrap();
    let third = aquamilr(&args, dir.path());
    assert!(third.status.success(), "{}", String::from_utf8_lossy(&third.stderr));
    assert!(
        String::from_utf8_lossy(&third.stderr).contains("controller: the results"),
        "names the stale one"
    );
    assert!(
        String::from_utf8_lossy(&third.stdout).contains("2 trials run"),
        "{}",
        String::from_utf8_lossy(&third.stdout)
    );
    let report = std::fs::read_to_string(dir.path().join("paper/REPORT.md")).unwrap();
    assert!(report.contains("under the previous model (`00000000deadbeef`)"), "{report}");
    assert!(report.contains("**Cost:** 29 trials"), "the controller's 2 trials replace its 2: {report}");
    // Same seeds, same simulation: nothing moved, so no table of identical rows.
    assert!(report.contains("gave the same numbers and the same verdict for every claim"), "{report}");
    assert!(!report.contains("| experiment | the paper says | previous model |"), "{report}");
    let previous = dir.path().join("paper/previous.json");
    assert!(previous.exists());

    // A claim that did move is shown beside the new one.
    let mut stored: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&previous).unwrap()).unwrap();
    stored["checks"][0]["simulator"] = serde_json::json!("what the other model said");
    std::fs::write(&previous, serde_json::to_string(&stored).unwrap()).unwrap();
    let fourth = aquamilr(&args, dir.path());
    assert!(fourth.status.success(), "{}", String::from_utf8_lossy(&fourth.stderr));
    let report = std::fs::read_to_string(dir.path().join("paper/REPORT.md")).unwrap();
    assert!(report.contains("| experiment | the paper says | previous model |"), "{report}");
    assert!(report.contains("what the other model said"), "{report}");
}
