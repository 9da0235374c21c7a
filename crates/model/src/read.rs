//! Reading an input file with a size cap, so that a path to an endless or enormous source
//! (`/dev/zero`, a named pipe that never closes, a multi-gigabyte file given by mistake) is
//! an error after at most [`MAX_INPUT_BYTES`] bytes instead of a hang or an exhausted memory.
//! Every reader of the workspace's input formats goes through [`read_text`].

use std::io::Read as _;
use std::path::Path;

/// Largest input file read, bytes (256 MiB: far above any robot, gait recording or model —
/// subject01's longest `.mot` is 0.6 MB).
pub const MAX_INPUT_BYTES: u64 = 256 << 20;

/// The text of `path`, or an error if it cannot be read, is not UTF-8 or is larger than
/// [`MAX_INPUT_BYTES`].
pub fn read_text(path: impl AsRef<Path>) -> std::io::Result<String> {
    let f = std::fs::File::open(path.as_ref())?;
    let mut buf = Vec::new();
    f.take(MAX_INPUT_BYTES + 1).read_to_end(&mut buf)?;
    if buf.len() as u64 > MAX_INPUT_BYTES {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "larger than {} MiB; not an input file of this tool",
                MAX_INPUT_BYTES >> 20
            ),
        ));
    }
    String::from_utf8(buf).map_err(|e| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("not UTF-8 text (byte {})", e.utf8_error().valid_up_to()),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_endless_source_is_an_error_not_a_hang() {
        // /dev/zero never ends; the cap turns it into an error (Linux and macOS have it).
        let p = Path::new("/dev/zero");
        if p.exists() {
            let e = read_text(p)
                .err()
                .map(|e| e.to_string())
                .unwrap_or_default();
            assert!(e.contains("larger than 256 MiB"), "{e}");
        }
        assert!(read_text(Path::new("/no/such/file")).is_err());
    }
}
