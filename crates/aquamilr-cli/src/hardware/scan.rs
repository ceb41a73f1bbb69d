//! `aquamilr hardware scan`: one line per servo that answers a broadcast ping, with how its own
//! pings came back, and a verdict on the bus's quality.

use aquamilr_control::dynamixel::{NOISY_BUS_ADVICE, ScanReport, scan};
use aquamilr_xl430::MODEL_NUMBER;
use clap::Args;

use super::robot_file::backend_error;

/// Arguments of `aquamilr hardware scan`.
#[derive(Args)]
pub struct ScanArgs {
    /// Serial device of the U2D2 (or a virtual bus's path or link).
    #[arg(long)]
    port: String,
    /// Baud rate, bit/s (the lab's is 1000000; the servo's factory default is 57600).
    #[arg(long, default_value_t = 1_000_000)]
    baud: u32,
    /// Pings to each servo found, one attempt each, to count its corrupt and missing replies;
    /// also the most broadcast rounds while one comes back corrupt.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..=10_000))]
    pings: u32,
}

/// Lists the servos on the bus, sorted by ID, and says how clean their replies were.
pub fn run(args: ScanArgs) -> anyhow::Result<()> {
    let report = scan(&args.port, args.baud, args.pings).map_err(backend_error)?;
    if report.servos.is_empty() {
        anyhow::bail!(
            "no servo answered on {} at {} bit/s{}: check the power, the wiring and --baud \
             (factory default 57600)",
            args.port,
            args.baud,
            if report.broadcast_corrupt > 0 { ", though corrupt replies came back" } else { "" }
        );
    }
    for servo in &report.servos {
        let name = if servo.model == MODEL_NUMBER { " (2XL430-W250)" } else { "" };
        println!(
            "ID {:3}  model {}{name}  firmware {}  replies {}/{}  corrupt {}",
            servo.id,
            servo.model,
            servo.firmware,
            servo.pings.seen(),
            args.pings,
            servo.pings.corrupt
        );
    }
    eprintln!("{}", verdict(&report, args.pings));
    Ok(())
}

/// One line on the bus's quality.
fn verdict(report: &ScanReport, pings: u32) -> String {
    let total = report.pings();
    let mut line = format!(
        "{} servos, {} pings each: {} of {} replies corrupt ({:.1} %), {} pings unanswered",
        report.servos.len(),
        pings,
        total.corrupt,
        total.seen(),
        100.0 * total.corrupt_fraction(),
        total.no_reply
    );
    if report.broadcast_corrupt > 0 {
        line += &format!(
            "; {} corrupt replies to {} broadcast pings, from IDs unknown",
            report.broadcast_corrupt, report.broadcasts
        );
    }
    if total.corrupt > 0 || report.broadcast_corrupt > 0 {
        line += &format!(": {NOISY_BUS_ADVICE}");
    }
    line
}
