//! Faults injected as plain data change what the host sees, and only that.
//!
//! A missing servo neither executes nor answers; a corrupt-CRC servo executes but its replies
//! fail the host's CRC check; a late servo's replies are tagged with a delay for the transport
//! to honour; a hardware condition latches Hardware Error Status, forces torque off and raises
//! the alert bit (ERR bit 7) on every reply until a reboot clears it after the condition is gone.
//! A stray-bytes servo sends a false packet start before an intact packet. Line noise spoils a
//! seeded fraction of everyone's replies, half with stray bytes and half with a broken CRC, the
//! same replies on every run with the same seed, and logs exactly the ones it spoiled.

use aquamilr_servo_bus::{
    ALERT_BIT, BusError, InstructionPacket, LineNoise, Reply, STRAY_BYTES, Spoil, VirtualBus, address,
    decode_status, encode_instruction, hardware_error, instruction,
};

fn send(bus: &mut VirtualBus, id: u8, instruction: u8, params: Vec<u8>) -> Vec<Reply> {
    bus.receive(&encode_instruction(&InstructionPacket { id, instruction, params }))
}

fn write(bus: &mut VirtualBus, id: u8, at: u16, data: &[u8]) -> Vec<Reply> {
    let mut params = at.to_le_bytes().to_vec();
    params.extend_from_slice(data);
    send(bus, id, instruction::WRITE, params)
}

#[test]
fn missing_servo_neither_answers_nor_executes() {
    let mut bus = VirtualBus::default();
    bus.faults_mut(2).unwrap().missing = true;
    assert!(send(&mut bus, 2, instruction::PING, vec![]).is_empty());
    assert!(write(&mut bus, 2, address::TORQUE_ENABLE, &[1]).is_empty());
    assert!(!bus.snapshot()[1].torque_enabled);
    bus.faults_mut(2).unwrap().missing = false;
    assert_eq!(send(&mut bus, 2, instruction::PING, vec![]).len(), 1, "plugged back in");
}

#[test]
fn corrupt_reply_crc_fails_the_check_but_the_write_happened() {
    let mut bus = VirtualBus::default();
    bus.faults_mut(3).unwrap().corrupt_reply_crc = true;
    let replies = write(&mut bus, 3, address::TORQUE_ENABLE, &[1]);
    assert!(matches!(decode_status(&replies[0].bytes), Err(BusError::CrcMismatch { .. })));
    assert!(bus.snapshot()[2].torque_enabled);
}

#[test]
fn stray_bytes_come_before_an_intact_packet() {
    let mut bus = VirtualBus::default();
    bus.faults_mut(6).unwrap().stray_bytes_before_reply = true;
    let replies = send(&mut bus, 6, instruction::PING, vec![]);
    let bytes = &replies[0].bytes;
    assert_eq!(bytes[..STRAY_BYTES.len()], STRAY_BYTES);
    assert!(decode_status(bytes).is_err(), "the false header is read first");
    assert_eq!(decode_status(&bytes[STRAY_BYTES.len()..]).unwrap().id, 6, "the packet behind it is intact");
}

/// Pings IDs 1..=10 in turn, `rounds` times; returns for each reply whether it arrived spoiled.
fn spoiled_pings(bus: &mut VirtualBus, rounds: usize) -> Vec<bool> {
    (0..rounds)
        .flat_map(|_| 1..=10u8)
        .map(|id| decode_status(&send(bus, id, instruction::PING, vec![])[0].bytes).is_err())
        .collect()
}

