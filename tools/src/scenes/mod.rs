//! The paper's four scenes (and any OBJ file), each with a fixed camera and
//! lighting: one shadowed directional light plus a sky/ground environment.

mod mesh;
mod render;

pub use mesh::{compute_normals, load_obj, parse_obj, LoadReport, Mesh};
pub use render::{GBuffer, Renderer};

use crate::Error;
use glam::{Mat4, Vec3};
use ssgi::{Camera, EnvironmentLight};
use std::path::{Path, PathBuf};

/// The named scenes, in the order of the paper's Table 1.
pub const NAMES: [&str; 4] = ["dragon", "buddha", "cornell", "boxes"];

/// The scene with a moving object: the Cornell box, its short block sliding
/// across the floor and back.
pub const MOVING: &str = "cornell-moving";

/// A scene ready to render: mesh, camera, light and the GI radius that suits it.
#[derive(Clone, Debug)]
pub struct Scene {
    pub name: String,
    pub mesh: Mesh,
    /// Faces of the scanned or modelled object alone (without the floor a
    /// scene may add).
    pub object_faces: usize,
    pub eye: Vec3,
    pub target: Vec3,
    /// Vertical field of view, radians.
    pub fov_y: f32,
    /// Direction towards the directional light.
    pub light_dir: Vec3,
    /// Irradiance of the light on a surface facing it.
    pub light_color: Vec3,
    pub environment: EnvironmentLight,
    /// World-space GI radius.
    pub radius: f32,
    /// Whether every surface the camera and the light see is a front face
    /// (counter-clockwise), so the renderer may cull back faces: half the
    /// triangles never reach llvmpipe's set-up and rasteriser (G-buffer of
    /// the dragon 81 → 42 ms without shadows). True for the closed, consistently
    /// wound dragon, buddha and boxes (their depth buffers are the same with and
    /// without culling but for the dragon's 1,207 hole pixels, which show what
    /// lies behind instead of the inside); false for the Cornell box, whose walls
    /// the light sees from outside, and for any OBJ file, whose winding is unknown.
    pub cull_back_faces: bool,
    /// The part of the mesh that moves, if any.
    pub motion: Option<SceneMotion>,
}

/// A part of a scene's mesh that slides back and forth, `step` a frame for
/// `frames` frames each way: the mesh's vertices from `first_vertex` and its
/// indices from `first_index`, to the end.
#[derive(Clone, Debug, PartialEq)]
pub struct SceneMotion {
    pub first_vertex: usize,
    pub first_index: usize,
    pub step: Vec3,
    pub frames: u32,
}

impl SceneMotion {
    /// The moving part's offset from where the mesh has it, at frame `time`.
    pub fn offset(&self, time: u32) -> Vec3 {
        let period = 2 * self.frames.max(1);
        let k = time % period;
        self.step * k.min(period - k) as f32
    }
}

/// Directory of the bundled meshes: `SSGI_ASSETS`, else `assets/` of this crate.
pub fn assets_dir() -> PathBuf {
    std::env::var_os("SSGI_ASSETS")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_MANIFEST_DIR")).join("assets"))
}

impl Scene {
    /// A named scene (`dragon`, `buddha`, `cornell`, `boxes`) or a path to an
    /// `.obj` / `.obj.gz` file, framed by its bounds.
    pub fn load(name_or_path: &str) -> Result<Scene, Error> {
        let assets = assets_dir();
        match name_or_path {
            "dragon" => Ok(Scene::on_floor(
                "dragon",
                load_obj(&assets.join("dragon_vrip_res2_dedup.obj.gz"))?,
                Vec3::new(0.25, 0.15, 1.0),
                0.42,
            )),
            "buddha" => Ok(Scene::on_floor(
                "buddha",
                load_obj(&assets.join("happy_buddha_100k.obj.gz"))?,
                Vec3::new(0.3, 0.1, 1.0),
                0.6,
            )),
            "cornell" => Ok(Scene::cornell(load_obj(&assets.join("cornell_box.obj"))?)),
            MOVING => Ok(Scene::cornell_moving(load_obj(&assets.join("cornell_box.obj"))?)),
            "boxes" => Ok(Scene::boxes()),
            path if path.ends_with(".obj") || path.ends_with(".obj.gz") => {
                let p = Path::new(path);
                let name = p.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_else(|| path.to_string());
                Ok(Scene::framed(&name, load_obj(p)?))
            }
            other => Err(Error::UnknownScene(other.to_string())),
        }
    }

    /// An `.obj` / `.obj.gz` file standing on a ground plane (as the dragon
    /// and the buddha stand), framed as they are; its albedo is kept.
    pub fn load_on_floor(path: &str) -> Result<Scene, Error> {
        if !(path.ends_with(".obj") || path.ends_with(".obj.gz")) {
            return Err(Error::UnknownScene(format!("{path} (a ground plane goes under an .obj or .obj.gz file)")));
        }
        let p = Path::new(path);
        let name = p.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_else(|| path.to_string());
        let mesh = load_obj(p)?;
        let albedo = mesh.albedo.clone();
        let mut scene = Scene::on_floor(&name, mesh, Vec3::new(0.3, 0.2, 1.0), 0.5);
        scene.mesh.albedo[..albedo.len()].copy_from_slice(&albedo);
        // The file's winding is unknown.
        scene.cull_back_faces = false;
        Ok(scene)
    }

