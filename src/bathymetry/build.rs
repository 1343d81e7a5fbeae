//! Soundings and shoreline to a classified TIN: depths from the file values, merging of
//! near-duplicates, a constrained Delaunay triangulation (spade, f64) with the shoreline as
//! constraint edges, crossing constraints split and reported, then water/land/island
//! classification and the corrections of contradictory soundings.
//!
//! spade panics on some inputs (crossing constraints through the non-`try_` calls, NaN in
//! `locate`); everything it sees is checked first, only its non-panicking and splitting
//! forms are used, and the whole triangulation still runs behind `catch_unwind`, so that a
//! bug there becomes an error naming the file, never a crash.

use super::classify::{FaceTopology, OUTSIDE, classify};
use super::error::BathymetryError;
use super::hull::ConvexHull;
use super::memory::charge_triangulation;
use super::merge::{DepthPoint, MergedPoints, MergedVertex, VertexOrigin, merge_points};
use super::options::BathymetryOptions;
use super::report::{BuildReport, EXAMPLES};
use super::spatial_order::morton_order;
use super::survey::{Shoreline, SoundingSet};
use super::tin::Tin;
use crate::budget::MemoryBudget;
use crate::messages::short;
use glam::DVec2;
use spade::handles::FixedVertexHandle;
use spade::{ConstrainedDelaunayTriangulation, HasPosition, InsertionError, Point2, Triangulation};
use std::collections::{BTreeSet, HashMap};
use std::panic::{self, AssertUnwindSafe};

