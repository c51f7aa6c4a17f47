//! From the validated scene to what each frame needs: the models resolved
//! for every material once per sequence, and per frame an owned snapshot of
//! the lights with the quantities that are constant over the frame hoisted.

use crate::brdf::{Geometry, HalfVector, ModelSpec, ParameterError, Shader, TermsUsed};
use crate::scene::{Basis, LightKind, Projection, Sampling, Scene, Shape, SpecularFilter};
use glam::Vec3;

/// What the whole sequence shares: built once, read by every frame.
#[derive(Clone, Debug)]
pub struct SequencePlan {
    /// The camera basis.
    pub basis: Basis,
    /// `shaders[object][model]`: each model resolved for each object's material.
    pub shaders: Vec<Vec<Shader>>,
    /// `terms[object]`: the lobe terms of the geometry its models use, which
    /// the kernels compute once a light and sample for all of them.
    pub terms: Vec<TermsUsed>,
    /// The model labels, in the scene's order (EXR layer and folder names).
    pub labels: Vec<String>,
    /// Why shadow rays are cast, if they are: spheres and planes alone cast
    /// none.
    pub shadows: Option<ShadowCause>,
    /// The eye is at infinity (orthographic): E is the same for every pixel.
    pub eye_at_infinity: bool,
    /// The tracing kernel the scene gets.
    pub kernel: Kernel,
    /// Whether the frames share one trace of the primary visibility.
    pub visibility: Visibility,
    /// How each pixel's samples are chosen (the scene's).
    pub sampling: Sampling,
    /// Whether the lobes are widened over each sample's footprint (the scene's).
    pub specular_filter: SpecularFilter,
}

/// The stratified samples an adaptive render gives a pixel it refines (a
/// 4×4 jittered grid): with the exact coverage of the orthographic sphere,
/// the highlight's and the rim's variation over the pixel is what they
/// resolve (docs/sampling.md has the errors it reaches).
pub const REFINED_SAMPLES: u32 = 16;

/// The stratified samples (a 6×6 jittered grid) of a refined pixel the
/// orthographic sphere's silhouette crosses and a light faces.
pub const PARTIAL_SAMPLES: u32 = 36;

/// The width, in pixels at its middle, at and under which the lit crescent
/// of the orthographic sphere lit from behind is integrated along itself in
/// a refined pixel ([`CRESCENT_STEPS`] samples a light) instead of by the
/// pixel's square samples, which hit a crescent much thinner than their
/// spacing by chance. It is (1 − cos θ) of the radius for a light θ from
/// the back: 8° at a radius of 200 pixels, 16° at 50.
pub const THIN_CRESCENT_PIXELS: f64 = 2.0;

/// The midpoint steps of a pixel's integral along a thin crescent: across
/// its extent along the crescent, and across the crescent's width within
/// the pixel at each of those (docs/sampling.md).
pub const CRESCENT_STEPS: (u32, u32) = (8, 8);

/// An adaptive render refines a pixel whose first sample's value, for some
/// model, differs from a horizontal or vertical neighbour's on the same
/// object by more than this fraction of max(1, either value): where the
/// shading varies fast (narrow highlights, the grazing rim, shadow and
/// texture edges).
pub const REFINE_TOLERANCE: f32 = 0.05;

/// An adaptive render also refines a pixel whose centre's normal turns from
/// a horizontal or vertical neighbour's on the same object by more than the
/// angle of this cosine (about 14°): a fold, a rolled lip, a crease, one
/// part of an object in front of another. A feature narrower than a pixel
/// can lie between two such centres unseen by both, as the teapot's lit lip
/// under its lid does when both centres are in shadow; 26° left it dashed,
/// and 8° found no more of it than 14° for 1.17× the pixels
/// (docs/sampling.md).
pub const REFINE_TURN_COS: f32 = 0.97;

/// An adaptive render refines every pixel of an object whose image (the
/// box around it, projected) is narrower than this many pixels along x or
/// along y, whatever the centres see: the centres are a pixel apart, and
/// a sphere whose image is up to √2 pixels across, or a thin one a pixel
/// wide, can lie between them unseen (docs/sampling.md).
pub const NARROW_PIXELS: f64 = 2.0;

