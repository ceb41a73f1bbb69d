//! Start-up's exchanges, each retried under the patient [`RetryPolicy`]: the check of every
//! servo (ping, model, Hardware Error Status) and the configuration steps, whose failures name
//! the step, the servo and the fault.

use std::borrow::BorrowMut;

use super::error::{DynamixelError, HardwareFault, StartupRefusal, WrongModel};
use super::retry::{RetryPolicy, RetryingBus};
use super::tally::CorruptReplies;
use super::transfer::{DynamixelBus, ReplyFault};
use aquamilr_xl430::{MODEL_NUMBER, address};

/// The bus during start-up (or calibration), and the policy every step is retried under.
pub(super) struct StartUp<'a, B> {
    /// The bus, counting every reply.
    pub bus: &'a mut RetryingBus<B>,
    /// Every step's attempts.
    pub policy: RetryPolicy,
}

impl<B: BorrowMut<DynamixelBus>> StartUp<'_, B> {
    /// The error of `step` on servo `id`, after every attempt ended in `fault`.
    fn failed(&self, step: &'static str, id: u8, fault: ReplyFault) -> DynamixelError {
        let corrupt = if matches!(fault, ReplyFault::Corrupt | ReplyFault::Unread) {
            self.bus.tally().corrupt()
        } else {
            CorruptReplies::default()
        };
        DynamixelError::Setup { step, id, fault, attempts: self.policy.attempts, corrupt }
    }

    /// Pings every ID, checks the model and reads Hardware Error Status; writes nothing.
    ///
    /// Each servo lands in one list at most: no reply (nothing arrived on any attempt), corrupt
    /// (it answered, but never intact), wrong model, or hardware error (the register read
    /// non-zero; the alert bit alone, or a corrupt read of the register, is not one).
    pub fn check(&mut self, ids: &[u8]) -> Result<StartupRefusal, DynamixelError> {
        let mut refusal = StartupRefusal::default();
        let mut corrupt = Vec::new();
        for &id in ids {
            let (step, fault) = match self.bus.ping(id, self.policy) {
                Ok((model, _, _)) if model != MODEL_NUMBER => {
                    refusal.wrong_model.push(WrongModel { id, model });
                    continue;
                }
                Ok(_) => match self.bus.read(id, address::HARDWARE_ERROR_STATUS, 1, self.policy) {
                    Ok(reply) if reply.data[0] != 0 => {
                        refusal.hardware_error.push(HardwareFault { id, status: reply.data[0] });
                        continue;
                    }
                    Ok(_) => continue,
                    Err(fault) => ("hardware error status", fault),
                },
                Err(fault) => ("ping", fault),
            };
            match fault {
                ReplyFault::NoReply => refusal.no_reply.push(id),
                ReplyFault::Corrupt | ReplyFault::Unread => corrupt.push(id),
                other => return Err(self.failed(step, id, other)),
            }
        }
        refusal.no_reply.sort_unstable();
        refusal.corrupt = CorruptReplies(
            self.bus.tally().corrupt().0.into_iter().filter(|servo| corrupt.contains(&servo.id)).collect(),
        );
        refusal.wrong_model.sort_unstable_by_key(|servo| servo.id);
        refusal.hardware_error.sort_unstable_by_key(|servo| servo.id);
        Ok(refusal)
    }

    /// A write that may be repeated whatever an earlier attempt did (torque off, profiles,
    /// goal := present, the watchdog), acknowledged.
    pub fn write(&mut self, id: u8, at: u16, data: &[u8], step: &'static str) -> Result<(), DynamixelError> {
        let outcome = self.bus.write(id, at, data, self.policy);
        outcome.map(drop).map_err(|fault| self.failed(step, id, fault))
    }

    /// A read that must succeed.
    pub fn read(
        &mut self,
        id: u8,
        at: u16,
        count: u16,
        step: &'static str,
    ) -> Result<Vec<u8>, DynamixelError> {
        let outcome = self.bus.read(id, at, count, self.policy);
        outcome.map(|reply| reply.data).map_err(|fault| self.failed(step, id, fault))
    }

    /// A write confirmed by reading it back (Torque Enable, EEPROM). It is written again only
    /// when the read shows it did not take, never on a lost acknowledgement alone, which says
    /// nothing of whether it took.
    pub fn confirmed(
        &mut self,
        id: u8,
        at: u16,
        data: &[u8],
        step: &'static str,
    ) -> Result<(), DynamixelError> {
        let mut read_back = Vec::new();
        for _ in 0..self.policy.attempts {
            match self.bus.write(id, at, data, RetryPolicy::ONCE) {
                Err(fault) if !RetryPolicy::tries_again(&fault) => return Err(self.failed(step, id, fault)),
                _taken_or_unknown_until_read_back => {}
            }
            read_back = self.read(id, at, data.len() as u16, step)?;
            if read_back == data {
                return Ok(());
            }
        }
        Err(DynamixelError::NotTaken {
            step,
            id,
            written: data.to_vec(),
            read_back,
            attempts: self.policy.attempts,
        })
    }

    /// An EEPROM value, written (and confirmed) only if it differs: EEPROM has limited write
    /// cycles.
    pub fn eeprom(&mut self, id: u8, at: u16, data: &[u8], step: &'static str) -> Result<(), DynamixelError> {
        if self.read(id, at, data.len() as u16, step)? != data {
            self.confirmed(id, at, data, step)?;
        }
        Ok(())
    }
}
