//! Writing glTF 2.0 (binary `.glb`, `screwkit export --gltf`): the mechanism for viewers
//! (Blender, three.js, the Khronos sample viewer), with a motion as an animation.
//!
//! - One node per body, named by the body, holding a mesh of line segments (`LINES`): the
//!   body's members between its sites, from [`screwkit_kinematics::bodies`] (the geometry the
//!   structure and the report draw); a rigid body (three or more sites off one line, no member
//!   listed) as a segment between every two of its sites; a body with one site has no mesh.
//!   Vertices are in world coordinates at the reference configuration, so a node's transform is
//!   the body's displacement from the reference ([`screwkit_kinematics::model::body_poses`]).
//! - The node transforms are those of the first sample when a motion is given, else identity
//!   (the reference).
//! - A motion is one animation: per moving body a `rotation` and a `translation` channel,
//!   `LINEAR` samplers whose input holds the N + 1 sample times (s). A body that does not move
//!   (the ground) gets no channel.
//! - One buffer, inside the GLB's BIN chunk: the vertices, then the times, then the channels'
//!   outputs, every view 4-byte aligned.

use gltf_json as json;
use json::validation::{Checked::Valid, USize64};
use nalgebra::{Rotation3, UnitQuaternion, Vector3};
use screwkit_kinematics::bodies::Bodies;
use screwkit_screw::Transform;
use std::collections::BTreeMap;

/// A motion to animate: sample times (s, increasing) and, per sample, every body's pose in the
/// order of [`Bodies::bodies`].
pub struct Motion {
    /// The sample times (s), strictly increasing.
    pub times: Vec<f64>,
    /// Per sample, every body's pose (ground frame), as many as `times`.
    pub poses: Vec<Vec<Transform<f64>>>,
}

/// A [`Motion`] that does not fit the mechanism, or a file that could not be written.
#[derive(Debug, thiserror::Error)]
pub enum GltfError {
    /// The motion's times and pose sets differ in number.
    #[error("the motion has {times} sample times but {poses} pose sets")]
    Samples {
        /// Sample times given.
        times: usize,
        /// Pose sets given.
        poses: usize,
    },
    /// A sample's pose set has not one pose per body.
    #[error("sample {sample} has {got} body poses, the mechanism {want} bodies")]
    Bodies {
        /// The sample's index.
        sample: usize,
        /// Poses given.
        got: usize,
        /// Bodies of the mechanism.
        want: usize,
    },
    /// This sample's time is not after the previous one's.
    #[error("the sample times must increase (sample {0})")]
    Times(usize),
    /// The glTF JSON chunk could not be serialised.
    #[error("the glTF JSON could not be written: {0}")]
    Json(String),
}

/// The mechanism, with `motion` if given, as a binary glTF 2.0 file.
pub fn model_glb(
    name: &str,
    bodies: &Bodies,
    motion: Option<&Motion>,
) -> Result<Vec<u8>, GltfError> {
    if let Some(m) = motion {
        check(bodies, m)?;
    }
    let mut w = Writer::default();
    let mut nodes = Vec::with_capacity(bodies.bodies.len());
    for (b, body) in bodies.bodies.iter().enumerate() {
        let mesh = w.body_mesh(body);
        let mut node = json::Node {
            name: Some(body.name.clone()),
            mesh,
            ..Default::default()
        };
        if let Some(m) = motion.filter(|m| !m.poses.is_empty()) {
            let (r, t) = trs(&m.poses[0][b]);
            node.rotation = Some(json::scene::UnitQuaternion(r));
            node.translation = Some(t);
        }
        nodes.push(w.root.push(node));
    }
    let scene = w.root.push(json::Scene {
        extensions: Default::default(),
        extras: Default::default(),
        name: Some(name.to_string()),
        nodes: nodes.clone(),
    });
    w.root.scene = Some(scene);
    if let Some(m) = motion.filter(|m| m.times.len() >= 2) {
        w.animation(m, &nodes);
    }
    w.root.asset.generator = Some(format!("screwkit {}", env!("CARGO_PKG_VERSION")));
    w.finish()
}