#[test]
fn line_noise_spoils_its_seeded_fraction_half_stray_half_crc() {
    let mut bus = VirtualBus::default();
    bus.set_line_noise(LineNoise { spoiled_fraction: 0.2, seed: 7 }).unwrap();
    let spoiled = spoiled_pings(&mut bus, 200);
    let count = spoiled.iter().filter(|&&spoiled| spoiled).count();
    // 2000 draws at 0.2: 400 expected, standard deviation 18.
    assert!((340..=460).contains(&count), "{count} of 2000 spoiled");
    let log: Vec<_> = bus.spoiled_replies().cloned().collect();
    assert_eq!(log.len(), count, "the log holds exactly the spoiled replies");
    assert!(log.iter().all(|reply| reply.instruction == instruction::PING));
    let stray = log.iter().filter(|reply| reply.spoil == Spoil::StrayBytes).count();
    assert!((count * 2 / 5..=count * 3 / 5).contains(&stray), "{stray} of {count} with stray bytes");

    let mut again = VirtualBus::default();
    again.set_line_noise(LineNoise { spoiled_fraction: 0.2, seed: 7 }).unwrap();
    assert_eq!(spoiled_pings(&mut again, 200), spoiled, "the same seed spoils the same replies");
    let mut other = VirtualBus::default();
    other.set_line_noise(LineNoise { spoiled_fraction: 0.2, seed: 8 }).unwrap();
    assert_ne!(spoiled_pings(&mut other, 200), spoiled, "another seed, other replies");
}

#[test]
fn a_clean_line_spoils_nothing_and_a_fraction_outside_0_1_is_refused() {
    let mut bus = VirtualBus::default();
    assert!(spoiled_pings(&mut bus, 20).iter().all(|&spoiled| !spoiled));
    for fraction in [-0.1, 1.5, f64::NAN] {
        let refused = bus.set_line_noise(LineNoise { spoiled_fraction: fraction, seed: 1 });
        assert!(matches!(refused, Err(BusError::InvalidSpoiledFraction(_))), "{fraction}");
    }
    bus.set_line_noise(LineNoise { spoiled_fraction: 1.0, seed: 1 }).unwrap();
    assert!(spoiled_pings(&mut bus, 2).iter().all(|&spoiled| spoiled));
}

#[test]
fn late_reply_is_tagged_with_its_delay() {
    let mut bus = VirtualBus::default();
    bus.faults_mut(4).unwrap().reply_delay_s = 0.050;
    let replies = send(&mut bus, 4, instruction::PING, vec![]);
    assert_eq!(replies[0].delay_s, 0.050);
    assert_eq!(decode_status(&replies[0].bytes).unwrap().id, 4, "the reply itself is intact");
}

#[test]
fn hardware_error_latches_until_reboot_after_the_condition_clears() {
    let mut bus = VirtualBus::default();
    write(&mut bus, 5, address::TORQUE_ENABLE, &[1]);
    bus.faults_mut(5).unwrap().hardware_error_bits = hardware_error::OVERLOAD;
    bus.advance(0.01);
    let servo = &bus.snapshot()[4];
    assert_eq!(servo.hardware_error_status, 0x20);
    assert!(!servo.torque_enabled, "the error forces torque off");

    let ping = decode_status(&send(&mut bus, 5, instruction::PING, vec![])[0].bytes).unwrap();
    assert_eq!(ping.error, ALERT_BIT);
    let refused = decode_status(&write(&mut bus, 5, address::TORQUE_ENABLE, &[1])[0].bytes).unwrap();
    assert_eq!(refused.error, ALERT_BIT | 1, "alert + result fail");
    let read_only =
        decode_status(&write(&mut bus, 5, address::HARDWARE_ERROR_STATUS, &[0])[0].bytes).unwrap();
    assert_eq!(read_only.error, ALERT_BIT | 7, "the register itself is read-only");

    send(&mut bus, 5, instruction::REBOOT, vec![]);
    assert_eq!(bus.snapshot()[4].hardware_error_status, 0x20, "condition still present: latches again");
    bus.faults_mut(5).unwrap().hardware_error_bits = 0;
    bus.advance(0.01);
    assert_eq!(bus.snapshot()[4].hardware_error_status, 0x20, "only a reboot clears the register");
    send(&mut bus, 5, instruction::REBOOT, vec![]);
    assert_eq!(bus.snapshot()[4].hardware_error_status, 0);
    let ping = decode_status(&send(&mut bus, 5, instruction::PING, vec![])[0].bytes).unwrap();
    assert_eq!(ping.error, 0);
    assert!(write(&mut bus, 5, address::TORQUE_ENABLE, &[1]).len() == 1);
    assert!(bus.snapshot()[4].torque_enabled);
}

#[test]
fn faults_of_unknown_servo_is_an_error() {
    let mut bus = VirtualBus::default();
    assert!(matches!(bus.faults_mut(42), Err(BusError::UnknownServo(42))));
}
