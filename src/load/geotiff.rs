//! Single-band GeoTIFF grids (a gridded depth or terrain model) through the pure-Rust `tiff`
//! crate: the values, where each cell's centre lies, and which cells hold no data.
//!
//! Georeferencing, from the GeoTIFF 1.1 standard (OGC 19-008r4):
//! - ModelPixelScaleTag (33550) `(Sx, Sy, Sz)` with ModelTiepointTag (33922)
//!   `(I, J, K, X, Y, Z)`: raster point (I, J) lies at model point (X, Y), and
//!   `X(i) = X + (i − I)·Sx`, `Y(j) = Y − (j − J)·Sy` (Sy is positive for a north-up grid).
//!   Only one tiepoint is accepted; several are ground control points, which need warping.
//! - or ModelTransformationTag (34264), a 4 × 4 row-major matrix: accepted only without
//!   rotation or shear (terms b and e zero); otherwise refused, since the depth grids of this
//!   program are north-up.
//! - GTRasterTypeGeoKey (1025, in the GeoKeyDirectoryTag 34735) says what a raster
//!   coordinate means. PixelIsArea (1, the default when absent): raster point (0, 0) is the
//!   outer corner of pixel (0, 0), whose centre is raster point (½, ½). PixelIsPoint (2):
//!   raster point (0, 0) is the centre of pixel (0, 0).
//! - GDAL_NODATA (42113), ASCII: cells equal to it (compared in the file's sample type) hold
//!   no data. They, and any non-finite cell, become NaN here and are dropped from a
//!   [`SoundingSet`].
//!
//! The CRS keys are not read: coordinates are taken as site-frame metres as written.
//! A `.tfw` world file beside a TIFF without georeferencing tags is not read either.
//!
//! The `tiff` crate is fed the whole file from memory under its default limits (a decoded
//! image of at most 256 MiB, i.e. 64 Mi float32 cells), and fenced with `catch_unwind`.
//! Before any cell is decoded, the cells the header declares are charged to the run's
//! [`MemoryBudget`] (the decoded samples while converting, 8 bytes per cell kept), and a
//! grid read as soundings is first checked against what its triangulation will take
//! (`bathymetry::BYTES_PER_POINT` per cell): a 262 KB deflate file of 8192² cells is
//! refused with the cell count, not triangulated until the allocator gives up.
//!
//! The `tiff` crate prints a `dbg!` line to stderr when an ASCII tag is longer than its
//! decoding limit; the one ASCII tag read here (GDAL_NODATA) has its length checked first,
//! so that line cannot appear.

use super::paths::{self, Input, limits};
use super::{SurveyLoadError, panic_message};
use crate::bathymetry::survey::{Sounding, SoundingSet};
use crate::budget::MemoryBudget;
use crate::messages::short;
use glam::DVec2;
use std::io::Cursor;
use std::path::Path;
use tiff::ColorType;
use tiff::decoder::{Decoder, DecodingResult};
use tiff::tags::Tag;

/// What a raster coordinate of the grid means (GTRasterTypeGeoKey).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RasterType {
    /// A pixel is an area; raster point (0, 0) is the outer corner of the first pixel.
    PixelIsArea,
    /// A pixel is a point sample; raster point (0, 0) is the centre of the first pixel.
    PixelIsPoint,
}

/// A single-band georeferenced grid as read from a GeoTIFF.
#[derive(Clone, Debug, PartialEq)]
pub struct GeoTiffGrid {
    pub width: usize,
    pub height: usize,
    /// Row-major values, row 0 first (the top of the image, north in a north-up grid),
    /// converted to f64. No-data cells are NaN.
    pub values: Vec<f64>,
    /// Site-frame plan position of the centre of pixel (column 0, row 0) [m].
    pub first_centre: DVec2,
    /// Plan offset from one column to the next (`x`) and one row to the next (`y`) [m];
    /// `y` is negative for a north-up grid.
    pub step: DVec2,
    pub raster_type: RasterType,
    /// The GDAL_NODATA value, if the file has one.
    pub nodata: Option<f64>,
}

