//! What the servos' replies were like: counted per ID (start-up, run, scan), and judged over a
//! sliding window of reads against the robot file's `max_corrupt_fraction`.

use std::collections::{BTreeMap, VecDeque};

use super::transfer::ReplyFault;

/// What to look at when replies arrive corrupt: the causes of a noisy bus.
pub const NOISY_BUS_ADVICE: &str = "check the wiring and connectors, the baud rate (every servo and the U2D2 \
     alike), the bus termination and the power supply";

/// How many reads the loop judges its bus over: 100, 5 s at 20 Hz, about 1000 replies, over
/// which a 5 % noise reads as 5 % +- 0.7 % and an 8 % one as 8 % +- 0.9 % (one standard
/// deviation), so the default limit of 10 % stops neither.
pub const NOISE_WINDOW_READS: usize = 100;

/// How one servo's replies went, over some exchanges.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ReplyCounts {
    /// Replies that arrived intact (CRC and framing good), whatever they said.
    pub intact: u64,
    /// Replies that arrived corrupt (CRC or framing).
    pub corrupt: u64,
    /// Exchanges in which nothing arrived from it before the deadline.
    pub no_reply: u64,
}

impl ReplyCounts {
    /// Counts one exchange's outcome. A reply left unread behind a corrupt one, or a port
    /// failure, says nothing of the servo and is not counted.
    pub fn record<T>(&mut self, outcome: &Result<T, ReplyFault>) {
        match outcome {
            Ok(_) | Err(ReplyFault::ErrorStatus(_) | ReplyFault::WrongLength { .. }) => self.intact += 1,
            Err(ReplyFault::Corrupt) => self.corrupt += 1,
            Err(ReplyFault::NoReply) => self.no_reply += 1,
            Err(ReplyFault::Unread | ReplyFault::Port(_)) => {}
        }
    }

    /// Replies that arrived, intact or corrupt.
    pub fn seen(&self) -> u64 {
        self.intact + self.corrupt
    }

    /// Corrupt replies over replies seen; 0 if none was seen.
    pub fn corrupt_fraction(&self) -> f64 {
        match self.seen() {
            0 => 0.0,
            seen => self.corrupt as f64 / seen as f64,
        }
    }
}

impl std::ops::Add for ReplyCounts {
    type Output = ReplyCounts;

    fn add(self, other: ReplyCounts) -> ReplyCounts {
        ReplyCounts {
            intact: self.intact + other.intact,
            corrupt: self.corrupt + other.corrupt,
            no_reply: self.no_reply + other.no_reply,
        }
    }
}

impl std::ops::Sub for ReplyCounts {
    type Output = ReplyCounts;

    /// # Panics
    /// If `other` counts more of anything than `self` (it must be an earlier total).
    fn sub(self, other: ReplyCounts) -> ReplyCounts {
        ReplyCounts {
            intact: self.intact - other.intact,
            corrupt: self.corrupt - other.corrupt,
            no_reply: self.no_reply - other.no_reply,
        }
    }
}

/// One servo's [`ReplyCounts`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ServoReplies {
    /// Its ID.
    pub id: u8,
    /// How its replies went.
    pub replies: ReplyCounts,
}

/// Every servo's [`ReplyCounts`], by ID.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ReplyTally {
    by_id: BTreeMap<u8, ReplyCounts>,
}

impl ReplyTally {
    /// Counts one exchange's outcome for servo `id`.
    pub fn record<T>(&mut self, id: u8, outcome: &Result<T, ReplyFault>) {
        self.by_id.entry(id).or_default().record(outcome);
    }

    /// Servo `id`'s counts (all 0 if it was never asked).
    pub fn of(&self, id: u8) -> ReplyCounts {
        self.by_id.get(&id).copied().unwrap_or_default()
    }

    /// Every servo's counts added up.
    pub fn total(&self) -> ReplyCounts {
        self.by_id.values().fold(ReplyCounts::default(), |sum, &counts| sum + counts)
    }

    /// Every servo asked, sorted by ID.
    pub fn servos(&self) -> Vec<ServoReplies> {
        self.by_id.iter().map(|(&id, &replies)| ServoReplies { id, replies }).collect()
    }

    /// The servos that sent at least one corrupt reply, sorted by ID.
    pub fn corrupt(&self) -> CorruptReplies {
        CorruptReplies(self.servos().into_iter().filter(|servo| servo.replies.corrupt > 0).collect())
    }
}

/// Servos that sent corrupt replies, sorted by ID; shown with their counts and
/// [`NOISY_BUS_ADVICE`], or as nothing if empty.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct CorruptReplies(pub Vec<ServoReplies>);

impl CorruptReplies {
    /// No servo in it.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The IDs, sorted.
    pub fn ids(&self) -> Vec<u8> {
        self.0.iter().map(|servo| servo.id).collect()
    }
}

impl std::fmt::Display for CorruptReplies {
    fn fmt(&self, formatter: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.is_empty() {
            return Ok(());
        }
        let listed: Vec<String> = self
            .0
            .iter()
            .map(|servo| {
                format!("{} ({} of {} corrupt)", servo.id, servo.replies.corrupt, servo.replies.seen())
            })
            .collect();
        write!(formatter, "corrupt replies from IDs [{}]: {NOISY_BUS_ADVICE}", listed.join(", "))
    }
}

/// Over what the noise was measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NoiseSpan {
    /// Every exchange of start-up, before torque on.
    StartUp,
    /// The last this many reads of the loop.
    LastReads(usize),
}

