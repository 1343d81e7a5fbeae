//! Bathymetry input: soundings (XYZ/CSV text, GeoTIFF grids), shorelines (CSV rings,
//! GeoJSON) and the depth GeoTIFF writer. Every fixture is written here, to known answers;
//! the GeoTIFFs are made with the `tiff` crate's encoder, tags set by hand. Bad input of
//! every kind must give an error that names the file (and the line, field or feature), and
//! never a panic.

use aquatint::bathymetry::survey::DepthGrid;
use aquatint::budget::MemoryBudget;
use aquatint::load::paths::InputError;
use aquatint::load::{
    GeoTiffGrid, RasterType, SurveyLoadError, load_geotiff_grid, load_shoreline, load_soundings,
};
use aquatint::output::geotiff::{world_file_path, write_depth_geotiff};
use glam::DVec2;
use std::fs;
use std::path::{Path, PathBuf};
use tiff::encoder::colortype::{self, ColorType};
use tiff::encoder::{TiffEncoder, TiffValue};
use tiff::tags::Tag;

/// A fresh, empty directory for one test.
fn scratch_dir(test: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("bathymetry_input")
        .join(format!("{test}-{}", std::process::id()));
    let _ = fs::remove_dir_all(&dir);
    fs::create_dir_all(&dir).expect("create scratch dir");
    dir
}

fn write(dir: &Path, name: &str, contents: impl AsRef<[u8]>) -> PathBuf {
    let path = dir.join(name);
    fs::write(&path, contents).expect("write test file");
    path
}

/// The error's message names the file and did not come from the panic guard.
fn checked_message(path: &Path, err: &SurveyLoadError) -> String {
    let text = err.to_string();
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
    assert!(
        text.starts_with(&path.display().to_string()) && text.contains(name),
        "error does not start with the path {}: {text}",
        path.display()
    );
    assert!(
        !matches!(err, SurveyLoadError::Internal { .. }),
        "a dependency panicked: {text}"
    );
    text
}

fn soundings_err(path: &Path) -> (SurveyLoadError, String) {
    match load_soundings(path, &MemoryBudget::for_machine()) {
        Ok(set) => panic!("{} should not load, gave {set:?}", path.display()),
        Err(e) => {
            let text = checked_message(path, &e);
            (e, text)
        }
    }
}

fn shoreline_err(path: &Path) -> (SurveyLoadError, String) {
    match load_shoreline(path, &MemoryBudget::for_machine()) {
        Ok(s) => panic!("{} should not load, gave {s:?}", path.display()),
        Err(e) => {
            let text = checked_message(path, &e);
            (e, text)
        }
    }
}

// ---------------------------------------------------------------------------------------
// Soundings as text
// ---------------------------------------------------------------------------------------

#[test]
fn xyz_with_comments_blank_lines_and_mixed_whitespace() {
    let dir = scratch_dir("xyz_plain");
    let path = write(
        &dir,
        "survey.XYZ",
        "# survey of the bay\n\
         % exported by a MATLAB script\n\
         // and a C-style note\n\
         \n\
         500000.5 6100000.25\t4.5\n\
         \t500001.0  \t 6100001.0 5.0   \n\
         \n\
         500002 6100002 -1.5e0\n",
    );
    let set = load_soundings(&path, &MemoryBudget::for_machine()).expect("loads");
    assert_eq!(set.source, path);
    assert_eq!(set.grid_width, None);
    assert_eq!(set.records_read, 3);
    assert_eq!(set.non_finite_dropped, 0);
    let records: Vec<usize> = set.points.iter().map(|p| p.record).collect();
    assert_eq!(records, [5, 6, 8], "records are 1-based file lines");
    assert_eq!(set.points[0].position, DVec2::new(500000.5, 6100000.25));
    assert_eq!(set.points[0].value, 4.5);
    assert_eq!(set.points[2].value, -1.5);
    assert_eq!(set.describe_record(8), "line 8");
}

#[test]
fn csv_header_finds_columns_by_name_in_any_order_and_ignores_extras() {
    let dir = scratch_dir("csv_header");
    let path = write(
        &dir,
        "s.csv",
        "\"id\", \"Depth (m)\", \"Northing\", \"Easting\", \"quality\"\n\
         1, 3.5, 20.0, 10.0, good\n\
         2, 4.5, 21.0, 11.0, good\n\
         3, 5.5, 22.0, 12.0, poor\n",
    );
    let set = load_soundings(&path, &MemoryBudget::for_machine()).expect("loads");
    assert_eq!(set.points.len(), 3);
    assert_eq!(set.points[1].position, DVec2::new(11.0, 21.0));
    assert_eq!(set.points[1].value, 4.5);
    assert_eq!(set.points[1].record, 3);

    // Short names and a header of unknown names (then the first three columns).
    let path = write(&dir, "short.csv", "E,N,Z\n1,2,3\n4,5,6\n7,8,9\n");
    let set = load_soundings(&path, &MemoryBudget::for_machine()).expect("loads");
    assert_eq!(set.points[2].position, DVec2::new(7.0, 8.0));
    let path = write(&dir, "unknown.txt", "a b c\n1 2 3\n4 5 6\n7 8 9\n");
    let set = load_soundings(&path, &MemoryBudget::for_machine()).expect("loads");
    assert_eq!(set.points[0].value, 3.0);
}

#[test]
fn semicolon_and_tab_delimiters_are_detected() {
    let dir = scratch_dir("delimiters");
    let path = write(&dir, "semi.csv", "x;y;z\n1.5;2;3\n4;5;6\n7;8;9,25\n");
    let set = load_soundings(&path, &MemoryBudget::for_machine()).expect("loads");
    assert_eq!(set.points[0].position.x, 1.5);
    assert_eq!(set.points[2].value, 9.25, "decimal comma read");
    let path = write(
        &dir,
        "tab.txt",
        "lon\tlat\televation\n1\t2\t3\n4\t5\t6\n7\t8\t9\n",
    );
    let set = load_soundings(&path, &MemoryBudget::for_machine()).expect("loads");
    assert_eq!(set.points[1].position, DVec2::new(4.0, 5.0));
    assert_eq!(set.points[1].value, 6.0);
}

#[test]
fn bom_and_crlf_are_accepted() {
    let dir = scratch_dir("bom_crlf");
    let path = write(
        &dir,
        "win.csv",
        "\u{feff}x,y,depth\r\n1,2,3\r\n4,5,6\r\n\r\n7,8,9\r\n",
    );
    let set = load_soundings(&path, &MemoryBudget::for_machine()).expect("loads");
    assert_eq!(set.points.len(), 3);
    assert_eq!(set.points[2].record, 5);
    assert_eq!(set.points[2].value, 9.0);
}

