//! Files written whole or not at all.

use std::path::{Path, PathBuf};

/// The temporary file [`write_atomically`] writes before renaming it to `path`: beside
/// it, named `.<stem>.partial.<ext>` (the extension kept, so that encoders that choose
/// the format by it, like the PNG and SVG backends, still do).
pub(crate) fn partial_path(path: &Path) -> PathBuf {
    let stem = path
        .file_stem()
        .map_or_else(Default::default, |s| s.to_string_lossy());
    let name = match path.extension() {
        Some(ext) => format!(".{stem}.partial.{}", ext.to_string_lossy()),
        None => format!(".{stem}.partial"),
    };
    path.with_file_name(name)
}

/// Writes `path` through `write`, which is given a temporary file beside it
/// ([`partial_path`]); the temporary file is renamed over `path` only once `write`
/// succeeds, and removed if it fails. A reader sees the old `path` (or none) until the
/// new one is complete, and an interrupted run leaves no half-written `path`.
pub(crate) fn write_atomically<E>(
    path: &Path,
    write: impl FnOnce(&Path) -> Result<(), E>,
    io_err: impl FnOnce(std::io::Error) -> E,
) -> Result<(), E> {
    let tmp = partial_path(path);
    if let Err(e) = write(&tmp) {
        let _ = std::fs::remove_file(&tmp);
        return Err(e);
    }
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io_err(e)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::fs;

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("cga-atomic-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_failed_write_leaves_the_old_file_and_no_partial_one() {
        let d = scratch("fail");
        let p = d.join("sweep.csv");
        fs::write(&p, "old\n").unwrap();
        let r: Result<(), String> = write_atomically(
            &p,
            |tmp| {
                fs::write(tmp, "half").unwrap();
                Err("disk full".into())
            },
            |e| e.to_string(),
        );
        assert_eq!(r, Err("disk full".into()));
        assert_eq!(fs::read_to_string(&p).unwrap(), "old\n");
        assert_eq!(
            fs::read_dir(&d).unwrap().count(),
            1,
            "the partial file is removed"
        );
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn a_complete_write_replaces_the_file_and_keeps_the_extension_while_writing() {
        let d = scratch("ok");
        let p = d.join("sweep.png");
        fs::write(&p, "old").unwrap();
        let r: Result<(), std::io::Error> = write_atomically(
            &p,
            |tmp| {
                assert_eq!(tmp.extension().unwrap(), "png");
                assert_ne!(tmp, p.as_path());
                fs::write(tmp, "new")
            },
            |e| e,
        );
        r.unwrap();
        assert_eq!(fs::read_to_string(&p).unwrap(), "new");
        assert_eq!(fs::read_dir(&d).unwrap().count(), 1);
        fs::remove_dir_all(&d).unwrap();
    }
}