/// Builds the depth TIN of `soundings`, constrained and classified by `shoreline` when
/// given (without one, every face of the convex hull is water).
///
/// Soundings lying on land stay vertices (they shape the land faces and the bottom rising
/// under the shoreline) and are counted in the report; contradictory depths (a land sounding
/// below the level, a water sounding above it) are set to 0 and reported with their records.
///
/// The memory the triangulation takes per point (`bathymetry::memory`) is charged to
/// `budget` before anything is allocated for it.
pub fn build_tin(
    soundings: &SoundingSet,
    shoreline: Option<&Shoreline>,
    options: &BathymetryOptions,
    budget: &MemoryBudget,
) -> Result<Tin, BathymetryError> {
    check_options(options)?;
    let shoreline_points: usize =
        shoreline.map_or(0, |s| s.lines.iter().map(|l| l.points.len()).sum());
    let _working = charge_triangulation(
        &soundings.source,
        soundings.points.len().saturating_add(shoreline_points),
        budget,
    )?;
    let depth_points = depth_points(soundings, options)?;
    if let Some(shore) = shoreline {
        check_shoreline_finite(shore)?;
        if !shore.lines.is_empty() && !shore.lines.iter().any(|l| l.closed) {
            return Err(BathymetryError::NoRing {
                path: shore.source.clone(),
                lines: shore.lines.len(),
            });
        }
    }
    let lines = shoreline.map(|s| s.lines.as_slice()).unwrap_or(&[]);
    let mut merged = merge_points(lines, &depth_points, options.merge_tolerance_m);
    into_spatial_order(&mut merged);

    let describe_line = |index: usize| -> String {
        match shoreline {
            Some(shore) => describe_polyline(shore, shore.lines[index].record),
            None => String::new(),
        }
    };
    if let Some(shore) = shoreline {
        for (index, ids) in merged.polylines.iter().enumerate() {
            let closed = shore.lines[index].closed;
            let needed = if closed { 3 } else { 2 };
            if ids.len() < needed {
                return Err(BathymetryError::DegeneratePolyline {
                    path: shore.source.clone(),
                    location: describe_line(index),
                    kind: if closed { "ring" } else { "line" },
                    needed,
                    distinct: ids.len(),
                });
            }
        }
    }
    if let Some(shore) = shoreline {
        for (index, ids) in merged.polylines.iter().enumerate() {
            let ring: Vec<DVec2> = ids
                .iter()
                .map(|&id| merged.vertices[id as usize].position)
                .collect();
            if shore.lines[index].closed && encloses_no_area(&ring) {
                return Err(BathymetryError::ZeroAreaRing {
                    path: shore.source.clone(),
                    location: describe_line(index),
                    vertices: ring.len(),
                });
            }
        }
    }
    if merged.vertices.len() < 3 {
        return Err(BathymetryError::TooFewPoints {
            path: soundings.source.clone(),
            points: soundings.points.len(),
            shoreline_vertices: merged.shoreline_vertices,
            distinct: merged.vertices.len(),
            tolerance_m: options.merge_tolerance_m,
        });
    }

    // Constraint edges, each once (spade reports an identical second copy as a conflict),
    // remembering which polyline each came from for the crossing report.
    let mut edges: Vec<[usize; 2]> = Vec::new();
    let mut edge_polyline: HashMap<[usize; 2], u32> = HashMap::new();
    for (index, ids) in merged.polylines.iter().enumerate() {
        let closed = shoreline.is_some_and(|s| s.lines[index].closed);
        let n = ids.len();
        let segments = if closed { n } else { n - 1 };
        for k in 0..segments {
            let a = ids[k] as usize;
            let b = ids[(k + 1) % n] as usize;
            let key = [a.min(b), a.max(b)];
            if a != b && !edge_polyline.contains_key(&key) {
                edge_polyline.insert(key, index as u32);
                edges.push([a, b]);
            }
        }
    }

    let is_shoreline = |v: &&MergedVertex| matches!(v.origin, VertexOrigin::Shoreline { .. });
    let shoreline_outside_hull = if merged.shoreline_vertices > 0 {
        let hull = ConvexHull::of(
            merged
                .vertices
                .iter()
                .filter(|v| !is_shoreline(v))
                .map(|v| v.position),
        );
        let slack = options.merge_tolerance_m.max(1e-9);
        merged
            .vertices
            .iter()
            .filter(is_shoreline)
            .filter(|v| !hull.contains(v.position, slack))
            .count()
    } else {
        0
    };

    check_coordinate_range(&merged, soundings, shoreline)?;
    let vertices: Vec<CdtVertex> = merged
        .vertices
        .iter()
        .map(|&v| CdtVertex {
            position: Point2::new(v.position.x, v.position.y),
            merged: v,
        })
        .collect();
    let triangulated = panic::catch_unwind(AssertUnwindSafe(|| {
        triangulate(vertices, edges, &edge_polyline)
    }))
    .map_err(|payload| BathymetryError::Triangulation {
        path: soundings.source.clone(),
        message: format!(
            "spade failed unexpectedly: {}",
            panic_message(payload.as_ref())
        ),
    })?
    .map_err(|e| BathymetryError::Triangulation {
        path: soundings.source.clone(),
        message: format!("a coordinate is out of spade's range ({e})"),
    })?;

    if triangulated.faces.is_empty() {
        let (first, last) = extremes(&triangulated.positions);
        return Err(BathymetryError::Collinear {
            path: soundings.source.clone(),
            distinct: triangulated.positions.len(),
            first: format!("({}, {})", coordinate(first.x), coordinate(first.y)),
            last: format!("({}, {})", coordinate(last.x), coordinate(last.y)),
        });
    }

    // Rings as plan polygons of the merged vertices (the positions the TIN really has).
    let rings: Vec<Vec<DVec2>> = merged
        .polylines
        .iter()
        .enumerate()
        .filter(|&(index, _)| shoreline.is_some_and(|s| s.lines[index].closed))
        .map(|(_, ids)| {
            ids.iter()
                .map(|&id| merged.vertices[id as usize].position)
                .collect()
        })
        .collect();
    let topology = FaceTopology {
        positions: &triangulated.positions,
        faces: &triangulated.faces,
        neighbours: &triangulated.neighbours,
        constraint: &triangulated.constraint,
    };
    let classes = classify(&topology, &rings);

    // Every water region needs depth data: one sounding among its vertices at least.
    let mut region_has_sounding = vec![false; classes.regions.len()];
    let mut region_first_face = vec![usize::MAX; classes.regions.len()];
    for (f, face) in triangulated.faces.iter().enumerate() {
        let region = classes.region_of_face[f] as usize;
        region_first_face[region] = region_first_face[region].min(f);
        if face.iter().any(|&v| {
            matches!(
                triangulated.origins[v as usize],
                VertexOrigin::Sounding { .. }
            )
        }) {
            region_has_sounding[region] = true;
        }
    }
    if let Some(shore) = shoreline {
        for (region, r) in classes.regions.iter().enumerate() {
            if !r.water || region_has_sounding[region] {
                continue;
            }
            let face = &triangulated.faces[region_first_face[region]];
            let polyline = face
                .iter()
                .find_map(|&v| match triangulated.origins[v as usize] {
                    VertexOrigin::Shoreline { polyline } | VertexOrigin::Split { polyline } => {
                        Some(polyline as usize)
                    }
                    VertexOrigin::Sounding { .. } => None,
                });
            return Err(BathymetryError::WaterWithoutSoundings {
                path: shore.source.clone(),
                location: polyline
                    .map(describe_line)
                    .unwrap_or_else(|| "a ring".to_owned()),
                soundings: soundings.source.clone(),
            });
        }
    }

    let mut touches_water = vec![false; triangulated.positions.len()];
    let mut water_triangles = Vec::new();
    let mut land_triangles = Vec::new();
    for (f, face) in triangulated.faces.iter().enumerate() {
        if classes.is_water(f) {
            for &v in face {
                touches_water[v as usize] = true;
            }
            water_triangles.push(*face);
        } else {
            land_triangles.push(*face);
        }
    }

    let mut depth_m = triangulated.depth_m;
    let mut report = BuildReport {
        soundings_source: soundings.source.clone(),
        shoreline_source: shoreline.map(|s| s.source.clone()),
        points_read: soundings.records_read,
        non_finite_dropped: soundings.non_finite_dropped,
        merged: merged.merged_soundings,
        merge_tolerance_m: options.merge_tolerance_m,
        shoreline_vertices: merged.shoreline_vertices,
        shoreline_outside_hull,
        crossings_split: triangulated.crossings_split,
        crossing_polylines: triangulated
            .crossing_polylines
            .iter()
            .take(EXAMPLES)
            .map(|&p| describe_line(p as usize))
            .collect(),
        vertices: triangulated.positions.len(),
        water_faces: water_triangles.len(),
        land_faces: land_triangles.len(),
        islands: classes.islands(),
        ..BuildReport::default()
    };
    // The lowest records, whatever the vertex order.
    let mut first_clamped = BTreeSet::new();
    for (v, origin) in triangulated.origins.iter().enumerate() {
        let VertexOrigin::Sounding { record, count } = *origin else {
            continue;
        };
        let depth = &mut depth_m[v];
        let clamped = if touches_water[v] {
            let wrong = *depth < 0.0;
            report.clamped_negative_water += wrong as usize;
            wrong
        } else {
            report.outside_shoreline += count as usize;
            let wrong = *depth > 0.0;
            report.clamped_positive_land += wrong as usize;
            wrong
        };
        if clamped {
            *depth = 0.0;
            first_clamped.insert(record);
            if first_clamped.len() > EXAMPLES {
                first_clamped.pop_last();
            }
        }
    }
    report.first_clamped = first_clamped
        .into_iter()
        .map(|r| soundings.describe_record(r))
        .collect();

    Ok(Tin {
        positions: triangulated.positions,
        depth_m,
        water_triangles,
        land_triangles,
        constraint_edges: triangulated.constraint_edges,
        report,
    })
}

