//! Camera calibration from surveyed control points: site coordinates and the pixels where
//! they appear in a photo give the camera that took it. docs/calibration.md describes the
//! method and how to read its report.
//!
//! 1. The layout is checked ([`layout`]): collinear points are refused; coplanar points
//!    cannot feed the DLT.
//! 2. A first camera: the normalised DLT and its RQ decomposition ([`dlt`], [`rq`]) from six
//!    or more points with depth, or, when the focal length is known, the pose alone from
//!    four or more points, coplanar or not ([`pose`]).
//! 3. Levenberg–Marquardt on the reprojection error ([`refine`]): the pose always, the
//!    focal length when the DLT gave it, the principal point on request, k1 when there are
//!    equations to spare.
//! 4. Leave-one-out screening for a mis-clicked point ([`screen`]), refitting without it.
//!
//! Everything is solved relative to the points' centroid (georeferenced coordinates of
//! 10⁶ m would otherwise cost the fit its centimetres).

pub mod dlt;
pub mod estimate;
pub mod layout;
pub mod linalg;
pub mod normalise;
pub mod pose;
pub mod refine;
pub mod rq;
pub mod screen;

use super::distortion::RadialK1;
use super::parameters::CameraParameters;
use super::{MAX_IMAGE_SIDE, PinholeCamera};
use estimate::Estimate;
use glam::{DVec2, DVec3};
use layout::Layout;
use refine::{Free, Refined, refine};

/// One surveyed point and where it appears in the photo.
#[derive(Clone, Debug, PartialEq)]
pub struct ControlPoint {
    pub name: String,
    /// Site coordinates: x east, y north, z up [m].
    pub site_m: DVec3,
    /// Pixel coordinates from the top-left corner of the (oriented) photo, x right, y down.
    pub pixel: DVec2,
}

/// What is known of the focal length before the fit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum FocalLength {
    /// Nothing: the DLT must find it.
    Unknown,
    /// Known (the lens was measured, or the user says so): held fixed; the pose alone is
    /// solved, from four or more points, coplanar or not.
    Known(f64),
    /// A starting value only (EXIF): used, held fixed, when the DLT cannot run (coplanar
    /// points or fewer than six); otherwise the DLT's focal length is preferred.
    Guess(f64),
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CalibrationOptions {
    pub focal: FocalLength,
    /// Fit the principal point too (otherwise it stays at the image centre).
    pub refine_principal_point: bool,
    /// Fit k1 when the points leave at least four equations to spare.
    pub refine_k1: bool,
    /// A point is flagged when its leave-one-out error exceeds this [px] (and 5 σ̂).
    pub outlier_threshold_px: f64,
}

impl Default for CalibrationOptions {
    fn default() -> Self {
        CalibrationOptions {
            focal: FocalLength::Unknown,
            refine_principal_point: false,
            refine_k1: true,
            outlier_threshold_px: 3.0,
        }
    }
}

/// How the first camera was found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Method {
    /// The normalised DLT; its focal length before refinement [px].
    Dlt { initial_focal_px: f64 },
    /// The pose alone, for a focal length held fixed [px].
    Pose { focal_px: f64 },
}

/// A point left out of the fit as mis-clicked.
#[derive(Clone, Debug, PartialEq)]
pub struct Flagged {
    pub index: usize,
    /// Its distance from where the camera fitted without it puts it [px].
    pub leave_one_out_px: f64,
}

/// The calibrated camera and the report on it.
#[derive(Clone, Debug, PartialEq)]
pub struct Calibration {
    pub parameters: CameraParameters,
    pub method: Method,
    /// Per control point, in input order: the distance between its click and its projection
    /// [px], flagged points included (measured against the final camera).
    pub residuals_px: Vec<f64>,
    /// Over the points kept.
    pub rms_px: f64,
    pub max_px: f64,
    pub flagged: Vec<Flagged>,
    /// One-σ uncertainties from the fit's covariance, where there were equations to spare.
    pub position_sigma_m: Option<DVec3>,
    pub focal_sigma_px: Option<f64>,
    pub k1_sigma: Option<f64>,
    /// Which parameters the refinement was free to move.
    pub refined_focal: bool,
    pub refined_principal_point: bool,
    pub refined_k1: bool,
    /// What the solver decided and why (held parameters, the focal source).
    pub notes: Vec<String>,
}