impl GeoTiffGrid {
    /// The plan position of the centre of cell (column, row).
    pub fn cell_centre(&self, column: usize, row: usize) -> DVec2 {
        self.first_centre + DVec2::new(column as f64 * self.step.x, row as f64 * self.step.y)
    }
}

/// What a grid is read for: its cells become soundings (and a triangulation) or not.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum GridUse {
    Grid,
    Soundings,
}

/// Reads the GeoTIFF at `path` as a single-band grid with its georeferencing, charging
/// its cells to `budget` before decoding them.
pub fn load_geotiff_grid(
    path: &Path,
    budget: &MemoryBudget,
) -> Result<GeoTiffGrid, SurveyLoadError> {
    load_grid(path, budget, GridUse::Grid)
}

fn load_grid(
    path: &Path,
    budget: &MemoryBudget,
    usage: GridUse,
) -> Result<GeoTiffGrid, SurveyLoadError> {
    let bytes = paths::read_input(path, &Input::named("the grid", limits::SURVEY), budget)?;
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        decode_grid(path, bytes, budget, usage)
    }))
    .unwrap_or_else(|payload| {
        Err(SurveyLoadError::Internal {
            path: path.to_owned(),
            message: panic_message(payload.as_ref()),
        })
    })
}

/// The grid's valid cells as soundings at the cell centres, in row-major order; record =
/// row × width + column + 1.
pub(crate) fn load_geotiff_soundings(
    path: &Path,
    budget: &MemoryBudget,
) -> Result<SoundingSet, SurveyLoadError> {
    let grid = load_grid(path, budget, GridUse::Soundings)?;
    budget
        .charge(
            || format!("the soundings of {} grid cells", grid.values.len()),
            (grid.values.len() * std::mem::size_of::<Sounding>()) as u64,
        )
        .map_err(|source| SurveyLoadError::Budget {
            path: path.to_owned(),
            error: source,
        })?;
    let mut set = SoundingSet {
        source: path.to_owned(),
        points: Vec::with_capacity(grid.values.len()),
        records_read: grid.values.len(),
        non_finite_dropped: 0,
        first_non_finite: Vec::new(),
        grid_width: Some(grid.width),
    };
    for (index, &value) in grid.values.iter().enumerate() {
        let record = index + 1;
        if value.is_finite() {
            set.points.push(Sounding {
                position: grid.cell_centre(index % grid.width, index / grid.width),
                value,
                record,
            });
        } else {
            set.non_finite_dropped += 1;
            if set.first_non_finite.len() < super::soundings::FIRST_NON_FINITE_KEPT {
                set.first_non_finite.push(record);
            }
        }
    }
    Ok(set)
}

