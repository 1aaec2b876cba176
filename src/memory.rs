//! What the kernel says about memory (Linux; `None` elsewhere): how much is free, for refusing
//! work that cannot fit, and this process's peak, for reporting what a large render really used.

/// Free memory (`MemAvailable`), in bytes.
pub fn available() -> Option<u64> {
    kib_field("/proc/meminfo", "MemAvailable:")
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
    }
}
