//! The PLY header: format line, elements, properties, scalar types.

use std::io::Read;

use crate::error::Result;
use crate::io::source::{Source, show, tokens};

/// A PLY scalar type.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    pub(crate) fn parse(s: &[u8]) -> Option<Scalar> {
        Some(match s {
            b"char" | b"int8" => Scalar::I8,
            b"uchar" | b"uint8" => Scalar::U8,
            b"short" | b"int16" => Scalar::I16,
            b"ushort" | b"uint16" => Scalar::U16,
            b"int" | b"int32" => Scalar::I32,
            b"uint" | b"uint32" => Scalar::U32,
            b"float" | b"float32" => Scalar::F32,
            b"double" | b"float64" => Scalar::F64,
            _ => return None,
        })
    }

    pub(crate) fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    /// The largest value of an integer type (colour scaling).
    pub(crate) fn max_int(self) -> f64 {
        match self {
            Scalar::I8 => 127.0,
            Scalar::U8 => 255.0,
            Scalar::I16 => 32767.0,
            Scalar::U16 => 65535.0,
            Scalar::I32 => 2_147_483_647.0,
            Scalar::U32 => 4_294_967_295.0,
            Scalar::F32 | Scalar::F64 => 1.0,
        }
    }

    /// Decodes one value from the front of `b` (which holds at least `size()` bytes).
    #[inline(always)]
    pub(crate) fn decode(self, b: &[u8], big: bool) -> f64 {
        macro_rules! get {
            ($t:ty, $n:literal) => {{
                let mut a = [0u8; $n];
                a.copy_from_slice(&b[..$n]);
                if big { <$t>::from_be_bytes(a) } else { <$t>::from_le_bytes(a) }
            }};
        }
        match self {
            Scalar::I8 => f64::from(b[0] as i8),
            Scalar::U8 => f64::from(b[0]),
            Scalar::I16 => f64::from(get!(i16, 2)),
            Scalar::U16 => f64::from(get!(u16, 2)),
            Scalar::I32 => f64::from(get!(i32, 4)),
            Scalar::U32 => f64::from(get!(u32, 4)),
            Scalar::F32 => f64::from(get!(f32, 4)),
            Scalar::F64 => get!(f64, 8),
        }
    }

    /// Decodes an index; floats are truncated towards a value that fails range checks when they
    /// are not integers.
    #[inline(always)]
    pub(crate) fn decode_int(self, b: &[u8], big: bool) -> i64 {
        match self {
            Scalar::I32 => {
                let a = [b[0], b[1], b[2], b[3]];
                i64::from(if big { i32::from_be_bytes(a) } else { i32::from_le_bytes(a) })
            }
            Scalar::U32 => {
                let a = [b[0], b[1], b[2], b[3]];
                i64::from(if big { u32::from_be_bytes(a) } else { u32::from_le_bytes(a) })
            }
            Scalar::F32 | Scalar::F64 => {
                let v = self.decode(b, big);
                if v.fract() == 0.0 && v.abs() < 1e15 { v as i64 } else { i64::MIN }
            }
            t => t.decode(b, big) as i64,
        }
    }
}

/// One property of an element.
#[derive(Clone, Debug)]
pub(crate) enum Property {
    Scalar { name: String, ty: Scalar },
    List { name: String, count: Scalar, item: Scalar },
}

/// One element declaration.
#[derive(Clone, Debug)]
pub(crate) struct Element {
    pub(crate) name: String,
    pub(crate) count: usize,
    pub(crate) props: Vec<Property>,
}

/// Body encoding.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Encoding {
    Ascii,
    LittleEndian,
    BigEndian,
}

/// The parsed header.
#[derive(Debug)]
pub(crate) struct Header {
    pub(crate) encoding: Encoding,
    pub(crate) elements: Vec<Element>,
}

/// Parses the header up to and including `end_header`.
pub(crate) fn parse<R: Read>(src: &mut Source<R>) -> Result<Header> {
    match src.line()? {
        Some(b"ply") => {}
        _ => return Err(src.err_line("not a PLY file (the first line must be `ply`)")),
    }
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    loop {
        let Some(line) = src.line()? else {
            return Err(src.err_line("the header has no `end_header`"));
        };
        let line = line.to_vec();
        let t: Vec<&[u8]> = tokens(&line).collect();
        match t.as_slice() {
            [] | [b"comment", ..] | [b"obj_info", ..] => {}
            [b"end_header"] => break,
            [b"format", enc, _version] => {
                encoding = Some(match *enc {
                    b"ascii" => Encoding::Ascii,
                    b"binary_little_endian" => Encoding::LittleEndian,
                    b"binary_big_endian" => Encoding::BigEndian,
                    e => return Err(src.err_line(format!("unknown PLY format {}", show(e)))),
                });
            }
            [b"element", name, count] => {
                let count = std::str::from_utf8(count)
                    .ok()
                    .and_then(|s| s.parse::<usize>().ok())
                    .filter(|&c| c <= u32::MAX as usize)
                    .ok_or_else(|| src.err_line(format!("bad element count {}", show(count))))?;
                let name = String::from_utf8_lossy(name).into_owned();
                elements.push(Element { name, count, props: Vec::new() });
            }
            [b"property", b"list", c, i, name] => {
                let (Some(count), Some(item)) = (Scalar::parse(c), Scalar::parse(i)) else {
                    return Err(src.err_line("unknown list types"));
                };
                if matches!(count, Scalar::F32 | Scalar::F64) {
                    return Err(src.err_line("a list count must have an integer type"));
                }
                let name = String::from_utf8_lossy(name).into_owned();
                let el = elements
                    .last_mut()
                    .ok_or_else(|| src.err_line("property before any element"))?;
                el.props.push(Property::List { name, count, item });
            }
            [b"property", ty, name] => {
                let ty = Scalar::parse(ty)
                    .ok_or_else(|| src.err_line(format!("unknown property type {}", show(ty))))?;
                let name = String::from_utf8_lossy(name).into_owned();
                let el = elements
                    .last_mut()
                    .ok_or_else(|| src.err_line("property before any element"))?;
                el.props.push(Property::Scalar { name, ty });
            }
            _ => return Err(src.err_line("malformed header line")),
        }
    }
    let encoding = encoding.ok_or_else(|| src.err_line("the header has no `format` line"))?;
    Ok(Header { encoding, elements })
}
