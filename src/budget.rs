//! The run's memory budget: every loader and the renderer charge what they are about to
//! allocate *before* allocating it, so that no input — a 600-byte glTF declaring 16 million
//! vertices, a JPEG header claiming 16384², a GeoTIFF of 8192² cells — can make the process
//! abort on a failed allocation. An input that would exceed the budget is refused with an
//! error that names what is too large, the limit, and the flag that raises it.
//!
//! The charges are estimates of the bytes a stage keeps alive (decoded pixels, vertices after
//! instancing, the frame's buffers), made from the sizes a file *declares*, so they can be
//! checked before a single element is decoded. Small allocations (names, tables of a few
//! kilobytes) are not charged; the budget bounds what grows with the input.
//!
//! A charge lasts for the run ([`MemoryBudget::charge`]) or until its [`Reservation`] is
//! dropped ([`MemoryBudget::reserve`]), for working memory that a stage frees again.

use std::fmt;
use std::sync::atomic::{AtomicU64, Ordering};

/// The command-line flag that sets the budget, named in every refusal.
pub const FLAG: &str = "--memory-limit";

/// One binary mebibyte and gibibyte.
pub const MIB: u64 = 1 << 20;
pub const GIB: u64 = 1 << 30;

/// A byte budget shared by the stages of one run (thread-safe: charges are atomic).
#[derive(Debug)]
pub struct MemoryBudget {
    limit: u64,
    used: AtomicU64,
}

/// An input or a stage would take more memory than the run's budget has left.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "{what} would need {} of memory, but the run's memory budget is {}{}; \
     raise it with {FLAG} SIZE (e.g. {FLAG} {}GiB)",
    ByteSize(*.bytes),
    ByteSize(*.limit),
    in_use(*.used),
    suggested_gib(*.bytes, *.used)
)]
pub struct BudgetError {
    /// What was to be allocated: "the decoded photo site.jpg (16384 × 16384)", …
    pub what: String,
    pub bytes: u64,
    /// Already charged when the refusal happened.
    pub used: u64,
    pub limit: u64,
}

fn in_use(used: u64) -> String {
    if used == 0 {
        String::new()
    } else {
        format!(" with {} already in use", ByteSize(used))
    }
}

/// A limit in whole GiB that would have let the charge through.
fn suggested_gib(bytes: u64, used: u64) -> u64 {
    bytes.saturating_add(used).div_ceil(GIB)
}

impl MemoryBudget {
    /// A budget of `limit` bytes.
    pub fn new(limit: u64) -> Self {
        MemoryBudget {
            limit,
            used: AtomicU64::new(0),
        }
    }

    /// The default budget: half of the machine's memory (the cgroup's limit where that is
    /// smaller), so a run leaves the other half to the system and other programs; 4 GiB when
    /// the memory cannot be read.
    pub fn for_machine() -> Self {
        MemoryBudget::new(default_limit())
    }

    /// The budget in bytes.
    pub fn limit(&self) -> u64 {
        self.limit
    }

    /// Bytes charged so far and not released.
    pub fn used(&self) -> u64 {
        self.used.load(Ordering::Relaxed)
    }

    /// Charges `bytes` for the rest of the run, or refuses them (charging nothing) when they
    /// would exceed the limit.
    pub fn charge(&self, what: impl FnOnce() -> String, bytes: u64) -> Result<(), BudgetError> {
        let mut used = self.used.load(Ordering::Relaxed);
        loop {
            let total = used.saturating_add(bytes);
            if total > self.limit {
                return Err(BudgetError {
                    what: what(),
                    bytes,
                    used,
                    limit: self.limit,
                });
            }
            match self
                .used
                .compare_exchange_weak(used, total, Ordering::Relaxed, Ordering::Relaxed)
            {
                Ok(_) => return Ok(()),
                Err(now) => used = now,
            }
        }
    }