/// The most memory the trace-once cache may take: 256 MiB, the size of a
/// frame in flight's framebuffers at 2048² with 4 models (200 MB), so that
/// caching at most doubles a render's memory (two frames are in flight on
/// two cores). A larger cache would page where tracing every frame costs
/// only time. It holds a 2048² general-kernel frame at 1 sample, or 512² at
/// 16.
pub const VISIBILITY_BUDGET_BYTES: u64 = 256 << 20;

/// The cache's bytes per sample in the general kernel: hit point, normal,
/// eye direction, texel, object and the normal's variance over the
/// sample's footprint (checked against the type in
/// `trace::kernel::visibility`).
pub const GENERAL_SAMPLE_BYTES: u64 = 52;

/// The cache's bytes per sample of an 8-pixel packet in the
/// orthographic-sphere kernel: 8 normals and the lanes hit (checked as
/// above).
pub const PACKET_SAMPLE_BYTES: u64 = 100;

/// The packets the cache keeps of each pixel of the orthographic sphere's
/// silhouette in an adaptive render: its refined samples at both counts,
/// [`REFINED_SAMPLES`] and [`PARTIAL_SAMPLES`], 8 a packet (checked as
/// above).
pub const RING_PACKETS: u64 = (REFINED_SAMPLES.div_ceil(8) + PARTIAL_SAMPLES.div_ceil(8)) as u64;

/// Why a scene needs shadow rays.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ShadowCause {
    /// More than one object: any may shadow another.
    Objects(usize),
    /// The only object (`objects[0]`) can shadow itself.
    SelfShadowing(&'static str),
}

impl ShadowCause {
    /// The cause of `scene`'s shadows, or None if it has none.
    pub fn of(scene: &Scene) -> Option<ShadowCause> {
        match scene.objects.as_slice() {
            [] => None,
            [only] => match only.shape {
                Shape::Torus { .. } => Some(ShadowCause::SelfShadowing("a torus")),
                Shape::Mesh { .. } => Some(ShadowCause::SelfShadowing("a mesh")),
                Shape::Bezier { .. } => Some(ShadowCause::SelfShadowing("Bézier patches")),
                Shape::Sphere { .. } | Shape::Plane { .. } => None,
            },
            several => Some(ShadowCause::Objects(several.len())),
        }
    }
}

/// Whether a sequence traces its primary visibility once or every frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Visibility {
    /// Traced once per sequence (per process: a shard traces its own), each
    /// frame only shading it and tracing the shadow rays the plan requires:
    /// the camera and the objects are static, the samples fall in the same
    /// places every frame and the cache fits [`VISIBILITY_BUDGET_BYTES`].
    Cached {
        /// The most the cache takes (every sample a hit).
        bytes: u64,
    },
    /// Traced with every frame.
    PerFrame(PerFrame),
}

/// Why a sequence traces every frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PerFrame {
    /// `seed_per_frame` with more than one sample: every frame places its
    /// samples elsewhere.
    MovingSamples,
    /// The cache would take `bytes`, over [`VISIBILITY_BUDGET_BYTES`].
    OverBudget {
        /// The most it would take.
        bytes: u64,
    },
    /// Asked for ([`SequencePlan::traced_per_frame`]): the uncached path the
    /// cache is checked and measured against.
    Asked,
}

/// How a scene's pixels are traced, chosen once per sequence from what the
/// scene requires. Every kernel computes the same hits and shades them with
/// the same functions; the specialised ones skip work the scene cannot need.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kernel {
    /// Any scene: every object intersected, shadow rays where something can
    /// shadow, L and F per pixel where a light or the eye is not at infinity.
    General,
    /// The general kernel shading in f64, F per pixel: the accuracy
    /// reference of `hilight tradeoff`, never chosen for a sequence.
    GeneralF64,
    /// One sphere, an orthographic camera and lights at infinity (the
    /// paper's own case): no object list, no shadow rays, no surface (u, v),
    /// and L, E, H and F constant over the frame.
    OrthographicSphere {
        /// The sphere's centre.
        center: Vec3,
        /// Its radius.
        radius: f32,
    },
}

