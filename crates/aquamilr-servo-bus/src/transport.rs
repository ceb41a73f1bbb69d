//! Serving a [`VirtualBus`] over any `Read + Write` byte stream; the only code that sleeps or reads a clock.

use std::io::{ErrorKind, Read, Write};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Mutex, MutexGuard, PoisonError};
use std::time::{Duration, Instant};

use crate::bus::VirtualBus;
use crate::error::BusError;

/// Where the served bus gets its time from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ServeClock {
    /// The server never advances time: the caller calls [`VirtualBus::advance`] itself
    /// (deterministic tests).
    #[default]
    Manual,
    /// The server advances the bus by the real time elapsed between loop turns (the CLI).
    RealTime,
}

/// Locks the shared bus, shrugging off poisoning (a panicked test thread must not wedge the bus).
pub fn lock_bus(bus: &Mutex<VirtualBus>) -> MutexGuard<'_, VirtualBus> {
    bus.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Serves `bus` over `stream` until `stop` is set or the stream ends.
///
/// Each turn reads what is available, feeds it to the bus and writes the replies in order,
/// sleeping first for each reply's [`crate::Reply::delay_s`] (the bus lock is not held while
/// sleeping or writing). Of several instructions read in one turn only the last is answered
/// ([`VirtualBus::receive_latest`]): the server was late, and the host has moved on. `stop` is checked between reads, so the stream should have a read timeout
/// (reads failing with `TimedOut` or `WouldBlock` count as idle turns). Returns `Ok` when stopped
/// or at end of stream.
pub fn serve_stream<S: Read + Write>(
    stream: &mut S,
    bus: &Mutex<VirtualBus>,
    stop: &AtomicBool,
    clock: ServeClock,
) -> Result<(), BusError> {
    let mut buffer = [0u8; 1024];
    let mut last_turn = Instant::now();
    while !stop.load(Ordering::Acquire) {
        let received = match stream.read(&mut buffer) {
            Ok(0) => return Ok(()),
            Ok(count) => count,
            Err(error) if matches!(error.kind(), ErrorKind::TimedOut | ErrorKind::Interrupted) => 0,
            Err(error) if error.kind() == ErrorKind::WouldBlock => {
                std::thread::sleep(Duration::from_millis(1));
                0
            }
            Err(error) => return Err(error.into()),
        };
        let replies = {
            let mut bus = lock_bus(bus);
            if clock == ServeClock::RealTime {
                let now = Instant::now();
                bus.advance((now - last_turn).as_secs_f64());
                last_turn = now;
            }
            if received > 0 { bus.receive_latest(&buffer[..received]) } else { Vec::new() }
        };
        // Replies due at once go out in one write (one hand-over to the host's side of a
        // pseudo-terminal); a held-back one waits its delay first.
        let mut due = Vec::new();
        for reply in &replies {
            if reply.delay_s > 0.0 {
                stream.write_all(&due)?;
                due.clear();
                std::thread::sleep(Duration::from_secs_f64(reply.delay_s));
            }
            due.extend_from_slice(&reply.bytes);
        }
        stream.write_all(&due)?;
        if !replies.is_empty() {
            stream.flush()?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::VecDeque;

    /// An in-memory stream: scripted input, captured output, end of stream when drained.
    struct ScriptedStream {
        input: VecDeque<Vec<u8>>,
        output: Vec<u8>,
    }

    impl Read for ScriptedStream {
        fn read(&mut self, buffer: &mut [u8]) -> std::io::Result<usize> {
            let Some(chunk) = self.input.pop_front() else { return Ok(0) };
            buffer[..chunk.len()].copy_from_slice(&chunk);
            Ok(chunk.len())
        }
    }

    impl Write for ScriptedStream {
        fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
            self.output.extend_from_slice(bytes);
            Ok(bytes.len())
        }
        fn flush(&mut self) -> std::io::Result<()> {
            Ok(())
        }
    }

    /// The e-manual ping, split across two reads, is answered once with the 2XL430's model 1090.
    #[test]
    fn serves_a_split_ping_over_a_plain_stream() {
        let ping = [0xFF, 0xFF, 0xFD, 0x00, 0x01, 0x03, 0x00, 0x01, 0x19, 0x4E];
        let mut stream = ScriptedStream {
            input: VecDeque::from([ping[..4].to_vec(), ping[4..].to_vec()]),
            output: vec![],
        };
        let bus = Mutex::new(VirtualBus::default());
        serve_stream(&mut stream, &bus, &AtomicBool::new(false), ServeClock::Manual).unwrap();
        let reply = crate::packet::decode_status(&stream.output).unwrap();
        assert_eq!(reply.params, [0x42, 0x04, 46]);
    }
}
