//! Bus exchanges with a deadline of our own, replies matched by packet ID.
//!
//! dynamixel2 0.9.1 is used for framing, CRC and stuffing (`Bus::write_instruction`,
//! `Bus::read_status_response_deadline`), but not for its instruction helpers, because:
//! - every status read waits a fixed ~34 ms (`read_status_response`), so one absent servo costs
//!   more than half a 20 Hz period, twice with a retry: here each exchange gets its own timeout;
//! - its sync read matches replies to IDs in list order, so one absent servo shifts every later
//!   reply into the wrong slot (wrong packet ID errors): here replies are matched by packet ID;
//! - its plain `sync_read_*` drops per-servo errors: here every listed servo gets an outcome;
//! - it drops the ID of a corrupt packet: here a corrupt reply goes to the servo whose turn it was;
//! - a false header before a reply (line noise) makes it announce a full buffer and read nothing
//!   more until the next instruction: here that ends the exchange ([`ReplyFault::Unread`]).
//!
//! Its unstuffing defect (FF FF FF FD keeps the stuffed FD) shows up here as
//! [`ReplyFault::WrongLength`]; the robot's read falls back to one-register reads for that servo.

use std::time::{Duration, Instant};

use dynamixel2::ReadError;
use dynamixel2::instructions::{instruction_id, packet_id};

/// The host side of the bus: dynamixel2 over a serial port, with 1 KiB buffers.
pub type DynamixelBus = dynamixel2::Bus<Vec<u8>, Vec<u8>>;

/// Why a servo's reply to one exchange is missing or unusable.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ReplyFault {
    /// Nothing arrived from it before the exchange's deadline.
    #[error("no reply before the deadline")]
    NoReply,
    /// Its reply failed the CRC or the framing. The ID of a corrupt packet cannot be trusted: in a
    /// sync read it is the servo whose turn it was (servos answer in list order).
    #[error("corrupt reply (CRC or framing)")]
    Corrupt,
    /// Its reply was not read: an earlier reply of the same exchange broke the framing, and
    /// dynamixel2 reads nothing more until the next instruction.
    #[error("reply not read (the exchange broke off at an earlier corrupt reply)")]
    Unread,
    /// The servo answered with a non-zero error code (low 7 bits of ERR: 1 result fail,
    /// 2 instruction, 3 CRC, 4 data range, 5 data length, 6 data limit, 7 access).
    #[error("servo refused the instruction: error code {0}")]
    ErrorStatus(u8),
    /// The reply held `actual` data bytes instead of `expected` (dynamixel2 0.9.1 leaves the
    /// stuffed FD of FF FF FF FD in place).
    #[error("reply with {actual} data bytes instead of {expected}")]
    WrongLength {
        /// Bytes asked for.
        expected: usize,
        /// Bytes received.
        actual: usize,
    },
    /// The serial port failed.
    #[error("serial port: {0}")]
    Port(String),
}

/// One servo's usable reply.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ServoReply {
    /// The servo's ID.
    pub id: u8,
    /// The alert bit: the servo has a hardware error latched (Hardware Error Status != 0).
    pub alert: bool,
    /// The data bytes (unstuffed).
    pub data: Vec<u8>,
}

/// Outcome of one servo in an exchange.
pub type ServoOutcome = Result<ServoReply, ReplyFault>;

fn is_timeout(error: &std::io::Error) -> bool {
    matches!(error.kind(), std::io::ErrorKind::TimedOut | std::io::ErrorKind::WouldBlock)
}

/// What arrived in an exchange, in arrival order.
enum Arrival {
    /// An intact reply, matched to its slot by packet ID.
    Reply(usize),
    /// A reply whose sender is unknown: corrupt, or a refusal (dynamixel2 drops the packet of a
    /// non-zero error code).
    Unattributed(ReplyFault),
}

