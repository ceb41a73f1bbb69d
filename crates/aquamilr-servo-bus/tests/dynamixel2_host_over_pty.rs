//! The real host crate, `dynamixel2` 0.9, talking to the virtual bus over a real pseudo-terminal.
//!
//! This is the contract the controller's hardware backend relies on: what `dynamixel2` sees from
//! the virtual servos is what it would see from ten 2XL430-W250 axes (model 1090) at 1 Mbps —
//! pings, register round trips, sync write then sync read, and the failure modes (a missing
//! servo times out, a corrupt CRC is caught, a hardware error raises the alert bit). Time on the
//! bus is manual: the tests advance the motor model explicitly, so results are deterministic.

use std::time::{Duration, Instant};

use aquamilr_servo_bus::{BusConfig, PtyOptions, PtyServer, VirtualBus, address, hardware_error};
use dynamixel2::instructions::SyncWriteData;
use dynamixel2::{ReadError, TransferError};

type HostBus = dynamixel2::Bus<Vec<u8>, Vec<u8>>;

const IDS: [u8; 10] = [1, 2, 3, 4, 5, 6, 7, 8, 9, 10];

fn start() -> (PtyServer, HostBus) {
    let (server, port) = PtyServer::spawn(VirtualBus::default(), &PtyOptions::default()).unwrap();
    let host = dynamixel2::Bus::new(port).unwrap();
    (server, host)
}

fn is_timeout(error: &TransferError) -> bool {
    matches!(error, TransferError::ReadError(ReadError::Io(io)) if io.kind() == std::io::ErrorKind::TimedOut)
}

fn motor_error_number(error: &TransferError) -> Option<u8> {
    match error {
        TransferError::ReadError(ReadError::MotorError(motor)) => Some(motor.error_number()),
        _ => None,
    }
}

#[test]
fn pty_reports_1_mbps_and_a_device_path() {
    let (server, host) = start();
    assert_eq!(host.baud_rate(), 1_000_000);
    let path = server.device_path().expect("Linux exposes /dev/pts/N");
    assert!(path.starts_with("/dev/pts"), "{}", path.display());
    // A second host can open the same slave by path, as the CLI's users will.
    let mut by_path = dynamixel2::Bus::open(path, 1_000_000).unwrap();
    assert_eq!(by_path.ping(3).unwrap().data.model, 1090);
}

#[test]
fn ping_of_each_of_ten_ids_returns_model_1090() {
    let (_server, mut host) = start();
    for id in IDS {
        let response = host.ping(id).unwrap();
        assert_eq!(response.motor_id, id);
        assert_eq!(response.data.model, 1090);
        assert_eq!(response.data.firmware, 46);
        assert!(!response.alert);
    }
}

#[test]
fn broadcast_scan_finds_every_servo_in_id_order() {
    let (_server, mut host) = start();
    let found: Vec<u8> =
        host.scan().unwrap().into_iter().map(|response| response.unwrap().motor_id).collect();
    assert_eq!(found, IDS);
}

#[test]
fn read_write_round_trips_u8_u16_u32() {
    let (_server, mut host) = start();
    host.write_u32(4, address::GOAL_POSITION, 3071).unwrap();
    assert_eq!(host.read_u32(4, address::GOAL_POSITION).unwrap().data, 3071);
    host.write_u16(4, address::GOAL_PWM, 400).unwrap();
    assert_eq!(host.read_u16(4, address::GOAL_PWM).unwrap().data, 400);
    host.write_u8(4, address::RETURN_DELAY_TIME, 0).unwrap();
    assert_eq!(host.read_u8(4, address::RETURN_DELAY_TIME).unwrap().data, 0);
    assert_eq!(host.read_u16(4, address::MODEL_NUMBER).unwrap().data, 1090);
    // Other servos are untouched.
    assert_eq!(host.read_u32(5, address::GOAL_POSITION).unwrap().data, 0);
}

#[test]
fn refusals_arrive_as_motor_errors() {
    let (_server, mut host) = start();
    host.write_u8(2, address::TORQUE_ENABLE, 1).unwrap();
    let eeprom = host.write_u8(2, address::OPERATING_MODE, 4).unwrap_err();
    assert_eq!(motor_error_number(&eeprom), Some(7), "EEPROM write with torque on: access error");
    let read_only = host.write_u32(2, address::PRESENT_POSITION, 0).unwrap_err();
    assert_eq!(motor_error_number(&read_only), Some(7));
    let range = host.write_u8(2, address::TORQUE_ENABLE, 9).unwrap_err();
    assert_eq!(motor_error_number(&range), Some(4));
}

