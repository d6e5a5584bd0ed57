//! Memory checked before allocating: one overflow-safe estimate and one limit for every
//! computation whose allocation grows with a number the user chose (grid resolution, sample
//! count, octree depth, ...).
//!
//! A computation states what it will allocate as a [`MemoryNeed`] (item count × bytes per item,
//! summed over its arrays, in `u128` so that no product of user numbers can wrap) and calls
//! [`MemoryNeed::check`] before the first allocation. The limit is, in order:
//! the process-wide limit set by [`set_limit`] (the CLI's `--max-memory`), else the memory the
//! operating system reports as available (`MemAvailable` of `/proc/meminfo`), else
//! [`FALLBACK_LIMIT`] where that file cannot be read. A refusal is a
//! [`MeshError::OutOfMemory`] naming what needed the memory, how much, the limit and the
//! parameter to change, before anything was allocated.
//!
//! The estimates are of the arrays the computation holds at its peak, not of every temporary:
//! they are meant to refuse a request that cannot fit (a 1000³ grid), not to predict the resident
//! size to the byte.

use std::sync::RwLock;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::error::{MeshError, Result};

/// The limit assumed when neither [`set_limit`] nor `/proc/meminfo` gives one: 4 GiB, a
/// machine's memory that few would miss.
pub const FALLBACK_LIMIT: u64 = 4 << 30;

/// 0 = no process-wide limit set.
static LIMIT: AtomicU64 = AtomicU64::new(0);

/// Sets the process-wide memory limit in bytes (the CLI's `--max-memory`); 0 clears it.
pub fn set_limit(bytes: u64) {
    LIMIT.store(bytes, Ordering::Relaxed);
}

/// How the user of the current front end raises the limit, as refusals name it.
static LIMIT_KNOB: RwLock<&'static str> = RwLock::new("meridian_mesh_core::memory::set_limit");

/// Names the way to raise the limit in refusals: each front end sets its own spelling (the
/// CLI `"--max-memory"`, the Python module `"meridian.set_max_memory(bytes)"`), so a message
/// never sends a user to an option their tool does not have. Rust callers see
/// `meridian_mesh_core::memory::set_limit` unless a front end changed it.
pub fn set_limit_knob(knob: &'static str) {
    // A poisoned lock only means a panic elsewhere while holding it: the value is still a
    // valid `&'static str`.
    *LIMIT_KNOB.write().unwrap_or_else(std::sync::PoisonError::into_inner) = knob;
}

/// The spelling set by [`set_limit_knob`].
pub fn limit_knob() -> &'static str {
    *LIMIT_KNOB.read().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// The memory a computation may use, in bytes, and where that number comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limit {
    /// Bytes.
    pub bytes: u64,
    /// Where the number comes from.
    pub source: LimitSource,
}

/// Where a [`Limit`] comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LimitSource {
    /// Set by [`set_limit`] (the CLI's `--max-memory`).
    Set,
    /// The available memory reported by the operating system.
    Available,
    /// [`FALLBACK_LIMIT`]: the available memory could not be read.
    Fallback,
}

/// The current limit: [`set_limit`]'s, else the available memory, else [`FALLBACK_LIMIT`].
pub fn limit() -> Limit {
    match LIMIT.load(Ordering::Relaxed) {
        0 => match available() {
            Some(bytes) => Limit { bytes, source: LimitSource::Available },
            None => Limit { bytes: FALLBACK_LIMIT, source: LimitSource::Fallback },
        },
        bytes => Limit { bytes, source: LimitSource::Set },
    }
}

/// `MemAvailable` of `/proc/meminfo` in bytes, when the file exists and has it.
pub fn available() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    parse_meminfo(&text)
}

fn parse_meminfo(text: &str) -> Option<u64> {
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let mut words = line.split_whitespace().skip(1);
    let value: u64 = words.next()?.parse().ok()?;
    let unit = match words.next() {
        None => 1,
        Some(u) if u.eq_ignore_ascii_case("kb") => 1024,
        Some(_) => return None,
    };
    value.checked_mul(unit)
}

/// What a computation will allocate, summed over its arrays without overflow.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct MemoryNeed {
    what: String,
    remedy: &'static str,
    bytes: u128,
}

impl MemoryNeed {
    /// An empty need for `what` ("a 1000³ grid"), which the user shrinks as `remedy` says
    /// ("lower --grid", "raise the radius").
    pub fn new(what: impl Into<String>, remedy: &'static str) -> Self {
        Self { what: what.into(), remedy, bytes: 0 }
    }

    /// Adds `count` items of `bytes_each` bytes. Counts are products of user numbers, so they
    /// come in as `u128` (see [`count`]); the sum saturates rather than wraps.
    #[must_use]
    pub fn items(mut self, count: u128, bytes_each: usize) -> Self {
        self.bytes = self.bytes.saturating_add(count.saturating_mul(bytes_each as u128));
        self
    }

    /// Adds `count` values of type `T`.
    #[must_use]
    pub fn array<T>(self, count: u128) -> Self {
        self.items(count, std::mem::size_of::<T>())
    }

    /// The bytes needed.
    pub fn bytes(&self) -> u128 {
        self.bytes
    }

    /// Refuses when the need exceeds [`limit`].
    ///
    /// # Errors
    /// [`MeshError::OutOfMemory`] naming the need, the limit and the parameter to change.
    pub fn check(&self) -> Result<()> {
        self.check_against(limit())
    }