#[test]
fn non_finite_values_are_dropped_and_counted_with_their_lines() {
    let dir = scratch_dir("non_finite");
    let path = write(
        &dir,
        "nan.xyz",
        "0 0 1\nnan 1 2\n1 0 NaN\n0 1 3\n1 1 inf\n2 2 -Infinity\n3 1 4\n",
    );
    let set = load_soundings(&path, &MemoryBudget::for_machine()).expect("loads");
    assert_eq!(set.records_read, 7);
    assert_eq!(set.non_finite_dropped, 4);
    assert_eq!(set.first_non_finite, [2, 3, 5, 6]);
    assert_eq!(set.points.len(), 3);
    assert!(set.points.iter().all(|p| p.value.is_finite()));
}

#[test]
fn empty_comment_only_and_header_only_files_say_what_they_hold() {
    let dir = scratch_dir("empty");
    let (e, text) = soundings_err(&write(&dir, "empty.xyz", ""));
    assert!(
        matches!(e, SurveyLoadError::NoData { .. }) && text.contains("empty"),
        "{text}"
    );
    let (e, text) = soundings_err(&write(&dir, "blank.xyz", "\n \n\t\r\n"));
    assert!(
        matches!(e, SurveyLoadError::NoData { .. }) && text.contains("empty"),
        "{text}"
    );
    let (e, text) = soundings_err(&write(&dir, "comments.xyz", "# a\n\n% b\n"));
    assert!(
        matches!(e, SurveyLoadError::NoData { .. }) && text.contains("only comments"),
        "{text}"
    );
    let (e, text) = soundings_err(&write(&dir, "header.csv", "# c\nx,y,z\n\n"));
    assert!(
        matches!(e, SurveyLoadError::NoData { .. }) && text.contains("line 2 is a header"),
        "{text}"
    );
}

#[test]
fn fewer_than_three_finite_points_is_an_error_with_the_counts() {
    let dir = scratch_dir("few");
    let (e, text) = soundings_err(&write(&dir, "two.xyz", "0 0 1\n1 0 2\n"));
    assert!(
        matches!(
            e,
            SurveyLoadError::TooFewPoints {
                finite: 2,
                read: 2,
                dropped: 0,
                ..
            }
        ),
        "{text}"
    );
    // Three records, but one is NaN.
    let (e, text) = soundings_err(&write(&dir, "nan.xyz", "0 0 1\n1 0 2\n0 1 nan\n"));
    assert!(
        matches!(
            e,
            SurveyLoadError::TooFewPoints {
                finite: 2,
                read: 3,
                dropped: 1,
                ..
            }
        ),
        "{text}"
    );
    assert!(text.contains("at least 3"), "{text}");
}

#[test]
fn a_short_or_long_row_names_its_line_and_the_counts() {
    let dir = scratch_dir("short_row");
    let (e, text) = soundings_err(&write(&dir, "short.xyz", "0 0 1\n1 0 2\n# c\n1 1\n0 1 3\n"));
    assert!(matches!(e, SurveyLoadError::Line { line: 4, .. }), "{text}");
    assert!(
        text.contains("line 4: 2 field(s)") && text.contains("line 1 has 3"),
        "{text}"
    );
    let (e, text) = soundings_err(&write(&dir, "long.csv", "x,y,z\n0,0,1\n1,0,2,7\n0,1,3\n"));
    assert!(matches!(e, SurveyLoadError::Line { line: 3, .. }), "{text}");
    // Only two columns in the whole file, no header.
    let (e, text) = soundings_err(&write(&dir, "two_columns.xyz", "0 0\n1 0\n0 1\n"));
    assert!(matches!(e, SurveyLoadError::Line { line: 1, .. }), "{text}");
    assert!(text.contains("x, y and a value"), "{text}");
}

#[test]
fn a_non_number_names_line_field_and_text() {
    let dir = scratch_dir("non_number");
    let (e, text) = soundings_err(&write(&dir, "typo.csv", "x,y,z\n0,0,1\n1,0x,2\n0,1,3\n"));
    assert!(matches!(e, SurveyLoadError::Line { line: 3, .. }), "{text}");
    assert!(
        text.contains("field 2 (y)") && text.contains("\"0x\""),
        "{text}"
    );
    // A typo in the very first line is reported, not taken for a header.
    let (e, text) = soundings_err(&write(&dir, "first.xyz", "0 0 1.2.3\n1 0 2\n0 1 3\n"));
    assert!(matches!(e, SurveyLoadError::Line { line: 1, .. }), "{text}");
    assert!(text.contains("field 3 (value)"), "{text}");
    let (_, text) = soundings_err(&write(&dir, "hole.csv", "0,0,1\n1,,2\n0,1,3\n"));
    assert!(text.contains("line 2: field 2 (y) is empty"), "{text}");
}

#[test]
fn a_header_missing_one_column_is_an_error_on_its_line() {
    let dir = scratch_dir("partial_header");
    let (e, text) = soundings_err(&write(
        &dir,
        "partial.csv",
        "# c\neasting,northing,quality\n1,2,3\n4,5,6\n7,8,9\n",
    ));
    assert!(matches!(e, SurveyLoadError::Line { line: 2, .. }), "{text}");
    assert!(
        text.contains("no value column") && text.contains("depth"),
        "{text}"
    );
}

#[test]
fn unknown_extension_missing_file_and_bad_utf8() {
    let dir = scratch_dir("misc");
    let (e, text) = soundings_err(&dir.join("survey.las"));
    assert!(
        matches!(e, SurveyLoadError::UnsupportedFormat { .. }),
        "{text}"
    );
    assert!(text.contains(".xyz") && text.contains(".tif"), "{text}");
    let (e, text) = soundings_err(&dir.join("missing.xyz"));
    assert!(
        matches!(e, SurveyLoadError::Input(InputError::NotFound { .. })),
        "{text}"
    );
    let (e, text) = soundings_err(&write(&dir, "latin1.xyz", b"0 0 1\n1 0 2\n0 1 3 \xe9\n"));
    assert!(matches!(e, SurveyLoadError::Line { line: 3, .. }), "{text}");
}

#[test]
fn a_large_file_keeps_file_order_and_line_numbers_across_chunks() {
    let dir = scratch_dir("large");
    // Several parallel chunks' worth, with comments and NaNs sprinkled in.
    let mut text = String::from("x y z\n");
    let mut expected = Vec::new();
    let mut line = 1;
    for i in 0..120_000 {
        line += 1;
        if i % 1000 == 7 {
            text.push_str("# a comment\n");
            line += 1;
        }
        if i % 5000 == 11 {
            text.push_str(&format!("{i} 0 nan\n"));
            continue;
        }
        text.push_str(&format!("{i}.25 {} {}\n", i * 2, i % 17));
        expected.push((line, i));
    }
    let path = write(&dir, "large.xyz", &text);
    let set = load_soundings(&path, &MemoryBudget::for_machine()).expect("loads");
    assert_eq!(set.points.len(), expected.len());
    assert_eq!(set.non_finite_dropped, 120_000 - expected.len());
    for (point, &(line, i)) in set.points.iter().zip(&expected) {
        assert_eq!(point.record, line);
        assert_eq!(point.position, DVec2::new(i as f64 + 0.25, (i * 2) as f64));
    }
}

