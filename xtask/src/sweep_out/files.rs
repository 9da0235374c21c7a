//! Files a sweep's tables are streamed into (issue 25): [`StreamFile`], written through a
//! buffer into a temporary file beside its destination and renamed over it when complete
//! (atomic, like `cli::write_atomic`, without holding the text), and [`Spill`], the
//! successful rows' numbers in binary (8 bytes a value, NaN for none) that the sensitivity's
//! passes replay instead of parsing the rows again; it is removed when dropped.

use std::fs::File;
use std::io::{BufReader, BufWriter, Read as _, Seek as _, Write as _};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use anyhow::{Result, anyhow};

static COUNTER: AtomicU64 = AtomicU64::new(0);

fn temporary(path: &Path, what: &str) -> Result<PathBuf> {
    let name = path
        .file_name()
        .ok_or_else(|| anyhow!("cannot write {}: not a file path", path.display()))?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    Ok(dir.join(format!(
        ".{}.{what}-{}-{n}",
        name.to_string_lossy(),
        std::process::id()
    )))
}

/// A file written as a stream and put in place atomically by [`StreamFile::commit`]; a
/// stream dropped uncommitted leaves no file behind.
pub struct StreamFile {
    path: PathBuf,
    tmp: PathBuf,
    out: Option<BufWriter<File>>,
}

impl StreamFile {
    /// Starts writing `path`.
    pub fn create(path: &Path) -> Result<Self> {
        let tmp = temporary(path, "tmp")?;
        let f = File::create(&tmp).map_err(|e| anyhow!("cannot write {}: {e}", path.display()))?;
        Ok(StreamFile {
            path: path.to_path_buf(),
            tmp,
            out: Some(BufWriter::with_capacity(1 << 16, f)),
        })
    }

    /// Appends text.
    pub fn write(&mut self, text: &str) -> Result<()> {
        let out = self
            .out
            .as_mut()
            .ok_or_else(|| anyhow!("{} is already complete", self.path.display()))?;
        out.write_all(text.as_bytes())
            .map_err(|e| anyhow!("cannot write {}: {e}", self.path.display()))
    }

    /// Flushes, syncs and renames the file into place.
    pub fn commit(mut self) -> Result<()> {
        let out = self
            .out
            .take()
            .ok_or_else(|| anyhow!("{} is already complete", self.path.display()))?;
        let done = out
            .into_inner()
            .map_err(|e| e.into_error())
            .and_then(|f| f.sync_all())
            .and_then(|()| std::fs::rename(&self.tmp, &self.path));
        done.map_err(|e| anyhow!("cannot write {}: {e}", self.path.display()))
    }
}

impl Drop for StreamFile {
    fn drop(&mut self) {
        if self.out.is_some() {
            self.out = None;
            let _ = std::fs::remove_file(&self.tmp);
        }
    }
}

/// Rows of numbers written once and replayed (module header).
pub struct Spill {
    path: PathBuf,
    width: usize,
    out: Option<BufWriter<File>>,
    file: Option<File>,
}

impl Spill {
    /// A spill of rows of `width` numbers beside `near` (in the output directory).
    pub fn create(near: &Path, width: usize) -> Result<Self> {
        let path = temporary(near, "spill")?;
        let f = File::options()
            .read(true)
            .write(true)
            .create_new(true)
            .open(&path)
            .map_err(|e| anyhow!("cannot write {}: {e}", path.display()))?;
        Ok(Spill {
            path,
            width,
            out: Some(BufWriter::with_capacity(1 << 16, f)),
            file: None,
        })
    }

    /// Appends one row (`width` values).
    pub fn push(&mut self, values: &[Option<f64>]) -> Result<()> {
        let out = self
            .out
            .as_mut()
            .ok_or_else(|| anyhow!("{}: spill already closed", self.path.display()))?;
        for v in values {
            out.write_all(&v.unwrap_or(f64::NAN).to_le_bytes())
                .map_err(|e| anyhow!("cannot write {}: {e}", self.path.display()))?;
        }
        Ok(())
    }

    /// Calls `f` with every row, in the order pushed.
    pub fn replay(&mut self, f: &mut dyn FnMut(&[Option<f64>])) -> Result<()> {
        let err = |e: std::io::Error| anyhow!("cannot read {}: {e}", self.path.display());
        if let Some(out) = self.out.take() {
            self.file = Some(out.into_inner().map_err(|e| err(e.into_error()))?);
        }
        let file = self
            .file
            .as_mut()
            .ok_or_else(|| anyhow!("{}: spill not open", self.path.display()))?;
        file.rewind().map_err(err)?;
        if self.width == 0 {
            return Ok(());
        }
        let mut r = BufReader::with_capacity(1 << 16, &*file);
        let mut bytes = vec![0u8; self.width * 8];
        let mut row = vec![None; self.width];
        loop {
            match r.read_exact(&mut bytes) {
                Ok(()) => {}
                Err(e) if e.kind() == std::io::ErrorKind::UnexpectedEof => return Ok(()),
                Err(e) => return Err(err(e)),
            }
            for (v, b) in row.iter_mut().zip(bytes.chunks_exact(8)) {
                let mut w = [0u8; 8];
                w.copy_from_slice(b);
                let x = f64::from_le_bytes(w);
                *v = (!x.is_nan()).then_some(x);
            }
            f(&row);
        }
    }
}

impl Drop for Spill {
    fn drop(&mut self) {
        self.out = None;
        self.file = None;
        let _ = std::fs::remove_file(&self.path);
    }
}