    /// `temporal` for this scene: a moving part is reprojected by the
    /// renderer's motion vectors, a still scene by the cameras.
    pub fn temporal(&self, temporal: ssgi::Temporal) -> ssgi::Temporal {
        ssgi::Temporal { motion_vectors: self.motion.is_some(), ..temporal }
    }

    /// The scene at frame `time`: its moving part moved (a copy).
    pub fn at(&self, time: u32) -> Scene {
        let mut scene = self.clone();
        if let Some(m) = &self.motion {
            let offset = m.offset(time);
            for p in &mut scene.mesh.positions[m.first_vertex..] {
                *p = (Vec3::from(*p) + offset).to_array();
            }
        }
        scene
    }

    /// The camera for a `width` × `height` frame.
    pub fn camera(&self, width: u32, height: u32) -> Camera {
        self.camera_at(self.eye, self.target, width, height)
    }

    /// The scene's lens at `eye`, looking at `target` (y up), its clip planes
    /// around the mesh's bounds from there.
    pub fn camera_at(&self, eye: Vec3, target: Vec3, width: u32, height: u32) -> Camera {
        let diag = {
            let (lo, hi) = self.mesh.bounds();
            (hi - lo).length()
        };
        let dist = (eye - target).length();
        let near = (dist - diag).max(dist * 0.01).max(1e-4);
        let far = dist + diag;
        Camera {
            view: Mat4::look_at_rh(eye, target, Vec3::Y),
            proj: Mat4::perspective_rh(self.fov_y, width as f32 / height as f32, near, far),
        }
    }

    /// Any mesh, seen from the front-right and above, at a distance that fits its bounds.
    fn framed(name: &str, mesh: Mesh) -> Scene {
        let (lo, hi) = mesh.bounds();
        let center = (lo + hi) * 0.5;
        let diag = (hi - lo).length();
        let fov_y = 40f32.to_radians();
        let dir = Vec3::new(0.35, 0.3, 1.0).normalize();
        Scene {
            name: name.to_string(),
            object_faces: mesh.triangle_count(),
            eye: center + dir * (0.5 * diag / (0.5 * fov_y).tan()),
            target: center,
            fov_y,
            light_dir: Vec3::new(-0.4, 0.8, 0.45).normalize(),
            light_color: Vec3::splat(2.0),
            environment: EnvironmentLight::default(),
            radius: 0.05 * diag,
            cull_back_faces: false,
            motion: None,
            mesh,
        }
    }

    /// A scanned object standing on a floor, seen along `view` (towards the
    /// eye) from `distance` × its diagonal over tan(fov / 2).
    fn on_floor(name: &str, object: Mesh, view: Vec3, distance: f32) -> Scene {
        let (lo, hi) = object.bounds();
        let size = hi - lo;
        let extent = size.x.max(size.z) * 1.6;
        let center = Vec3::new((lo.x + hi.x) * 0.5, lo.y, (lo.z + hi.z) * 0.5);
        let floor = quad(center, extent, [0.7, 0.68, 0.62]);
        let object_faces = object.triangle_count();
        let mut mesh = object;
        for a in mesh.albedo.iter_mut() {
            *a = [0.78, 0.74, 0.68];
        }
        mesh.append(&floor);
        let mut scene = Scene::framed(name, mesh);
        scene.object_faces = object_faces;
        let target = (lo + hi) * 0.5;
        let fov_y = 35f32.to_radians();
        scene.eye = target + view.normalize() * (distance * size.length() / (0.5 * fov_y).tan());
        scene.target = target;
        scene.fov_y = fov_y;
        scene.radius = 0.1 * size.length();
        scene.cull_back_faces = true;
        scene
    }

    fn cornell(mesh: Mesh) -> Scene {
        let object_faces = mesh.triangle_count();
        Scene {
            name: "cornell".into(),
            object_faces,
            // The measured Cornell camera.
            eye: Vec3::new(278.0, 273.0, -800.0),
            target: Vec3::new(278.0, 273.0, 0.0),
            fov_y: 39.3f32.to_radians(),
            // From the open front, high and from the green (x = 0) side, so
            // the red wall is lit and bleeds onto the floor and blocks.
            light_dir: Vec3::new(-0.7, 0.4, -0.6).normalize(),
            light_color: Vec3::splat(2.5),
            environment: EnvironmentLight { sky: [0.5, 0.55, 0.65], ground: [0.2, 0.18, 0.15], up: [0.0, 1.0, 0.0] },
            radius: 150.0,
            cull_back_faces: false,
            motion: None,
            mesh,
        }
    }