#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CalibrationError {
    #[error("{given} control points are too few: {why}")]
    TooFewPoints { given: usize, why: &'static str },
    #[error("control point {name}: {what} is not a finite number")]
    NonFinite { name: String, what: &'static str },
    #[error(
        "the control points all lie on one line (width/length = {width_ratio:.1e}): a line leaves the rotation about it undetermined; add points off the line"
    )]
    Collinear { width_ratio: f64 },
    #[error(
        "the control points all lie on one plane (thickness/extent = {thickness_ratio:.1e}): the DLT needs points off the plane to find the focal length; give the focal length (--focal-mm with --sensor-width-mm, or a photo with EXIF) to solve the pose alone, or add points off the plane"
    )]
    CoplanarNeedsFocal { thickness_ratio: f64 },
    #[error("{name} = {value} must be a positive finite number")]
    BadValue { name: &'static str, value: f64 },
    #[error("the image size {0}×{1} must lie in 1..=16384 per side")]
    ImageSize(u32, u32),
    #[error("no camera fits the control points: {0}")]
    NoSolution(String),
}

/// Calibrates the camera of a `width` × `height` photo from its control points.
pub fn calibrate(
    points: &[ControlPoint],
    width: u32,
    height: u32,
    options: &CalibrationOptions,
) -> Result<Calibration, CalibrationError> {
    if width == 0 || height == 0 || width > MAX_IMAGE_SIDE || height > MAX_IMAGE_SIDE {
        return Err(CalibrationError::ImageSize(width, height));
    }
    for p in points {
        if !p.site_m.is_finite() {
            return Err(CalibrationError::NonFinite {
                name: p.name.clone(),
                what: "the site position",
            });
        }
        if !p.pixel.is_finite() {
            return Err(CalibrationError::NonFinite {
                name: p.name.clone(),
                what: "the pixel position",
            });
        }
    }
    if !(options.outlier_threshold_px > 0.0 && options.outlier_threshold_px.is_finite()) {
        return Err(CalibrationError::BadValue {
            name: "the outlier threshold [px]",
            value: options.outlier_threshold_px,
        });
    }
    let n = points.len();
    if n < 4 {
        return Err(CalibrationError::TooFewPoints {
            given: n,
            why: "the pose needs at least 4 (with a known focal length), the DLT at least 6",
        });
    }
    let centroid = points.iter().map(|p| p.site_m).sum::<DVec3>() / n as f64;
    let site: Vec<DVec3> = points.iter().map(|p| p.site_m - centroid).collect();
    let pixels: Vec<DVec2> = points.iter().map(|p| p.pixel).collect();
    let scale_m = (site.iter().map(|p| p.length_squared()).sum::<f64>() / n as f64).sqrt();
    let layout = layout::layout(&site);
    if let Layout::Collinear { width_ratio } = layout {
        return Err(CalibrationError::Collinear { width_ratio });
    }
    let centre = DVec2::new(width as f64, height as f64) * 0.5;
    let can_dlt = n >= 6 && matches!(layout, Layout::Spread { .. });
    let mut notes = Vec::new();
    let fixed_focal = match options.focal {
        FocalLength::Known(f) => Some(f),
        FocalLength::Guess(f) if !can_dlt => {
            notes.push(format!(
                "the focal length {f:.1} px is the photo's EXIF value, held fixed: {}",
                if n < 6 {
                    "fewer than 6 points cannot give the DLT"
                } else {
                    "coplanar points cannot give the DLT"
                }
            ));
            Some(f)
        }
        _ => None,
    };
    if let Some(f) = fixed_focal
        && !(f.is_finite() && f > 0.0)
    {
        return Err(CalibrationError::BadValue {
            name: "the focal length [px]",
            value: f,
        });
    }
    let (start, method) = match fixed_focal {
        Some(f) => {
            let e =
                pose::pose_from_known_intrinsics(&site, &pixels, f, centre).ok_or_else(|| {
                    CalibrationError::NoSolution(
                        "no pose puts every point in front of the camera".to_owned(),
                    )
                })?;
            (e, Method::Pose { focal_px: f })
        }
        None => {
            if let Layout::Coplanar { thickness_ratio } = layout {
                return Err(CalibrationError::CoplanarNeedsFocal { thickness_ratio });
            }
            if n < 6 {
                return Err(CalibrationError::TooFewPoints {
                    given: n,
                    why: "the DLT needs at least 6; with a known focal length (--focal-mm, or EXIF) 4 suffice",
                });
            }
            let p = dlt::dlt(&site, &pixels).ok_or_else(|| {
                CalibrationError::NoSolution("the DLT's equations have no unique solution".into())
            })?;
            let d = rq::decompose(&p).ok_or_else(|| {
                CalibrationError::NoSolution("the DLT's matrix is singular".into())
            })?;
            let focal_px = 0.5 * (d.focal_x_px + d.focal_y_px);
            let e = Estimate {
                camera_from_site: d.camera_from_site,
                position: d.centre,
                focal_px,
                principal_point_px: if options.refine_principal_point {
                    d.principal_point_px
                } else {
                    centre
                },
                k1: 0.0,
            };
            if site.iter().filter(|p| e.depth(**p) <= 0.0).count() > n / 2 {
                return Err(CalibrationError::NoSolution(
                    "the DLT puts the points behind the camera (are u and v swapped, or measured from the bottom?)".into(),
                ));
            }
            (
                e,
                Method::Dlt {
                    initial_focal_px: focal_px,
                },
            )
        }
    };
    let mut free = Free {
        focal: fixed_focal.is_none(),
        principal_point: options.refine_principal_point,
        k1: false,
    };
    if options.refine_principal_point && !matches!(layout, Layout::Spread { .. }) {
        free.principal_point = false;
        notes.push("the principal point is held at the image centre: coplanar points with a fixed focal length cannot separate it from the pose".into());
    }
    if options.refine_k1 {
        let with_k1 = Free { k1: true, ..free };
        if 2 * n >= with_k1.count() + 4 {
            free = with_k1;
        } else {
            notes.push(format!(
                "k1 is held at 0: {n} points give {} equations for {} parameters, fewer than 4 to spare",
                2 * n,
                with_k1.count()
            ));
        }
    }
    let full = refine(&start, &site, &pixels, free, scale_m);
    let min_points = if fixed_focal.is_some() { 4 } else { 6 };
    let screened = screen::screen(
        full,
        &site,
        &pixels,
        free,
        scale_m,
        options.outlier_threshold_px,
        min_points,
    );
    let Refined {
        estimate,
        position_sigma_m,
        focal_sigma_px,
        k1_sigma,
    } = screened.refined;
    let residuals_px: Vec<f64> = site
        .iter()
        .zip(&pixels)
        .map(|(s, x)| {
            estimate
                .project(*s)
                .map_or(f64::INFINITY, |q| (q - *x).length())
        })
        .collect();
    let kept: Vec<f64> = residuals_px
        .iter()
        .enumerate()
        .filter(|(i, _)| !screened.flags.iter().any(|f| f.index == *i))
        .map(|(_, r)| *r)
        .collect();
    let rms_px = (kept.iter().map(|r| r * r).sum::<f64>() / kept.len() as f64).sqrt();
    let max_px = kept.iter().copied().fold(0.0, f64::max);
    if !rms_px.is_finite() {
        return Err(CalibrationError::NoSolution(
            "the fitted camera has points behind it".into(),
        ));
    }
    let parameters = CameraParameters {
        position_m: estimate.position + centroid,
        camera_from_site: estimate.camera_from_site,
        focal_px: estimate.focal_px,
        principal_point_px: estimate.principal_point_px,
        lens: RadialK1 { k1: estimate.k1 },
        width,
        height,
    };
    PinholeCamera::from_parameters(&parameters)
        .map_err(|e| CalibrationError::NoSolution(format!("the fitted camera is unusable: {e}")))?;
    Ok(Calibration {
        parameters,
        method,
        residuals_px,
        rms_px,
        max_px,
        flagged: screened
            .flags
            .into_iter()
            .map(|f| Flagged {
                index: f.index,
                leave_one_out_px: f.leave_one_out_px,
            })
            .collect(),
        position_sigma_m,
        focal_sigma_px,
        k1_sigma,
        refined_focal: free.focal,
        refined_principal_point: free.principal_point,
        refined_k1: free.k1,
        notes,
    })
}
