//! The model fingerprint: a hash of everything that decides what a trial does, so that results
//! made by another model are recognised as stale. It covers the physics and the controller's
//! core (`aquamilr-sim/src`, `aquamilr-control/src` outside the Dynamixel backend, whose
//! scenario defaults live in those files too), the servo's facts (`aquamilr-xl430/src`, the
//! defaults of `servo.*`), the vendored rapier's two patches and manifest, and
//! the versions of rapier and parry in `Cargo.lock`.

use std::hash::Hasher;
use std::path::{Path, PathBuf};

fn files(dir: &Path, skip: &[&str], out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for entry in entries.flatten() {
        let path = entry.path();
        if skip.iter().any(|s| path.file_name().is_some_and(|n| n == *s)) {
            continue;
        }
        if path.is_dir() {
            files(&path, skip, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

fn main() {
    let crate_dir = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let root = crate_dir.join("../..");
    let mut sources = Vec::new();
    // Every path under `root`, so that each is hashed relative to it: the fingerprint must not
    // depend on where the checkout lies.
    files(&root.join("crates/aquamilr-sim/src"), &[], &mut sources);
    files(&root.join("crates/aquamilr-control/src"), &["dynamixel", "dynamixel.rs"], &mut sources);
    files(&root.join("crates/aquamilr-xl430/src"), &[], &mut sources);
    sources.push(root.join("vendor/rapier2d-f64/aquamilr.patch"));
    sources.push(root.join("vendor/rapier2d-f64/speed.patch"));
    sources.push(root.join("vendor/rapier2d-f64/Cargo.toml"));
    sources.sort();
    let mut hasher = siphasher::sip::SipHasher13::new_with_keys(0, 0);
    for path in &sources {
        println!("cargo:rerun-if-changed={}", path.display());
        let relative = path.strip_prefix(&root).unwrap_or(path).to_string_lossy().replace('\\', "/");
        hasher.write(relative.as_bytes());
        hasher.write(&std::fs::read(path).unwrap_or_default());
    }
    let lock = root.join("Cargo.lock");
    println!("cargo:rerun-if-changed={}", lock.display());
    let lock = std::fs::read_to_string(&lock).unwrap_or_default();
    for package in lock.split("[[package]]") {
        if package.contains("name = \"rapier2d-f64\"") || package.contains("name = \"parry2d-f64\"") {
            hasher.write(package.lines().take(3).collect::<Vec<_>>().join("\n").as_bytes());
        }
    }
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rustc-env=AQUAMILR_MODEL_FINGERPRINT={:016x}", hasher.finish());
}