#[test]
fn sync_write_goals_then_sync_read_present_positions() {
    let (server, mut host) = start();
    let torque_on: Vec<SyncWriteData<u8>> =
        IDS.iter().map(|&id| SyncWriteData { motor_id: id, data: 1 }).collect();
    host.sync_write_u8(address::TORQUE_ENABLE, &torque_on).unwrap();
    let goals: Vec<SyncWriteData<u32>> =
        IDS.iter().map(|&id| SyncWriteData { motor_id: id, data: 100 * u32::from(id) }).collect();
    host.sync_write_u32(address::GOAL_POSITION, &goals).unwrap();

    // Sync write has no reply; a read afterwards proves the pty pipeline drained it.
    assert_eq!(host.read_u32(10, address::GOAL_POSITION).unwrap().data, 1000);
    server.advance(1.0); // 1 s at 3891 ticks/s: every goal (≤ 1000 ticks) is reached.

    let mut positions = Vec::new();
    host.sync_read_u32_cb(&IDS, address::PRESENT_POSITION, |response| {
        let response = response.unwrap();
        positions.push((response.motor_id, response.data));
    })
    .unwrap();
    let expected: Vec<(u8, u32)> = IDS.iter().map(|&id| (id, 100 * u32::from(id))).collect();
    assert_eq!(positions, expected);
    assert!(server.snapshot().iter().all(|servo| servo.torque_enabled));
}

#[test]
fn missing_servo_times_out_and_is_reported() {
    let (server, mut host) = start();
    server.with_bus(|bus| bus.faults_mut(3).unwrap().missing = true);

    let started = Instant::now();
    let error = host.ping(3).unwrap_err();
    assert!(is_timeout(&error), "{error:?}");
    assert!(started.elapsed() >= Duration::from_millis(30), "dynamixel2 waits its ~34 ms timeout");
    assert_eq!(host.ping(4).unwrap().data.model, 1090, "the others still answer");

    // The `_cb` sync read reports the absent servo; because dynamixel2 matches replies to IDs in
    // list order, the missing one must be last in the list for the others to be read cleanly.
    let mut outcomes = Vec::new();
    host.sync_read_u32_cb(&[1, 2, 3], address::PRESENT_POSITION, |response| {
        outcomes.push(response.map(|response| response.motor_id).map_err(|error| format!("{error:?}")));
    })
    .unwrap();
    assert_eq!(outcomes[..2], [Ok(1), Ok(2)]);
    assert!(outcomes[2].as_ref().is_err_and(|error| error.contains("TimedOut")), "{outcomes:?}");

    // The plain variant drops the error: Ok with one entry fewer (known dynamixel2 0.9 caveat).
    let plain = host.sync_read_u32(&[1, 2, 3], address::PRESENT_POSITION).unwrap();
    assert_eq!(plain.len(), 2);

    // The scan lists the servos that answer.
    let found: Vec<u8> =
        host.scan().unwrap().into_iter().map(|response| response.unwrap().motor_id).collect();
    assert_eq!(found, [1, 2, 4, 5, 6, 7, 8, 9, 10]);
    assert!(server.snapshot()[2].missing);
}

#[test]
fn missing_servo_mid_list_shifts_later_replies() {
    let (server, mut host) = start();
    server.with_bus(|bus| bus.faults_mut(2).unwrap().missing = true);
    let mut outcomes = Vec::new();
    host.sync_read_u32_cb(&[1, 2, 3], address::PRESENT_POSITION, |response| outcomes.push(response.is_ok()))
        .unwrap();
    // ID 3's reply is consumed in ID 2's slot (wrong packet ID), then ID 3's slot times out.
    assert_eq!(outcomes, [true, false, false]);
}

#[test]
fn hardware_error_sets_alert_bit_and_blocks_torque_until_reboot() {
    let (server, mut host) = start();
    host.write_u8(6, address::TORQUE_ENABLE, 1).unwrap();
    server.with_bus(|bus| bus.faults_mut(6).unwrap().hardware_error_bits = hardware_error::OVERLOAD);

    let ping = host.ping(6).unwrap();
    assert!(ping.alert, "alert bit set while Hardware Error Status is non-zero");
    let status = host.read_u8(6, address::HARDWARE_ERROR_STATUS).unwrap();
    assert!(status.alert);
    assert_eq!(status.data, hardware_error::OVERLOAD);
    assert_eq!(host.read_u8(6, address::TORQUE_ENABLE).unwrap().data, 0, "the error forced torque off");
    let refused = host.write_u8(6, address::TORQUE_ENABLE, 1).unwrap_err();
    assert_eq!(motor_error_number(&refused), Some(1), "result fail");
    assert!(!host.ping(5).unwrap().alert, "other servos are fine");

    // The condition clears, but only a reboot clears the latched register.
    server.with_bus(|bus| bus.faults_mut(6).unwrap().hardware_error_bits = 0);
    assert!(host.ping(6).unwrap().alert);
    host.reboot(6).unwrap();
    let after = host.read_u8(6, address::HARDWARE_ERROR_STATUS).unwrap();
    assert!(!after.alert);
    assert_eq!(after.data, 0);
    host.write_u8(6, address::TORQUE_ENABLE, 1).unwrap();
}