// ---------------------------------------------------------------------------------------
// GeoTIFF grids
// ---------------------------------------------------------------------------------------

/// Georeferencing tags to write into a test GeoTIFF.
#[derive(Default)]
struct GeoTags {
    scale: Option<Vec<f64>>,
    tiepoints: Option<Vec<f64>>,
    transformation: Option<Vec<f64>>,
    raster_type: Option<u16>,
    nodata: Option<&'static str>,
}

impl GeoTags {
    /// North-up, tiepoint raster (0, 0) at (x, y), square cells.
    fn north_up(x: f64, y: f64, cell: f64) -> GeoTags {
        GeoTags {
            scale: Some(vec![cell, cell, 0.0]),
            tiepoints: Some(vec![0.0, 0.0, 0.0, x, y, 0.0]),
            ..GeoTags::default()
        }
    }
}

fn write_geotiff<C: ColorType>(
    path: &Path,
    width: u32,
    height: u32,
    data: &[C::Inner],
    geo: &GeoTags,
) where
    [C::Inner]: TiffValue,
{
    let mut file = fs::File::create(path).expect("create tiff");
    let mut encoder = TiffEncoder::new(&mut file).expect("encoder");
    let mut image = encoder.new_image::<C>(width, height).expect("image");
    let tags = image.encoder();
    if let Some(v) = &geo.scale {
        tags.write_tag(Tag::ModelPixelScaleTag, &v[..]).unwrap();
    }
    if let Some(v) = &geo.tiepoints {
        tags.write_tag(Tag::ModelTiepointTag, &v[..]).unwrap();
    }
    if let Some(v) = &geo.transformation {
        tags.write_tag(Tag::ModelTransformationTag, &v[..]).unwrap();
    }
    if let Some(raster_type) = geo.raster_type {
        let keys: [u16; 12] = [1, 1, 0, 2, 1024, 0, 1, 1, 1025, 0, 1, raster_type];
        tags.write_tag(Tag::GeoKeyDirectoryTag, &keys[..]).unwrap();
    }
    if let Some(nodata) = geo.nodata {
        tags.write_tag(Tag::GdalNodata, nodata).unwrap();
    }
    image.write_data(data).expect("write data");
}

/// 3 × 2 float32 grid with value 10·row + column.
fn ramp_f32() -> Vec<f32> {
    (0..2)
        .flat_map(|row| (0..3).map(move |col| (10 * row + col) as f32))
        .collect()
}

#[test]
fn pixel_is_area_centres_sit_half_a_cell_inside_the_tiepoint() {
    let dir = scratch_dir("area");
    for raster_type in [None, Some(1)] {
        let path = dir.join(format!("area-{raster_type:?}.tif"));
        let geo = GeoTags {
            raster_type,
            ..GeoTags::north_up(1000.0, 2000.0, 2.0)
        };
        write_geotiff::<colortype::Gray32Float>(&path, 3, 2, &ramp_f32(), &geo);
        let set = load_soundings(&path, &MemoryBudget::for_machine()).expect("loads");
        assert_eq!(set.grid_width, Some(3));
        assert_eq!(set.records_read, 6);
        assert_eq!(set.points.len(), 6);
        for p in &set.points {
            let index = p.record - 1;
            let (col, row) = (index % 3, index / 3);
            assert_eq!(p.value, (10 * row + col) as f64);
            let expected = DVec2::new(1001.0 + 2.0 * col as f64, 1999.0 - 2.0 * row as f64);
            assert_eq!(p.position, expected, "cell ({col}, {row})");
        }
        assert_eq!(set.describe_record(5), "row 2, column 2");
    }
}

#[test]
fn pixel_is_point_centres_sit_on_the_tiepoint() {
    let dir = scratch_dir("point");
    let path = dir.join("point.tif");
    let geo = GeoTags {
        raster_type: Some(2),
        ..GeoTags::north_up(1000.0, 2000.0, 2.0)
    };
    write_geotiff::<colortype::Gray32Float>(&path, 3, 2, &ramp_f32(), &geo);
    let grid = load_geotiff_grid(&path, &MemoryBudget::for_machine()).expect("loads");
    assert_eq!(grid.raster_type, RasterType::PixelIsPoint);
    assert_eq!(grid.cell_centre(0, 0), DVec2::new(1000.0, 2000.0));
    assert_eq!(grid.cell_centre(2, 1), DVec2::new(1004.0, 1998.0));
    assert_eq!(grid.step, DVec2::new(2.0, -2.0));
}

#[test]
fn a_tiepoint_away_from_the_first_pixel_and_an_unrotated_transformation() {
    let dir = scratch_dir("tiepoint");
    // Raster point (10, 5) at (1000, 2000): pixel (0, 0)'s corner is at (980, 2010).
    let path = dir.join("offset.tif");
    let geo = GeoTags {
        scale: Some(vec![2.0, 2.0, 0.0]),
        tiepoints: Some(vec![10.0, 5.0, 0.0, 1000.0, 2000.0, 0.0]),
        ..GeoTags::default()
    };
    write_geotiff::<colortype::Gray32Float>(&path, 3, 2, &ramp_f32(), &geo);
    let grid = load_geotiff_grid(&path, &MemoryBudget::for_machine()).expect("loads");
    assert_eq!(grid.cell_centre(0, 0), DVec2::new(981.0, 2009.0));

    // The same grid as a ModelTransformationTag without rotation (x = 2i + 980, y = −2j + 2010).
    let path = dir.join("transform.tif");
    let geo = GeoTags {
        transformation: Some(vec![
            2.0, 0.0, 0.0, 980.0, 0.0, -2.0, 0.0, 2010.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0,
        ]),
        ..GeoTags::default()
    };
    write_geotiff::<colortype::Gray32Float>(&path, 3, 2, &ramp_f32(), &geo);
    let grid = load_geotiff_grid(&path, &MemoryBudget::for_machine()).expect("loads");
    assert_eq!(grid.cell_centre(0, 0), DVec2::new(981.0, 2009.0));
    assert_eq!(grid.cell_centre(2, 1), DVec2::new(985.0, 2007.0));
}

#[test]
fn float64_and_integer_grids_are_read() {
    let dir = scratch_dir("types");
    let geo = GeoTags::north_up(0.0, 3.0, 1.0);
    let path = dir.join("f64.tif");
    write_geotiff::<colortype::Gray64Float>(&path, 2, 2, &[0.125, -1.5, 2.0, 1e-9], &geo);
    let grid = load_geotiff_grid(&path, &MemoryBudget::for_machine()).expect("f64");
    assert_eq!(grid.values, [0.125, -1.5, 2.0, 1e-9]);
    let path = dir.join("i16.tif");
    write_geotiff::<colortype::GrayI16>(&path, 2, 2, &[-32768, -1, 0, 32767], &geo);
    let grid = load_geotiff_grid(&path, &MemoryBudget::for_machine()).expect("i16");
    assert_eq!(grid.values, [-32768.0, -1.0, 0.0, 32767.0]);
    let path = dir.join("i32.tif");
    write_geotiff::<colortype::GrayI32>(&path, 2, 2, &[-70000, 1, 2, 3], &geo);
    let grid = load_geotiff_grid(&path, &MemoryBudget::for_machine()).expect("i32");
    assert_eq!(grid.values, [-70000.0, 1.0, 2.0, 3.0]);
}