fn check(bodies: &Bodies, m: &Motion) -> Result<(), GltfError> {
    if m.times.len() != m.poses.len() {
        return Err(GltfError::Samples {
            times: m.times.len(),
            poses: m.poses.len(),
        });
    }
    for (k, p) in m.poses.iter().enumerate() {
        if p.len() != bodies.bodies.len() {
            return Err(GltfError::Bodies {
                sample: k,
                got: p.len(),
                want: bodies.bodies.len(),
            });
        }
    }
    if let Some(k) = (1..m.times.len()).find(|&k| m.times[k] <= m.times[k - 1]) {
        return Err(GltfError::Times(k));
    }
    Ok(())
}

/// A pose as glTF's rotation quaternion (x, y, z, w) and translation.
fn trs(g: &Transform<f64>) -> ([f32; 4], [f32; 3]) {
    let q = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(g.rotation));
    let c = q.coords; // (i, j, k, w)
    let t = g.translation;
    (
        [c.x as f32, c.y as f32, c.z as f32, c.w as f32],
        [t.x as f32, t.y as f32, t.z as f32],
    )
}

#[derive(Default)]
struct Writer {
    root: json::Root,
    bin: Vec<u8>,
    buffer: Option<json::Index<json::Buffer>>,
}

impl Writer {
    fn buffer(&mut self) -> json::Index<json::Buffer> {
        if let Some(b) = self.buffer {
            return b;
        }
        // The length is set in `finish`, when the BIN chunk is complete.
        let b = self.root.push(json::Buffer {
            byte_length: USize64(0),
            name: None,
            uri: None,
            extensions: Default::default(),
            extras: Default::default(),
        });
        self.buffer = Some(b);
        b
    }