/// Sends one instruction and collects the replies of `repliers` (each `reply_len` data bytes)
/// until all have answered or `timeout` has passed. Outcomes are in `repliers` order.
///
/// An intact reply goes to the servo with its packet ID. A corrupt one (or a refusal, whose ID
/// dynamixel2 drops) goes to the first servo after the last one heard that has not answered:
/// servos answer in list order, so that is whose turn it was. Framing that breaks off (a false
/// header announcing more bytes than the buffer holds) ends the exchange: the servos not heard
/// by then get [`ReplyFault::Unread`].
pub fn exchange(
    bus: &mut DynamixelBus,
    target: u8,
    instruction: u8,
    params: &[u8],
    repliers: &[u8],
    reply_len: usize,
    timeout: Duration,
) -> Vec<ServoOutcome> {
    let deadline = Instant::now() + timeout;
    let sent =
        bus.write_instruction(target, instruction, params.len(), |buffer| buffer.copy_from_slice(params));
    if let Err(error) = sent {
        return vec![Err(ReplyFault::Port(error.to_string())); repliers.len()];
    }
    let mut outcomes: Vec<Option<ServoOutcome>> = vec![None; repliers.len()];
    let mut arrivals = Vec::new();
    let mut unheard = ReplyFault::NoReply;
    while arrivals.len() < repliers.len() {
        match bus.read_status_response_deadline(deadline) {
            Ok(packet) => {
                let slot = repliers
                    .iter()
                    .zip(&outcomes)
                    .position(|(&id, outcome)| id == packet.packet_id() && outcome.is_none());
                // A reply from a servo not asked (or asked and already answered) is stale: skip it.
                if let Some(slot) = slot {
                    let data = packet.parameters();
                    outcomes[slot] = Some(if data.len() == reply_len {
                        Ok(ServoReply { id: packet.packet_id(), alert: packet.alert(), data: data.to_vec() })
                    } else {
                        Err(ReplyFault::WrongLength { expected: reply_len, actual: data.len() })
                    });
                    arrivals.push(Arrival::Reply(slot));
                }
            }
            Err(ReadError::Io(error)) if is_timeout(&error) => break,
            Err(ReadError::MotorError(error)) => {
                arrivals.push(Arrival::Unattributed(ReplyFault::ErrorStatus(error.error_number())));
            }
            Err(ReadError::InvalidMessage(_)) => arrivals.push(Arrival::Unattributed(ReplyFault::Corrupt)),
            Err(ReadError::BufferFull(_)) => {
                arrivals.push(Arrival::Unattributed(ReplyFault::Corrupt));
                unheard = ReplyFault::Unread;
                if arrivals.len() < repliers.len() {
                    wait_out(deadline);
                }
                break;
            }
            Err(ReadError::Io(error)) => {
                unheard = ReplyFault::Port(error.to_string());
                break;
            }
        }
    }
    let mut turn = 0;
    for arrival in arrivals {
        match arrival {
            Arrival::Reply(slot) => turn = slot + 1,
            Arrival::Unattributed(fault) => {
                let sender = (turn..repliers.len()).chain(0..turn).find(|&slot| outcomes[slot].is_none());
                if let Some(slot) = sender {
                    outcomes[slot] = Some(Err(fault));
                    turn = slot + 1;
                }
            }
        }
    }
    outcomes.into_iter().map(|outcome| outcome.unwrap_or_else(|| Err(unheard.clone()))).collect()
}

/// Waits out an exchange whose framing broke off while servos were still to answer: the next
/// instruction would collide with their replies on a real bus, and what arrived late would be
/// read as the next exchange's (the next instruction discards what arrived before it).
fn wait_out(deadline: Instant) {
    if let Some(left) = deadline.checked_duration_since(Instant::now()) {
        std::thread::sleep(left);
    }
}

/// The single outcome of a unicast exchange.
fn single(mut outcomes: Vec<ServoOutcome>) -> ServoOutcome {
    outcomes.pop().unwrap_or(Err(ReplyFault::NoReply))
}

/// Ping: `(model, firmware)` and the alert bit.
pub fn ping(bus: &mut DynamixelBus, id: u8, timeout: Duration) -> Result<(u16, u8, bool), ReplyFault> {
    let reply = single(exchange(bus, id, instruction_id::PING, &[], &[id], 3, timeout))?;
    Ok((u16::from_le_bytes([reply.data[0], reply.data[1]]), reply.data[2], reply.alert))
}