#[test]
fn no_data_cells_are_dropped_and_counted_as_non_finite() {
    let dir = scratch_dir("nodata");
    let mut data = ramp_f32();
    data[1] = -9999.0;
    data[4] = f32::NAN;
    let path = dir.join("nodata.tif");
    let geo = GeoTags {
        nodata: Some("-9999"),
        ..GeoTags::north_up(0.0, 0.0, 1.0)
    };
    write_geotiff::<colortype::Gray32Float>(&path, 3, 2, &data, &geo);
    let set = load_soundings(&path, &MemoryBudget::for_machine()).expect("loads");
    assert_eq!(set.records_read, 6);
    assert_eq!(set.non_finite_dropped, 2);
    assert_eq!(set.first_non_finite, [2, 5]);
    assert_eq!(set.points.len(), 4);

    // GDAL's float32 "lowest" no-data value written as a decimal matches -f32::MAX.
    data[1] = -f32::MAX;
    let geo = GeoTags {
        nodata: Some("-3.4028234663852886e+38"),
        ..GeoTags::north_up(0.0, 0.0, 1.0)
    };
    let path = dir.join("lowest.tif");
    write_geotiff::<colortype::Gray32Float>(&path, 3, 2, &data, &geo);
    let grid = load_geotiff_grid(&path, &MemoryBudget::for_machine()).expect("loads");
    assert!(grid.values[1].is_nan() && grid.values[4].is_nan());
    assert_eq!(grid.values.iter().filter(|v| v.is_nan()).count(), 2);

    // A no-data value that float32 cannot hold exactly is compared in float32, as GDAL does.
    data[1] = -9999.1;
    let geo = GeoTags {
        nodata: Some("-9999.1"),
        ..GeoTags::north_up(0.0, 0.0, 1.0)
    };
    let path = dir.join("inexact.tif");
    write_geotiff::<colortype::Gray32Float>(&path, 3, 2, &data, &geo);
    let set = load_soundings(&path, &MemoryBudget::for_machine()).expect("loads");
    assert_eq!(set.first_non_finite, [2, 5]);

    // Integer no-data.
    let geo = GeoTags {
        nodata: Some("0"),
        ..GeoTags::north_up(0.0, 0.0, 1.0)
    };
    let path = dir.join("int.tif");
    write_geotiff::<colortype::GrayI16>(&path, 2, 2, &[0, 5, 6, 7], &geo);
    let set = load_soundings(&path, &MemoryBudget::for_machine()).expect("loads");
    assert_eq!((set.points.len(), set.non_finite_dropped), (3, 1));

    // All no-data: too few points.
    let path = dir.join("all.tif");
    write_geotiff::<colortype::GrayI16>(&path, 2, 2, &[0, 0, 0, 5], &geo);
    let (e, text) = soundings_err(&path);
    assert!(
        matches!(
            e,
            SurveyLoadError::TooFewPoints {
                finite: 1,
                read: 4,
                dropped: 3,
                ..
            }
        ),
        "{text}"
    );
}

#[test]
fn a_tiff_without_georeferencing_is_refused() {
    let dir = scratch_dir("no_geo");
    let path = dir.join("plain.tif");
    write_geotiff::<colortype::Gray32Float>(&path, 3, 2, &ramp_f32(), &GeoTags::default());
    let (e, text) = soundings_err(&path);
    assert!(matches!(e, SurveyLoadError::Grid { .. }), "{text}");
    assert!(text.contains("no georeferencing"), "{text}");
    let path = dir.join("scale_only.tif");
    let geo = GeoTags {
        scale: Some(vec![1.0, 1.0, 0.0]),
        ..GeoTags::default()
    };
    write_geotiff::<colortype::Gray32Float>(&path, 3, 2, &ramp_f32(), &geo);
    let (_, text) = soundings_err(&path);
    assert!(text.contains("no ModelTiepointTag"), "{text}");
    let path = dir.join("zero_scale.tif");
    write_geotiff::<colortype::Gray32Float>(
        &path,
        3,
        2,
        &ramp_f32(),
        &GeoTags::north_up(0.0, 0.0, 0.0),
    );
    let (_, text) = soundings_err(&path);
    assert!(text.contains("degenerate"), "{text}");
}

#[test]
fn a_rotated_transformation_and_ground_control_points_are_refused() {
    let dir = scratch_dir("rotated");
    let (s, c) = (0.3f64.sin(), 0.3f64.cos());
    let path = dir.join("rotated.tif");
    let geo = GeoTags {
        transformation: Some(vec![
            c, -s, 0.0, 100.0, s, c, 0.0, 200.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0,
        ]),
        ..GeoTags::default()
    };
    write_geotiff::<colortype::Gray32Float>(&path, 3, 2, &ramp_f32(), &geo);
    let (e, text) = soundings_err(&path);
    assert!(matches!(e, SurveyLoadError::Grid { .. }), "{text}");
    assert!(text.contains("rotated or sheared"), "{text}");

    let path = dir.join("gcps.tif");
    let geo = GeoTags {
        scale: Some(vec![1.0, 1.0, 0.0]),
        tiepoints: Some(vec![
            0.0, 0.0, 0.0, 10.0, 20.0, 0.0, 2.0, 1.0, 0.0, 12.0, 19.0, 0.0,
        ]),
        ..GeoTags::default()
    };
    write_geotiff::<colortype::Gray32Float>(&path, 3, 2, &ramp_f32(), &geo);
    let (_, text) = soundings_err(&path);
    assert!(text.contains("2 tiepoints"), "{text}");
}

#[test]
fn a_multi_band_image_is_refused() {
    let dir = scratch_dir("bands");
    let path = dir.join("rgb.tif");
    let data: Vec<f32> = (0..18).map(|i| i as f32).collect();
    write_geotiff::<colortype::RGB32Float>(&path, 3, 2, &data, &GeoTags::north_up(0.0, 0.0, 1.0));
    let (e, text) = soundings_err(&path);
    assert!(matches!(e, SurveyLoadError::Grid { .. }), "{text}");
    assert!(text.contains("3 bands"), "{text}");
}

