//! VTK XML UnstructuredGrid files (`.vtu`) with appended raw binary data, and their parallel
//! index (`.pvtu`). Written with quick-xml; each appended block is a UInt64 byte count followed by
//! little-endian values (`header_type="UInt64"`). Particles are VTK_VERTEX cells.

use crate::IoError;
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;
use std::collections::HashMap;
use std::path::Path;

/// The values of one data array.
#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    /// Float32.
    F32(Vec<f32>),
    /// Float64.
    F64(Vec<f64>),
    /// Int32.
    I32(Vec<i32>),
    /// Int64.
    I64(Vec<i64>),
    /// UInt64.
    U64(Vec<u64>),
    /// UInt8.
    U8(Vec<u8>),
}

impl Values {
    /// The VTK type name.
    pub fn type_name(&self) -> &'static str {
        match self {
            Values::F32(_) => "Float32",
            Values::F64(_) => "Float64",
            Values::I32(_) => "Int32",
            Values::I64(_) => "Int64",
            Values::U64(_) => "UInt64",
            Values::U8(_) => "UInt8",
        }
    }
    fn len(&self) -> usize {
        match self {
            Values::F32(v) => v.len(),
            Values::F64(v) => v.len(),
            Values::I32(v) => v.len(),
            Values::I64(v) => v.len(),
            Values::U64(v) => v.len(),
            Values::U8(v) => v.len(),
        }
    }
    fn append_bytes(&self, out: &mut Vec<u8>) {
        macro_rules! put {
            ($v:expr) => {{
                out.extend_from_slice(&((std::mem::size_of_val(&$v[..])) as u64).to_le_bytes());
                for x in $v.iter() {
                    out.extend_from_slice(&x.to_le_bytes());
                }
            }};
        }
        match self {
            Values::F32(v) => put!(v),
            Values::F64(v) => put!(v),
            Values::I32(v) => put!(v),
            Values::I64(v) => put!(v),
            Values::U64(v) => put!(v),
            Values::U8(v) => put!(v),
        }
    }
    /// The values converted to f64 (exact for every type used here).
    pub fn to_f64(&self) -> Vec<f64> {
        match self {
            Values::F32(v) => v.iter().map(|&x| x as f64).collect(),
            Values::F64(v) => v.clone(),
            Values::I32(v) => v.iter().map(|&x| x as f64).collect(),
            Values::I64(v) => v.iter().map(|&x| x as f64).collect(),
            Values::U64(v) => v.iter().map(|&x| x as f64).collect(),
            Values::U8(v) => v.iter().map(|&x| x as f64).collect(),
        }
    }
}

/// A named array with its number of components.
#[derive(Clone, Debug, PartialEq)]
pub struct Array {
    /// Name.
    pub name: String,
    /// Components per tuple (1 or 3).
    pub components: usize,
    /// The values, tuple after tuple.
    pub values: Values,
}

impl Array {
    /// A named array.
    pub fn new(name: &str, components: usize, values: Values) -> Self {
        Array {
            name: name.to_string(),
            components,
            values,
        }
    }
}

/// How the appended data block is stored.
#[derive(Copy, Clone, Debug, Default, PartialEq, Eq)]
pub enum Encoding {
    /// Raw little-endian bytes (the default: smallest and fastest; ParaView reads it).
    #[default]
    Raw,
    /// Each array block base64-encoded (for readers that cannot take raw bytes in XML).
    Base64,
}

/// Standard base64 (RFC 4648, padded) of `bytes`, appended to `out`.
fn base64(bytes: &[u8], out: &mut Vec<u8>) {
    use base64::Engine;
    let start = out.len();
    let len = base64::encoded_len(bytes.len(), true).expect("an array block fits in memory");
    out.resize(start + len, 0);
    base64::engine::general_purpose::STANDARD
        .encode_slice(bytes, &mut out[start..])
        .expect("the output was sized by encoded_len");
}

