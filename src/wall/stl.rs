//! STL reading (ASCII and binary, through `stl_io`) into a welded triangle mesh, refusing
//! what would make a wall silently wrong: a malformed facet (other than three vertices, a
//! broken line), a non-finite vertex or normal, a stored normal that points against the
//! facet's winding, a file of only zero-area triangles. Every message names the facet
//! (counted from 1). Coordinates are single precision, as the format stores them.

use super::shape::TriMesh;
use glam::DVec3;
use std::io::Cursor;

/// A triangle is of zero area when |ab × ac| is below this fraction of its longest edge
/// squared (its smallest angle under ~1e-10 rad: no normal can be defined).
const ZERO_AREA: f64 = 1e-10;

/// Parses STL bytes (ASCII or binary); returns the welded mesh or a message naming the facet.
pub fn parse_stl(bytes: &[u8]) -> Result<TriMesh, String> {
    let blanked;
    let bytes = if is_binary_with_solid_header(bytes) {
        blanked = [b"     ".as_slice(), &bytes[5..]].concat();
        &blanked[..]
    } else {
        bytes
    };
    check_binary_size(bytes)?;
    let mut cursor = Cursor::new(bytes);
    let reader = stl_io::create_stl_reader(&mut cursor).map_err(|e| format!("not an STL file: {e}"))?;
    let mut soup = Vec::new();
    for (k, facet) in reader.enumerate() {
        let facet_no = k + 1;
        let t = facet.map_err(|e| {
            let e = e.to_string();
            let shape = "(a facet is `facet normal nx ny nz`, `outer loop`, three `vertex x y z`, `endloop`, `endfacet`)";
            if e.contains("finite") { format!("facet {facet_no}: {e}") } else { format!("facet {facet_no}: {e} {shape}") }
        })?;
        soup.push(checked_facet(facet_no, &t)?);
    }
    if soup.is_empty() {
        return Err("the STL file holds no triangles".into());
    }
    if soup.iter().all(|t| winding_normal(t).is_none()) {
        return Err(format!("all {} triangles of the STL file have zero area: it defines no surface", soup.len()));
    }
    Ok(TriMesh::weld(&soup))
}

/// Exporters (SolidWorks among them) start the free 80-byte header of a binary file with
/// "solid", which stl_io takes for ASCII. A file whose size is exactly that of its announced
/// binary triangles, with no "facet" keyword near its start, is binary: its header's first
/// word is blanked before reading.
fn is_binary_with_solid_header(bytes: &[u8]) -> bool {
    if !bytes.starts_with(b"solid") || bytes.len() < 84 {
        return false;
    }
    let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64;
    let head = &bytes[..bytes.len().min(1024)];
    bytes.len() as u64 == 84 + 50 * count && !head.windows(5).any(|w| w == b"facet")
}

/// stl_io reads a truncated binary file until it runs out; its size says so at once (and a
/// file that starts like ASCII but fails its probe lands here too).
fn check_binary_size(bytes: &[u8]) -> Result<(), String> {
    if bytes.starts_with(b"solid ") {
        return Ok(());
    }
    if bytes.len() < 84 {
        return Err(format!("binary STL of {} bytes, shorter than its 84-byte header", bytes.len()));
    }
    let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64;
    let expected = 84 + 50 * count;
    if bytes.len() as u64 != expected {
        let hint = if bytes.starts_with(b"solid") { " (an ASCII STL's first line must be `solid <name>`)" } else { "" };
        return Err(format!("binary STL announces {count} triangles ({expected} bytes) but holds {} bytes{hint}", bytes.len()));
    }
    Ok(())
}

/// The facet's vertices, if finite and agreeing with its stored normal.
fn checked_facet(facet_no: usize, t: &stl_io::Triangle) -> Result<[DVec3; 3], String> {
    let to_d = |v: [f32; 3]| DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64);
    let tri = t.vertices.map(|v| to_d(v.0));
    if let Some(k) = tri.iter().position(|v| !v.is_finite()) {
        return Err(format!("facet {facet_no}: vertex {} is not finite: {:?}", k + 1, tri[k].to_array()));
    }
    let stored = to_d(t.normal.0);
    if !stored.is_finite() {
        return Err(format!("facet {facet_no}: its normal is not finite: {:?}", stored.to_array()));
    }
    if let Some(n) = winding_normal(&tri)
        && stored != DVec3::ZERO
        && stored.normalize().dot(n) <= 0.0
    {
        return Err(format!(
            "facet {facet_no}: its stored normal {:?} points against the normal of its winding {:?} (right-hand rule over its vertices): \
             the file's two orientations disagree, and flexdem takes a wall's side from the winding",
            stored.to_array(),
            n.to_array()
        ));
    }
    Ok(tri)
}

