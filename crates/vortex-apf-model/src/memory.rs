//! What the kernel says about memory (Linux; `None` elsewhere): how much is free, for refusing
//! work that cannot fit, and this process's peak, for reporting what a large render really used.

/// Free memory (`MemAvailable`), in bytes.
pub fn available() -> Option<u64> {
    kib_field("/proc/meminfo", "MemAvailable:")
}

/// Share of the free memory one piece of work may take: the GPU's staging copies, the images
/// drawn from it and everything else need the rest.
pub(crate) const SHARE: f64 = 0.5;

/// Work that would need more than `SHARE` of the free memory.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shortfall {
    /// Bytes the work needs.
    pub needed: u64,
    /// Bytes free.
    pub available: u64,
}

/// Refuses, before any work, `needed` bytes more than `SHARE` of the free memory (allowed when
/// the free memory cannot be known).
pub fn check_share(needed: u64) -> Result<(), Shortfall> {
    match available() {
        Some(available) if needed as f64 > SHARE * available as f64 => {
            Err(Shortfall { needed, available })
        }
        _ => Ok(()),
    }
}

/// The most resident memory this process has held so far (`VmHWM`), in bytes.
pub fn peak_resident() -> Option<u64> {
    kib_field("/proc/self/status", "VmHWM:")
}

fn kib_field(file: &str, key: &str) -> Option<u64> {
    let text = std::fs::read_to_string(file).ok()?;
    let line = text.lines().find(|l| l.starts_with(key))?;
    let kib: u64 = line[key.len()..].split_whitespace().next()?.parse().ok()?;
    Some(kib * 1024)
}

#[cfg(test)]
mod tests {
    #[test]
    #[cfg(target_os = "linux")]
    fn both_figures_are_read_on_linux() {
        let peak = super::peak_resident().expect("VmHWM");
        let free = super::available().expect("MemAvailable");
        assert!(peak > 1 << 20, "a running test holds more than 1 MiB");
        assert!(free > 0);
        assert!(super::check_share(1 << 20).is_ok());
        let too_much = super::check_share(free).unwrap_err();
        assert_eq!(too_much.needed, free);
    }
}