#[test]
fn truncated_and_corrupt_tiffs_are_errors_not_panics() {
    let dir = scratch_dir("corrupt");
    let good = dir.join("good.tif");
    let data: Vec<f32> = (0..16 * 16).map(|i| i as f32).collect();
    write_geotiff::<colortype::Gray32Float>(
        &good,
        16,
        16,
        &data,
        &GeoTags::north_up(0.0, 0.0, 1.0),
    );
    let bytes = fs::read(&good).unwrap();
    assert!(load_soundings(&good, &MemoryBudget::for_machine()).is_ok());
    let path = dir.join("cut.tif");
    let mut failures = 0;
    let mut cuts = 0;
    for cut in (0..bytes.len()).step_by(13) {
        fs::write(&path, &bytes[..cut]).unwrap();
        cuts += 1;
        if let Err(e) = load_soundings(&path, &MemoryBudget::for_machine()) {
            checked_message(&path, &e);
            failures += 1;
        }
    }
    // The image data comes before the directory, so every cut loses one of them.
    assert_eq!(failures, cuts, "every truncated file is refused");

    // Flipped bytes anywhere: an error or a (garbled) grid, never a panic.
    for position in 0..bytes.len() {
        let mut bad = bytes.clone();
        bad[position] ^= 0xa5;
        fs::write(&path, &bad).unwrap();
        if let Err(e) = load_soundings(&path, &MemoryBudget::for_machine()) {
            checked_message(&path, &e);
        }
    }
    let garbage = write(
        &dir,
        "garbage.tiff",
        b"II*\0this is not really a tiff at all",
    );
    let (e, _) = soundings_err(&garbage);
    assert!(matches!(e, SurveyLoadError::Grid { .. }));
    let (e, text) = soundings_err(&write(&dir, "text.tif", "1 2 3\n"));
    assert!(matches!(e, SurveyLoadError::Grid { .. }), "{text}");
}

/// Rewrites the value of a LONG or SHORT tag of the first IFD of a little-endian TIFF.
fn patch_tag(bytes: &mut [u8], tag: u16, value: u32) {
    let ifd = u32::from_le_bytes(bytes[4..8].try_into().unwrap()) as usize;
    let count = u16::from_le_bytes(bytes[ifd..ifd + 2].try_into().unwrap()) as usize;
    for entry in (0..count).map(|i| ifd + 2 + 12 * i) {
        if u16::from_le_bytes(bytes[entry..entry + 2].try_into().unwrap()) == tag {
            let kind = u16::from_le_bytes(bytes[entry + 2..entry + 4].try_into().unwrap());
            match kind {
                3 => bytes[entry + 8..entry + 10].copy_from_slice(&(value as u16).to_le_bytes()),
                4 => bytes[entry + 8..entry + 12].copy_from_slice(&value.to_le_bytes()),
                _ => panic!("tag {tag} has type {kind}"),
            }
            return;
        }
    }
    panic!("tag {tag} not found");
}

#[test]
fn a_grid_claiming_a_huge_size_is_refused_without_allocating_it() {
    let dir = scratch_dir("huge");
    let path = dir.join("huge.tif");
    write_geotiff::<colortype::Gray32Float>(
        &path,
        3,
        2,
        &ramp_f32(),
        &GeoTags::north_up(0.0, 0.0, 1.0),
    );
    let mut bytes = fs::read(&path).unwrap();
    // 200 000 × 200 000 float32 cells would be 160 GB.
    patch_tag(&mut bytes, 256, 200_000);
    patch_tag(&mut bytes, 257, 200_000);
    // One strip for all rows, so that the strip count still matches the one strip written.
    patch_tag(&mut bytes, 278, 200_000);
    fs::write(&path, &bytes).unwrap();
    // As soundings, the cells' triangulation is over any budget: refused by the budget,
    // before decoding. As a bare grid, by the decoder's own limit.
    let (e, text) = soundings_err(&path);
    assert!(matches!(e, SurveyLoadError::Budget { .. }), "{text}");
    assert!(text.contains("40 000 000 000 cells"), "{text}");
    let e = load_geotiff_grid(&path, &MemoryBudget::new(u64::MAX)).unwrap_err();
    assert!(matches!(e, SurveyLoadError::Grid { .. }), "{e}");
    assert!(e.to_string().contains("256 MiB"), "{e}");
}

// ---------------------------------------------------------------------------------------
// The depth GeoTIFF writer
// ---------------------------------------------------------------------------------------

fn bay_grid() -> DepthGrid {
    let (width, height) = (5, 4);
    let depth_m = (0..width * height)
        .map(|i| {
            let (col, row) = (i % width, i / width);
            if col == 0 || (row == 3 && col == 4) {
                f32::NAN
            } else {
                0.5 * col as f32 + 0.125 * row as f32
            }
        })
        .collect();
    DepthGrid {
        north_west_m: DVec2::new(512_000.0, 6_170_250.0),
        cell_m: 2.5,
        width,
        height,
        depth_m,
    }
}

#[test]
fn the_depth_geotiff_reads_back_with_values_nan_and_georeferencing() {
    let dir = scratch_dir("writer");
    let path = dir.join("depth.tif");
    let grid = bay_grid();
    write_depth_geotiff(&path, &grid).expect("writes");

    let back: GeoTiffGrid =
        load_geotiff_grid(&path, &MemoryBudget::for_machine()).expect("reads back");
    assert_eq!((back.width, back.height), (grid.width, grid.height));
    assert_eq!(back.raster_type, RasterType::PixelIsArea);
    assert!(back.nodata.is_some_and(f64::is_nan));
    for row in 0..grid.height {
        for col in 0..grid.width {
            let (written, read) = (grid.at(col, row), back.values[row * grid.width + col]);
            if written.is_nan() {
                assert!(read.is_nan(), "({col}, {row})");
            } else {
                assert_eq!(read, f64::from(written), "({col}, {row})");
            }
            assert_eq!(back.cell_centre(col, row), grid.cell_centre(col, row));
        }
    }
    let set = load_soundings(&path, &MemoryBudget::for_machine()).expect("as soundings");
    let nan_count = grid.depth_m.iter().filter(|v| v.is_nan()).count();
    assert_eq!(set.non_finite_dropped, nan_count);
    assert_eq!(set.points.len(), grid.depth_m.len() - nan_count);

    // The tags themselves, read with the tiff crate.
    let mut decoder = tiff::decoder::Decoder::new(fs::File::open(&path).unwrap()).unwrap();
    assert_eq!(decoder.colortype().unwrap(), tiff::ColorType::Gray(32));
    assert_eq!(
        decoder.get_tag_u16_vec(Tag::SampleFormat).unwrap(),
        [3],
        "IEEE float"
    );
    assert_eq!(
        decoder.get_tag_f64_vec(Tag::ModelPixelScaleTag).unwrap(),
        [2.5, 2.5, 0.0]
    );
    assert_eq!(
        decoder.get_tag_f64_vec(Tag::ModelTiepointTag).unwrap(),
        [0.0, 0.0, 0.0, 512_000.0, 6_170_250.0, 0.0]
    );
    let keys = decoder.get_tag_u16_vec(Tag::GeoKeyDirectoryTag).unwrap();
    assert_eq!(&keys[..4], [1, 1, 0, 3]);
    assert!(
        keys[4..].chunks(4).any(|k| k == [1024, 0, 1, 1]),
        "projected"
    );
    assert!(
        keys[4..].chunks(4).any(|k| k == [1025, 0, 1, 1]),
        "PixelIsArea"
    );
    assert_eq!(
        decoder
            .get_tag_ascii_string(Tag::GdalNodata)
            .unwrap()
            .trim_end_matches('\0'),
        "nan"
    );
}