/// The content of one `.vtu` file: points, per-point arrays and field data.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Vtu {
    /// Field data (one tuple each): parameters and globals.
    pub field: Vec<Array>,
    /// Point positions, 3 components.
    pub points: Option<Array>,
    /// Per-point arrays.
    pub point_data: Vec<Array>,
}

fn xml_err(path: &Path, e: impl std::fmt::Display) -> IoError {
    IoError::new(path, format!("cannot format XML: {e}"))
}

fn data_array(a: &Array, offset: usize, ntuples_attr: bool) -> BytesStart<'static> {
    let mut el = BytesStart::new("DataArray");
    el.push_attribute(("type", a.values.type_name()));
    el.push_attribute(("Name", a.name.as_str()));
    el.push_attribute(("NumberOfComponents", a.components.to_string().as_str()));
    if ntuples_attr {
        let n = a.values.len() / a.components.max(1);
        el.push_attribute(("NumberOfTuples", n.to_string().as_str()));
    }
    el.push_attribute(("format", "appended"));
    el.push_attribute(("offset", offset.to_string().as_str()));
    el
}

impl Vtu {
    /// Number of points.
    pub fn num_points(&self) -> usize {
        self.points.as_ref().map_or(0, |p| p.values.len() / 3)
    }

    /// Serialise to bytes.
    pub fn to_bytes(&self, path: &Path, encoding: Encoding) -> Result<Vec<u8>, IoError> {
        let n = self.num_points();
        let cells = [
            Array::new("connectivity", 1, Values::I64((0..n as i64).collect())),
            Array::new("offsets", 1, Values::I64((1..=n as i64).collect())),
            Array::new("types", 1, Values::U8(vec![1u8; n])),
        ];
        let mut blob = Vec::new();
        let mut w = Writer::new_with_indent(Vec::new(), b' ', 1);
        let e = |r: std::io::Result<()>| r.map_err(|e| xml_err(path, e));
        e(w.write_event(Event::Decl(BytesDecl::new("1.0", None, None))))?;
        let mut root = BytesStart::new("VTKFile");
        root.push_attribute(("type", "UnstructuredGrid"));
        root.push_attribute(("version", "1.0"));
        root.push_attribute(("byte_order", "LittleEndian"));
        root.push_attribute(("header_type", "UInt64"));
        e(w.write_event(Event::Start(root)))?;
        e(w.write_event(Event::Start(BytesStart::new("UnstructuredGrid"))))?;
        let mut block = Vec::new();
        let mut push = |w: &mut Writer<Vec<u8>>, a: &Array, field: bool| {
            let el = data_array(a, blob.len(), field);
            match encoding {
                Encoding::Raw => a.values.append_bytes(&mut blob),
                Encoding::Base64 => {
                    block.clear();
                    a.values.append_bytes(&mut block);
                    base64(&block, &mut blob);
                }
            }
            e(w.write_event(Event::Empty(el)))
        };
        if !self.field.is_empty() {
            e(w.write_event(Event::Start(BytesStart::new("FieldData"))))?;
            for a in &self.field {
                push(&mut w, a, true)?;
            }
            e(w.write_event(Event::End(BytesEnd::new("FieldData"))))?;
        }
        let mut piece = BytesStart::new("Piece");
        piece.push_attribute(("NumberOfPoints", n.to_string().as_str()));
        piece.push_attribute(("NumberOfCells", n.to_string().as_str()));
        e(w.write_event(Event::Start(piece)))?;
        e(w.write_event(Event::Start(BytesStart::new("PointData"))))?;
        for a in &self.point_data {
            push(&mut w, a, false)?;
        }
        e(w.write_event(Event::End(BytesEnd::new("PointData"))))?;
        e(w.write_event(Event::Start(BytesStart::new("Points"))))?;
        let points = self
            .points
            .clone()
            .unwrap_or_else(|| Array::new("Points", 3, Values::F32(Vec::new())));
        push(&mut w, &points, false)?;
        e(w.write_event(Event::End(BytesEnd::new("Points"))))?;
        e(w.write_event(Event::Start(BytesStart::new("Cells"))))?;
        for a in &cells {
            push(&mut w, a, false)?;
        }
        e(w.write_event(Event::End(BytesEnd::new("Cells"))))?;
        e(w.write_event(Event::End(BytesEnd::new("Piece"))))?;
        e(w.write_event(Event::End(BytesEnd::new("UnstructuredGrid"))))?;
        let mut out = w.into_inner();
        out.extend_from_slice(match encoding {
            Encoding::Raw => b"\n <AppendedData encoding=\"raw\">_",
            Encoding::Base64 => b"\n <AppendedData encoding=\"base64\">_",
        });
        out.extend_from_slice(&blob);
        out.extend_from_slice(b"\n </AppendedData>\n</VTKFile>\n");
        Ok(out)
    }