    /// Checks that `bytes` would fit without charging them: for an estimate made before a
    /// stage whose own loaders charge the pieces as they go.
    pub fn check(&self, what: impl FnOnce() -> String, bytes: u64) -> Result<(), BudgetError> {
        let used = self.used();
        if used.saturating_add(bytes) > self.limit {
            return Err(BudgetError {
                what: what(),
                bytes,
                used,
                limit: self.limit,
            });
        }
        Ok(())
    }

    /// Charges `bytes` until the returned reservation is dropped.
    pub fn reserve(
        &self,
        what: impl FnOnce() -> String,
        bytes: u64,
    ) -> Result<Reservation<'_>, BudgetError> {
        self.charge(what, bytes)?;
        Ok(Reservation {
            budget: self,
            bytes,
        })
    }

    /// Gives back `bytes` of an earlier [`charge`](Self::charge) whose memory has been freed.
    pub fn release_charge(&self, bytes: u64) {
        self.release(bytes);
    }

    fn release(&self, bytes: u64) {
        // Saturating: a release never takes the count below zero.
        let _ = self
            .used
            .fetch_update(Ordering::Relaxed, Ordering::Relaxed, |u| {
                Some(u.saturating_sub(bytes))
            });
    }
}

impl Default for MemoryBudget {
    fn default() -> Self {
        MemoryBudget::for_machine()
    }
}

/// Bytes held from a [`MemoryBudget`] until this is dropped.
#[derive(Debug)]
#[must_use = "the reservation is released when dropped"]
pub struct Reservation<'a> {
    budget: &'a MemoryBudget,
    bytes: u64,
}

impl Reservation<'_> {
    /// The bytes held.
    pub fn bytes(&self) -> u64 {
        self.bytes
    }
}

impl Drop for Reservation<'_> {
    fn drop(&mut self) {
        self.budget.release(self.bytes);
    }
}

/// Half of the physical memory, or of the cgroup's limit where one is set and smaller.
fn default_limit() -> u64 {
    let physical = physical_memory();
    let cgroup = cgroup_limit();
    let memory = match (physical, cgroup) {
        (Some(p), Some(c)) => p.min(c),
        (Some(m), None) | (None, Some(m)) => m,
        (None, None) => return 4 * GIB,
    };
    (memory / 2).max(256 * MIB)
}

/// `MemTotal` of /proc/meminfo, in bytes.
fn physical_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    kib.checked_mul(1024)
}

/// The cgroup v2 (`memory.max`) or v1 (`memory.limit_in_bytes`) limit of this process.
fn cgroup_limit() -> Option<u64> {
    [
        "/sys/fs/cgroup/memory.max",
        "/sys/fs/cgroup/memory/memory.limit_in_bytes",
    ]
    .iter()
    .filter_map(|p| std::fs::read_to_string(p).ok())
    .filter_map(|t| t.trim().parse::<u64>().ok())
    // v1 reports "no limit" as a huge number near i64::MAX.
    .find(|&b| b < (1 << 62))
}

/// A byte count in binary units, to three significant figures: "1.50 GiB", "640 KiB".
#[derive(Clone, Copy, Debug)]
pub struct ByteSize(pub u64);

impl fmt::Display for ByteSize {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        const UNITS: [&str; 6] = ["bytes", "KiB", "MiB", "GiB", "TiB", "PiB"];
        let mut value = self.0 as f64;
        let mut unit = 0;
        while value >= 1024.0 && unit + 1 < UNITS.len() {
            value /= 1024.0;
            unit += 1;
        }
        if unit == 0 {
            write!(f, "{} bytes", self.0)
        } else if value >= 100.0 {
            write!(f, "{value:.0} {}", UNITS[unit])
        } else if value >= 10.0 {
            write!(f, "{value:.1} {}", UNITS[unit])
        } else {
            write!(f, "{value:.2} {}", UNITS[unit])
        }
    }
}