    /// The Cornell box with its short block moved to the end of the mesh,
    /// sliding towards the green wall (−x) by 3 units a frame, 24 frames
    /// each way (72 of the box's 556; about 5 pixels a frame at 1024×768).
    fn cornell_moving(mesh: Mesh) -> Scene {
        // The short block is the only geometry inside this box.
        let inside = |p: &[f32; 3]| (81.0..=291.0).contains(&p[0]) && (64.0..=273.0).contains(&p[2]) && p[1] <= 166.0;
        let (fixed, block) = split(&mesh, |t| t.iter().all(|&i| inside(&mesh.positions[i as usize])));
        let (first_vertex, first_index) = (fixed.positions.len(), fixed.indices.len());
        let mut moving = fixed;
        moving.append(&block);
        moving.report = mesh.report;
        let mut scene = Scene::cornell(moving);
        scene.name = MOVING.into();
        scene.motion = Some(SceneMotion { first_vertex, first_index, step: Vec3::new(-3.0, 0.0, 0.0), frames: 24 });
        scene
    }

    /// The paper's "Boxes": 191 boxes of 12 triangles on a ground of 2
    /// (2,294 faces), placed by a fixed pseudo-random sequence.
    pub fn boxes() -> Scene {
        let mut mesh = quad(Vec3::ZERO, 24.0, [0.72, 0.7, 0.66]);
        let mut seed = 0x2545_f491_u32;
        let mut next = move || {
            seed ^= seed << 13;
            seed ^= seed >> 17;
            seed ^= seed << 5;
            seed as f32 / u32::MAX as f32
        };
        let palette = [[0.8, 0.25, 0.2], [0.25, 0.6, 0.3], [0.3, 0.4, 0.8], [0.85, 0.75, 0.3], [0.75, 0.75, 0.75]];
        for i in 0..191 {
            let (gx, gz) = ((i % 14) as f32, (i / 14) as f32);
            let size = Vec3::new(0.5 + 0.6 * next(), 0.4 + 2.2 * next() * next(), 0.5 + 0.6 * next());
            let c = Vec3::new((gx - 6.5) * 1.45 + 0.3 * next(), size.y * 0.5, (gz - 6.5) * 1.45 + 0.3 * next());
            mesh.append(&cuboid(c, size, palette[i % palette.len()]));
        }
        let object_faces = mesh.triangle_count();
        Scene {
            name: "boxes".into(),
            object_faces,
            eye: Vec3::new(9.0, 9.5, 15.0),
            target: Vec3::new(0.0, 0.0, 0.5),
            fov_y: 45f32.to_radians(),
            light_dir: Vec3::new(-0.5, 0.75, 0.35).normalize(),
            light_color: Vec3::splat(2.0),
            environment: EnvironmentLight::default(),
            radius: 0.8,
            cull_back_faces: true,
            motion: None,
            mesh,
        }
    }
}

/// The triangles of `mesh` for which `chosen` fails and those for which it
/// holds, as two meshes with their own vertices.
fn split(mesh: &Mesh, chosen: impl Fn(&[u32]) -> bool) -> (Mesh, Mesh) {
    let mut parts = [Mesh::default(), Mesh::default()];
    let mut index = [std::collections::HashMap::new(), std::collections::HashMap::new()];
    for t in mesh.indices.chunks_exact(3) {
        let k = usize::from(chosen(t));
        for &v in t {
            let part = &mut parts[k];
            let next = part.positions.len() as u32;
            let i = *index[k].entry(v).or_insert_with(|| {
                part.positions.push(mesh.positions[v as usize]);
                part.normals.push(mesh.normals[v as usize]);
                part.albedo.push(mesh.albedo[v as usize]);
                next
            });
            part.indices.push(i);
        }
    }
    let [fixed, chosen] = parts;
    (fixed, chosen)
}

/// A horizontal square of side `size` centred on `center`, facing +y.
fn quad(center: Vec3, size: f32, albedo: [f32; 3]) -> Mesh {
    let h = size * 0.5;
    let corners = [(-h, -h), (h, -h), (h, h), (-h, h)];
    Mesh {
        positions: corners.iter().map(|&(x, z)| (center + Vec3::new(x, 0.0, z)).to_array()).collect(),
        normals: vec![[0.0, 1.0, 0.0]; 4],
        albedo: vec![albedo; 4],
        indices: vec![0, 2, 1, 0, 3, 2],
        report: LoadReport::default(),
    }
}

/// An axis-aligned box: 6 faces of 2 triangles, each face with its own vertices.
fn cuboid(center: Vec3, size: Vec3, albedo: [f32; 3]) -> Mesh {
    let mut mesh = Mesh::default();
    for axis in 0..3 {
        for sign in [-1.0f32, 1.0] {
            let n = Vec3::from_array(std::array::from_fn(|i| if i == axis { sign } else { 0.0 }));
            let u = Vec3::from_array(std::array::from_fn(|i| if i == (axis + 1) % 3 { 1.0 } else { 0.0 }));
            let v = n.cross(u);
            let base = mesh.positions.len() as u32;
            for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                let p = center + 0.5 * size * (n + a * u + b * v);
                mesh.positions.push(p.to_array());
                mesh.normals.push(n.to_array());
                mesh.albedo.push(albedo);
            }
            mesh.indices.extend([base, base + 1, base + 2, base, base + 2, base + 3]);
        }
    }
    mesh
}
