//! glTF accessor reading with every range checked against the loaded buffers.
//!
//! The `gltf` crate's own reader trusts strides and types (it asserts in debug builds and can slice out of
//! range on malformed files), so accessors are read here: component types and normalisation per the glTF
//! 2.0 spec, byte strides, sparse substitution, and an error for anything that does not fit.

use gltf::accessor::{DataType, Dimensions};

type Result<T> = std::result::Result<T, String>;

fn dimensions_len(d: Dimensions) -> usize {
    match d {
        Dimensions::Scalar => 1,
        Dimensions::Vec2 => 2,
        Dimensions::Vec3 => 3,
        Dimensions::Vec4 => 4,
        Dimensions::Mat2 => 4,
        Dimensions::Mat3 => 9,
        Dimensions::Mat4 => 16,
    }
}

/// The bytes of `count` elements of `element_size` bytes at `offset` into `view`, with the view's stride.
fn view_elements<'a>(
    view: &gltf::buffer::View,
    offset: usize,
    count: usize,
    element_size: usize,
    buffers: &'a [Vec<u8>],
) -> Result<(&'a [u8], usize)> {
    let buffer = buffers
        .get(view.buffer().index())
        .ok_or_else(|| format!("buffer view {} uses a missing buffer", view.index()))?;
    let stride = view.stride().unwrap_or(element_size);
    if stride < element_size {
        return Err(format!(
            "buffer view {}: stride {stride} is smaller than the element ({element_size} bytes)",
            view.index()
        ));
    }
    let view_end = view.offset().checked_add(view.length());
    let view_bytes = view_end
        .and_then(|end| buffer.get(view.offset()..end))
        .ok_or_else(|| {
            format!(
                "buffer view {} ({}+{}) is outside its buffer of {} bytes",
                view.index(),
                view.offset(),
                view.length(),
                buffer.len()
            )
        })?;
    if count == 0 {
        return Ok((&[], stride));
    }
    let needed = (count - 1)
        .checked_mul(stride)
        .and_then(|n| n.checked_add(element_size))
        .and_then(|n| n.checked_add(offset));
    match needed {
        Some(end) if end <= view_bytes.len() => Ok((&view_bytes[offset..end], stride)),
        _ => Err(format!(
            "{count} elements of {element_size} bytes (stride {stride}) at offset {offset} overrun buffer view {} of {} bytes",
            view.index(),
            view_bytes.len()
        )),
    }
}

fn component_size(t: DataType) -> usize {
    match t {
        DataType::I8 | DataType::U8 => 1,
        DataType::I16 | DataType::U16 => 2,
        DataType::U32 | DataType::F32 => 4,
    }
}

/// One component as f32, normalised as the spec says when `normalized` is set.
fn read_component(bytes: &[u8], t: DataType, normalized: bool) -> f32 {
    match (t, normalized) {
        (DataType::F32, _) => f32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]),
        (DataType::U8, false) => f32::from(bytes[0]),
        (DataType::U8, true) => f32::from(bytes[0]) / 255.0,
        (DataType::I8, false) => f32::from(bytes[0] as i8),
        (DataType::I8, true) => (f32::from(bytes[0] as i8) / 127.0).max(-1.0),
        (DataType::U16, false) => f32::from(u16::from_le_bytes([bytes[0], bytes[1]])),
        (DataType::U16, true) => f32::from(u16::from_le_bytes([bytes[0], bytes[1]])) / 65535.0,
        (DataType::I16, false) => f32::from(i16::from_le_bytes([bytes[0], bytes[1]])),
        (DataType::I16, true) => {
            (f32::from(i16::from_le_bytes([bytes[0], bytes[1]])) / 32767.0).max(-1.0)
        }
        (DataType::U32, _) => u32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]) as f32,
    }
}

fn read_u32(bytes: &[u8], t: DataType) -> Result<u32> {
    Ok(match t {
        DataType::U8 => u32::from(bytes[0]),
        DataType::U16 => u32::from(u16::from_le_bytes([bytes[0], bytes[1]])),
        DataType::U32 => u32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]),
        other => {
            return Err(format!(
                "indices of type {other:?} (expected an unsigned integer)"
            ));
        }
    })
}

