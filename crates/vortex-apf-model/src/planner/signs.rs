//! The vortex turns a robot has latched (`auto`), by body: a short list kept sorted, since a run
//! meets a handful of bodies and looks a sign up for each nearby one at every step.

/// Latched signs, sorted by body.
#[derive(Debug, Clone, Default)]
pub(super) struct Signs(Vec<(usize, f64)>);

impl Signs {
    pub(super) fn get(&self, body: usize) -> Option<f64> {
        let found = self.0.binary_search_by_key(&body, |&(b, _)| b);
        found.ok().map(|k| self.0[k].1)
    }

    /// Fixes body's sign to `sign()` unless it has one already.
    pub(super) fn latch(&mut self, body: usize, sign: impl FnOnce() -> f64) {
        if let Err(k) = self.0.binary_search_by_key(&body, |&(b, _)| b) {
            self.0.insert(k, (body, sign()));
        }
    }
}