/// Read of `count` bytes at `address` from one servo.
pub fn read(bus: &mut DynamixelBus, id: u8, address: u16, count: u16, timeout: Duration) -> ServoOutcome {
    let [address_low, address_high] = address.to_le_bytes();
    let [count_low, count_high] = count.to_le_bytes();
    let params = [address_low, address_high, count_low, count_high];
    single(exchange(bus, id, instruction_id::READ, &params, &[id], usize::from(count), timeout))
}

/// Write of `data` at `address` to one servo, waiting for its status.
pub fn write(bus: &mut DynamixelBus, id: u8, address: u16, data: &[u8], timeout: Duration) -> ServoOutcome {
    let mut params = address.to_le_bytes().to_vec();
    params.extend_from_slice(data);
    single(exchange(bus, id, instruction_id::WRITE, &params, &[id], 0, timeout))
}

/// Sync read of `count` bytes at `address` from every servo in `ids`; outcomes in `ids` order.
pub fn sync_read(
    bus: &mut DynamixelBus,
    ids: &[u8],
    address: u16,
    count: u16,
    timeout: Duration,
) -> Vec<ServoOutcome> {
    let mut params = address.to_le_bytes().to_vec();
    params.extend_from_slice(&count.to_le_bytes());
    params.extend_from_slice(ids);
    exchange(bus, packet_id::BROADCAST, instruction_id::SYNC_READ, &params, ids, usize::from(count), timeout)
}

/// Sync write of one `N`-byte value per servo at `address` (no replies).
pub fn sync_write<const N: usize>(
    bus: &mut DynamixelBus,
    address: u16,
    values: &[(u8, [u8; N])],
) -> Result<(), ReplyFault> {
    let mut params = address.to_le_bytes().to_vec();
    params.extend_from_slice(&(N as u16).to_le_bytes());
    for (id, bytes) in values {
        params.push(*id);
        params.extend_from_slice(bytes);
    }
    bus.write_instruction(packet_id::BROADCAST, instruction_id::SYNC_WRITE, params.len(), |buffer| {
        buffer.copy_from_slice(&params)
    })
    .map_err(|error| ReplyFault::Port(error.to_string()))
}

/// What a broadcast ping heard.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct BroadcastPing {
    /// Every intact reply, as `(id, model, firmware)`, in arrival order.
    pub found: Vec<(u8, u16, u8)>,
    /// Replies that arrived corrupt (their sender unknown). A framing that broke off ends the
    /// listening: the servos after it are not heard.
    pub corrupt: u32,
}

/// Broadcast ping: every reply until `timeout`. Corrupt replies are counted, not fatal
/// (dynamixel2's `scan` stops at the first one).
pub fn broadcast_ping(bus: &mut DynamixelBus, timeout: Duration) -> Result<BroadcastPing, ReplyFault> {
    let deadline = Instant::now() + timeout;
    bus.write_instruction(packet_id::BROADCAST, instruction_id::PING, 0, |_| ())
        .map_err(|error| ReplyFault::Port(error.to_string()))?;
    let mut heard = BroadcastPing::default();
    loop {
        match bus.read_status_response_deadline(deadline) {
            Ok(packet) => {
                // Anything but a ping reply is stale: skip it.
                if let [model_low, model_high, firmware] = *packet.parameters() {
                    heard.found.push((
                        packet.packet_id(),
                        u16::from_le_bytes([model_low, model_high]),
                        firmware,
                    ));
                }
            }
            Err(ReadError::Io(error)) if is_timeout(&error) => return Ok(heard),
            Err(ReadError::Io(error)) => return Err(ReplyFault::Port(error.to_string())),
            // dynamixel2 reads nothing more until the next instruction.
            Err(ReadError::BufferFull(_)) => {
                heard.corrupt += 1;
                wait_out(deadline);
                return Ok(heard);
            }
            Err(ReadError::InvalidMessage(_)) => heard.corrupt += 1,
            Err(ReadError::MotorError(_refused_ping)) => {}
        }
    }
}