/// Puts the kept vertices in Morton order (see `spatial_order`), renumbering the polylines.
fn into_spatial_order(merged: &mut MergedPoints) {
    let positions: Vec<DVec2> = merged.vertices.iter().map(|v| v.position).collect();
    let order = morton_order(&positions);
    let mut new_index = vec![0u32; order.len()];
    for (new, &old) in order.iter().enumerate() {
        new_index[old as usize] = new as u32;
    }
    merged.vertices = order
        .iter()
        .map(|&old| merged.vertices[old as usize])
        .collect();
    for line in &mut merged.polylines {
        for id in line.iter_mut() {
            *id = new_index[*id as usize];
        }
    }
}

fn check_options(options: &BathymetryOptions) -> Result<(), BathymetryError> {
    if !(options.merge_tolerance_m.is_finite() && options.merge_tolerance_m >= 0.0) {
        return Err(BathymetryError::InvalidOption {
            what: "merge_tolerance_m",
            requirement: "finite and ≥ 0",
            value: options.merge_tolerance_m,
        });
    }
    if !options.datum_offset_m.is_finite() {
        return Err(BathymetryError::InvalidOption {
            what: "datum_offset_m",
            requirement: "finite",
            value: options.datum_offset_m,
        });
    }
    Ok(())
}

/// Depth below the level of every sounding; a non-finite coordinate or depth is an error
/// (the loaders drop them, but a set made otherwise must not reach spade).
fn depth_points(
    soundings: &SoundingSet,
    options: &BathymetryOptions,
) -> Result<Vec<DepthPoint>, BathymetryError> {
    let non_finite = |what, value, record| BathymetryError::NonFinite {
        path: soundings.source.clone(),
        location: soundings.describe_record(record),
        what,
        value,
    };
    soundings
        .points
        .iter()
        .map(|s| {
            if !s.position.x.is_finite() {
                return Err(non_finite("x coordinate", s.position.x, s.record));
            }
            if !s.position.y.is_finite() {
                return Err(non_finite("y coordinate", s.position.y, s.record));
            }
            let depth_m = options
                .value_kind
                .depth_below_level(s.value, options.datum_offset_m);
            if !depth_m.is_finite() {
                return Err(non_finite("value", s.value, s.record));
            }
            Ok(DepthPoint {
                position: s.position,
                depth_m,
                record: s.record,
            })
        })
        .collect()
}