    /// Append `data` (f32s) as a buffer view and an accessor of `type_`, with its min and max.
    fn accessor(
        &mut self,
        data: &[f32],
        type_: json::accessor::Type,
        components: usize,
        target: Option<json::buffer::Target>,
        bounds: bool,
    ) -> json::Index<json::Accessor> {
        let buffer = self.buffer();
        let offset = self.bin.len();
        for x in data {
            self.bin.extend_from_slice(&x.to_le_bytes());
        }
        let view = self.root.push(json::buffer::View {
            buffer,
            byte_length: USize64::from(data.len() * 4),
            byte_offset: Some(USize64::from(offset)),
            byte_stride: None,
            name: None,
            target: target.map(Valid),
            extensions: Default::default(),
            extras: Default::default(),
        });
        let (min, max) = if bounds {
            let mut lo = vec![f32::INFINITY; components];
            let mut hi = vec![f32::NEG_INFINITY; components];
            for c in data.chunks(components) {
                for i in 0..components {
                    lo[i] = lo[i].min(c[i]);
                    hi[i] = hi[i].max(c[i]);
                }
            }
            (Some(json::Value::from(lo)), Some(json::Value::from(hi)))
        } else {
            (None, None)
        };
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(data.len() / components),
            component_type: Valid(json::accessor::GenericComponentType(
                json::accessor::ComponentType::F32,
            )),
            extensions: Default::default(),
            extras: Default::default(),
            type_: Valid(type_),
            min,
            max,
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    fn body_mesh(
        &mut self,
        body: &screwkit_kinematics::bodies::Body,
    ) -> Option<json::Index<json::Mesh>> {
        let segments = body.segments();
        if segments.is_empty() {
            return None;
        }
        let site = |s: usize| -> Vector3<f64> { body.reference[body.sites[s]] };
        let mut v: Vec<f32> = Vec::with_capacity(segments.len() * 6);
        for [a, b] in segments {
            for p in [site(a), site(b)] {
                v.extend([p.x as f32, p.y as f32, p.z as f32]);
            }
        }
        let positions = self.accessor(
            &v,
            json::accessor::Type::Vec3,
            3,
            Some(json::buffer::Target::ArrayBuffer),
            true,
        );
        let mut attributes = BTreeMap::new();
        attributes.insert(Valid(json::mesh::Semantic::Positions), positions);
        Some(self.root.push(json::Mesh {
            extensions: Default::default(),
            extras: Default::default(),
            name: Some(body.name.clone()),
            primitives: vec![json::mesh::Primitive {
                attributes,
                extensions: Default::default(),
                extras: Default::default(),
                indices: None,
                material: None,
                mode: Valid(json::mesh::Mode::Lines),
                targets: None,
            }],
            weights: None,
        }))
    }

    /// The motion: one animation, a rotation and a translation channel per moving body.
    fn animation(&mut self, m: &Motion, nodes: &[json::Index<json::Node>]) {
        let t0 = m.times[0];
        // glTF times start anywhere ≥ 0; the first sample is time 0 of the animation.
        let times: Vec<f32> = m.times.iter().map(|t| (t - t0) as f32).collect();
        let input = self.accessor(&times, json::accessor::Type::Scalar, 1, None, true);
        let mut channels = Vec::new();
        let mut samplers = Vec::new();
        for (b, &node) in nodes.iter().enumerate() {
            let poses: Vec<([f32; 4], [f32; 3])> = m.poses.iter().map(|p| trs(&p[b])).collect();
            let first = poses[0];
            if poses.iter().all(|p| *p == first) {
                continue;
            }
            let r: Vec<f32> = poses.iter().flat_map(|p| p.0).collect();
            let t: Vec<f32> = poses.iter().flat_map(|p| p.1).collect();
            for (data, type_, n, path) in [
                (
                    r,
                    json::accessor::Type::Vec4,
                    4,
                    json::animation::Property::Rotation,
                ),
                (
                    t,
                    json::accessor::Type::Vec3,
                    3,
                    json::animation::Property::Translation,
                ),
            ] {
                let output = self.accessor(&data, type_, n, None, false);
                channels.push(json::animation::Channel {
                    sampler: json::Index::new(samplers.len() as u32),
                    target: json::animation::Target {
                        node,
                        path: Valid(path),
                        extensions: Default::default(),
                        extras: Default::default(),
                    },
                    extensions: Default::default(),
                    extras: Default::default(),
                });
                samplers.push(json::animation::Sampler {
                    input,
                    interpolation: Valid(json::animation::Interpolation::Linear),
                    output,
                    extensions: Default::default(),
                    extras: Default::default(),
                });
            }
        }
        if !channels.is_empty() {
            self.root.push(json::Animation {
                extensions: Default::default(),
                extras: Default::default(),
                channels,
                name: Some("motion".to_string()),
                samplers,
            });
        }
    }

    /// The GLB container: header, JSON chunk (space-padded), BIN chunk (zero-padded).
    fn finish(mut self) -> Result<Vec<u8>, GltfError> {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        if let Some(b) = self.buffer {
            self.root.buffers[b.value()].byte_length = USize64::from(self.bin.len());
        }
        let mut text =
            json::serialize::to_vec(&self.root).map_err(|e| GltfError::Json(e.to_string()))?;
        while !text.len().is_multiple_of(4) {
            text.push(b' ');
        }
        let bin_chunk = if self.bin.is_empty() {
            0
        } else {
            8 + self.bin.len()
        };
        let total = 12 + 8 + text.len() + bin_chunk;
        let mut out = Vec::with_capacity(total);
        out.extend_from_slice(b"glTF");
        out.extend_from_slice(&2u32.to_le_bytes());
        out.extend_from_slice(&(total as u32).to_le_bytes());
        out.extend_from_slice(&(text.len() as u32).to_le_bytes());
        out.extend_from_slice(b"JSON");
        out.extend_from_slice(&text);
        if !self.bin.is_empty() {
            out.extend_from_slice(&(self.bin.len() as u32).to_le_bytes());
            out.extend_from_slice(b"BIN\0");
            out.extend_from_slice(&self.bin);
        }
        Ok(out)
    }
}