impl SequencePlan {
    /// Resolve every model for every object of `scene`.
    pub fn new(scene: &Scene) -> Result<SequencePlan, ParameterError> {
        let shaders = scene
            .objects
            .iter()
            .map(|object| {
                let resolve = |spec: &ModelSpec| Shader::new(*spec, object.material);
                scene
                    .models
                    .iter()
                    .map(resolve)
                    .collect::<Result<Vec<_>, _>>()
            })
            .collect::<Result<Vec<_>, _>>()?;
        let terms = (shaders.iter())
            .map(|models| TermsUsed::of(models.iter().map(|shader| &shader.lobe)))
            .collect();
        let eye_at_infinity = matches!(scene.camera.projection, Projection::Orthographic { .. });
        let lights_at_infinity = scene
            .lights
            .iter()
            .all(|l| l.kind == LightKind::Directional);
        let kernel = match scene.objects.as_slice() {
            [only] if eye_at_infinity && lights_at_infinity && only.roughness_texture.is_none() => {
                match only.shape {
                    Shape::Sphere { center, radius } => {
                        Kernel::OrthographicSphere { center, radius }
                    }
                    _ => Kernel::General,
                }
            }
            _ => Kernel::General,
        };
        let visibility = visibility(scene, kernel);
        Ok(SequencePlan {
            basis: scene.camera.basis(),
            shaders,
            terms,
            labels: scene.models.iter().map(ModelSpec::label).collect(),
            shadows: ShadowCause::of(scene),
            eye_at_infinity,
            kernel,
            visibility,
            sampling: scene.samples,
            specular_filter: scene.specular_filter,
        })
    }

    /// This plan tracing every frame: the reference the trace-once cache
    /// gives the same bytes as.
    pub fn traced_per_frame(self) -> SequencePlan {
        SequencePlan {
            visibility: Visibility::PerFrame(PerFrame::Asked),
            ..self
        }
    }

    /// The plan of [`SequencePlan::new`] with the general kernel forced:
    /// the reference the specialised kernels are measured against (`hilight
    /// tradeoff`). Everything else (shadow rays, hoisted F) is as `new` plans it.
    pub fn general(scene: &Scene) -> Result<SequencePlan, ParameterError> {
        let plan = SequencePlan::new(scene)?;
        Ok(SequencePlan {
            kernel: Kernel::General,
            visibility: visibility(scene, Kernel::General),
            ..plan
        })
    }

    /// The plan of [`SequencePlan::general`] shading in f64
    /// ([`Kernel::GeneralF64`]).
    pub fn general_f64(scene: &Scene) -> Result<SequencePlan, ParameterError> {
        let plan = SequencePlan::new(scene)?;
        Ok(SequencePlan {
            kernel: Kernel::GeneralF64,
            visibility: visibility(scene, Kernel::GeneralF64),
            ..plan
        })
    }

    /// What this plan specialised and why, one line each (`render --explain`).
    pub fn explain(&self) -> Vec<String> {
        let mut lines = vec![match self.kernel {
            Kernel::General => "kernel: general (several objects, a perspective camera, a point \
                                light, a texture or a shape other than a sphere)"
                .to_string(),
            Kernel::GeneralF64 => {
                "kernel: general, shading in f64 (the accuracy reference)".to_string()
            }
            Kernel::OrthographicSphere { .. } => "kernel: orthographic-sphere (one sphere, eye \
                                                  and lights at infinity: the paper's case), \
                                                  8 pixels per SIMD packet"
                .to_string(),
        }];
        lines.push(match self.shadows {
            Some(ShadowCause::Objects(n)) => {
                format!("shadow rays: yes ({n} objects, which can shadow each other)")
            }
            Some(ShadowCause::SelfShadowing(shape)) => {
                format!("shadow rays: yes (objects[0] is {shape}, which can shadow itself)")
            }
            None => {
                "shadow rays: none (one sphere or plane, which cannot shadow itself)".to_string()
            }
        });
        lines.push(if self.eye_at_infinity {
            "F: once per frame and light where the light is at infinity (E·H is constant)"
                .to_string()
        } else {
            "F: per pixel (a perspective eye makes E·H vary)".to_string()
        });
        lines.push(self.explain_visibility());
        lines.push(self.explain_sampling());
        lines.push(match self.specular_filter {
            SpecularFilter::None => "specular filter: none".to_string(),
            SpecularFilter::Footprint => "specular filter: footprint: each sample's lobe widened \
                by the variance of the normal over its share of the pixel, from the camera's ray \
                differentials (biased; docs/sampling.md)"
                .to_string(),
        });
        lines.push(format!(
            "shading: one hit per sample shaded with {} models ({})",
            self.labels.len(),
            self.labels.join(", ")
        ));
        let terms = (self.terms.iter()).fold(TermsUsed::default(), |all, &object| all | object);
        lines.push(match terms.names().as_slice() {
            [] => "lobe terms: none (no model has a specular lobe)".to_string(),
            names => format!(
                "lobe terms: {}, each once a light and sample for all the models, and only these",
                names.join(", ")
            ),
        });
        lines
    }

