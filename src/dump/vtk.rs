//! Building VTK poly data with vtkio: points with point data, optional lines or triangles
//! with cell data.

use glam::DVec3;
use vtkio::model::{Attribute, Attributes, ByteOrder, DataArray, DataSet, IOBuffer, PolyDataPiece, Version, VertexNumbers, Vtk};

/// A one-component array.
pub fn scalars(name: &str, values: impl Into<IOBuffer>) -> Attribute {
    Attribute::DataArray(DataArray::scalars(name, 1).with_data(values))
}

/// A three-component array.
pub fn vectors(name: &str, values: &[DVec3]) -> Attribute {
    let flat: Vec<f64> = values.iter().flat_map(|v| v.to_array()).collect();
    Attribute::DataArray(DataArray::vectors(name).with_data(flat))
}

/// Cells of one kind: each a list of point indices.
pub enum Cells {
    /// Line segments.
    Lines(Vec<[u64; 2]>),
    /// Triangles.
    Triangles(Vec<[u64; 3]>),
}

fn numbers<const N: usize>(cells: &[[u64; N]]) -> VertexNumbers {
    VertexNumbers::XML {
        connectivity: cells.iter().flatten().copied().collect(),
        offsets: (1..=cells.len() as u64).map(|k| k * N as u64).collect(),
    }
}

/// Poly data: `points` (each a vertex cell when `cells` is `None`, so that ParaView shows
/// them), their point data, and optional lines or triangles with cell data.
pub fn point_cloud(title: &str, points: &[DVec3], cells: Option<Cells>, point: Vec<Attribute>, cell: Vec<Attribute>) -> Vtk {
    let n = points.len() as u64;
    let mut piece = PolyDataPiece {
        points: points.iter().flat_map(|p| p.to_array()).collect::<Vec<f64>>().into(),
        data: Attributes { point, cell },
        ..Default::default()
    };
    match cells {
        None => piece.verts = Some(VertexNumbers::XML { connectivity: (0..n).collect(), offsets: (1..=n).collect() }),
        Some(Cells::Lines(l)) => piece.lines = Some(numbers(&l)),
        Some(Cells::Triangles(t)) => piece.polys = Some(numbers(&t)),
    }
    Vtk { version: Version::new((1, 0)), title: title.to_owned(), byte_order: ByteOrder::LittleEndian, file_path: None, data: DataSet::inline(piece) }
}