#[test]
fn the_world_file_holds_the_north_west_pixel_centre() {
    let dir = scratch_dir("world");
    let path = dir.join("depth.tiff");
    let grid = bay_grid();
    write_depth_geotiff(&path, &grid).expect("writes");
    let world = world_file_path(&path);
    assert_eq!(world, dir.join("depth.tfw"));
    let numbers: Vec<f64> = fs::read_to_string(&world)
        .unwrap()
        .lines()
        .map(|l| l.trim().parse().unwrap())
        .collect();
    assert_eq!(
        numbers,
        [2.5, 0.0, 0.0, -2.5, 512_000.0 + 1.25, 6_170_250.0 - 1.25]
    );
    // The world file and the GeoTIFF agree on where pixel (0, 0) is.
    let back = load_geotiff_grid(&path, &MemoryBudget::for_machine()).unwrap();
    assert_eq!(back.cell_centre(0, 0), DVec2::new(numbers[4], numbers[5]));
}

#[test]
fn the_writer_is_deterministic_and_leaves_no_temporary_files() {
    let dir = scratch_dir("writer_bytes");
    let (a, b) = (dir.join("a.tif"), dir.join("b.tif"));
    write_depth_geotiff(&a, &bay_grid()).unwrap();
    write_depth_geotiff(&b, &bay_grid()).unwrap();
    assert_eq!(fs::read(&a).unwrap(), fs::read(&b).unwrap());
    // Overwriting in place works too.
    write_depth_geotiff(&a, &bay_grid()).unwrap();
    let mut names: Vec<String> = fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["a.tfw", "a.tif", "b.tfw", "b.tif"]);
}

// ---------------------------------------------------------------------------------------
// Shorelines
// ---------------------------------------------------------------------------------------

#[test]
fn csv_rings_are_separated_by_blank_lines_and_closed() {
    let dir = scratch_dir("csv_rings");
    let path = write(
        &dir,
        "shore.csv",
        "# the bay and an island\n\
         easting,northing\n\
         0,0\n\
         100,0\n\
         100,100\n\
         0,100\n\
         0,0\n\
         \n\
         \n\
         40,40\n\
         # a comment inside a ring\n\
         60,40\n\
         50,60\n",
    );
    let shore = load_shoreline(&path, &MemoryBudget::for_machine()).expect("loads");
    assert!(!shore.records_are_features);
    assert_eq!(shore.lines.len(), 2);
    let outer = &shore.lines[0];
    assert!(outer.closed);
    assert_eq!(outer.points.len(), 4, "the closing repeat is dropped");
    assert_eq!(outer.record, 3);
    let island = &shore.lines[1];
    assert!(island.closed);
    assert_eq!(island.record, 10);
    assert_eq!(island.points[2], DVec2::new(50.0, 60.0));

    // No header, whitespace, CRLF; a bow-tie (self-crossing) ring is not rejected here.
    let path = write(&dir, "bowtie.txt", "0 0\r\n1 1\r\n1 0\r\n0 1\r\n");
    let shore = load_shoreline(&path, &MemoryBudget::for_machine()).expect("loads");
    assert_eq!(shore.lines[0].points.len(), 4);
}

#[test]
fn csv_shoreline_bad_input() {
    let dir = scratch_dir("csv_bad");
    let (e, text) = shoreline_err(&write(&dir, "two.csv", "0,0\n1,0\n\n5,5\n6,5\n7,7\n"));
    assert!(matches!(e, SurveyLoadError::Line { line: 1, .. }), "{text}");
    assert!(text.contains("3 distinct points"), "{text}");
    let (e, text) = shoreline_err(&write(
        &dir,
        "dup.csv",
        "0,0\n5,5\n6,5\n7,7\n\n1,1\n2,2\n1,1\n",
    ));
    assert!(matches!(e, SurveyLoadError::Line { line: 6, .. }), "{text}");
    let (e, text) = shoreline_err(&write(&dir, "typo.csv", "x,y\n0,0\n1,O\n1,1\n"));
    assert!(matches!(e, SurveyLoadError::Line { line: 3, .. }), "{text}");
    assert!(text.contains("field 2 (y)"), "{text}");
    let (e, text) = shoreline_err(&write(&dir, "nan.csv", "0,0\n1,nan\n1,1\n"));
    assert!(matches!(e, SurveyLoadError::Line { line: 2, .. }), "{text}");
    let (e, text) = shoreline_err(&write(&dir, "short.csv", "0,0\n1\n1,1\n"));
    assert!(matches!(e, SurveyLoadError::Line { line: 2, .. }), "{text}");
    let (e, _) = shoreline_err(&write(&dir, "empty.csv", ""));
    assert!(matches!(e, SurveyLoadError::NoData { .. }));
    let (e, text) = shoreline_err(&write(&dir, "header.csv", "x,y\n# nothing\n"));
    assert!(
        matches!(e, SurveyLoadError::NoData { .. }) && text.contains("header"),
        "{text}"
    );
    let (e, _) = shoreline_err(&dir.join("shore.shp"));
    assert!(matches!(e, SurveyLoadError::UnsupportedFormat { .. }));
}

#[test]
fn geojson_features_of_every_supported_geometry() {
    let dir = scratch_dir("geojson");
    let path = write(
        &dir,
        "shore.geojson",
        r#"{
  "type": "FeatureCollection",
  "features": [
    {"type": "Feature", "properties": {"kind": "breakline"},
     "geometry": {"type": "LineString", "coordinates": [[0, 0, 1.5], [10, 0, 1.0], [20, 5, 0.5]]}},
    {"type": "Feature", "properties": {},
     "geometry": {"type": "LineString", "coordinates": [[0, 0], [1, 0], [1, 1], [0, 0]]}},
    {"type": "Feature", "properties": null,
     "geometry": {"type": "Polygon", "coordinates": [
        [[0, 0], [100, 0], [100, 100], [0, 100], [0, 0]],
        [[40, 40], [60, 40], [50, 60], [40, 40]]]}},
    {"type": "Feature", "geometry": {"type": "MultiPolygon", "coordinates": [
        [[[200, 0], [210, 0], [210, 10], [200, 0]]],
        [[[300, 0], [310, 0], [310, 10], [300, 0]]]]}},
    {"type": "Feature", "geometry": {"type": "MultiLineString", "coordinates": [
        [[0, 5], [5, 5]], [[0, 6], [5, 6]]]}}
  ]
}"#,
    );
    let shore = load_shoreline(&path, &MemoryBudget::for_machine()).expect("loads");
    assert!(shore.records_are_features);
    let summary: Vec<(usize, bool, usize)> = shore
        .lines
        .iter()
        .map(|l| (l.record, l.closed, l.points.len()))
        .collect();
    assert_eq!(
        summary,
        [
            (1, false, 3),
            (2, true, 3),
            (3, true, 4),
            (3, true, 3),
            (4, true, 3),
            (4, true, 3),
            (5, false, 2),
            (5, false, 2),
        ]
    );
    assert_eq!(shore.lines[0].points[2], DVec2::new(20.0, 5.0), "z ignored");

    // A single Feature and a bare geometry are feature 1.
    let path = write(
        &dir,
        "one.json",
        r#"{"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [[[0,0],[1,0],[1,1],[0,0]]]}}"#,
    );
    assert_eq!(
        load_shoreline(&path, &MemoryBudget::for_machine())
            .unwrap()
            .lines[0]
            .record,
        1
    );
    let path = write(
        &dir,
        "bare.geojson",
        "\u{feff}{\"type\": \"LineString\", \"coordinates\": [[0,0],[3,4]]}",
    );
    let shore = load_shoreline(&path, &MemoryBudget::for_machine()).expect("BOM accepted");
    assert!(!shore.lines[0].closed);
}

