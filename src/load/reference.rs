//! Paths that one file names for another (an OBJ's `mtllib` and `map_Kd`, a glTF's buffer
//! and image URIs, once percent-decoded): taken relative to the referring file's folder and
//! refused when absolute or when `..` climbs out of it, by the text alone, for OBJ as for
//! glTF. The file is then read through `load::paths`, which also refuses a symlink inside the
//! folder that points out of it, and anything but a regular file.

use std::path::{Path, PathBuf};

/// `name` (a relative path, `/` or `\` separated) as a path inside `folder`, or why not.
pub(crate) fn inside_folder(folder: &Path, name: &str) -> Result<PathBuf, String> {
    refuse_absolute(name)?;
    let mut parts: Vec<&str> = Vec::new();
    // Backslashes too: Windows exporters write them, and on Windows they would separate.
    for part in name.split(['/', '\\']) {
        match part {
            "" | "." => {}
            ".." => {
                if parts.pop().is_none() {
                    return Err("it leads outside the model's folder".to_owned());
                }
            }
            part => parts.push(part),
        }
    }
    if parts.is_empty() {
        return Err("it names no file".to_owned());
    }
    Ok(parts
        .iter()
        .fold(folder.to_path_buf(), |p, part| p.join(part)))
}

/// `name`, relative to `subfolder` (a `/`-separated path inside `folder`, such as the
/// folder of an OBJ's material library), as a path inside `folder`: `../` may climb out of
/// the subfolder but not out of `folder`.
pub(crate) fn inside_folder_from(
    folder: &Path,
    subfolder: &str,
    name: &str,
) -> Result<PathBuf, String> {
    refuse_absolute(name)?;
    if subfolder.is_empty() {
        inside_folder(folder, name)
    } else {
        inside_folder(folder, &format!("{subfolder}/{name}"))
    }
}

fn refuse_absolute(name: &str) -> Result<(), String> {
    let bytes = name.as_bytes();
    let drive_letter = bytes.len() >= 2 && bytes[0].is_ascii_alphabetic() && bytes[1] == b':';
    if name.starts_with(['/', '\\']) || drive_letter {
        return Err("absolute paths are not followed; use a path relative to the model".into());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_names_stay_inside_and_others_are_refused() {
        let folder = Path::new("/site/models");
        assert_eq!(
            inside_folder(folder, "tex/../wood.png"),
            Ok(PathBuf::from("/site/models/wood.png"))
        );
        assert_eq!(
            inside_folder(folder, "tex\\wood.png"),
            Ok(PathBuf::from("/site/models/tex/wood.png"))
        );
        for refused in [
            "../x.mtl",
            "a/../../x.mtl",
            "/etc/passwd",
            "C:\\x.png",
            ".",
            "",
        ] {
            assert!(inside_folder(folder, refused).is_err(), "{refused:?}");
        }
    }
}
