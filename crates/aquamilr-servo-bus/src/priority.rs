//! Asking the operating system to run a thread before the host's other work: a servo answers
//! within its Return Delay Time whatever its host is doing, and a virtual one on a busy host
//! only does if its thread is run as soon as the host's request arrives.
//!
//! A low nice value is not enough on Linux: with autogroups (one per session, the default) it
//! orders threads only within their session, and a session that also runs the host's own
//! busy-waiting SDK waits its turn behind every other session. The real-time FIFO policy, at
//! its lowest priority, comes before all of them; a thread that sleeps between requests, as
//! the server does, takes almost nothing from the rest.

/// How a thread came to be run first.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ThreadPreference {
    /// The real-time FIFO policy, lowest priority: before every time-shared thread.
    RealTime,
    /// Time-shared, at this nice value (the real-time policy was refused).
    Nice(i32),
}

/// The nice value a thread gets when the real-time policy is refused: the lowest.
pub const FIRST_NICE: i32 = -20;

/// Runs the calling thread first: the real-time FIFO policy, or failing that (no privilege:
/// root or CAP_SYS_NICE is needed) nice [`FIRST_NICE`]; an error if both are refused.
pub fn run_this_thread_first() -> Result<ThreadPreference, String> {
    use thread_priority::{
        RealtimeThreadSchedulePolicy, ThreadPriority, ThreadSchedulePolicy, set_thread_priority_and_policy,
        thread_native_id,
    };
    let fifo = ThreadSchedulePolicy::Realtime(RealtimeThreadSchedulePolicy::Fifo);
    match set_thread_priority_and_policy(thread_native_id(), ThreadPriority::Min, fifo) {
        Ok(()) => Ok(ThreadPreference::RealTime),
        Err(real_time) => match set_this_thread_nice(FIRST_NICE) {
            Ok(()) => Ok(ThreadPreference::Nice(FIRST_NICE)),
            Err(nice) => {
                Err(format!("real-time policy refused ({real_time:?}), nice {FIRST_NICE} refused ({nice})"))
            }
        },
    }
}

/// Sets the calling thread's nice value to `nice` (-20..=19, lower runs first; below 0 needs
/// root or CAP_SYS_NICE). An error if the system refuses or has no per-thread priorities; the
/// thread runs on at its priority either way.
pub fn set_this_thread_nice(nice: i32) -> std::io::Result<()> {
    #[cfg(target_os = "linux")]
    {
        rustix::process::setpriority_process(Some(rustix::thread::gettid()), nice)
            .map_err(std::io::Error::from)
    }
    #[cfg(not(target_os = "linux"))]
    {
        let _ = nice;
        Err(std::io::ErrorKind::Unsupported.into())
    }
}