/// Whether all of a ring's vertices lie on one line (up to rounding): such a ring encloses
/// nothing. (A self-crossing ring, whose signed area may also vanish, is not degenerate:
/// the triangulation splits it.)
fn encloses_no_area(ring: &[DVec2]) -> bool {
    let Some(&origin) = ring.first() else {
        return true;
    };
    // Relative to the first vertex, so that georeferenced offsets do not swamp the products.
    let far = ring
        .iter()
        .map(|&p| p - origin)
        .max_by(|a, b| a.length_squared().total_cmp(&b.length_squared()))
        .unwrap_or(DVec2::ZERO);
    let scale = far.length_squared();
    // A span too large to square (1e308) is out of range, not flat: the coordinate check
    // after the merge names it.
    if !scale.is_finite() {
        return false;
    }
    ring.iter()
        .all(|&p| far.perp_dot(p - origin).abs() <= 1e-12 * scale)
}

/// A coordinate for a message: to the millimetre where that is short, else in short form.
fn coordinate(x: f64) -> String {
    if x.abs() < 1e9 {
        format!("{x:.3}")
    } else {
        short(x)
    }
}

/// Every coordinate within what spade can triangulate, checked before spade sees it so that
/// the error names the file and record the value came from (a shoreline's 1e308 is the
/// shoreline's fault), in words instead of spade's `TooLarge`.
fn check_coordinate_range(
    merged: &MergedPoints,
    soundings: &SoundingSet,
    shoreline: Option<&Shoreline>,
) -> Result<(), BathymetryError> {
    for v in &merged.vertices {
        for (axis, value) in [("x", v.position.x), ("y", v.position.y)] {
            let in_range = value.abs() <= spade::MAX_ALLOWED_VALUE
                && (value == 0.0 || value.abs() >= spade::MIN_ALLOWED_VALUE);
            if in_range {
                continue;
            }
            let (path, location, whose) = match (v.origin, shoreline) {
                (VertexOrigin::Shoreline { polyline }, Some(shore)) => (
                    shore.source.clone(),
                    describe_polyline(shore, shore.lines[polyline as usize].record),
                    "a shoreline vertex",
                ),
                (VertexOrigin::Sounding { record, .. }, _) => (
                    soundings.source.clone(),
                    soundings.describe_record(record),
                    "a sounding",
                ),
                _ => (soundings.source.clone(), "a vertex".to_owned(), "a vertex"),
            };
            return Err(BathymetryError::CoordinateOutOfRange {
                path,
                location,
                axis,
                whose,
                value,
            });
        }
    }
    Ok(())
}

fn check_shoreline_finite(shore: &Shoreline) -> Result<(), BathymetryError> {
    for line in &shore.lines {
        for p in &line.points {
            if !p.is_finite() {
                return Err(BathymetryError::NonFinite {
                    path: shore.source.clone(),
                    location: describe_polyline(shore, line.record),
                    what: "shoreline coordinate",
                    value: if p.x.is_finite() { p.y } else { p.x },
                });
            }
        }
    }
    Ok(())
}

/// "line 4" or "feature 2" (1-based) for a polyline record of this shoreline.
fn describe_polyline(shore: &Shoreline, record: usize) -> String {
    if shore.records_are_features {
        format!("feature {record}")
    } else {
        format!("line {record}")
    }
}

fn extremes(positions: &[DVec2]) -> (DVec2, DVec2) {
    let key = |a: &&DVec2, b: &&DVec2| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y));
    let first = positions.iter().min_by(key).copied().unwrap_or_default();
    let last = positions.iter().max_by(key).copied().unwrap_or_default();
    (first, last)
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "panic with a non-text payload".to_owned()
    }
}

/// A vertex as spade stores it.
#[derive(Clone, Copy, Debug)]
struct CdtVertex {
    position: Point2<f64>,
    merged: MergedVertex,
}

impl HasPosition for CdtVertex {
    type Scalar = f64;
    fn position(&self) -> Point2<f64> {
        self.position
    }
}

type Cdt = ConstrainedDelaunayTriangulation<CdtVertex>;