    /// The `--explain` line of [`SequencePlan::visibility`].
    fn explain_visibility(&self) -> String {
        let mib = |bytes: u64| bytes as f64 / f64::from(1 << 20);
        let budget = mib(VISIBILITY_BUDGET_BYTES);
        match self.visibility {
            Visibility::Cached { bytes } => {
                let refined = match (self.kernel, self.sampling) {
                    (Kernel::General | Kernel::GeneralF64, Sampling::Adaptive) => {
                        "; each refined pixel's samples are kept, in the rest of the budget, as \
                         the first frame that refines it traces them"
                    }
                    _ => "",
                };
                format!(
                    "visibility: traced once, each frame only shades it (the camera and the \
                     objects are static, as in every timeline, which keys only lights; the \
                     samples fall in the same places every frame; the cache takes at most {:.1} \
                     MiB of the {budget} MiB budget{refined})",
                    mib(bytes)
                )
            }
            Visibility::PerFrame(PerFrame::MovingSamples) => "visibility: traced every frame \
                (seed_per_frame moves the samples every frame)"
                .to_string(),
            Visibility::PerFrame(PerFrame::OverBudget { bytes }) => format!(
                "visibility: traced every frame (a trace-once cache would take {:.0} MiB, over \
                 the {budget} MiB budget)",
                mib(bytes)
            ),
            Visibility::PerFrame(PerFrame::Asked) => {
                "visibility: traced every frame (asked for)".to_string()
            }
        }
    }

    /// The `--explain` line of [`SequencePlan::sampling`].
    fn explain_sampling(&self) -> String {
        match self.sampling {
            Sampling::Stratified(1) => "sampling: the pixel centre".to_string(),
            Sampling::Stratified(n) => format!("sampling: {n} stratified samples in every pixel"),
            Sampling::Adaptive => {
                let kernel = match self.kernel {
                    Kernel::OrthographicSphere { .. } => format!(
                        "; the silhouette's coverage is the disc's exact area in the pixel, \
                         and a lit pixel it crosses gets {PARTIAL_SAMPLES} samples"
                    ),
                    _ => format!(
                        ", or whose normal turns from a neighbour's by more than {:.0}°; and \
                         every pixel of an object whose image is narrower than {NARROW_PIXELS} \
                         pixels",
                        REFINE_TURN_COS.acos().to_degrees()
                    ),
                };
                format!(
                    "sampling: adaptive: every pixel's centre, then {REFINED_SAMPLES} stratified \
                     samples in a pixel whose centre hits another object than a neighbour's (or \
                     the background) or faces other lights, or whose value for some model \
                     differs from a neighbour's by more than {:.0}% of max(1, value){kernel} \
                     (docs/sampling.md)",
                    100.0 * REFINE_TOLERANCE
                )
            }
        }
    }