    /// Write atomically to `path`.
    pub fn write(&self, path: &Path, encoding: Encoding) -> Result<(), IoError> {
        crate::atomic::write_atomic(path, &self.to_bytes(path, encoding)?)
    }

    /// Read a file written by [`Vtu::write`] with [`Encoding::Raw`] (UInt64 headers).
    pub fn read(path: &Path) -> Result<Vtu, IoError> {
        let bytes = std::fs::read(path).map_err(|e| {
            IoError::new(
                path,
                format!("cannot read ({e}); check the name and the output step number"),
            )
        })?;
        Self::parse(path, &bytes)
    }

    fn parse(path: &Path, bytes: &[u8]) -> Result<Vtu, IoError> {
        let corrupt = |what: &str| {
            IoError::new(
                path,
                format!("not a valid sphdem VTU file ({what}); was it truncated or edited?"),
            )
        };
        let marker = b"<AppendedData";
        let head_end = bytes
            .windows(marker.len())
            .position(|w| w == marker)
            .ok_or_else(|| corrupt("no AppendedData section"))?;
        let tag_end = bytes[head_end..]
            .iter()
            .position(|&b| b == b'>')
            .ok_or_else(|| corrupt("unterminated AppendedData tag"))?;
        if !bytes[head_end..head_end + tag_end]
            .windows(5)
            .any(|w| w == b"\"raw\"")
        {
            return Err(corrupt(
                "appended data is not raw; sphdem writes restarts raw",
            ));
        }
        let data_start = bytes[head_end..]
            .iter()
            .position(|&b| b == b'_')
            .map(|p| head_end + p + 1)
            .ok_or_else(|| corrupt("no '_' starting the appended data"))?;
        let head =
            std::str::from_utf8(&bytes[..head_end]).map_err(|_| corrupt("non-UTF-8 header"))?;
        let mut reader = quick_xml::Reader::from_str(head);
        reader.config_mut().check_end_names = false;
        let mut section = String::new();
        let mut vtu = Vtu::default();
        loop {
            match reader.read_event() {
                Ok(Event::Start(el)) => {
                    let name = el.name().as_ref().to_owned();
                    if matches!(
                        name.as_str(),
                        "FieldData" | "PointData" | "Points" | "Cells"
                    ) {
                        section = name;
                    }
                }
                Ok(Event::Empty(el)) if el.name().as_ref() == "DataArray" => {
                    let mut attrs = HashMap::new();
                    for a in el.attributes() {
                        let a = a.map_err(|_| corrupt("bad attribute"))?;
                        attrs.insert(a.key.as_ref().to_owned(), a.value.into_owned());
                    }
                    let get = |k: &str| attrs.get(k).cloned().unwrap_or_default();
                    let offset: usize = get("offset").parse().map_err(|_| corrupt("bad offset"))?;
                    let components: usize = get("NumberOfComponents").parse().unwrap_or(1);
                    let values = decode(&bytes[data_start..], offset, &get("type"))
                        .ok_or_else(|| corrupt(&format!("array {} is truncated", get("Name"))))?;
                    let array = Array::new(&get("Name"), components, values);
                    match section.as_str() {
                        "FieldData" => vtu.field.push(array),
                        "PointData" => vtu.point_data.push(array),
                        "Points" => vtu.points = Some(array),
                        _ => {}
                    }
                }
                Ok(Event::Eof) => break,
                Ok(_) => {}
                Err(e) => return Err(corrupt(&format!("XML error {e}"))),
            }
        }
        if vtu.points.is_none() {
            return Err(corrupt("no Points"));
        }
        Ok(vtu)
    }