/// A bus found too noisy: more of its replies corrupt than `max_corrupt_fraction` allows.
#[derive(Clone, Debug, PartialEq)]
pub struct NoiseReport {
    /// Where it was measured.
    pub span: NoiseSpan,
    /// The replies over that span, all servos together.
    pub replies: ReplyCounts,
    /// The robot file's `max_corrupt_fraction`.
    pub limit: f64,
    /// Every servo with a corrupt reply so far (start-up, or the run), with its counts.
    pub corrupt: CorruptReplies,
}

impl NoiseReport {
    /// A report if `replies` has more than `limit` of its replies corrupt.
    pub fn judge(span: NoiseSpan, replies: ReplyCounts, limit: f64, tally: &ReplyTally) -> Option<Self> {
        (replies.corrupt_fraction() > limit).then(|| NoiseReport {
            span,
            replies,
            limit,
            corrupt: tally.corrupt(),
        })
    }
}

impl std::fmt::Display for NoiseReport {
    fn fmt(&self, formatter: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let span = match self.span {
            NoiseSpan::StartUp => "during start-up".to_string(),
            NoiseSpan::LastReads(reads) => format!("over the last {reads} reads"),
        };
        write!(
            formatter,
            "bus too noisy: {} of the {} replies {span} were corrupt ({:.1} %, max_corrupt_fraction {})",
            self.replies.corrupt,
            self.replies.seen(),
            100.0 * self.replies.corrupt_fraction(),
            self.limit,
        )?;
        if !self.corrupt.is_empty() {
            write!(formatter, "; {}", self.corrupt)?;
        }
        Ok(())
    }
}

/// The replies of the last `reads` reads, from the running totals of a [`ReplyTally`].
#[derive(Clone, Debug)]
pub struct NoiseWindow {
    reads: VecDeque<ReplyCounts>,
    capacity: usize,
    sum: ReplyCounts,
    last_total: ReplyCounts,
}

impl NoiseWindow {
    /// An empty window of `capacity` reads, counting from the tally's `total` now.
    pub fn new(capacity: usize, total: ReplyCounts) -> Self {
        NoiseWindow {
            reads: VecDeque::with_capacity(capacity),
            capacity,
            sum: ReplyCounts::default(),
            last_total: total,
        }
    }

    /// Closes one read: what the tally counted since the last call joins the window (the oldest
    /// read leaves it once full). Returns the window's counts once it holds `capacity` reads.
    pub fn close_read(&mut self, total: ReplyCounts) -> Option<ReplyCounts> {
        let read = total - self.last_total;
        self.last_total = total;
        self.reads.push_back(read);
        self.sum = self.sum + read;
        if self.reads.len() > self.capacity {
            let oldest = self.reads.pop_front().unwrap_or_default();
            self.sum = self.sum - oldest;
        }
        (self.reads.len() == self.capacity).then_some(self.sum)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn counts(intact: u64, corrupt: u64) -> ReplyCounts {
        ReplyCounts { intact, corrupt, no_reply: 0 }
    }

    #[test]
    fn only_arrived_replies_count_toward_the_fraction() {
        let mut tally = ReplyTally::default();
        tally.record::<()>(3, &Ok(()));
        tally.record::<()>(3, &Err(ReplyFault::Corrupt));
        tally.record::<()>(3, &Err(ReplyFault::ErrorStatus(1)));
        tally.record::<()>(3, &Err(ReplyFault::NoReply));
        tally.record::<()>(3, &Err(ReplyFault::Unread));
        tally.record::<()>(5, &Err(ReplyFault::NoReply));
        assert_eq!(tally.of(3), ReplyCounts { intact: 2, corrupt: 1, no_reply: 1 });
        assert_eq!(tally.of(3).corrupt_fraction(), 1.0 / 3.0);
        assert_eq!(tally.of(5).corrupt_fraction(), 0.0, "silence is not noise");
        assert_eq!(tally.total(), ReplyCounts { intact: 2, corrupt: 1, no_reply: 2 });
        assert_eq!(tally.corrupt().ids(), [3]);
        assert_eq!(
            tally.corrupt().to_string(),
            format!("corrupt replies from IDs [3 (1 of 3 corrupt)]: {NOISY_BUS_ADVICE}")
        );
        assert_eq!(ReplyTally::default().corrupt().to_string(), "");
    }

    #[test]
    fn the_window_judges_only_the_last_reads_once_full() {
        let mut window = NoiseWindow::new(3, counts(100, 50));
        let mut total = counts(100, 50);
        let mut step = |intact, corrupt| {
            total = total + counts(intact, corrupt);
            window.close_read(total)
        };
        assert_eq!(step(9, 1), None, "start-up's replies are not in it");
        assert_eq!(step(10, 0), None);
        assert_eq!(step(7, 3), Some(counts(26, 4)));
        assert_eq!(step(10, 0), Some(counts(27, 3)), "the first read left");
    }

    #[test]
    fn a_report_only_above_the_limit() {
        let tally = ReplyTally::default();
        assert_eq!(NoiseReport::judge(NoiseSpan::StartUp, counts(90, 10), 0.1, &tally), None, "at the limit");
        let report = NoiseReport::judge(NoiseSpan::LastReads(40), counts(89, 11), 0.1, &tally).unwrap();
        assert!(report.to_string().starts_with(
            "bus too noisy: 11 of the 100 replies over the last 40 reads were corrupt (11.0 %, max_corrupt_fraction 0.1)"
        ));
    }
}
