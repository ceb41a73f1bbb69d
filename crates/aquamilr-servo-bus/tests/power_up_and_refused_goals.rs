//! A virtual servo powers up with what its EEPROM holds and refuses a goal the way a real
//! 2XL430-W250 does.
//!
//! The lab's servos hold Operating Mode 4 (extended position) in EEPROM, set once beforehand;
//! its script never writes the mode and sends goals from about -2400 to 7300 ticks. Factory
//! servos are in mode 3 (position), where Goal Position must lie within Min/Max Position Limit
//! (0..=4095 by default; e-manual, Goal Position(116)). A goal outside it is not taken: a write
//! with a reply gets a status packet with error 6, Data Limit Error ("Data to be written in the
//! corresponding Address is outside of the Limit value", e-manual Protocol 2.0, Status Packet);
//! a sync write is a broadcast and has no status packet at all, so the refusal is silent. Every
//! Goal Position write and refusal is counted per servo, and so is every read answered.

use aquamilr_servo_bus::{
    BROADCAST_ID, BusConfig, EepromSettings, InstructionPacket, ServoTally, StatusError, StatusPacket,
    VirtualBus, address, decode_status, encode_instruction, instruction,
};

fn send(bus: &mut VirtualBus, id: u8, instruction: u8, params: Vec<u8>) -> Vec<StatusPacket> {
    let bytes = encode_instruction(&InstructionPacket { id, instruction, params });
    bus.receive(&bytes).iter().map(|reply| decode_status(&reply.bytes).unwrap()).collect()
}

fn write_goal(bus: &mut VirtualBus, id: u8, goal: i32) -> Vec<StatusPacket> {
    let mut params = address::GOAL_POSITION.to_le_bytes().to_vec();
    params.extend_from_slice(&goal.to_le_bytes());
    send(bus, id, instruction::WRITE, params)
}

/// One sync write of Goal Position: `goals` as (id, ticks).
fn sync_write_goals(bus: &mut VirtualBus, goals: &[(u8, i32)]) -> Vec<StatusPacket> {
    let mut params = address::GOAL_POSITION.to_le_bytes().to_vec();
    params.extend_from_slice(&4u16.to_le_bytes());
    for (id, goal) in goals {
        params.push(*id);
        params.extend_from_slice(&goal.to_le_bytes());
    }
    send(bus, BROADCAST_ID, instruction::SYNC_WRITE, params)
}

fn goal(bus: &VirtualBus, id: u8) -> i64 {
    bus.servo(id).unwrap().table.value(address::GOAL_POSITION)
}

#[test]
fn a_factory_servo_refuses_goals_outside_its_position_limits() {
    let mut bus = VirtualBus::default();
    assert_eq!(bus.servo(3).unwrap().table.operating_mode(), 3, "factory: position mode");
    assert_eq!(write_goal(&mut bus, 3, 1500), [StatusPacket { id: 3, error: 0, params: vec![] }]);
    // A write with a reply: the status says Data Limit (6) and the goal stays.
    assert_eq!(write_goal(&mut bus, 3, 7300), [StatusPacket { id: 3, error: 6, params: vec![] }]);
    assert_eq!(write_goal(&mut bus, 3, -2400), [StatusPacket { id: 3, error: 6, params: vec![] }]);
    assert_eq!(goal(&bus, 3), 1500);
    // A sync write: no reply at all, the refused goal is simply not taken; the others are.
    assert_eq!(sync_write_goals(&mut bus, &[(3, 7300), (4, 2000), (5, -2400)]), []);
    assert_eq!((goal(&bus, 3), goal(&bus, 4), goal(&bus, 5)), (1500, 2000, 0));
    let tally = |id| bus.servo(id).unwrap().tally;
    assert_eq!(
        tally(3),
        ServoTally {
            goal_writes: 4,
            goal_refusals: 3,
            last_goal_refusal: Some(StatusError::DataLimit),
            reads_answered: 0
        }
    );
    assert_eq!((tally(4).goal_writes, tally(4).goal_refusals), (1, 0));
    assert_eq!((tally(5).goal_writes, tally(5).goal_refusals), (1, 1));
}

#[test]
fn a_servo_powered_up_in_extended_position_mode_takes_the_labs_goals() {
    let lab = EepromSettings { baud_rate: 3, operating_mode: 4, ..EepromSettings::default() };
    let mut bus = VirtualBus::new(&BusConfig { eeprom: lab, ..BusConfig::default() }).unwrap();
    for servo in bus.servos() {
        assert_eq!(servo.table.operating_mode(), 4, "ID {}", servo.id());
        assert_eq!(servo.table.value(address::BAUD_RATE), 3, "1 Mbps stored");
    }
    // No mode write, torque on per ID, then goals outside one turn: all taken.
    for id in 1..=10 {
        assert_eq!(send(&mut bus, id, instruction::WRITE, vec![64, 0, 1])[0].error, 0);
    }
    assert_eq!(sync_write_goals(&mut bus, &[(1, 7300), (2, -2400)]), []);
    assert_eq!((goal(&bus, 1), goal(&bus, 2)), (7300, -2400));
    assert_eq!(bus.servo(1).unwrap().tally.goal_refusals, 0);
    // Two sync reads: every listed servo answers each, and each answer is counted.
    for (at, length) in [(address::PRESENT_POSITION, 4u16), (address::PRESENT_LOAD, 2)] {
        let mut params = at.to_le_bytes().to_vec();
        params.extend_from_slice(&length.to_le_bytes());
        params.extend(1..=10u8);
        let replies = send(&mut bus, BROADCAST_ID, instruction::SYNC_READ, params);
        assert_eq!(replies.iter().map(|status| status.id).collect::<Vec<_>>(), (1..=10).collect::<Vec<_>>());
    }
    assert!(bus.servos().iter().all(|servo| servo.tally.reads_answered == 2));
}

#[test]
fn a_setting_the_servo_cannot_store_is_refused_with_its_name() {
    let config = BusConfig {
        eeprom: EepromSettings { pwm_limit: 900, ..EepromSettings::default() },
        ..BusConfig::default()
    };
    let error = VirtualBus::new(&config).unwrap_err();
    assert_eq!(error.to_string(), "PWM Limit = 900 cannot be stored in a 2XL430's EEPROM (Data Range Error)");
}