/// Reads a VECn / SCALAR accessor as f32 vectors of `N` components.
pub fn read_f32<const N: usize>(
    accessor: &gltf::Accessor,
    buffers: &[Vec<u8>],
) -> Result<Vec<[f32; N]>> {
    let context = |e: String| format!("accessor {}: {e}", accessor.index());
    let dims = dimensions_len(accessor.dimensions());
    if dims != N {
        return Err(context(format!(
            "has {:?} elements, expected {N} components",
            accessor.dimensions()
        )));
    }
    let t = accessor.data_type();
    let size = component_size(t);
    let element = |bytes: &[u8]| -> [f32; N] {
        std::array::from_fn(|k| read_component(&bytes[k * size..], t, accessor.normalized()))
    };
    let count = accessor.count();
    let mut out = match accessor.view() {
        Some(view) => {
            let (bytes, stride) = view_elements(&view, accessor.offset(), count, size * N, buffers)
                .map_err(context)?;
            (0..count)
                .map(|i| element(&bytes[i * stride..]))
                .collect::<Vec<_>>()
        }
        // No buffer view: all zeros (sparse values may follow). The count is bounded by the JSON's own
        // sparse data below, or by the caller's vertex limit.
        None => {
            if count > MAX_ELEMENTS {
                return Err(context(format!("{count} elements without a buffer view")));
            }
            vec![[0.0; N]; count]
        }
    };
    if let Some(sparse) = accessor.sparse() {
        let indices = sparse_indices(&sparse, count, buffers).map_err(context)?;
        let values = sparse.values();
        let (bytes, stride) = view_elements(
            &values.view(),
            values.offset(),
            indices.len(),
            size * N,
            buffers,
        )
        .map_err(context)?;
        for (k, &i) in indices.iter().enumerate() {
            out[i as usize] = element(&bytes[k * stride..]);
        }
    }
    Ok(out)
}

/// Elements an accessor without a buffer view may declare (it allocates without backing data).
const MAX_ELEMENTS: usize = 1 << 26;

fn sparse_indices(
    sparse: &gltf::accessor::sparse::Sparse,
    count: usize,
    buffers: &[Vec<u8>],
) -> Result<Vec<u32>> {
    let indices = sparse.indices();
    let t = match indices.index_type() {
        gltf::accessor::sparse::IndexType::U8 => DataType::U8,
        gltf::accessor::sparse::IndexType::U16 => DataType::U16,
        gltf::accessor::sparse::IndexType::U32 => DataType::U32,
    };
    let size = component_size(t);
    let (bytes, stride) = view_elements(
        &indices.view(),
        indices.offset(),
        sparse.count(),
        size,
        buffers,
    )?;
    (0..sparse.count())
        .map(|k| {
            let i = read_u32(&bytes[k * stride..], t)?;
            match (i as usize) < count {
                true => Ok(i),
                false => Err(format!(
                    "sparse index {i} is out of range for {count} elements"
                )),
            }
        })
        .collect()
}

/// Reads an index accessor (SCALAR of u8/u16/u32) and checks every index against `vertex_count`.
pub fn read_indices(
    accessor: &gltf::Accessor,
    buffers: &[Vec<u8>],
    vertex_count: usize,
) -> Result<Vec<u32>> {
    let context = |e: String| format!("accessor {}: {e}", accessor.index());
    if accessor.dimensions() != Dimensions::Scalar || accessor.sparse().is_some() {
        return Err(context(
            "indices must be a non-sparse SCALAR accessor".into(),
        ));
    }
    let t = accessor.data_type();
    let view = accessor
        .view()
        .ok_or_else(|| context("indices have no buffer view".into()))?;
    let size = component_size(t);
    let (bytes, stride) = view_elements(&view, accessor.offset(), accessor.count(), size, buffers)
        .map_err(context)?;
    (0..accessor.count())
        .map(|k| {
            let i = read_u32(&bytes[k * stride..], t).map_err(context)?;
            match (i as usize) < vertex_count {
                true => Ok(i),
                false => Err(context(format!(
                    "index {i} is out of range for {vertex_count} vertices"
                ))),
            }
        })
        .collect()
}
