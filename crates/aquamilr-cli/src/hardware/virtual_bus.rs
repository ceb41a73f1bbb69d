//! `aquamilr hardware virtual`: virtual 2XL430 servos on a pseudo-terminal, served in real time
//! until killed, optionally the simulated robot's (`--sim`), optionally on a noisy line
//! (`--spoiled-fraction`), so the robot workflow, and its troubleshooting, can be rehearsed
//! without a robot.

use std::path::{Path, PathBuf};
use std::time::Duration;

use anyhow::Context;
use aquamilr_control::dynamixel::{RobotConfig, SERVO_COUNT};
use aquamilr_files::load_scenario;
use aquamilr_servo_bus::{BusConfig, LineNoise, PtyOptions, PtyServer, ServeClock, VirtualBus};
use aquamilr_sim::Model;
use aquamilr_sim_bus::SimBridge;
use clap::Args;

use super::robot_file;
use super::stop::StopRequest;
use crate::UsageError;

/// Arguments of `aquamilr hardware virtual`.
#[derive(Args)]
pub struct VirtualArgs {
    /// Number of servos, IDs 1..=N (with --sim: the robot file's ten).
    #[arg(long, default_value_t = 10)]
    servos: u8,
    /// Also make PATH a symbolic link to the device (replacing an older link, never a file).
    #[arg(long, value_name = "PATH")]
    link: Option<PathBuf>,
    /// Make the servos the simulated robot of this scenario: goal positions drive its cables,
    /// the registers report its pulleys and loads.
    #[arg(long, value_name = "SCENARIO")]
    sim: Option<PathBuf>,
    /// With --sim: the robot file whose IDs, directions, zero offsets and pulley radius the
    /// virtual servos use [default: the lab's robot in extended position mode].
    #[arg(long)]
    robot: Option<PathBuf>,
    /// With --sim: the trial seed that draws the start pose, as `aquamilr run --seed`.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Baud rate set on the terminal, bit/s.
    #[arg(long, default_value_t = 1_000_000)]
    baud: u32,
    /// Fraction of every servo's replies the line spoils, in [0, 1]: half get stray bytes
    /// before the packet, half a broken CRC.
    #[arg(long, default_value_t = 0.0, value_name = "FRACTION")]
    spoiled_fraction: f64,
    /// Seed of the line's draws (which replies it spoils).
    #[arg(long, default_value_t = 1)]
    noise_seed: u64,
}

fn usage(message: String) -> anyhow::Error {
    anyhow::Error::new(UsageError(anyhow::anyhow!(message)))
}

/// The robot file of a simulated bus: given, or the lab's robot in extended position mode (the
/// paper's gait moves a cable more than one pulley turn).
pub fn sim_robot(path: Option<&Path>) -> anyhow::Result<RobotConfig> {
    match path {
        Some(path) => robot_file::load(path),
        None => Ok(RobotConfig::default()),
    }
}

/// The bus to serve, and a line saying what it is.
fn build_bus(args: &VirtualArgs) -> anyhow::Result<(VirtualBus, String)> {
    let Some(scenario_path) = &args.sim else {
        if args.robot.is_some() {
            return Err(usage("--robot only applies with --sim".into()));
        }
        if args.servos == 0 {
            return Err(usage("--servos 0 is out of range: allowed 1..=252".into()));
        }
        let bus = VirtualBus::new(&BusConfig::with_servo_count(args.servos))
            .map_err(|error| usage(format!("--servos {}: {error}", args.servos)))?;
        return Ok((bus, format!("{} virtual 2XL430-W250 servos, IDs 1..={}", args.servos, args.servos)));
    };
    if usize::from(args.servos) != SERVO_COUNT {
        return Err(usage(format!(
            "--sim serves the robot's {SERVO_COUNT} servos; --servos {} is not 10",
            args.servos
        )));
    }
    let loaded = load_scenario(scenario_path, &[]).map_err(|error| usage(format!("{error:#}")))?;
    let model = Model::new(&loaded.scenario);
    let robot = sim_robot(args.robot.as_deref())?;
    let bridge = SimBridge::new(model, &robot, args.seed).map_err(|error| usage(format!("{error:#}")))?;
    let bus = bridge.virtual_bus()?;
    let what = format!(
        "the simulated robot of {} (seed {}) on servos {:?}",
        loaded.scenario.name,
        args.seed,
        bridge.ids()
    );
    Ok((bus, what))
}

/// Refuses a `--link` path that holds anything but a symbolic link.
fn check_link(link: &Path) -> anyhow::Result<()> {
    match std::fs::symlink_metadata(link) {
        Ok(metadata) if !metadata.file_type().is_symlink() => {
            Err(usage(format!("--link {}: exists and is not a symbolic link", link.display())))
        }
        _ => Ok(()),
    }
}

/// Points `link` at `device`, replacing an older symbolic link.
fn make_link(link: &Path, device: &Path) -> anyhow::Result<()> {
    check_link(link)?;
    if std::fs::symlink_metadata(link).is_ok() {
        std::fs::remove_file(link).with_context(|| format!("removing the old link {}", link.display()))?;
    }
    std::os::unix::fs::symlink(device, link)
        .with_context(|| format!("linking {} to {}", link.display(), device.display()))
}

/// Serves until Ctrl-C or SIGTERM.
pub fn run(args: VirtualArgs) -> anyhow::Result<()> {
    if let Some(link) = &args.link {
        check_link(link)?;
    }
    let (mut bus, what) = build_bus(&args)?;
    let noise = LineNoise { spoiled_fraction: args.spoiled_fraction, seed: args.noise_seed };
    bus.set_line_noise(noise).map_err(|error| usage(format!("--spoiled-fraction: {error}")))?;
    let what = if noise.spoiled_fraction > 0.0 {
        format!("{what}, {} % of replies spoiled (noise seed {})", 100.0 * noise.spoiled_fraction, noise.seed)
    } else {
        what
    };
    let stop = StopRequest::install()?;
    let options = PtyOptions { baud_rate: args.baud, clock: ServeClock::RealTime, ..PtyOptions::default() };
    let (server, host_end) = PtyServer::spawn(bus, &options)?;
    // The server keeps the device open; this process needs no host end of its own.
    drop(host_end);
    let device =
        server.device_path().context("the platform does not name the pseudo-terminal")?.to_path_buf();
    if let Some(link) = &args.link {
        make_link(link, &device)?;
    }
    println!("{}", device.display());
    let linked = args.link.as_ref().map(|link| format!(" (link {})", link.display())).unwrap_or_default();
    eprintln!("serving {what} on {}{linked}; Ctrl-C to stop", device.display());
    while !stop.is_requested() && server.is_running() {
        std::thread::sleep(Duration::from_millis(50));
    }
    if let Some(link) = &args.link {
        let _already_gone = std::fs::remove_file(link);
    }
    server.stop().context("the virtual bus stopped with an error")?;
    Ok(())
}