fn decode_grid(
    path: &Path,
    bytes: Vec<u8>,
    budget: &MemoryBudget,
    usage: GridUse,
) -> Result<GeoTiffGrid, SurveyLoadError> {
    let grid_error = |problem: String| SurveyLoadError::Grid {
        path: path.to_owned(),
        problem,
    };
    let tiff_error = |what: &str, e: tiff::TiffError| {
        grid_error(match e {
            tiff::TiffError::LimitsExceeded => format!(
                "{what}: the grid exceeds the TIFF decoder's limit of 256 MiB of decoded \
                 samples; crop or resample it"
            ),
            // The crate says "12 samples per pixel" for 12 *bits* per sample.
            tiff::TiffError::UnsupportedError(
                tiff::TiffUnsupportedError::UnsupportedSampleDepth(bits),
            ) => format!("{what}: {}", unsupported_bits(bits)),
            tiff::TiffError::UnsupportedError(e) => format!("{what}: {e}"),
            e => format!("{what}: {e} (is the file a complete TIFF?)"),
        })
    };
    let mut decoder =
        Decoder::new(Cursor::new(bytes)).map_err(|e| tiff_error("not a readable TIFF", e))?;
    let (width, height) = decoder
        .dimensions()
        .map_err(|e| tiff_error("cannot read the image size", e))?;
    let (width, height) = (width as usize, height as usize);
    if width == 0 || height == 0 {
        return Err(grid_error(format!(
            "the image is {width} × {height} pixels"
        )));
    }

    let bands = decoder
        .find_tag_unsigned::<u32>(Tag::SamplesPerPixel)
        .map_err(|e| tiff_error("cannot read SamplesPerPixel", e))?
        .unwrap_or(1);
    if bands != 1 {
        return Err(grid_error(format!(
            "the image has {bands} bands (samples per pixel); only a single-band grid of \
             depths or elevations can be read (extract the band first, e.g. gdal_translate -b 1)"
        )));
    }
    let bits = match decoder.colortype() {
        Ok(ColorType::Gray(bits)) if matches!(bits, 8 | 16 | 32 | 64) => bits,
        Ok(ColorType::Gray(bits)) => return Err(grid_error(unsupported_bits(bits))),
        Ok(ColorType::Palette(_)) => {
            return Err(grid_error(
                "the image is a palette (colour-mapped) image, not a grid of values".to_owned(),
            ));
        }
        Ok(other) => {
            return Err(grid_error(format!(
                "the image is {other:?}, not a single-band grid of values"
            )));
        }
        Err(e) => return Err(tiff_error("unsupported pixel layout", e)),
    };

    // The cells the header declares, charged before one is decoded.
    let cells = (width as u64).saturating_mul(height as u64);
    let budget_error = |source| SurveyLoadError::Budget {
        path: path.to_owned(),
        error: source,
    };
    if usage == GridUse::Soundings {
        let per_cell = u64::from(bits / 8)
            + 8
            + std::mem::size_of::<Sounding>() as u64
            + crate::bathymetry::BYTES_PER_POINT;
        budget
            .check(
                || {
                    format!(
                        "the {width} × {height} grid ({} cells) as soundings and their \
                         triangulation",
                        super::error::group(cells)
                    )
                },
                cells.saturating_mul(per_cell),
            )
            .map_err(budget_error)?;
    }
    let describe = || {
        format!(
            "the {width} × {height} grid ({} cells)",
            super::error::group(cells)
        )
    };
    budget
        .charge(describe, cells.saturating_mul(8))
        .map_err(budget_error)?;
    let samples = budget
        .reserve(describe, cells.saturating_mul(u64::from(bits / 8)))
        .map_err(budget_error)?;

    check_nodata_length(&mut decoder).map_err(grid_error)?;
    let nodata = read_nodata(&mut decoder).map_err(grid_error)?;
    let raster_type = read_raster_type(&mut decoder).map_err(grid_error)?;
    let (raster_origin, step) = read_georeferencing(&mut decoder).map_err(grid_error)?;

    let decoded = decoder
        .read_image()
        .map_err(|e| tiff_error("cannot decode the image data", e))?;
    let values = values_as_f64(decoded, nodata).map_err(grid_error)?;
    drop(samples);
    if values.len() != width * height {
        return Err(grid_error(format!(
            "the image data holds {} values, not {width} × {height}",
            values.len()
        )));
    }

    let centre_offset = match raster_type {
        RasterType::PixelIsArea => 0.5,
        RasterType::PixelIsPoint => 0.0,
    };
    Ok(GeoTiffGrid {
        width,
        height,
        values,
        first_centre: raster_origin + centre_offset * step,
        step,
        raster_type,
        nodata,
    })
}

/// "12 bits per sample": what the `tiff` crate calls "12 samples per pixel".
fn unsupported_bits(bits: u8) -> String {
    format!(
        "the grid has {bits} bits per sample; only 8, 16, 32 and 64 bits per sample can be \
         read (convert it, e.g. gdal_translate -ot Float32)"
    )
}

/// Refuses a GDAL_NODATA tag too long to be a number before the `tiff` crate reads it:
/// past its decoding limit the crate prints a `dbg!` line to stderr.
fn check_nodata_length(decoder: &mut Decoder<Cursor<Vec<u8>>>) -> Result<(), String> {
    /// Far longer than any number's text.
    const MAX_CHARACTERS: u64 = 1024;
    let Some(ifd) = decoder.ifd_pointer() else {
        return Ok(());
    };
    let directory = decoder
        .read_directory(ifd)
        .map_err(|e| format!("cannot read the TIFF directory: {e}"))?;
    match directory.get(Tag::GdalNodata).map(|entry| entry.count()) {
        Some(count) if count > MAX_CHARACTERS => Err(format!(
            "the GDAL_NODATA tag holds {count} characters, not a number"
        )),
        _ => Ok(()),
    }
}