#[test]
fn geojson_bad_input() {
    let dir = scratch_dir("geojson_bad");
    let (e, text) = shoreline_err(&write(
        &dir,
        "syntax.geojson",
        "{\n  \"type\": \"LineString\",\n  \"coordinates\": [[0, 0] [1, 1]]\n}\n",
    ));
    assert!(
        matches!(e, SurveyLoadError::JsonSyntax { line: 3, .. }),
        "{text}"
    );
    assert!(
        text.contains("line 3, column") && !text.contains("at line 3"),
        "position printed once: {text}"
    );
    let (e, text) = shoreline_err(&write(
        &dir,
        "point.geojson",
        r#"{"type": "FeatureCollection", "features": [
            {"type": "Feature", "geometry": {"type": "LineString", "coordinates": [[0,0],[1,1]]}},
            {"type": "Feature", "geometry": {"type": "Point", "coordinates": [0, 0]}}]}"#,
    ));
    assert!(
        matches!(e, SurveyLoadError::Feature { feature: 2, .. }),
        "{text}"
    );
    assert!(
        text.contains("Point") && text.contains("LineString"),
        "{text}"
    );
    let (e, text) = shoreline_err(&write(
        &dir,
        "curve.geojson",
        r#"{"type": "CircularString", "coordinates": [[0,0],[1,1],[2,0]]}"#,
    ));
    assert!(
        matches!(e, SurveyLoadError::Feature { feature: 1, .. }),
        "{text}"
    );
    assert!(
        text.contains("unsupported geometry type \"CircularString\""),
        "{text}"
    );
    let (e, text) = shoreline_err(&write(
        &dir,
        "small_ring.geojson",
        r#"{"type": "FeatureCollection", "features": [
            {"type": "Feature", "geometry": {"type": "Polygon", "coordinates": [
               [[0,0],[9,0],[9,9],[0,0]], [[1,1],[2,2],[1,1]]]}}]}"#,
    ));
    assert!(
        matches!(e, SurveyLoadError::Feature { feature: 1, .. }),
        "{text}"
    );
    assert!(
        text.contains("hole 1") && text.contains("3 distinct points"),
        "{text}"
    );
    let (e, text) = shoreline_err(&write(
        &dir,
        "null.geojson",
        r#"{"type": "FeatureCollection", "features": [{"type": "Feature", "geometry": null}]}"#,
    ));
    assert!(
        matches!(e, SurveyLoadError::Feature { feature: 1, .. }),
        "{text}"
    );
    let (e, text) = shoreline_err(&write(
        &dir,
        "position.geojson",
        r#"{"type": "LineString", "coordinates": [[0,0],["a",1]]}"#,
    ));
    assert!(text.contains("position 2"), "{text}: {e:?}");
    let (e, _) = shoreline_err(&write(&dir, "empty.geojson", "  \n"));
    assert!(matches!(e, SurveyLoadError::NoData { .. }));
    let (e, _) = shoreline_err(&write(
        &dir,
        "no_features.geojson",
        r#"{"type": "FeatureCollection", "features": []}"#,
    ));
    assert!(matches!(e, SurveyLoadError::NoData { .. }));
}

// ---------------------------------------------------------------------------------------
// Issue #15: hostile survey inputs (reproducers 6, 8, 10 and 11 of the fuzz campaign)
// ---------------------------------------------------------------------------------------

/// A scratch directory removed again when the test ends, passed or failed.
struct Scratch(PathBuf);

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

/// Reproducer 6: a 262 KB deflate grid of 8192² cells was accepted, then the triangulation
/// aborted. The header's cells are checked against the budget before one is decoded.
#[test]
fn reproducer_6_a_grid_too_large_to_triangulate_is_refused_before_decoding() {
    let dir = Scratch(scratch_dir("issue15-grid"));
    let path = dir.0.join("bay.tif");
    write_geotiff::<colortype::Gray32Float>(
        &path,
        3,
        2,
        &ramp_f32(),
        &GeoTags::north_up(0.0, 0.0, 1.0),
    );
    let mut bytes = fs::read(&path).unwrap();
    patch_tag(&mut bytes, 256, 8192);
    patch_tag(&mut bytes, 257, 8192);
    patch_tag(&mut bytes, 278, 8192);
    fs::write(&path, &bytes).unwrap();
    let budget = MemoryBudget::new(4 << 30);
    let e = load_soundings(&path, &budget).unwrap_err();
    let text = checked_message(&path, &e);
    assert!(matches!(e, SurveyLoadError::Budget { .. }), "{text}");
    assert!(
        text.contains("67 108 864 cells") && text.contains("--memory-limit"),
        "{text}"
    );
    // Nothing was charged: the grid was refused from its header (the file's bytes are
    // checked against the budget, not kept).
    assert_eq!(budget.used(), 0);

    // A small grid is charged its cells (8 bytes each as f64) and loads.
    let small = dir.0.join("small.tif");
    write_geotiff::<colortype::Gray32Float>(
        &small,
        3,
        2,
        &ramp_f32(),
        &GeoTags::north_up(0.0, 0.0, 1.0),
    );
    let budget = MemoryBudget::new(1 << 20);
    load_geotiff_grid(&small, &budget).expect("loads");
    assert!(budget.used() >= 6 * 8);
}

