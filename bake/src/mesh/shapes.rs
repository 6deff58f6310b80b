//! The original project's procedural `MeshFilter.shape` meshes (`point` has no mesh).
//!
//! Sizes follow the original's unit conventions: a sphere of radius 1, a cube from -1 to 1, a plane of
//! 2 x 2 in XZ facing +Y; the object's Transform scales them. UVs run (0, 0) top-left like glTF's.

use std::f32::consts::{PI, TAU};

use formats::scene::Shape;

use super::Primitive;

/// Segments around the sphere's equator; rings are half as many.
const SPHERE_SEGMENTS: u32 = 64;

/// The primitive for a shape, or `None` for `point`.
pub fn primitive(shape: Shape) -> Option<Primitive> {
    match shape {
        Shape::Sphere => Some(sphere(SPHERE_SEGMENTS)),
        Shape::Cube => Some(cube()),
        Shape::Plane => Some(quad(
            [0.0; 3],
            [0.0, 1.0, 0.0],
            [1.0, 0.0, 0.0],
            [0.0, 0.0, 1.0],
        )),
        Shape::Point => None,
    }
}

/// A UV sphere; seam vertices are duplicated so UVs do not wrap backwards.
fn sphere(segments: u32) -> Primitive {
    let rings = segments / 2;
    let mut p = Primitive {
        normals: Some(Vec::new()),
        uvs: Some(Vec::new()),
        ..Primitive::default()
    };
    for ring in 0..=rings {
        let v = ring as f32 / rings as f32;
        let theta = v * PI;
        for segment in 0..=segments {
            let u = segment as f32 / segments as f32;
            let phi = u * TAU;
            // u runs from +X toward -Z (counter-clockwise seen from above), v from the north pole down.
            let n = [
                theta.sin() * phi.cos(),
                theta.cos(),
                -theta.sin() * phi.sin(),
            ];
            p.positions.push(n);
            p.normals.as_mut().expect("set above").push(n);
            p.uvs.as_mut().expect("set above").push([u, v]);
        }
    }
    let row = segments + 1;
    for ring in 0..rings {
        for segment in 0..segments {
            let a = ring * row + segment;
            let (b, c, d) = (a + row, a + row + 1, a + 1);
            if ring != 0 {
                p.indices.extend([a, b, d]);
            }
            if ring != rings - 1 {
                p.indices.extend([d, b, c]);
            }
        }
    }
    p
}

/// A 2 x 2 square around `centre` facing `normal`, with `u` and `v` along its texture axes.
fn quad(centre: [f32; 3], normal: [f32; 3], u: [f32; 3], v: [f32; 3]) -> Primitive {
    let corner = |su: f32, sv: f32| -> [f32; 3] {
        std::array::from_fn(|k| centre[k] + su * u[k] + sv * v[k])
    };
    Primitive {
        material: None,
        part: 0,
        positions: vec![
            corner(-1.0, -1.0),
            corner(1.0, -1.0),
            corner(1.0, 1.0),
            corner(-1.0, 1.0),
        ],
        normals: Some(vec![normal; 4]),
        tangents: None,
        uvs: Some(vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]),
        indices: vec![0, 2, 1, 0, 3, 2],
    }
}

fn cube() -> Primitive {
    let faces: [([f32; 3], [f32; 3], [f32; 3]); 6] = [
        ([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, -1.0, 0.0]),
        ([-1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]),
        ([0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]),
        ([0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]),
        ([0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0]),
        ([0.0, 0.0, -1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]),
    ];
    let mut cube = Primitive {
        normals: Some(Vec::new()),
        uvs: Some(Vec::new()),
        ..Primitive::default()
    };
    for (normal, u, v) in faces {
        // Each face sits one unit out along its normal.
        let face = quad(normal, normal, u, v);
        let base = cube.positions.len() as u32;
        cube.positions.extend(face.positions);
        cube.normals
            .as_mut()
            .expect("set above")
            .extend(face.normals.expect("quads have normals"));
        cube.uvs
            .as_mut()
            .expect("set above")
            .extend(face.uvs.expect("quads have UVs"));
        cube.indices.extend(face.indices.iter().map(|i| i + base));
    }
    cube
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    /// Every triangle's winding agrees with its vertex normals (counter-clockwise seen from outside).
    fn assert_outward(p: &Primitive) {
        let normals = p.normals.as_ref().unwrap();
        for tri in p.indices.chunks_exact(3) {
            let [a, b, c] = [0, 1, 2].map(|k| Vec3::from(p.positions[tri[k] as usize]));
            let face = (b - a).cross(c - a);
            assert!(face.length() > 0.0, "degenerate triangle {tri:?}");
            assert!(
                face.dot(Vec3::from(normals[tri[0] as usize])) > 0.0,
                "triangle {tri:?} faces inward"
            );
        }
    }

    #[test]
    fn shapes_are_closed_outward_and_unit_sized() {
        let sphere = primitive(Shape::Sphere).unwrap();
        assert_outward(&sphere);
        assert!(
            sphere
                .positions
                .iter()
                .all(|p| (Vec3::from(*p).length() - 1.0).abs() < 1e-5)
        );
        let cube = primitive(Shape::Cube).unwrap();
        assert_outward(&cube);
        assert_eq!(cube.indices.len(), 36);
        assert!(
            cube.positions
                .iter()
                .all(|p| p.iter().all(|x| x.abs() == 1.0))
        );
        let plane = primitive(Shape::Plane).unwrap();
        assert_outward(&plane);
        assert!(plane.positions.iter().all(|p| p[1] == 0.0));
        assert!(primitive(Shape::Point).is_none());
    }
}
