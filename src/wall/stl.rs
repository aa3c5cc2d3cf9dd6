//! STL reading (ASCII and binary) into a welded triangle mesh.

use super::shape::TriMesh;
use glam::DVec3;

/// Parses STL bytes (ASCII or binary); returns the welded mesh or a message.
pub fn parse_stl(bytes: &[u8]) -> Result<TriMesh, String> {
    let soup = if looks_ascii(bytes) { parse_ascii(bytes)? } else { parse_binary(bytes)? };
    if soup.is_empty() {
        return Err("the STL file holds no triangles".into());
    }
    Ok(TriMesh::weld(&soup))
}

fn looks_ascii(bytes: &[u8]) -> bool {
    // Binary files may also start with "solid"; a real ASCII file has "facet" soon after.
    bytes.starts_with(b"solid") && bytes.iter().take(1024).all(|b| b.is_ascii()) && {
        let head = String::from_utf8_lossy(&bytes[..bytes.len().min(1024)]).to_string();
        head.contains("facet") || head.contains("endsolid")
    }
}

fn parse_ascii(bytes: &[u8]) -> Result<Vec<[DVec3; 3]>, String> {
    let text = std::str::from_utf8(bytes).map_err(|e| format!("ASCII STL is not UTF-8: {e}"))?;
    let mut tris = Vec::new();
    let mut current = Vec::with_capacity(3);
    for (n, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        if words.next() == Some("vertex") {
            let coords: Result<Vec<f64>, _> = words.map(str::parse::<f64>).collect();
            match coords {
                Ok(c) if c.len() == 3 => current.push(DVec3::new(c[0], c[1], c[2])),
                _ => return Err(format!("line {}: expected `vertex x y z`", n + 1)),
            }
            if current.len() == 3 {
                tris.push([current[0], current[1], current[2]]);
                current.clear();
            }
        }
    }
    Ok(tris)
}

fn parse_binary(bytes: &[u8]) -> Result<Vec<[DVec3; 3]>, String> {
    if bytes.len() < 84 {
        return Err("binary STL shorter than its 84-byte header".into());
    }
    let count = u32::from_le_bytes(bytes[80..84].try_into().unwrap()) as usize;
    if bytes.len() < 84 + count * 50 {
        return Err(format!("binary STL announces {count} triangles but holds only {} bytes", bytes.len()));
    }
    let f = |o: usize| f32::from_le_bytes(bytes[o..o + 4].try_into().unwrap()) as f64;
    Ok((0..count)
        .map(|t| {
            let base = 84 + t * 50 + 12; // skip the normal
            let v = |k: usize| DVec3::new(f(base + 12 * k), f(base + 12 * k + 4), f(base + 12 * k + 8));
            [v(0), v(1), v(2)]
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ascii_and_binary_agree() {
        let ascii = b"solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n\
facet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n";
        let a = parse_stl(ascii).unwrap();
        assert_eq!(a.vertices.len(), 4, "shared vertices are welded");
        assert_eq!(a.triangles.len(), 2);
        let mut bin = vec![0u8; 80];
        bin.extend(2u32.to_le_bytes());
        for tri in [[[0.0f32, 0., 0.], [1., 0., 0.], [0., 1., 0.]], [[1., 0., 0.], [1., 1., 0.], [0., 1., 0.]]] {
            bin.extend([0u8; 12]);
            for v in tri {
                for c in v {
                    bin.extend(c.to_le_bytes());
                }
            }
            bin.extend([0u8; 2]);
        }
        let b = parse_stl(&bin).unwrap();
        assert_eq!((b.vertices, b.triangles), (a.vertices, a.triangles));
    }
}