#[test]
fn corrupt_reply_crc_is_caught_by_the_host() {
    let (server, mut host) = start();
    server.with_bus(|bus| bus.faults_mut(8).unwrap().corrupt_reply_crc = true);
    let error = host.ping(8).unwrap_err();
    assert!(
        matches!(
            error,
            TransferError::ReadError(ReadError::InvalidMessage(dynamixel2::InvalidMessage::InvalidChecksum(
                _
            )))
        ),
        "{error:?}"
    );
    assert!(host.ping(7).is_ok());
}

#[test]
fn stray_bytes_before_a_reply_make_the_host_give_up_on_it() {
    // The false header's ID and LEN are the real header's FF FF FD: 0xFDFF bytes announced,
    // more than the host's buffer, so dynamixel2 reports a full buffer, not the packet.
    let (server, mut host) = start();
    server.with_bus(|bus| bus.faults_mut(4).unwrap().stray_bytes_before_reply = true);
    let error = host.ping(4).unwrap_err();
    assert!(matches!(error, TransferError::ReadError(ReadError::BufferFull(_))), "{error:?}");
    assert!(host.ping(5).is_ok(), "the next instruction starts clean");
}

#[test]
fn late_reply_misses_the_host_deadline() {
    let (server, mut host) = start();
    server.with_bus(|bus| bus.faults_mut(9).unwrap().reply_delay_s = 0.080);
    let error = host.ping(9).unwrap_err();
    assert!(is_timeout(&error), "{error:?}");
    // Let the late reply land, then a fresh transaction starts clean (dynamixel2 discards input).
    std::thread::sleep(Duration::from_millis(120));
    assert_eq!(host.ping(9 - 1).unwrap().motor_id, 8);

    server.with_bus(|bus| bus.faults_mut(9).unwrap().reply_delay_s = 0.010);
    assert_eq!(host.ping(9).unwrap().motor_id, 9, "10 ms is within the ~34 ms timeout");
}

#[test]
fn bus_watchdog_trips_on_injected_time_and_refuses_goals() {
    let (server, mut host) = start();
    host.write_u8(1, address::TORQUE_ENABLE, 1).unwrap();
    host.write_u8(1, address::BUS_WATCHDOG, 5).unwrap(); // 100 ms
    host.write_u32(1, address::GOAL_POSITION, 2000).unwrap();
    server.advance(0.25); // no instruction for 250 ms of bus time

    assert_eq!(host.read_u8(1, address::BUS_WATCHDOG).unwrap().data, 0xFF, "-1: tripped");
    let goal = host.read_u32(1, address::GOAL_POSITION).unwrap().data;
    assert_eq!(goal, host.read_u32(1, address::PRESENT_POSITION).unwrap().data, "stopped: goal := present");
    let refused = host.write_u32(1, address::GOAL_POSITION, 100).unwrap_err();
    assert_eq!(motor_error_number(&refused), Some(4), "data range error until the watchdog is cleared");
    host.write_u8(1, address::BUS_WATCHDOG, 0).unwrap();
    host.write_u32(1, address::GOAL_POSITION, 100).unwrap();
}

#[test]
fn stop_reports_torque_off_in_the_virtual_servos() {
    let (server, mut host) = start();
    host.write_u8(3, address::TORQUE_ENABLE, 1).unwrap();
    assert!(server.snapshot()[2].torque_enabled);
    // What careful host code does on exit: torque off everywhere, then confirm.
    let torque_off: Vec<SyncWriteData<u8>> =
        IDS.iter().map(|&id| SyncWriteData { motor_id: id, data: 0 }).collect();
    host.sync_write_u8(address::TORQUE_ENABLE, &torque_off).unwrap();
    assert_eq!(host.read_u8(3, address::TORQUE_ENABLE).unwrap().data, 0);
    assert!(server.is_running());
    let final_state = server.stop().unwrap();
    assert_eq!(final_state.len(), 10);
    assert!(final_state.iter().all(|servo| !servo.torque_enabled));
}

