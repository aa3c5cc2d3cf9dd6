//! When a dump writes a frame: every `interval` of simulated time from t = 0, and at the
//! steps nearest to listed times.

/// The steps of a dump's frames.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameSteps {
    /// A frame every this many steps (from step 0), if an interval was given.
    every: Option<u64>,
    /// Steps of the listed times, ascending, without repeats.
    listed: Vec<u64>,
}

impl FrameSteps {
    /// Frames every `interval` s and at `times` s, with a step of `dt` s.
    pub fn new(interval: Option<f64>, times: &[f64], dt: f64) -> Self {
        let every = interval.map(|i| ((i / dt).round() as u64).max(1));
        let mut listed: Vec<u64> = times.iter().map(|t| (t / dt).round() as u64).collect();
        listed.sort_unstable();
        listed.dedup();
        FrameSteps { every, listed }
    }

    /// `every 0.5 s, at 1 s, 2 s` (empty without frames).
    pub fn describe(&self, dt: f64) -> String {
        let mut parts = Vec::new();
        if let Some(k) = self.every {
            parts.push(format!("every {:.4} s", k as f64 * dt));
        }
        if !self.listed.is_empty() {
            let times: Vec<String> = self.listed.iter().map(|s| format!("{:.4} s", *s as f64 * dt)).collect();
            parts.push(format!("at {}", times.join(", ")));
        }
        parts.join(", ")
    }

    /// Whether `step` has a frame.
    pub fn due(&self, step: u64) -> bool {
        self.every.is_some_and(|k| step % k == 0) || self.listed.binary_search(&step).is_ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interval_frames_start_at_zero_and_listed_times_take_the_nearest_step() {
        let f = FrameSteps::new(Some(0.01), &[0.0234, 0.0234, 0.5], 1e-3);
        let due: Vec<u64> = (0..60).filter(|s| f.due(*s)).collect();
        assert_eq!(due, vec![0, 10, 20, 23, 30, 40, 50]);
        assert!(f.due(500));
        let only_times = FrameSteps::new(None, &[0.0016], 1e-3);
        assert_eq!((0..10).filter(|s| only_times.due(*s)).collect::<Vec<_>>(), vec![2]);
    }
}