    /// The plan of frame `frame` (1-based).
    pub fn frame(&self, scene: &Scene, frame: u32) -> FramePlan {
        // The f64 reference computes F per pixel in f64, not once in f32.
        let hoist = self.eye_at_infinity && self.kernel != Kernel::GeneralF64;
        let eye = hoist.then_some(-self.basis.forward);
        let lights = scene
            .lights
            .iter()
            .map(|light| {
                let direction = light.track.direction_at(frame as f32, &self.basis);
                let (azimuth, elevation) = light.track.angles_at(frame as f32, &self.basis);
                let position = match light.kind {
                    LightKind::Directional => None,
                    LightKind::Point { distance } => {
                        Some(scene.camera.target + distance * direction)
                    }
                };
                let fresnel = match (eye, position) {
                    (Some(eye), None) => Some(self.hoisted_fresnel(direction, eye)),
                    _ => None,
                };
                FrameLight {
                    direction,
                    position,
                    distance: match light.kind {
                        LightKind::Point { distance } => distance,
                        LightKind::Directional => f32::INFINITY,
                    },
                    radiance: light.intensity * light.color,
                    azimuth,
                    elevation,
                    fresnel,
                }
            })
            .collect();
        let seed = if scene.seed_per_frame {
            scene.seed ^ (u64::from(frame) << 32)
        } else {
            scene.seed
        };
        FramePlan {
            frame,
            lights,
            seed,
        }
    }

    /// F for each (object, model) when L and E are both constant over the
    /// frame: F depends on E·H and n only (the paper's first saving).
    fn hoisted_fresnel(&self, light: Vec3, eye: Vec3) -> Vec<Vec<f32>> {
        // E·H = |L + E|/2 does not depend on N: any normal gives the same F.
        let (light, eye) = (light.into(), eye.into());
        let geometry = Geometry::from_unit(eye, light, eye, &HalfVector::new(light, eye));
        self.shaders
            .iter()
            .map(|models| {
                models
                    .iter()
                    .map(|shader| shader.lobe.fresnel(&geometry))
                    .collect()
            })
            .collect()
    }
}

/// Whether `scene`'s frames, traced by `kernel`, can share one trace of the
/// primary visibility. The camera and the objects need no test: a timeline
/// keys only its lights.
fn visibility(scene: &Scene, kernel: Kernel) -> Visibility {
    if scene.samples.per_pixel() > 1 && scene.seed_per_frame {
        return Visibility::PerFrame(PerFrame::MovingSamples);
    }
    let (width, height, samples) = (
        u64::from(scene.width),
        u64::from(scene.height),
        u64::from(scene.samples.per_pixel()),
    );
    let bytes = match kernel {
        // Every sample a hit, and one end offset (u32) a pixel.
        Kernel::General | Kernel::GeneralF64 => {
            width * height * (samples * GENERAL_SAMPLE_BYTES + 4)
        }
        Kernel::OrthographicSphere { radius, .. } => {
            let ring = match (scene.samples, scene.camera.projection) {
                // A circle of radius r pixels crosses at most 2 of every
                // grid line within its 2r + 1 columns and rows: a pixel
                // per crossing, 8r + 4 of them.
                (Sampling::Adaptive, Projection::Orthographic { height: view }) => {
                    let r = f64::from(radius) * height as f64 / f64::from(view);
                    (8.0 * r + 4.0).min((width * height) as f64) as u64
                }
                _ => 0,
            };
            (height * width.div_ceil(8) * samples + ring * RING_PACKETS) * PACKET_SAMPLE_BYTES
        }
    };
    if bytes > VISIBILITY_BUDGET_BYTES {
        Visibility::PerFrame(PerFrame::OverBudget { bytes })
    } else {
        Visibility::Cached { bytes }
    }
}

/// One light as it is at one frame.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameLight {
    /// Unit direction towards the light (for a point light, from the camera target).
    pub direction: Vec3,
    /// Position of a point light; None at infinity.
    pub position: Option<Vec3>,
    /// A point light's distance from the camera target (its falloff is 1 there).
    pub distance: f32,
    /// Colour times intensity.
    pub radiance: Vec3,
    /// Azimuth relative to the camera, radians.
    pub azimuth: f32,
    /// Elevation relative to the camera, radians.
    pub elevation: f32,
    /// `fresnel[object][model]` when constant over the frame.
    pub fresnel: Option<Vec<Vec<f32>>>,
}

/// Everything that varies from frame to frame, owned.
#[derive(Clone, Debug, PartialEq)]
pub struct FramePlan {
    /// The frame number, 1-based.
    pub frame: u32,
    /// The lights at this frame.
    pub lights: Vec<FrameLight>,
    /// The seed of this frame's sample positions.
    pub seed: u64,
}
