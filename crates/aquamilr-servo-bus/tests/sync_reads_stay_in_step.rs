//! A late server never puts a host's sync reads out of step.
//!
//! A real servo answers within its return delay (250 x 2 us by default), before its host can
//! send anything else. A virtual one runs in a process that the operating system may hold back
//! (a busy host): when it runs again it can find two instructions waiting, because the host
//! gave up on the first (ROBOTIS's SDK times out after about 35 ms) and sent the next. If it
//! answered both, the host would read the replies to the first as the replies to the second,
//! and, since the SDK matches replies by ID only, every read after it would be one behind. So
//! of the instructions found in one turn every one is executed, but only the last is
//! answered, and the replies dropped are counted.

use aquamilr_servo_bus::{
    BROADCAST_ID, InstructionPacket, ServeClock, VirtualBus, address, decode_status, encode_instruction,
    instruction, serve_stream,
};
use std::collections::VecDeque;
use std::io::{Read, Write};
use std::sync::Mutex;
use std::sync::atomic::AtomicBool;

fn sync_read(at: u16, length: u16) -> Vec<u8> {
    let mut params = at.to_le_bytes().to_vec();
    params.extend_from_slice(&length.to_le_bytes());
    params.extend(1..=10u8);
    encode_instruction(&InstructionPacket { id: BROADCAST_ID, instruction: instruction::SYNC_READ, params })
}

fn goal_sync_write(goal: i32) -> Vec<u8> {
    let mut params = address::GOAL_POSITION.to_le_bytes().to_vec();
    params.extend_from_slice(&4u16.to_le_bytes());
    for id in 1..=10u8 {
        params.push(id);
        params.extend_from_slice(&goal.to_le_bytes());
    }
    encode_instruction(&InstructionPacket { id: BROADCAST_ID, instruction: instruction::SYNC_WRITE, params })
}

/// Reads in the chunks given, then the end of the stream; keeps what is written.
struct Host {
    chunks: VecDeque<Vec<u8>>,
    written: Vec<u8>,
}

impl Read for Host {
    fn read(&mut self, buffer: &mut [u8]) -> std::io::Result<usize> {
        let Some(chunk) = self.chunks.pop_front() else { return Ok(0) };
        buffer[..chunk.len()].copy_from_slice(&chunk);
        Ok(chunk.len())
    }
}

impl Write for Host {
    fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
        self.written.extend_from_slice(bytes);
        Ok(bytes.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// The status packets in `bytes`, as (ID, parameter count).
fn statuses(mut bytes: &[u8]) -> Vec<(u8, usize)> {
    let mut found = Vec::new();
    while !bytes.is_empty() {
        let length = usize::from(u16::from_le_bytes([bytes[5], bytes[6]])) + 7;
        let status = decode_status(&bytes[..length]).unwrap();
        found.push((status.id, status.params.len()));
        bytes = &bytes[length..];
    }
    found
}

#[test]
fn a_late_turn_answers_only_the_last_instruction() {
    // One tick of the lab's loop found in one turn: the position read the host gave up on,
    // the load read it sent next.
    let mut late = sync_read(address::PRESENT_POSITION, 4);
    late.extend(sync_read(address::PRESENT_LOAD, 2));
    let mut host = Host { chunks: VecDeque::from([late]), written: Vec::new() };
    let bus = Mutex::new(VirtualBus::default());
    serve_stream(&mut host, &bus, &AtomicBool::new(false), ServeClock::Manual).unwrap();
    let answered = statuses(&host.written);
    assert_eq!(answered, (1..=10).map(|id| (id, 2)).collect::<Vec<_>>(), "only the load read, 2 bytes each");
    let bus = bus.lock().unwrap();
    assert_eq!(bus.superseded_replies(), 10);
    assert!(bus.servos().iter().all(|servo| servo.tally.reads_answered == 2), "both reads were executed");
}

#[test]
fn every_instruction_runs_and_one_on_time_is_answered_in_full() {
    let mut bus = VirtualBus::default();
    // A read given up on, then a goal write: the write is executed, the read's replies dropped.
    let mut late = sync_read(address::PRESENT_POSITION, 4);
    late.extend(goal_sync_write(1234));
    assert!(bus.receive_latest(&late).is_empty());
    assert!(bus.servos().iter().all(|servo| servo.table.value(address::GOAL_POSITION) == 1234));
    // On time: one instruction a turn, every reply, in list order.
    let replies = bus.receive_latest(&sync_read(address::PRESENT_POSITION, 4));
    assert_eq!(replies.iter().map(|reply| reply.id).collect::<Vec<_>>(), (1..=10).collect::<Vec<_>>());
    // A packet split across turns is one instruction, answered when complete.
    let whole = sync_read(address::PRESENT_LOAD, 2);
    assert!(bus.receive_latest(&whole[..7]).is_empty());
    assert_eq!(bus.receive_latest(&whole[7..]).len(), 10);
    assert_eq!(bus.superseded_replies(), 10);
}
