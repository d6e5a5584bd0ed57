//! A buffered byte source that hands out contiguous slices and lines, and knows where it is.
//!
//! Readers stream through it instead of loading whole files, so peak memory stays close to the
//! size of the final arrays; it also tracks the byte offset and line number for error messages.

use std::io::Read;
use std::path::{Path, PathBuf};

use crate::error::MeshError;

const CHUNK: usize = 1 << 16;

/// Streaming input with byte-offset and line tracking.
pub(crate) struct Source<R> {
    reader: R,
    buf: Vec<u8>,
    pos: usize,
    end: usize,
    /// Absolute offset of `buf[0]`.
    base: u64,
    eof: bool,
    /// Number of lines consumed through [`Source::line`].
    pub(crate) line_no: usize,
    pub(crate) path: PathBuf,
}

impl<R: Read> Source<R> {
    pub(crate) fn new(reader: R, path: &Path) -> Self {
        Self {
            reader,
            buf: vec![0; CHUNK],
            pos: 0,
            end: 0,
            base: 0,
            eof: false,
            line_no: 0,
            path: path.to_path_buf(),
        }
    }

    /// Absolute offset of the next unread byte.
    pub(crate) fn offset(&self) -> u64 {
        self.base + self.pos as u64
    }

    /// A parse error at the current line.
    pub(crate) fn err_line(&self, message: impl Into<String>) -> MeshError {
        super::parse_err(&self.path, format!("line {}", self.line_no), message)
    }

    /// A parse error at the current byte offset.
    pub(crate) fn err_byte(&self, message: impl Into<String>) -> MeshError {
        super::parse_err(&self.path, format!("byte {}", self.offset()), message)
    }

    /// A parse error at an arbitrary location.
    pub(crate) fn err_at(
        &self,
        location: impl Into<String>,
        message: impl Into<String>,
    ) -> MeshError {
        super::parse_err(&self.path, location, message)
    }

    /// Makes at least `n` bytes available unless the input ends first; returns what is available.
    fn fill(&mut self, n: usize) -> Result<usize, MeshError> {
        if self.end - self.pos >= n || self.eof {
            return Ok(self.end - self.pos);
        }
        // Move the tail to the front, then grow if one request is larger than the buffer.
        self.buf.copy_within(self.pos..self.end, 0);
        self.base += self.pos as u64;
        self.end -= self.pos;
        self.pos = 0;
        if self.buf.len() < n {
            self.buf.resize(n.max(CHUNK), 0);
        }
        while self.end < n {
            match self.reader.read(&mut self.buf[self.end..]) {
                Ok(0) => {
                    self.eof = true;
                    break;
                }
                Ok(k) => self.end += k,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(source) => return Err(MeshError::Io { path: self.path.clone(), source }),
            }
        }
        Ok(self.end - self.pos)
    }

    /// Gives back the last `n` bytes taken; only valid right after a `take` of at least `n`.
    pub(crate) fn unread(&mut self, n: usize) {
        debug_assert!(n <= self.pos);
        self.pos -= n.min(self.pos);
    }

    /// True when at least `n` more bytes are available.
    pub(crate) fn has(&mut self, n: usize) -> Result<bool, MeshError> {
        Ok(self.fill(n)? >= n)
    }

    /// The next `n` bytes, or a "truncated" error naming `what`.
    pub(crate) fn take(&mut self, n: usize, what: &str) -> Result<&[u8], MeshError> {
        if self.fill(n)? < n {
            return Err(self.err_byte(format!("the file ends inside {what} (truncated)")));
        }
        let s = self.pos;
        self.pos += n;
        Ok(&self.buf[s..s + n])
    }

    /// The next line without its terminator (`\n`, `\r\n` or a lone `\r` before `\n`), or `None`
    /// at the end of input. Lines longer than the buffer grow it.
    pub(crate) fn line(&mut self) -> Result<Option<&[u8]>, MeshError> {
        let mut scanned = 0;
        loop {
            let avail = &self.buf[self.pos + scanned..self.end];
            if let Some(i) = memchr_nl(avail) {
                let start = self.pos;
                let stop = self.pos + scanned + i;
                self.pos = stop + 1;
                self.line_no += 1;
                let mut l = &self.buf[start..stop];
                if let [rest @ .., b'\r'] = l {
                    l = rest;
                }
                return Ok(Some(strip_bom(l, self.line_no)));
            }
            scanned = self.end - self.pos;
            if self.eof {
                if scanned == 0 {
                    return Ok(None);
                }
                let start = self.pos;
                self.pos = self.end;
                self.line_no += 1;
                let mut l = &self.buf[start..self.end];
                if let [rest @ .., b'\r'] = l {
                    l = rest;
                }
                return Ok(Some(strip_bom(l, self.line_no)));
            }
            let want = scanned + CHUNK;
            self.fill(want)?;
        }
    }
}

/// The UTF-8 byte-order mark some editors put at the start of text files.
pub(crate) const BOM: &[u8] = b"\xEF\xBB\xBF";

/// The first line without a leading byte-order mark; other lines unchanged.
fn strip_bom(line: &[u8], line_no: usize) -> &[u8] {
    if line_no == 1 { line.strip_prefix(BOM).unwrap_or(line) } else { line }
}

fn memchr_nl(s: &[u8]) -> Option<usize> {
    s.iter().position(|&b| b == b'\n')
}

/// Splits a line into whitespace-separated tokens.
pub(crate) fn tokens(line: &[u8]) -> impl Iterator<Item = &[u8]> {
    line.split(|b| b.is_ascii_whitespace()).filter(|t| !t.is_empty())
}

/// Parses a finite `f64` token.
pub(crate) fn parse_f64(tok: &[u8]) -> Option<f64> {
    let s = std::str::from_utf8(tok).ok()?;
    let v: f64 = s.parse().ok()?;
    Some(v)
}

/// Parses a signed integer token.
pub(crate) fn parse_i64(tok: &[u8]) -> Option<i64> {
    let (neg, digits) = match tok {
        [b'-', rest @ ..] => (true, rest),
        [b'+', rest @ ..] => (false, rest),
        _ => (false, tok),
    };
    if digits.is_empty() || digits.len() > 18 {
        return None;
    }
    let mut v: i64 = 0;
    for &d in digits {
        if !d.is_ascii_digit() {
            return None;
        }
        v = v * 10 + i64::from(d - b'0');
    }
    Some(if neg { -v } else { v })
}

/// Shows a token in an error message (lossy, shortened).
pub(crate) fn show(tok: &[u8]) -> String {
    let s = String::from_utf8_lossy(&tok[..tok.len().min(40)]);
    format!("`{s}`")
}