/// The triangulation copied out of spade into plain arrays (spade's vertex and inner-face
/// order, both deterministic for the same input).
struct Triangulated {
    positions: Vec<DVec2>,
    depth_m: Vec<f64>,
    origins: Vec<VertexOrigin>,
    faces: Vec<[u32; 3]>,
    neighbours: Vec<[u32; 3]>,
    constraint: Vec<[bool; 3]>,
    constraint_edges: Vec<[u32; 2]>,
    crossings_split: usize,
    /// Polylines involved in a crossing, sorted.
    crossing_polylines: BTreeSet<u32>,
}

/// Bulk-loads the CDT (fast, and it keeps the vertex order), then adds the constraints it
/// had to skip because they cross earlier ones, splitting both at the crossing (the new
/// vertex lies on the shoreline: depth 0).
fn triangulate(
    vertices: Vec<CdtVertex>,
    edges: Vec<[usize; 2]>,
    edge_polyline: &HashMap<[usize; 2], u32>,
) -> Result<Triangulated, InsertionError> {
    let mut conflicts = Vec::new();
    let mut cdt = Cdt::try_bulk_load_cdt(vertices, edges, |e| conflicts.push(e))?;

    let mut crossings_split = 0;
    let mut crossing_polylines = BTreeSet::new();
    let polyline_of_vertex =
        |cdt: &Cdt, v: FixedVertexHandle| match cdt.vertex(v).data().merged.origin {
            VertexOrigin::Shoreline { polyline } | VertexOrigin::Split { polyline } => {
                Some(polyline)
            }
            VertexOrigin::Sounding { .. } => None,
        };
    for [a, b] in conflicts {
        let (from, to) = (
            FixedVertexHandle::from_index(a),
            FixedVertexHandle::from_index(b),
        );
        let polyline = edge_polyline
            .get(&[a.min(b), a.max(b)])
            .copied()
            .or_else(|| polyline_of_vertex(&cdt, from))
            .unwrap_or(0);
        crossing_polylines.insert(polyline);
        let crossed: Vec<FixedVertexHandle> = cdt
            .get_conflicting_edges_between_vertices(from, to)
            .flat_map(|e| [e.from().fix(), e.to().fix()])
            .collect();
        for v in crossed {
            if let Some(p) = polyline_of_vertex(&cdt, v) {
                crossing_polylines.insert(p);
            }
        }
        let before = cdt.num_vertices();
        cdt.add_constraint_and_split(from, to, |p| CdtVertex {
            position: p,
            merged: MergedVertex {
                position: DVec2::new(p.x, p.y),
                depth_m: 0.0,
                origin: VertexOrigin::Split { polyline },
            },
        });
        crossings_split += cdt.num_vertices() - before;
    }

    let mut positions = Vec::with_capacity(cdt.num_vertices());
    let mut depth_m = Vec::with_capacity(cdt.num_vertices());
    let mut origins = Vec::with_capacity(cdt.num_vertices());
    for v in cdt.vertices() {
        let data = v.data();
        positions.push(DVec2::new(data.position.x, data.position.y));
        depth_m.push(data.merged.depth_m);
        origins.push(data.merged.origin);
    }

    let mut slot = vec![OUTSIDE; cdt.num_all_faces()];
    for (i, face) in cdt.inner_faces().enumerate() {
        slot[face.fix().index()] = i as u32;
    }
    let n = cdt.num_inner_faces();
    let mut faces = Vec::with_capacity(n);
    let mut neighbours = Vec::with_capacity(n);
    let mut constraint = Vec::with_capacity(n);
    for face in cdt.inner_faces() {
        let edges = face.adjacent_edges();
        faces.push(edges.map(|e| e.from().fix().index() as u32));
        neighbours.push(edges.map(|e| {
            e.rev()
                .face()
                .as_inner()
                .map_or(OUTSIDE, |f| slot[f.fix().index()])
        }));
        constraint.push(edges.map(|e| e.is_constraint_edge()));
    }
    let mut constraint_edges: Vec<[u32; 2]> = cdt
        .undirected_edges()
        .filter(|e| e.is_constraint_edge())
        .map(|e| {
            let [a, b] = e.vertices().map(|v| v.fix().index() as u32);
            [a.min(b), a.max(b)]
        })
        .collect();
    constraint_edges.sort_unstable();

    Ok(Triangulated {
        positions,
        depth_m,
        origins,
        faces,
        neighbours,
        constraint,
        constraint_edges,
        crossings_split,
        crossing_polylines,
    })
}