/// The triangulation is charged per point by `build_tin`, naming the soundings file.
#[test]
fn the_triangulation_is_charged_to_the_budget() {
    use aquatint::bathymetry::{BathymetryError, BathymetryOptions, build_tin};
    let dir = Scratch(scratch_dir("issue15-tin"));
    let path = write(&dir.0, "s.xyz", "0 0 1\n10 0 2\n0 10 3\n10 10 4\n5 5 5\n");
    let set = load_soundings(&path, &MemoryBudget::new(1 << 20)).unwrap();
    let e = build_tin(
        &set,
        None,
        &BathymetryOptions::default(),
        &MemoryBudget::new(1000),
    )
    .unwrap_err();
    assert!(matches!(e, BathymetryError::Budget { .. }), "{e}");
    let text = e.to_string();
    assert!(
        text.starts_with(&path.display().to_string()) && text.contains("5 points"),
        "{text}"
    );
    let budget = MemoryBudget::new(1 << 20);
    build_tin(&set, None, &BathymetryOptions::default(), &budget).expect("fits");
    // The working memory is released, the kept part stays.
    assert_eq!(
        budget.used(),
        5 * aquatint::bathymetry::KEPT_BYTES_PER_POINT
    );
}

/// Reproducer 8 (survey): a symlink to /dev/zero or a directory as soundings, shoreline or
/// grid is refused unread, and "does not exist" is kept for what does not exist.
#[cfg(unix)]
#[test]
fn reproducer_8_survey_files_go_through_the_input_policy() {
    let dir = Scratch(scratch_dir("issue15-paths"));
    let budget = MemoryBudget::new(1 << 20);
    for name in ["zero.xyz", "zero.tif", "zero.csv"] {
        std::os::unix::fs::symlink("/dev/zero", dir.0.join(name)).unwrap();
    }
    fs::create_dir_all(dir.0.join("folder.xyz")).unwrap();
    for (path, expected) in [
        (dir.0.join("zero.xyz"), "a character device"),
        (dir.0.join("zero.tif"), "a character device"),
        (dir.0.join("folder.xyz"), "is a directory"),
        (dir.0.join("gone.xyz"), "does not exist"),
    ] {
        let e = load_soundings(&path, &budget).unwrap_err();
        assert!(matches!(e, SurveyLoadError::Input(_)), "{e}");
        assert!(e.to_string().contains(expected), "{e}");
    }
    let e = load_shoreline(&dir.0.join("zero.csv"), &budget).unwrap_err();
    assert!(e.to_string().contains("a character device"), "{e}");
    let e = load_geotiff_grid(&dir.0.join("zero.tif"), &budget).unwrap_err();
    assert!(e.to_string().contains("a character device"), "{e}");
    assert_eq!(budget.used(), 0, "nothing was read");
}

/// Reproducer 10 (survey): a zero-area shoreline ring gave 0 water faces and no warning.
#[test]
fn reproducer_10_a_ring_enclosing_no_area_is_named() {
    use aquatint::bathymetry::{BathymetryError, BathymetryOptions, build_tin};
    let dir = Scratch(scratch_dir("issue15-ring"));
    let soundings = write(&dir.0, "s.xyz", "0 0 1\n10 0 2\n0 10 3\n10 10 4\n5 5 5\n");
    let shore = write(
        &dir.0,
        "shore.csv",
        "x,y\n1,1\n9,1\n9,9\n1,9\n\n2,2\n4,4\n6,6\n",
    );
    let budget = MemoryBudget::new(1 << 20);
    let set = load_soundings(&soundings, &budget).unwrap();
    let shoreline = load_shoreline(&shore, &budget).unwrap();
    let e = build_tin(
        &set,
        Some(&shoreline),
        &BathymetryOptions::default(),
        &budget,
    )
    .unwrap_err();
    assert!(
        matches!(e, BathymetryError::ZeroAreaRing { vertices: 3, .. }),
        "{e}"
    );
    let text = e.to_string();
    assert!(
        text.starts_with(&shore.display().to_string()) && text.contains("line 7"),
        "{text}"
    );
}

/// Reproducer 11: misleading messages.
#[test]
fn reproducer_11_messages_name_the_right_file_in_words_and_short() {
    use aquatint::bathymetry::{BathymetryError, BathymetryOptions, build_tin};
    let dir = Scratch(scratch_dir("issue15-messages"));
    let budget = MemoryBudget::new(64 << 20);

    // A shoreline's 1e308: blamed on the shoreline, its line, in words, in short form.
    let soundings = write(&dir.0, "s.xyz", "0 0 1\n10 0 2\n0 10 3\n10 10 4\n5 5 5\n");
    let shore = write(&dir.0, "shore.csv", "1,1\n9,1\n1e308,9\n1,9\n");
    let set = load_soundings(&soundings, &budget).unwrap();
    let shoreline = load_shoreline(&shore, &budget).unwrap();
    let e = build_tin(
        &set,
        Some(&shoreline),
        &BathymetryOptions::default(),
        &budget,
    )
    .unwrap_err();
    let text = e.to_string();
    assert!(
        matches!(e, BathymetryError::CoordinateOutOfRange { .. }),
        "{text}"
    );
    assert!(
        text.starts_with(&shore.display().to_string())
            && text.contains("line 1")
            && text.contains("1e308")
            && text.contains("too large")
            && !text.contains("TooLarge")
            && text.len() < 300,
        "{text}"
    );

    // A triangle with a 1e308 vertex is out of range, not "flat": its span cannot be squared.
    let triangle = write(&dir.0, "tri.csv", "x,y\n0,0\n1e308,0\n0,100\n");
    let shoreline = load_shoreline(&triangle, &budget).unwrap();
    let e = build_tin(
        &set,
        Some(&shoreline),
        &BathymetryOptions::default(),
        &budget,
    )
    .unwrap_err();
    assert!(
        matches!(e, BathymetryError::CoordinateOutOfRange { .. }),
        "{e}"
    );

    // A 10 MB bad value is not echoed whole.
    let long = "x".repeat(10 << 20);
    let path = write(&dir.0, "long.xyz", format!("0 0 1\n1 {long} 2\n"));
    let (_, text) = soundings_err(&path);
    assert!(text.len() < 300 && text.contains("characters"), "{text}");

    // 12 bits per sample is named as bits, not samples.
    let path = dir.0.join("twelve.tif");
    write_geotiff::<colortype::Gray8>(
        &path,
        3,
        2,
        &[1, 2, 3, 4, 5, 6],
        &GeoTags::north_up(0.0, 0.0, 1.0),
    );
    let mut bytes = fs::read(&path).unwrap();
    patch_tag(&mut bytes, 258, 12);
    fs::write(&path, &bytes).unwrap();
    let (_, text) = soundings_err(&path);
    assert!(
        text.contains("12 bits per sample") && !text.contains("samples per pixel"),
        "{text}"
    );

    // A GDAL_NODATA tag far too long for a number is refused before the TIFF crate reads
    // it (past its limit the crate prints a dbg! line to stderr).
    let path = dir.0.join("nodata.tif");
    let nodata: &'static str = Box::leak("9".repeat(5000).into_boxed_str());
    write_geotiff::<colortype::Gray32Float>(
        &path,
        3,
        2,
        &ramp_f32(),
        &GeoTags {
            nodata: Some(nodata),
            ..GeoTags::north_up(0.0, 0.0, 1.0)
        },
    );
    let (_, text) = soundings_err(&path);
    assert!(text.contains("GDAL_NODATA tag holds 500"), "{text}");
}
