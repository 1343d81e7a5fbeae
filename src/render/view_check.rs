//! A warning for a view that shows no scene: the camera inside a mesh (or under the terrain),
//! or so close to one surface that it fills the frame. Either renders a plausible-looking but
//! meaningless image with exit 0, so the user is told before trusting it.
//!
//! The check draws the scene's geometry once through a thumbnail of the camera (64 pixels
//! wide, the same pose and field of view: a few milliseconds beside a frame) and looks at
//! what every sample hit. The water plane is not drawn: a sample that misses every mesh sees
//! sky or water, a view of the scene either way.

use super::PreparedScene;
use crate::camera::PinholeCamera;
use crate::raster::{self, RasterTarget};
use glam::Vec2;

/// Width of the thumbnail the check draws, in pixels.
const THUMBNAIL_WIDTH: u32 = 64;

/// Share of the view showing the back of surfaces above which the camera is taken to be
/// inside a closed mesh (from inside, every face is seen from behind; a real view of a
/// scene shows back faces only at the odd open edge).
const INSIDE_SHARE: f64 = 0.9;

/// What the thumbnail saw.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewSurvey {
    pub samples: usize,
    /// Samples that hit no mesh (sky or water).
    pub open: usize,
    /// Samples showing the back of a triangle (its winding turns away from the camera).
    pub back_facing: usize,
    /// Whether every sample that hit a mesh hit the same triangle.
    pub one_triangle: bool,
}

/// Draws the thumbnail and counts what it saw.
pub fn survey(prepared: &PreparedScene) -> Option<ViewSurvey> {
    let camera = &prepared.camera;
    let height = ((u64::from(THUMBNAIL_WIDTH) * u64::from(camera.height()))
        / u64::from(camera.width()).max(1))
    .max(1) as u32;
    let small = camera
        .parameters()
        .scaled_to(THUMBNAIL_WIDTH, height)
        .ok()
        .and_then(|p| PinholeCamera::from_parameters(&p).ok())?;
    let mut target = RasterTarget::new(small.width(), small.height());
    raster::render_gbuffer_into(
        &prepared.geometry,
        &small,
        Vec2::splat(0.5),
        None,
        &mut target,
        &|| {},
    );
    let scene = &prepared.geometry;
    let mut survey = ViewSurvey {
        samples: target.gbuffer.samples.len(),
        open: 0,
        back_facing: 0,
        one_triangle: true,
    };
    let mut first_triangle = None;
    for sample in &target.gbuffer.samples {
        if sample.triangle == u32::MAX {
            survey.open += 1;
            continue;
        }
        match first_triangle {
            None => first_triangle = Some(sample.triangle),
            Some(t) if t != sample.triangle => survey.one_triangle = false,
            Some(_) => {}
        }
        let [a, b, c] = scene.triangles[sample.triangle as usize]
            .vertices
            .map(|i| scene.positions[i as usize]);
        // Render coordinates put the camera at the origin: a face whose counter-clockwise
        // normal points away from the camera is seen from behind.
        if (b - a).cross(c - a).dot(a) > 0.0 {
            survey.back_facing += 1;
        }
    }
    Some(survey)
}

/// The warning for the prepared view, if it shows no scene.
pub fn view_warning(prepared: &PreparedScene) -> Option<String> {
    let s = survey(prepared)?;
    if s.open > 0 || s.samples == 0 {
        return None;
    }
    let p = prepared.camera.position_site();
    let at = format!("({:.2}, {:.2}, {:.2})", p.x, p.y, p.z);
    let back = s.back_facing as f64 / s.samples as f64;
    if back >= INSIDE_SHARE {
        Some(format!(
            "the camera at {at} seems to be inside a mesh or under the terrain: {:.0} % of the \
             view shows the back of surfaces and none of it shows sky or water; check \
             [camera] position_m (and the meshes' placement)",
            100.0 * back
        ))
    } else if s.one_triangle {
        Some(format!(
            "the camera at {at} sees nothing but one surface, which fills the whole view; \
             check [camera] position_m and look_at_m"
        ))
    } else {
        None
    }
}