/// The GDAL_NODATA value: ASCII, so "nan", "-9999", "-3.4028234663852886e+38".
fn read_nodata(decoder: &mut Decoder<Cursor<Vec<u8>>>) -> Result<Option<f64>, String> {
    let Some(value) = decoder
        .find_tag(Tag::GdalNodata)
        .map_err(|e| format!("cannot read the GDAL_NODATA tag: {e}"))?
    else {
        return Ok(None);
    };
    let text = value
        .into_string()
        .map_err(|e| format!("the GDAL_NODATA tag is not text: {e}"))?;
    let trimmed = text.trim_matches(|c: char| c == '\0' || c.is_whitespace());
    trimmed.parse::<f64>().map(Some).map_err(|_| {
        format!(
            "the GDAL_NODATA tag is {}, not a number",
            crate::messages::quote(trimmed)
        )
    })
}

/// GTRasterTypeGeoKey from the GeoKeyDirectoryTag; PixelIsArea when absent.
fn read_raster_type(decoder: &mut Decoder<Cursor<Vec<u8>>>) -> Result<RasterType, String> {
    const GT_RASTER_TYPE_GEO_KEY: u16 = 1025;
    let Some(value) = decoder
        .find_tag(Tag::GeoKeyDirectoryTag)
        .map_err(|e| format!("cannot read the GeoKeyDirectoryTag: {e}"))?
    else {
        return Ok(RasterType::PixelIsArea);
    };
    let keys = value
        .into_u16_vec()
        .map_err(|e| format!("the GeoKeyDirectoryTag is not a list of shorts: {e}"))?;
    // Header: version, revision, minor revision, number of keys; then 4 shorts per key:
    // key id, location (0 = the value is the 4th short), count, value or offset.
    let count = usize::from(*keys.get(3).ok_or("the GeoKeyDirectoryTag is truncated")?);
    for index in 0..count {
        let entry = keys
            .get(4 + 4 * index..8 + 4 * index)
            .ok_or("the GeoKeyDirectoryTag is truncated")?;
        if entry[0] == GT_RASTER_TYPE_GEO_KEY {
            return match (entry[1], entry[3]) {
                (0, 1) => Ok(RasterType::PixelIsArea),
                (0, 2) => Ok(RasterType::PixelIsPoint),
                (0, other) => Err(format!(
                    "GTRasterTypeGeoKey is {other}; only 1 (PixelIsArea) and 2 (PixelIsPoint) \
                     are defined"
                )),
                (location, _) => Err(format!(
                    "GTRasterTypeGeoKey is stored in tag {location}, not inline as the \
                     standard requires"
                )),
            };
        }
    }
    Ok(RasterType::PixelIsArea)
}