/// Parses a size for [`FLAG`]: a number of bytes, or a number with a unit — `K`, `M`, `G`,
/// `T` (binary, as `KiB`, `MiB`, …; `KB`/`MB`/`GB`/`TB` are decimal), case-insensitive.
pub fn parse_size(text: &str) -> Result<u64, String> {
    let t = text.trim();
    let split = t
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(t.len());
    let (number, unit) = t.split_at(split);
    let value: f64 = number
        .parse()
        .map_err(|_| format!("{text:?} is not a size: expected e.g. 2GiB, 512M or 1500000000"))?;
    let factor: f64 = match unit.trim().to_ascii_lowercase().as_str() {
        "" | "b" => 1.0,
        "k" | "kib" => 1024.0,
        "m" | "mib" => MIB as f64,
        "g" | "gib" => GIB as f64,
        "t" | "tib" => (1u64 << 40) as f64,
        "kb" => 1e3,
        "mb" => 1e6,
        "gb" => 1e9,
        "tb" => 1e12,
        other => {
            return Err(format!(
                "{text:?}: unknown unit {other:?}; use K, M, G, T (binary) or KB, MB, GB, TB"
            ));
        }
    };
    let bytes = value * factor;
    if !bytes.is_finite() || bytes < 1.0 || bytes > u64::MAX as f64 {
        return Err(format!(
            "{text:?}: a memory limit must be at least one byte"
        ));
    }
    Ok(bytes as u64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn charges_accumulate_and_a_refusal_charges_nothing() {
        let budget = MemoryBudget::new(1000);
        budget.charge(|| "a".into(), 600).unwrap();
        let err = budget.charge(|| "the photo".into(), 500).unwrap_err();
        assert_eq!(budget.used(), 600);
        assert_eq!((err.bytes, err.used, err.limit), (500, 600, 1000));
        let text = err.to_string();
        assert!(text.contains("the photo") && text.contains(FLAG), "{text}");
        // The suggested flag value is one the flag accepts.
        let suggestion = text.rsplit(' ').next().unwrap().trim_end_matches(')');
        assert_eq!(parse_size(suggestion), Ok(GIB), "{text}");
        budget.charge(|| "b".into(), 400).unwrap();
        assert_eq!(budget.used(), 1000);
    }

    #[test]
    fn reservations_are_released_when_dropped() {
        let budget = MemoryBudget::new(100);
        {
            let r = budget.reserve(|| "tile".into(), 80).unwrap();
            assert_eq!(r.bytes(), 80);
            assert!(budget.reserve(|| "second".into(), 30).is_err());
        }
        assert_eq!(budget.used(), 0);
        let _again = budget.reserve(|| "second".into(), 30).unwrap();
    }

    #[test]
    fn check_does_not_charge() {
        let budget = MemoryBudget::new(100);
        budget.check(|| "x".into(), 100).unwrap();
        assert!(budget.check(|| "x".into(), 101).is_err());
        assert_eq!(budget.used(), 0);
    }

    #[test]
    fn the_default_is_within_the_machine() {
        let limit = default_limit();
        assert!(limit >= 256 * MIB);
        if let Some(p) = physical_memory() {
            assert!(limit <= p, "{limit} of {p}");
        }
    }

    #[test]
    fn sizes_parse_with_units() {
        assert_eq!(parse_size("2GiB"), Ok(2 * GIB));
        assert_eq!(parse_size("2g"), Ok(2 * GIB));
        assert_eq!(parse_size("512M"), Ok(512 * MIB));
        assert_eq!(parse_size("1.5GB"), Ok(1_500_000_000));
        assert_eq!(parse_size("1000"), Ok(1000));
        assert!(parse_size("lots").is_err());
        assert!(parse_size("2 parsecs").is_err());
        assert!(parse_size("0").is_err());
    }

    #[test]
    fn byte_sizes_print_short() {
        assert_eq!(ByteSize(512).to_string(), "512 bytes");
        assert_eq!(ByteSize(1536).to_string(), "1.50 KiB");
        assert_eq!(ByteSize(9_400_000_000).to_string(), "8.75 GiB");
        assert_eq!(ByteSize(300 * MIB).to_string(), "300 MiB");
    }
}
