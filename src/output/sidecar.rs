//! The JSON sidecar written next to every render output (`out.png` → `out.png.json`): the
//! camera, a SHA-256 of the scene file and of every input file it names, the program version,
//! the render settings and the time. With it, a planning board can check which inputs and
//! which camera a montage came from, and the render can be redone.

use super::{OutputError, write_atomically};
use crate::camera::CameraReport;
use serde::Serialize;
use sha2::{Digest, Sha256};
use std::io::Read;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

/// The program that wrote the output.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Program {
    pub name: &'static str,
    pub version: &'static str,
}

impl Program {
    /// This build: the crate's name and version (Cargo.toml).
    pub fn this() -> Program {
        Program {
            name: env!("CARGO_PKG_NAME"),
            version: env!("CARGO_PKG_VERSION"),
        }
    }
}

/// A file and its hash.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HashedFile {
    /// The scene field that names it (`scene` for the scene file itself).
    pub field: String,
    pub path: String,
    pub bytes: u64,
    /// Lower-case hex.
    pub sha256: String,
}

/// The sidecar's contents.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Sidecar {
    pub program: Program,
    /// When the output was written, ISO 8601 in UTC.
    pub created_utc: String,
    /// The output file's name (the sidecar sits beside it).
    pub output: String,
    pub scene: HashedFile,
    pub inputs: Vec<HashedFile>,
    pub camera: CameraReport,
    /// Image size, samples, time, exposure, tone map, models: as the caller rendered.
    pub settings: serde_json::Value,
    /// The montage's photo, exposure match and outputs, when there is a photo.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub montage: Option<serde_json::Value>,
}

/// Where the sidecar of `output` goes: the output's name with `.json` appended.
pub fn sidecar_path(output: &Path) -> PathBuf {
    let mut name = output.file_name().unwrap_or_default().to_os_string();
    name.push(".json");
    output.with_file_name(name)
}

/// SHA-256 of a file's bytes, read in blocks (photos and soundings can be large).
pub fn hash_file(field: &str, path: &Path) -> Result<HashedFile, OutputError> {
    let io = |source| OutputError::Io {
        path: path.to_owned(),
        source,
    };
    let mut file = std::fs::File::open(path).map_err(io)?;
    // Only a regular file is hashed: a referenced path that became a device or FIFO (the
    // loader refused it with a warning) would be read for ever.
    if !file.metadata().map_err(io)?.is_file() {
        return Err(io(std::io::Error::other("not a regular file")));
    }
    let mut hasher = Sha256::new();
    let mut buffer = vec![0u8; 1 << 16];
    let mut bytes = 0u64;
    loop {
        let n = file.read(&mut buffer).map_err(io)?;
        if n == 0 {
            break;
        }
        hasher.update(&buffer[..n]);
        bytes += n as u64;
    }
    Ok(HashedFile {
        field: field.to_owned(),
        path: path.display().to_string(),
        bytes,
        sha256: hex(&hasher.finalize()),
    })
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// `time` as ISO 8601 UTC to the second ("2026-12-13T14:08:47Z"), from the days-from-civil
/// inverse (Hinnant, "chrono-Compatible Low-Level Date Algorithms").
pub fn utc_timestamp(time: SystemTime) -> String {
    let seconds = time
        .duration_since(SystemTime::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs()) as i64;
    let (days, second_of_day) = (seconds.div_euclid(86_400), seconds.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let day_of_era = z - era * 146_097;
    let year_of_era =
        (day_of_era - day_of_era / 1460 + day_of_era / 36_524 - day_of_era / 146_096) / 365;
    let day_of_year = day_of_era - (365 * year_of_era + year_of_era / 4 - year_of_era / 100);
    let mp = (5 * day_of_year + 2) / 153;
    let day = day_of_year - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = year_of_era + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02}T{:02}:{:02}:{:02}Z",
        second_of_day / 3600,
        second_of_day / 60 % 60,
        second_of_day % 60
    )
}

/// Writes the sidecar as pretty JSON, atomically.
pub fn write_sidecar(path: &Path, sidecar: &Sidecar) -> Result<(), OutputError> {
    let text = serde_json::to_string_pretty(sidecar).map_err(|e| OutputError::Encode {
        path: path.to_owned(),
        message: e.to_string(),
    })?;
    write_atomically(path, |w| {
        use std::io::Write;
        w.write_all(text.as_bytes())
            .and_then(|_| w.write_all(b"\n"))
            .map_err(|e| e.to_string())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn sha256_matches_the_fips_180_2_example() {
        let dir = std::env::temp_dir().join(format!("aquatint-sidecar-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("abc.txt");
        std::fs::write(&path, b"abc").unwrap();
        let h = hash_file("scene", &path).unwrap();
        assert_eq!(
            h.sha256,
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
        assert_eq!(h.bytes, 3);
        let err = hash_file("photo.path", &dir.join("missing.jpg")).unwrap_err();
        assert!(err.to_string().contains("missing.jpg"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn timestamps_are_utc_calendar_dates() {
        let at = |s| utc_timestamp(SystemTime::UNIX_EPOCH + Duration::from_secs(s));
        assert_eq!(at(0), "1970-01-01T00:00:00Z");
        assert_eq!(at(1_700_000_000), "2023-11-14T22:13:20Z");
        // 2024-02-29 12:00:00 (a leap day) and the last second of 1999.
        assert_eq!(at(1_709_208_000), "2024-02-29T12:00:00Z");
        assert_eq!(at(946_684_799), "1999-12-31T23:59:59Z");
    }

    #[test]
    fn the_sidecar_goes_beside_the_output() {
        assert_eq!(
            sidecar_path(Path::new("out/montage.png")),
            PathBuf::from("out/montage.png.json")
        );
    }
}
