//! One part of a study split N ways, so that N processes (a Slurm job array's tasks, say) can
//! each run their part and `merge` can put the parts back together.
//!
//! Item `i` of a study (a scene of `sweep`, a scenario of `movingai`) belongs to shard
//! `i mod N`. Dealing items round-robin rather than in blocks keeps the shards' costs close when
//! the cost grows along the study (the sweep's scenes are ordered by obstacle count, a `.scen`
//! file's scenarios by length).

/// Shard `index` of `count` (0 ≤ index < count).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub index: usize,
    pub count: usize,
}

/// Why a shard could not be named.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct ShardError(String);

impl Shard {
    /// The whole study as one part: what a run without `--shard` does.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// `K/N`, K counted from 0.
    pub fn parse(text: &str) -> Result<Shard, ShardError> {
        let bad = || ShardError(format!("`{text}` is not K/N (shard K of N, 0 ≤ K < N)"));
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let index: usize = k.trim().parse().map_err(|_| bad())?;
        let count: usize = n.trim().parse().map_err(|_| bad())?;
        Shard::new(index, count)
    }

    pub fn new(index: usize, count: usize) -> Result<Shard, ShardError> {
        if count == 0 || index >= count {
            return Err(ShardError(format!(
                "shard {index}/{count} does not exist (shard K of N needs 0 ≤ K < N)"
            )));
        }
        Ok(Shard { index, count })
    }

    /// The shard of a Slurm array task, from the variables Slurm sets in each task
    /// (`SLURM_ARRAY_TASK_ID`, `SLURM_ARRAY_TASK_COUNT`, `SLURM_ARRAY_TASK_MIN`), looked up with
    /// `var`. Task ids are counted from the array's first, so `--array=1-4` works as well as
    /// `--array=0-3`; an array with gaps or steps (`0-9:2`) cannot be told apart from missing
    /// tasks and is refused.
    pub fn from_slurm(var: impl Fn(&str) -> Option<String>) -> Result<Shard, ShardError> {
        let number = |name: &str| -> Result<usize, ShardError> {
            let value = var(name).ok_or_else(|| {
                ShardError(format!(
                    "{name} is not set: `--shard auto` works only inside a Slurm job array \
                     (sbatch --array=0-N)"
                ))
            })?;
            value
                .trim()
                .parse()
                .map_err(|_| ShardError(format!("{name} is `{value}`, not a whole number")))
        };
        let id = number("SLURM_ARRAY_TASK_ID")?;
        let count = number("SLURM_ARRAY_TASK_COUNT")?;
        let first = match var("SLURM_ARRAY_TASK_MIN") {
            Some(_) => number("SLURM_ARRAY_TASK_MIN")?,
            None => 0,
        };
        let index = id
            .checked_sub(first)
            .filter(|&k| k < count)
            .ok_or_else(|| {
                ShardError(format!(
                    "task {id} of an array of {count} starting at {first}: the array must be \
                 contiguous (--array=0-{})",
                    count.saturating_sub(1)
                ))
            })?;
        Shard::new(index, count)
    }

    /// Whether item `i` of the study is this shard's.
    pub fn contains(self, i: usize) -> bool {
        i % self.count == self.index
    }

    /// This shard's items of a study of `total`, in order.
    pub fn items(self, total: usize) -> impl Iterator<Item = usize> {
        (self.index..total).step_by(self.count)
    }

    /// The file a shard's results go to: `shard-K-of-N.json`, K padded to N's digits so the
    /// files list in order.
    pub fn file_name(self) -> String {
        let width = self.count.to_string().len();
        format!("shard-{:0width$}-of-{}.json", self.index, self.count)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env<'a>(pairs: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |name| {
            pairs
                .iter()
                .find(|(k, _)| *k == name)
                .map(|(_, v)| v.to_string())
        }
    }

    #[test]
    fn the_shards_of_a_study_cover_it_once() {
        for count in 1..6 {
            let mut seen = vec![0; 17];
            for index in 0..count {
                let shard = Shard::new(index, count).unwrap();
                for i in shard.items(17) {
                    assert!(shard.contains(i));
                    seen[i] += 1;
                }
            }
            assert!(seen.iter().all(|&n| n == 1), "{count}: {seen:?}");
        }
    }

    #[test]
    fn parse_takes_k_of_n_and_refuses_the_rest() {
        assert_eq!(Shard::parse("2/4"), Ok(Shard { index: 2, count: 4 }));
        for bad in ["4/4", "0/0", "1", "a/3", "-1/3", "1/2/3"] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
        assert_eq!(
            Shard::new(3, 12).unwrap().file_name(),
            "shard-03-of-12.json"
        );
    }

    #[test]
    fn slurm_task_ids_count_from_the_first_task() {
        let ids = [
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ];
        assert_eq!(
            Shard::from_slurm(env(&ids)),
            Ok(Shard { index: 3, count: 4 })
        );
        let from_one = [
            ("SLURM_ARRAY_TASK_ID", "4"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
        ];
        assert_eq!(
            Shard::from_slurm(env(&from_one)),
            Ok(Shard { index: 3, count: 4 })
        );
        let stepped = [
            ("SLURM_ARRAY_TASK_ID", "8"),
            ("SLURM_ARRAY_TASK_COUNT", "5"),
            ("SLURM_ARRAY_TASK_MIN", "0"),
        ];
        assert!(Shard::from_slurm(env(&stepped)).is_err());
        let none = Shard::from_slurm(env(&[])).unwrap_err().to_string();
        assert!(none.contains("SLURM_ARRAY_TASK_ID is not set"), "{none}");
    }
}