/// The model position of raster point (0, 0) and the model step per column and per row.
fn read_georeferencing(decoder: &mut Decoder<Cursor<Vec<u8>>>) -> Result<(DVec2, DVec2), String> {
    let mut doubles = |tag: Tag, name: &str| -> Result<Option<Vec<f64>>, String> {
        decoder
            .find_tag(tag)
            .map_err(|e| format!("cannot read the {name}: {e}"))?
            .map(|v| {
                v.into_f64_vec()
                    .map_err(|e| format!("the {name} is not a list of numbers: {e}"))
            })
            .transpose()
    };
    let transformation = doubles(Tag::ModelTransformationTag, "ModelTransformationTag")?;
    let scale = doubles(Tag::ModelPixelScaleTag, "ModelPixelScaleTag")?;
    let tiepoints = doubles(Tag::ModelTiepointTag, "ModelTiepointTag")?;

    let (origin, step) = if let Some(m) = transformation {
        let &[a, b, _, d, e, f, _, h, ..] = m.as_slice() else {
            return Err(format!(
                "the ModelTransformationTag holds {} values, not 16",
                m.len()
            ));
        };
        if b != 0.0 || e != 0.0 {
            return Err(format!(
                "the grid is rotated or sheared (ModelTransformationTag terms b = {}, e = {}); \
                 only north-up grids can be read: resample it first (e.g. gdalwarp)",
                short(b),
                short(e)
            ));
        }
        (DVec2::new(d, h), DVec2::new(a, f))
    } else {
        match (scale, tiepoints) {
            (Some(scale), Some(tiepoints)) => {
                let &[sx, sy, ..] = scale.as_slice() else {
                    return Err(format!(
                        "the ModelPixelScaleTag holds {} value(s), not 3",
                        scale.len()
                    ));
                };
                if tiepoints.len() != 6 {
                    return Err(if tiepoints.len() > 6 && tiepoints.len() % 6 == 0 {
                        format!(
                            "the grid has {} tiepoints (ground control points); only one \
                             tiepoint with a pixel scale can be read: warp it first (gdalwarp)",
                            tiepoints.len() / 6
                        )
                    } else {
                        format!(
                            "the ModelTiepointTag holds {} values, not 6",
                            tiepoints.len()
                        )
                    });
                }
                let (i, j, x, y) = (tiepoints[0], tiepoints[1], tiepoints[3], tiepoints[4]);
                (DVec2::new(x - i * sx, y + j * sy), DVec2::new(sx, -sy))
            }
            (None, None) => {
                return Err(
                    "the TIFF has no georeferencing (neither ModelPixelScaleTag with \
                     ModelTiepointTag nor ModelTransformationTag); save it as a GeoTIFF"
                        .to_owned(),
                );
            }
            (None, Some(_)) => {
                return Err(
                    "the TIFF has a ModelTiepointTag but no ModelPixelScaleTag; only \
                            a scaled grid with one tiepoint can be read"
                        .to_owned(),
                );
            }
            (Some(_), None) => {
                return Err("the TIFF has a ModelPixelScaleTag but no ModelTiepointTag".to_owned());
            }
        }
    };
    if !(origin.is_finite() && step.is_finite()) || step.x == 0.0 || step.y == 0.0 {
        return Err(format!(
            "the georeferencing is degenerate: origin ({}, {}), pixel step ({}, {})",
            short(origin.x),
            short(origin.y),
            short(step.x),
            short(step.y)
        ));
    }
    Ok((origin, step))
}

/// The decoded samples as f64, no-data (compared in the sample type) as NaN.
fn values_as_f64(decoded: DecodingResult, nodata: Option<f64>) -> Result<Vec<f64>, String> {
    fn convert<T: Copy>(
        samples: Vec<T>,
        to_f64: impl Fn(T) -> f64,
        nodata: Option<f64>,
    ) -> Vec<f64> {
        samples
            .into_iter()
            .map(|s| {
                let v = to_f64(s);
                if Some(v) == nodata { f64::NAN } else { v }
            })
            .collect()
    }
    Ok(match decoded {
        // Float32: compare with the no-data value rounded to float32, as GDAL does, so that
        // "-3.4028234663852886e+38" matches -f32::MAX.
        DecodingResult::F32(v) => {
            let nodata = nodata.map(|n| f64::from(n as f32));
            convert(v, f64::from, nodata)
        }
        DecodingResult::F64(v) => convert(v, |s| s, nodata),
        DecodingResult::U8(v) => convert(v, f64::from, nodata),
        DecodingResult::U16(v) => convert(v, f64::from, nodata),
        DecodingResult::U32(v) => convert(v, f64::from, nodata),
        DecodingResult::I8(v) => convert(v, f64::from, nodata),
        DecodingResult::I16(v) => convert(v, f64::from, nodata),
        DecodingResult::I32(v) => convert(v, f64::from, nodata),
        DecodingResult::U64(v) => convert(v, |s| s as f64, nodata),
        DecodingResult::I64(v) => convert(v, |s| s as f64, nodata),
        DecodingResult::F16(_) => {
            return Err(
                "the grid holds 16-bit floats, which are not supported; convert it to \
                 float32 (gdal_translate -ot Float32)"
                    .to_owned(),
            );
        }
    })
}