#[test]
fn bus_of_other_size_and_ids() {
    let config = BusConfig::with_ids(vec![21, 22]);
    let (server, port) = PtyServer::spawn(VirtualBus::new(&config).unwrap(), &PtyOptions::default()).unwrap();
    let mut host = dynamixel2::Bus::new(port).unwrap();
    let found: Vec<u8> =
        host.scan().unwrap().into_iter().map(|response| response.unwrap().motor_id).collect();
    assert_eq!(found, [21, 22]);
    drop(server);
}

/// Known dynamixel2 0.9.1 defect, pinned so that a fix shows up here: its unstuffing state
/// machine resets on a third FF, so it misses the FF FF FD in FF FF FF FD and keeps the stuffed
/// FD. The virtual bus stuffs per the e-manual (sliding window); a block read whose bytes run
/// FF FF FF FD (e.g. Goal Velocity -1 then Profile Acceleration 253, or Present PWM -1, Present
/// Load -1, Present Velocity 253 in one read of 124..) comes back one byte long. Workaround in
/// host code: read one register per transaction (no single register can hold FF FF FF FD).
#[test]
fn dynamixel2_misreads_a_stuffed_ff_ff_ff_fd_reply() {
    let (server, mut host) = start();
    host.write_u8(5, address::OPERATING_MODE, 1).unwrap();
    host.write_u32(5, address::GOAL_VELOCITY, u32::MAX).unwrap(); // -1: bytes FF FF FF FF
    host.write_u32(5, address::PROFILE_ACCELERATION, 0xFD).unwrap(); // bytes FD 00 00 00
    let stored =
        server.with_bus(|bus| bus.servo(5).unwrap().table.read(address::GOAL_VELOCITY, 5).unwrap().to_vec());
    assert_eq!(stored, [0xFF, 0xFF, 0xFF, 0xFF, 0xFD]);

    let error = host.read(5, address::GOAL_VELOCITY, 5).unwrap_err();
    let count_error = match error {
        TransferError::ReadError(ReadError::InvalidMessage(
            dynamixel2::InvalidMessage::InvalidParameterCount(count),
        )) => count,
        other => panic!("expected the parameter-count error of dynamixel2 0.9.1, got {other:?}"),
    };
    assert_eq!(count_error.actual, 6, "the stuffed FD was not removed");

    // The workaround: one register per read.
    assert_eq!(host.read_u32(5, address::GOAL_VELOCITY).unwrap().data, u32::MAX);
    assert_eq!(host.read_u32(5, address::PROFILE_ACCELERATION).unwrap().data, 0xFD);
}

/// The other direction: dynamixel2 does not stuff FF FF FF FD in what it sends either; the
/// virtual bus accepts the unstuffed pattern as is when no FD follows it, so the write lands.
#[test]
fn unstuffed_ff_ff_ff_fd_from_the_host_is_accepted() {
    let (server, mut host) = start();
    host.write_u8(5, address::OPERATING_MODE, 1).unwrap();
    let data = [0xFF, 0xFF, 0xFF, 0xFF, 0xFD, 0x00, 0x00, 0x00]; // Goal Velocity -1, Profile Acceleration 253
    host.write(5, address::GOAL_VELOCITY, &data).unwrap();
    let stored =
        server.with_bus(|bus| bus.servo(5).unwrap().table.read(address::GOAL_VELOCITY, 8).unwrap().to_vec());
    assert_eq!(stored, data);
}

/// The CLI serves with the real clock: the motor moves with wall time and nothing else.
#[test]
fn real_time_clock_moves_the_motor_without_manual_steps() {
    let options = PtyOptions { clock: aquamilr_servo_bus::ServeClock::RealTime, ..PtyOptions::default() };
    let (server, port) = PtyServer::spawn(VirtualBus::default(), &options).unwrap();
    let mut host = dynamixel2::Bus::new(port).unwrap();
    host.write_u32(2, address::GOAL_POSITION, 4000).unwrap();
    host.write_u8(2, address::TORQUE_ENABLE, 1).unwrap();
    std::thread::sleep(Duration::from_millis(100));
    let present = host.read_u32(2, address::PRESENT_POSITION).unwrap().data;
    assert!(present > 0 && present < 4000, "{present} ticks after ~0.1 s at 3891 ticks/s");
    assert!(server.with_bus(|bus| bus.now_s()) >= 0.1);
}
