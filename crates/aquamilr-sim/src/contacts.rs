//! Which posts the hull presses and how hard: each post's contact force, the mean over a
//! control period, from rapier's contact impulses.

use rapier2d_f64::prelude::{ColliderSet, Group, NarrowPhase};

pub use aquamilr_control::PostForce;

/// Collision group of the posts.
pub const POST_GROUP: Group = Group::GROUP_2;

/// Contact impulses summed per post since the last [`PostContacts::take_mean`].
///
/// A post's collider carries its index in `user_data` and is in [`POST_GROUP`] (a fixed post
/// has no body, a post that gives has one); every contact pair joins a segment to a post
/// (segments collide with posts only).
#[derive(Clone, Debug, PartialEq)]
pub struct PostContacts {
    impulse_n_s: Vec<f64>,
    time_s: f64,
}

impl PostContacts {
    /// No contact yet, for `post_count` posts.
    pub fn new(post_count: usize) -> Self {
        Self { impulse_n_s: vec![0.0; post_count], time_s: 0.0 }
    }

    /// Adds one step of `dt_s`: each active pair's impulse to its post. Returns the step's
    /// total impulse over every pair, N s.
    pub fn add_step(&mut self, narrow_phase: &NarrowPhase, colliders: &ColliderSet, dt_s: f64) -> f64 {
        let mut total_n_s = 0.0;
        for pair in narrow_phase.contact_pairs().filter(|pair| pair.has_any_active_contact()) {
            let impulse_n_s = pair.total_impulse().length();
            total_n_s += impulse_n_s;
            let post = [pair.collider1, pair.collider2]
                .into_iter()
                .filter_map(|handle| colliders.get(handle))
                .find(|collider| collider.collision_groups().memberships == POST_GROUP)
                .map(|collider| collider.user_data as usize);
            if let Some(slot) = post.and_then(|index| self.impulse_n_s.get_mut(index)) {
                *slot += impulse_n_s;
            }
        }
        self.time_s += dt_s;
        total_n_s
    }

    /// The mean force on every post pressed since the last call, sorted by post, and starts a
    /// new period.
    pub fn take_mean(&mut self) -> Vec<PostForce> {
        let time_s = self.time_s;
        self.time_s = 0.0;
        self.impulse_n_s
            .iter_mut()
            .enumerate()
            .filter(|(_, impulse)| **impulse > 0.0)
            .map(|(post, impulse)| {
                let force_n = if time_s > 0.0 { *impulse / time_s } else { 0.0 };
                *impulse = 0.0;
                PostForce { post, force_n }
            })
            .collect()
    }
}