    /// Refuses when the need exceeds `limit`.
    ///
    /// # Errors
    /// As [`MemoryNeed::check`].
    pub fn check_against(&self, limit: Limit) -> Result<()> {
        if self.bytes <= u128::from(limit.bytes) {
            return Ok(());
        }
        Err(MeshError::OutOfMemory {
            what: self.what.clone(),
            needed: u64::try_from(self.bytes).unwrap_or(u64::MAX),
            limit: limit.bytes,
            limit_source: match limit.source {
                LimitSource::Set => "the limit set",
                LimitSource::Available => "the memory available",
                LimitSource::Fallback => "the assumed limit (available memory unknown)",
            },
            remedy: self.remedy,
            knob: limit_knob(),
        })
    }
}

/// The product of user-given sizes (grid dimensions, counts) as a `u128`, which cannot
/// overflow for up to two `u64` factors and saturates beyond.
pub fn count(factors: &[usize]) -> u128 {
    factors.iter().fold(1u128, |acc, &f| acc.saturating_mul(f as u128))
}

/// `bytes` for people: "812 B", "3.4 MiB", "22.4 TiB".
pub fn human(bytes: u128) -> String {
    const UNITS: [&str; 7] = ["B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"];
    let mut value = bytes as f64;
    let mut unit = 0;
    while value >= 1024.0 && unit + 1 < UNITS.len() {
        value /= 1024.0;
        unit += 1;
    }
    if unit == 0 { format!("{bytes} B") } else { format!("{value:.1} {}", UNITS[unit]) }
}

/// Parses a size: a number of bytes with an optional unit `K`, `M`, `G`, `T` (powers of 1024;
/// `KB`/`KiB` spellings and lowercase accepted), e.g. `512M`, `1.5G`, `4000000000`.
///
/// # Errors
/// [`MeshError::InvalidParameter`] naming the text and the expected form.
pub fn parse_size(name: &'static str, text: &str) -> Result<u64> {
    let t = text.trim();
    let split = t.find(|c: char| !(c.is_ascii_digit() || c == '.')).unwrap_or(t.len());
    let (number, unit) = t.split_at(split);
    let scale: f64 = match unit.trim().to_ascii_lowercase().as_str() {
        "" | "b" => 1.0,
        "k" | "kb" | "kib" => 1024.0,
        "m" | "mb" | "mib" => 1024f64.powi(2),
        "g" | "gb" | "gib" => 1024f64.powi(3),
        "t" | "tb" | "tib" => 1024f64.powi(4),
        _ => f64::NAN,
    };
    let bytes = number.parse::<f64>().map(|n| n * scale).unwrap_or(f64::NAN);
    if bytes.is_finite() && bytes >= 1.0 && bytes < u64::MAX as f64 {
        Ok(bytes as u64)
    } else {
        Err(MeshError::InvalidParameter {
            name,
            reason: format!(
                "`{}` is not a memory size; give bytes with an optional unit K, M, G or T \
                 (e.g. 512M, 8G)",
                crate::io::escape(text)
            ),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn meminfo_is_read_in_kilobytes() {
        let text = "MemTotal:       16000000 kB\nMemFree: 1 kB\nMemAvailable:    8000000 kB\n";
        assert_eq!(parse_meminfo(text), Some(8_000_000 * 1024));
        assert_eq!(parse_meminfo("MemTotal: 3 kB\n"), None);
        assert_eq!(parse_meminfo("MemAvailable: 3 MB\n"), None);
    }

    #[test]
    fn needs_never_wrap_and_refusals_say_what_to_lower() {
        // 2097152³ grid points of 24 bytes: wraps usize, not u128.
        let n = 2_097_152;
        let need = MemoryNeed::new("a grid", "lower --grid").array::<[f64; 3]>(count(&[n, n, n]));
        assert_eq!(need.bytes(), 24 * (n as u128).pow(3));
        let huge = MemoryNeed::new("x", "lower --n").items(count(&[usize::MAX; 4]), usize::MAX);
        assert_eq!(huge.bytes(), u128::MAX);
        let limit = Limit { bytes: 1 << 30, source: LimitSource::Set };
        let e = need.check_against(limit).unwrap_err().to_string();
        assert!(e.contains("a grid") && e.contains("--grid") && e.contains("1.0 GiB"), "{e}");
        assert!(e.contains(limit_knob()), "{e}");
        let small = MemoryNeed::new("a grid", "lower --grid").array::<f64>(count(&[10, 10, 10]));
        assert!(small.check_against(limit).is_ok());
    }

    #[test]
    fn sizes_parse_with_units() {
        assert_eq!(parse_size("m", "512M").unwrap(), 512 << 20);
        assert_eq!(parse_size("m", "1.5g").unwrap(), 3 << 29);
        assert_eq!(parse_size("m", "4096").unwrap(), 4096);
        assert_eq!(parse_size("m", "2 GiB").unwrap(), 2 << 30);
        for bad in ["", "x", "-1G", "0", "1Q", "nan", "1e400"] {
            assert!(parse_size("m", bad).is_err(), "{bad}");
        }
        assert_eq!(human(812), "812 B");
        assert_eq!(human(3 << 20), "3.0 MiB");
    }
}