/// Unit normal of a triangle by the right-hand rule, or `None` for zero area.
fn winding_normal([a, b, c]: &[DVec3; 3]) -> Option<DVec3> {
    let n = (*b - *a).cross(*c - *a);
    let longest = (*b - *a).length_squared().max((*c - *a).length_squared()).max((*c - *b).length_squared());
    (n.length() > ZERO_AREA * longest).then(|| n.normalize())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ascii(facets: &str) -> Vec<u8> {
        format!("solid t\n{facets}endsolid t\n").into_bytes()
    }

    const TWO: &str = "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n\
facet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\n";

    fn binary(tris: &[[[f32; 3]; 3]], normal: [f32; 3]) -> Vec<u8> {
        let mut bin = vec![0u8; 80];
        bin.extend((tris.len() as u32).to_le_bytes());
        for tri in tris {
            for c in normal {
                bin.extend(c.to_le_bytes());
            }
            for v in tri {
                for c in v {
                    bin.extend(c.to_le_bytes());
                }
            }
            bin.extend([0u8; 2]);
        }
        bin
    }

    #[test]
    fn ascii_and_binary_agree() {
        let a = parse_stl(&ascii(TWO)).unwrap();
        assert_eq!(a.vertices.len(), 4, "shared vertices are welded");
        assert_eq!(a.triangles.len(), 2);
        let b = parse_stl(&binary(&[[[0.0, 0., 0.], [1., 0., 0.], [0., 1., 0.]], [[1., 0., 0.], [1., 1., 0.], [0., 1., 0.]]], [0.0; 3])).unwrap();
        assert_eq!((b.vertices, b.triangles), (a.vertices, a.triangles));
    }

    #[test]
    fn a_binary_file_whose_header_starts_with_solid_is_read_as_binary() {
        let tris = [[[0.0, 0., 0.], [1., 0., 0.], [0., 1., 0.]], [[1., 0., 0.], [1., 1., 0.], [0., 1., 0.]]];
        let mut b = binary(&tris, [0.0; 3]);
        b[..14].copy_from_slice(b"solid exported");
        let m = parse_stl(&b).unwrap();
        assert_eq!((m.vertices, m.triangles), {
            let a = parse_stl(&ascii(TWO)).unwrap();
            (a.vertices, a.triangles)
        });
    }

    #[test]
    fn a_facet_with_four_vertices_is_named() {
        let bad = TWO.replace("vertex 1 1 0\nvertex 0 1 0\n", "vertex 1 1 0\nvertex 0 1 0\nvertex 0 0 1\n");
        let e = parse_stl(&ascii(&bad)).unwrap_err();
        assert!(e.starts_with("facet 2: "), "{e}");
    }

    #[test]
    fn non_finite_vertices_are_named() {
        let e = parse_stl(&ascii(&TWO.replace("vertex 1 1 0", "vertex 1 nan 0"))).unwrap_err();
        assert!(e.starts_with("facet 2: "), "{e}");
        let e = parse_stl(&binary(&[[[0.0, 0., 0.], [1., 0., 0.], [0., 1., 0.]], [[1., 0., 0.], [f32::INFINITY, 1., 0.], [0., 1., 0.]]], [0.0; 3]))
            .unwrap_err();
        assert_eq!(e, "facet 2: vertex 2 is not finite: [inf, 1.0, 0.0]");
    }

    #[test]
    fn only_zero_area_triangles_is_refused() {
        let line = "facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 2 0 0\nendloop\nendfacet\n";
        let e = parse_stl(&ascii(&line.repeat(3))).unwrap_err();
        assert!(e.contains("all 3 triangles") && e.contains("zero area"), "{e}");
    }

    #[test]
    fn a_normal_against_the_winding_is_named() {
        let e = parse_stl(&ascii(&TWO.replacen("facet normal 0 0 1", "facet normal 0 0 -1", 1))).unwrap_err();
        assert!(e.starts_with("facet 1: its stored normal"), "{e}");
        // A zero normal (many exporters write one) leaves the winding in charge.
        assert!(parse_stl(&ascii(&TWO.replace("facet normal 0 0 1", "facet normal 0 0 0"))).is_ok());
    }

    #[test]
    fn a_truncated_binary_file_is_refused() {
        let mut bin = binary(&[[[0.0, 0., 0.], [1., 0., 0.], [0., 1., 0.]]], [0.0; 3]);
        bin.truncate(100);
        assert_eq!(parse_stl(&bin).unwrap_err(), "binary STL announces 1 triangles (134 bytes) but holds 100 bytes");
    }
}
