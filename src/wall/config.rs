//! The `walls` section: planes, rectangles, meshes and STL files, with the side they face.

use crate::world::checked::{finite, finite_list, one, positive, positive_opt};
use glam::DVec3;
use serde::Deserialize;

/// A rigid wall.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    /// Name (for diagnostics).
    #[serde(default)]
    pub name: Option<String>,
    /// Material name.
    pub material: String,
    /// Prescribed translational velocity, m/s.
    #[serde(default, deserialize_with = "finite")]
    pub velocity: DVec3,
    /// Time at which the wall is taken away, s (a gate that holds a packing until then);
    /// default never. The elastic energy of its contacts at that moment is booked as lost.
    #[serde(default, deserialize_with = "positive_opt")]
    pub remove_at: Option<f64>,
    /// Geometry.
    pub shape: WallShapeSpec,
}

/// Wall geometry.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum WallShapeSpec {
    /// Infinite plane; particles live on the side the normal points to.
    Plane {
        /// A point on the plane, m.
        #[serde(deserialize_with = "finite")]
        point: DVec3,
        /// Normal pointing into the particle side.
        #[serde(deserialize_with = "finite")]
        normal: DVec3,
    },
    /// Finite rectangle: corner `origin`, edges `u` and `v`. One-sided: particles live on the
    /// side of u × v (right-hand rule), unless `side: Flip`.
    Rectangle {
        /// One corner, m.
        #[serde(deserialize_with = "finite")]
        origin: DVec3,
        /// First edge vector, m.
        #[serde(deserialize_with = "finite")]
        u: DVec3,
        /// Second edge vector, m (perpendicular to `u`).
        #[serde(deserialize_with = "finite")]
        v: DVec3,
        /// Which side faces the particles.
        #[serde(default)]
        side: WallSide,
    },
    /// Triangle mesh given inline. One-sided: particles live on the side of the triangles'
    /// normals by the right-hand rule over (a, b, c), unless `side: Flip`.
    Mesh {
        /// Vertex positions, m.
        #[serde(deserialize_with = "finite_list")]
        vertices: Vec<DVec3>,
        /// Vertex index triples.
        triangles: Vec<(u32, u32, u32)>,
        /// Which side faces the particles.
        #[serde(default)]
        side: WallSide,
    },
    /// Triangle mesh from an ASCII or binary STL file, relative to the scenario file;
    /// one-sided as `Mesh`, from the facets' winding.
    Stl {
        /// Path of the STL file.
        file: String,
        /// Scale applied to the coordinates (e.g. 0.001 for millimetres).
        #[serde(default = "one", deserialize_with = "positive")]
        scale: f64,
        /// Offset added after scaling, m.
        #[serde(default, deserialize_with = "finite")]
        offset: DVec3,
        /// Which side faces the particles.
        #[serde(default)]
        side: WallSide,
    },
}

/// Which side of a rectangle or mesh wall faces the particles.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
pub enum WallSide {
    /// The side of the normal by the right-hand rule: u × v, or each triangle's winding.
    #[default]
    Winding,
    /// The other side.
    Flip,
}
