//! The viewer's clock for a scene that moves: the scene time on screen, whether it plays, and
//! how fast against the wall clock. A still scene's clock never moves.

/// Playback rates the viewer steps through with `[` and `]`: halving and doubling from 1.
const RATES: (f64, f64) = (1.0 / 16.0, 16.0);

#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    /// The scene time shown, in seconds.
    pub time: f64,
    pub playing: bool,
    /// Scene seconds per wall-clock second.
    pub rate: f64,
    /// Where rewinding goes: the scene's own start time.
    start: f64,
}

impl Clock {
    /// A clock at `start`, playing when `moves` (a still scene has nothing to play).
    pub fn new(start: f64, moves: bool) -> Clock {
        Clock {
            time: start,
            playing: moves,
            rate: 1.0,
            start,
        }
    }

    /// Moves the clock on by `seconds` of wall-clock time; true when the time shown changed.
    pub fn tick(&mut self, seconds: f64) -> bool {
        if !self.playing || seconds.is_nan() || seconds <= 0.0 {
            return false;
        }
        self.time += seconds * self.rate;
        true
    }

    pub fn toggle(&mut self) {
        self.playing = !self.playing;
    }

    pub fn slower(&mut self) {
        self.rate = (self.rate / 2.0).max(RATES.0);
    }

    pub fn faster(&mut self) {
        self.rate = (self.rate * 2.0).min(RATES.1);
    }

    pub fn rewind(&mut self) {
        self.time = self.start;
    }

    /// Plays over again from the start once the time shown runs `length` seconds past it (a
    /// crowd's run, replayed while the window is open).
    pub fn wrap(&mut self, length: f64) {
        if length > 0.0 && self.time > self.start + length {
            self.time = self.start + (self.time - self.start) % length;
        }
    }

    /// "t = 7.50 s, ×2, playing", for the outcome box.
    pub fn describe(&self) -> String {
        let state = if self.playing { "playing" } else { "paused" };
        format!("t = {:.2} s, ×{}, {state}", self.time, self.rate)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_clock_plays_pauses_changes_speed_and_rewinds() {
        let mut clock = Clock::new(2.0, true);
        assert!(clock.tick(0.5));
        assert_eq!(clock.time, 2.5);
        clock.faster();
        assert!(clock.tick(0.5));
        assert_eq!(clock.time, 3.5);
        clock.toggle();
        assert!(!clock.tick(1.0));
        assert_eq!(clock.time, 3.5);
        clock.rewind();
        assert_eq!(clock.time, 2.0);
        for _ in 0..10 {
            clock.slower();
        }
        assert_eq!(clock.rate, 1.0 / 16.0);
        assert!(!Clock::new(0.0, false).tick(1.0));
        let mut run = Clock::new(1.0, true);
        run.tick(2.5);
        run.wrap(3.0);
        assert_eq!(run.time, 3.5);
        run.wrap(2.0);
        assert_eq!(run.time, 1.5);
    }
}