    /// The field-data array called `name`.
    pub fn field(&self, name: &str) -> Option<&Array> {
        self.field.iter().find(|a| a.name == name)
    }

    /// The point-data array called `name`.
    pub fn point_array(&self, name: &str) -> Option<&Array> {
        self.point_data.iter().find(|a| a.name == name)
    }
}

fn decode(data: &[u8], offset: usize, ty: &str) -> Option<Values> {
    let len = u64::from_le_bytes(data.get(offset..offset + 8)?.try_into().ok()?) as usize;
    let raw = data.get(offset + 8..offset + 8 + len)?;
    macro_rules! take {
        ($t:ty, $variant:ident) => {{
            let size = std::mem::size_of::<$t>();
            if raw.len() % size != 0 {
                return None;
            }
            Values::$variant(
                raw.chunks_exact(size)
                    .map(|c| <$t>::from_le_bytes(c.try_into().unwrap()))
                    .collect(),
            )
        }};
    }
    Some(match ty {
        "Float32" => take!(f32, F32),
        "Float64" => take!(f64, F64),
        "Int32" => take!(i32, I32),
        "Int64" => take!(i64, I64),
        "UInt64" => take!(u64, U64),
        "UInt8" => take!(u8, U8),
        _ => return None,
    })
}

/// Write the `.pvtu` index of one output: the array layout of `like` and the piece file names.
pub fn write_pvtu(path: &Path, like: &Vtu, pieces: &[String]) -> Result<(), IoError> {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 1);
    let e = |r: std::io::Result<()>| r.map_err(|e| xml_err(path, e));
    e(w.write_event(Event::Decl(BytesDecl::new("1.0", None, None))))?;
    let mut root = BytesStart::new("VTKFile");
    root.push_attribute(("type", "PUnstructuredGrid"));
    root.push_attribute(("version", "1.0"));
    root.push_attribute(("byte_order", "LittleEndian"));
    root.push_attribute(("header_type", "UInt64"));
    e(w.write_event(Event::Start(root)))?;
    let mut grid = BytesStart::new("PUnstructuredGrid");
    grid.push_attribute(("GhostLevel", "0"));
    e(w.write_event(Event::Start(grid)))?;
    let pdesc = |a: &Array| {
        let mut el = BytesStart::new("PDataArray");
        el.push_attribute(("type", a.values.type_name()));
        el.push_attribute(("Name", a.name.as_str()));
        el.push_attribute(("NumberOfComponents", a.components.to_string().as_str()));
        el
    };
    e(w.write_event(Event::Start(BytesStart::new("PPointData"))))?;
    for a in &like.point_data {
        e(w.write_event(Event::Empty(pdesc(a))))?;
    }
    e(w.write_event(Event::End(BytesEnd::new("PPointData"))))?;
    e(w.write_event(Event::Start(BytesStart::new("PPoints"))))?;
    if let Some(p) = &like.points {
        e(w.write_event(Event::Empty(pdesc(p))))?;
    }
    e(w.write_event(Event::End(BytesEnd::new("PPoints"))))?;
    for piece in pieces {
        let mut el = BytesStart::new("Piece");
        el.push_attribute(("Source", piece.as_str()));
        e(w.write_event(Event::Empty(el)))?;
    }
    e(w.write_event(Event::End(BytesEnd::new("PUnstructuredGrid"))))?;
    e(w.write_event(Event::End(BytesEnd::new("VTKFile"))))?;
    let mut out = w.into_inner();
    out.push(b'\n');
    crate::atomic::write_atomic(path, &out)
}
