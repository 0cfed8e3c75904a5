//! The objects' checks: each object's one shape and one placement, off the
//! carriageway and along the road, and a row's objects apart.

use super::*;

/// Every object (or row), and how many objects the rows make.
pub(super) fn check_objects(c: &mut Checker, objects: &[ObjectSpec], half_width: f64, road_length: f64) {
    let mut count = 0.0;
    for (i, o) in objects.iter().enumerate() {
        let f = format!("objects[{i}]");
        check_object(c, &f, o, half_width);
        count += check_extent(c, &f, o, road_length);
    }
    if count > MAX_OBJECTS {
        c.fail(
            "objects",
            format!(
                "the rows expand to {count:.0} objects (the pieces of walls, façades, fences, parked cars and lamps counted); at most {MAX_OBJECTS}"
            ),
        );
    }
}

/// Checks that an object (or row) stands along the road, not beyond it, and
/// that a row's objects do not overlap; returns how many objects it makes,
/// a wall's pillars and recesses counted (0 when its placement is invalid).
fn check_extent(c: &mut Checker, f: &str, o: &ObjectSpec, road_length: f64) -> f64 {
    let (lo, hi) = (-OBJECT_MARGIN, road_length + OBJECT_MARGIN);
    let beyond = |s: f64| s.is_finite() && !(lo..=hi).contains(&s);
    let problem = |s: f64| {
        let s = number(s);
        format!("{s} m is beyond the road ({road_length:.0} m long, objects within {OBJECT_MARGIN} m of it)")
    };
    // How long the object is along the road, and the field that says so.
    let (along, length_field) = match o {
        ObjectSpec { pole: Some(p), .. } => (2.0 * p.radius, None),
        ObjectSpec { tree: Some(t), .. } => (2.0 * t.trunk_radius * (1.0 + t.radius_jitter), None),
        ObjectSpec { sign: Some(_), .. } => (0.08, None),
        ObjectSpec { wall: Some(w), .. } => (w.length, Some("wall")),
        ObjectSpec { building: Some(b), .. } => (b.length, Some("building")),
        ObjectSpec { platform: Some(p), .. } => (p.length, Some("platform")),
        ObjectSpec { hedge: Some(h), .. } => (h.length, Some("hedge")),
        ObjectSpec { parked_car: Some(p), .. } => (p.length, None),
        ObjectSpec { fence: Some(f), .. } => (f.length, Some("fence")),
        ObjectSpec { lamp: Some(l), .. } => (2.0 * l.radius, None),
        ObjectSpec { bin: Some(b), .. } => (2.0 * b.radius, None),
        ObjectSpec { bollard: Some(b), .. } => (2.0 * b.radius, None),
        ObjectSpec { bush: Some(b), .. } => (2.0 * b.radius, None),
        _ => (0.0, None),
    };
    let (first, last, count) = match (&o.at, &o.row) {
        (Some(at), _) => {
            if beyond(at.s) {
                c.fail(format!("{f}.at.s"), problem(at.s));
                return 0.0;
            }
            (at.s, at.s, 1.0)
        }
        (None, Some(row)) => {
            for (name, s) in [("start", row.start), ("end", row.end)] {
                if beyond(s) {
                    c.fail(format!("{f}.row.{name}"), problem(s));
                    return 0.0;
                }
            }
            if !(row.spacing.is_finite() && row.spacing > 0.0 && row.end.is_finite() && row.start.is_finite()) {
                return 0.0;
            }
            // The row's objects must not overlap, whatever their jitter.
            if along.is_finite() && row.spacing - 2.0 * row.jitter < along {
                c.fail(
                    format!("{f}.row.spacing"),
                    format!(
                        "the row's objects overlap: spacing {} m minus twice the jitter {} m leaves less than their {along:.2} m along the road",
                        row.spacing, row.jitter
                    ),
                );
            }
            (row.start, row.end, ((row.end - row.start) / row.spacing).floor().max(0.0) + 1.0)
        }
        (None, None) => return 0.0,
    };
    // A wall is a piece per pillar and per recess besides its own; a
    // building with a façade a piece per window and balcony; a fence a
    // piece per post and picket and per rail's chord; a parked car six
    // and a lamp three.
    let parts = match o {
        ObjectSpec { wall: Some(w), .. } => {
            1.0 + [w.pillars, w.recesses].iter().flatten().map(|r| (w.length / r.spacing).ceil()).sum::<f64>()
        }
        ObjectSpec { building: Some(b), .. } => building_parts(b),
        ObjectSpec { fence: Some(f), .. } => {
            let pickets = f.picket_spacing.map_or(0.0, |p| (f.length / p).ceil());
            (f.length / f.post_spacing).ceil() + 1.0 + pickets + f.rails as f64 * (f.length / 1.5).ceil()
        }
        ObjectSpec { parked_car: Some(_), .. } => 6.0,
        ObjectSpec { lamp: Some(_), .. } => 3.0,
        _ => 1.0,
    };
    if let Some(kind) = length_field.filter(|_| first.is_finite() && beyond(last + along)) {
        c.fail(
            format!("{f}.{kind}.length"),
            format!("{along} m from s = {first} runs beyond the road ({road_length:.0} m long, objects within {OBJECT_MARGIN} m of it)"),
        );
    }
    count * parts
}

/// Checks one object (or row): its one shape, its one placement, and that
/// its nearest edge stays off the carriageway.
fn check_object(c: &mut Checker, f: &str, o: &ObjectSpec, half_width: f64) {
    let Some(reach) = check_shape(c, f, o) else {
        return;
    };
    let Some(nearest) = check_placement(c, f, o, reach) else {
        return;
    };
    if nearest.is_finite() && nearest < half_width {
        c.fail(f, format!("stands on the road: its nearest edge is {nearest:.2} m from the centreline, inside the carriageway's half width {half_width} m"));
    }
}

/// The object's one shape and its sizes; returns how far it reaches toward
/// the road from its `d` (m), `None` without exactly one shape.
fn check_shape(c: &mut Checker, f: &str, o: &ObjectSpec) -> Option<f64> {
    let shapes = [
        o.pole.is_some(),
        o.tree.is_some(),
        o.wall.is_some(),
        o.building.is_some(),
        o.platform.is_some(),
        o.sign.is_some(),
        o.hedge.is_some(),
        o.parked_car.is_some(),
        o.fence.is_some(),
        o.lamp.is_some(),
        o.bin.is_some(),
        o.bollard.is_some(),
        o.bush.is_some(),
    ];
    if shapes.iter().filter(|&&b| b).count() != 1 {
        c.fail(
            f,
            "give exactly one of pole, tree, wall, building, platform, sign, hedge, parked_car, fence, lamp, bin, bollard, bush",
        );
        return None;
    }
    let mut sizes = |shape: &str, fields: &[(&str, f64, f64)]| {
        for &(name, v, max) in fields {
            c.size(format!("{f}.{shape}.{name}"), v, max);
        }
    };
    const M: f64 = MAX_OBJECT_SIZE;
    Some(if let Some(p) = &o.pole {
        sizes("pole", &[("radius", p.radius, M), ("height", p.height, M)]);
        p.radius
    } else if let Some(t) = &o.tree {
        check_tree(c, f, t)
    } else if let Some(w) = &o.wall {
        check_wall(c, f, w)
    } else if let Some(b) = &o.building {
        sizes("building", &[("length", b.length, M), ("depth", b.depth, M), ("height", b.height, M)]);
        b.facade.map_or(0.0, |facade| check_facade(c, f, b, &facade))
    } else if let Some(p) = &o.platform {
        sizes("platform", &[("length", p.length, M), ("depth", p.depth, M), ("height", p.height, M)]);
        0.0
    } else if let Some(s) = &o.sign {
        sizes("sign", &[("height", s.height, M), ("width", s.width, M)]);
        s.width / 2.0
    } else if let Some(h) = &o.hedge {
        let density = ("foliage_density", h.foliage_density, MAX_FOLIAGE_DENSITY);
        sizes("hedge", &[("length", h.length, M), ("height", h.height, M), ("depth", h.depth, M), density]);
        0.0
    } else if let Some(p) = &o.parked_car {
        sizes("parked_car", &[("length", p.length, M), ("width", p.width, M), ("height", p.height, M)]);
        c.within(format!("{f}.parked_car.occupancy"), p.occupancy, 0.0, 1.0);
        p.width / 2.0
    } else if let Some(fence) = &o.fence {
        check_fence(c, f, fence);
        0.0
    } else if let Some(l) = &o.lamp {
        check_lamp(c, f, l)
    } else if let Some(b) = &o.bin {
        sizes("bin", &[("radius", b.radius, M), ("height", b.height, M)]);
        b.radius
    } else if let Some(b) = &o.bollard {
        sizes("bollard", &[("radius", b.radius, M), ("height", b.height, M)]);
        b.radius
    } else if let Some(b) = &o.bush {
        sizes("bush", &[("radius", b.radius, M), ("foliage_density", b.foliage_density, MAX_FOLIAGE_DENSITY)]);
        b.radius
    } else {
        unreachable!()
    })
}

/// A tree's trunk, crown and jitters; returns its trunk's radius: the
/// crown may overhang the road, above the traffic.
fn check_tree(c: &mut Checker, f: &str, t: &TreeSpec) -> f64 {
    c.size(format!("{f}.tree.trunk_radius"), t.trunk_radius, MAX_OBJECT_SIZE);
    c.size(format!("{f}.tree.trunk_height"), t.trunk_height, MAX_OBJECT_SIZE);
    c.size(format!("{f}.tree.canopy_radius"), t.canopy_radius, MAX_OBJECT_SIZE);
    c.size(format!("{f}.tree.foliage_density"), t.foliage_density, MAX_FOLIAGE_DENSITY);
    c.non_negative(format!("{f}.tree.trunk_height_jitter"), t.trunk_height_jitter);
    if t.trunk_height - t.trunk_height_jitter < 0.3 {
        c.fail(
            format!("{f}.tree.trunk_height_jitter"),
            format!(
                "trunk_height - trunk_height_jitter must leave 0.3 m of trunk, got {}",
                t.trunk_height - t.trunk_height_jitter
            ),
        );
    }
    if !(t.radius_jitter.is_finite() && (0.0..0.9).contains(&t.radius_jitter)) {
        c.fail(format!("{f}.tree.radius_jitter"), format!("must be in [0, 0.9), got {}", t.radius_jitter));
    }
    if !(t.trunk_lean_deg.is_finite() && (0.0..=30.0).contains(&t.trunk_lean_deg)) {
        c.fail(format!("{f}.tree.trunk_lean_deg"), format!("must be in [0, 30] deg, got {}", t.trunk_lean_deg));
    }
    t.trunk_radius
}

/// A wall and its pillars and recesses; returns how far its pillars stand
/// out toward the road (m).
fn check_wall(c: &mut Checker, f: &str, w: &WallSpec) -> f64 {
    c.size(format!("{f}.wall.length"), w.length, MAX_OBJECT_SIZE);
    c.size(format!("{f}.wall.height"), w.height, MAX_OBJECT_SIZE);
    c.size(format!("{f}.wall.thickness"), w.thickness, MAX_OBJECT_SIZE);
    for (name, rel) in [("pillars", w.pillars), ("recesses", w.recesses)] {
        if let Some(rel) = rel {
            c.positive(format!("{f}.wall.{name}.spacing"), rel.spacing);
            c.size(format!("{f}.wall.{name}.width"), rel.width, MAX_OBJECT_SIZE);
            c.size(format!("{f}.wall.{name}.depth"), rel.depth, MAX_OBJECT_SIZE);
            if rel.width >= rel.spacing {
                c.fail(format!("{f}.wall.{name}.width"), "must be smaller than the spacing");
            }
        }
    }
    w.pillars.map_or(0.0, |p| p.depth)
}

/// A building's façade; returns how far its balconies stand out toward
/// the road (m).
fn check_facade(c: &mut Checker, f: &str, b: &BuildingSpec, facade: &FacadeSpec) -> f64 {
    let field = |name: &str| format!("{f}.building.facade.{name}");
    c.size(field("storey_height"), facade.storey_height, MAX_OBJECT_SIZE);
    c.size(field("window_spacing"), facade.window_spacing, MAX_OBJECT_SIZE);
    c.size(field("window_width"), facade.window_width, MAX_OBJECT_SIZE);
    c.size(field("window_height"), facade.window_height, MAX_OBJECT_SIZE);
    c.size(field("window_depth"), facade.window_depth, MAX_OBJECT_SIZE);
    c.within(field("balconies"), facade.balconies, 0.0, 1.0);
    c.size(field("balcony_depth"), facade.balcony_depth, MAX_OBJECT_SIZE);
    c.size(field("door_width"), facade.door_width, MAX_OBJECT_SIZE);
    c.size(field("door_height"), facade.door_height, MAX_OBJECT_SIZE);
    let head = facade.window_head();
    if facade.door_height > head {
        c.fail(
            field("door_height"),
            format!("must be at most the ground storey's window heads ({head} m), got {}", facade.door_height),
        );
    }
    let smaller = [
        ("window_width", facade.window_width, "window_spacing", facade.window_spacing),
        ("door_width", facade.door_width, "window_spacing", facade.window_spacing),
        ("window_height", facade.window_height, "storey_height", facade.storey_height),
        ("window_depth", facade.window_depth, "the building's depth", b.depth),
    ];
    for (name, v, other, bound) in smaller {
        if v >= bound {
            c.fail(field(name), format!("must be smaller than {other} ({bound} m), got {v}"));
        }
    }
    if facade.balconies > 0.0 {
        facade.balcony_depth
    } else {
        0.0
    }
}

/// A fence's sizes: posts apart, rails counted, pickets apart.
fn check_fence(c: &mut Checker, f: &str, fence: &FenceSpec) {
    let field = |name: &str| format!("{f}.fence.{name}");
    c.size(field("length"), fence.length, MAX_OBJECT_SIZE);
    c.size(field("height"), fence.height, MAX_OBJECT_SIZE);
    c.size(field("post_spacing"), fence.post_spacing, MAX_OBJECT_SIZE);
    if !(1..=MAX_RAILS).contains(&fence.rails) {
        c.fail(field("rails"), format!("must be from 1 to {MAX_RAILS}, got {}", fence.rails));
    }
    if let Some(p) = fence.picket_spacing {
        c.size(field("picket_spacing"), p, MAX_OBJECT_SIZE);
        if p.is_finite() && p < 2.0 * FenceSpec::PICKET_M {
            c.fail(
                field("picket_spacing"),
                format!(
                    "must leave a gap between pickets {} m wide: at least {} m, got {p}",
                    FenceSpec::PICKET_M,
                    2.0 * FenceSpec::PICKET_M
                ),
            );
        }
    }
    // The lowest rail and the top one must both fit.
    if fence.rails > 1 && fence.height.is_finite() && fence.height < fence.min_height() {
        c.fail(field("height"), format!("too low for {} rails: at least {} m", fence.rails, fence.min_height()));
    }
}

/// A lamp's sizes; returns its pole's radius: its arm reaches over the
/// road above the traffic.
fn check_lamp(c: &mut Checker, f: &str, l: &LampSpec) -> f64 {
    c.size(format!("{f}.lamp.radius"), l.radius, MAX_OBJECT_SIZE);
    c.size(format!("{f}.lamp.arm"), l.arm, MAX_OBJECT_SIZE);
    c.size(format!("{f}.lamp.height"), l.height, MAX_OBJECT_SIZE);
    if l.height.is_finite() && l.height < LAMP_CLEARANCE_M {
        c.fail(
            format!("{f}.lamp.height"),
            format!(
                "its arm must clear the road: at least {LAMP_CLEARANCE_M} m (a carriageway's usual headroom), got {}",
                l.height
            ),
        );
    }
    l.radius
}

/// The pieces a building with a façade is made of, at most: per storey the
/// layer below and above its windows and the piers between them, and a
/// balcony's two pieces at every window; at a door, the layer below the
/// windows broken once more and the piece over it; a plain one is one
/// piece.
fn building_parts(b: &BuildingSpec) -> f64 {
    b.facade.map_or(1.0, |f| {
        let storeys = (b.height / f.storey_height).floor();
        let windows = (b.length / f.window_spacing).floor();
        2.0 + storeys * (3.0 + windows) + storeys * windows * 2.0 + 2.0 * windows
    })
}

/// The object's one placement, `at` or `row`; returns the distance of its
/// nearest edge from the centreline (m), `None` where it cannot be told.
fn check_placement(c: &mut Checker, f: &str, o: &ObjectSpec, reach: f64) -> Option<f64> {
    match (&o.at, &o.row) {
        (Some(at), None) => {
            c.finite(format!("{f}.at.s"), at.s);
            c.within(format!("{f}.at.d"), at.d, -OBJECT_MARGIN, OBJECT_MARGIN);
            at.d.is_finite().then(|| at.d.abs() - reach)
        }
        (None, Some(row)) => {
            c.size(format!("{f}.row.offset"), row.offset, OBJECT_MARGIN);
            c.finite(format!("{f}.row.start"), row.start);
            c.positive(format!("{f}.row.spacing"), row.spacing);
            c.non_negative(format!("{f}.row.jitter"), row.jitter);
            c.within(format!("{f}.row.lateral_jitter"), row.lateral_jitter, 0.0, OBJECT_MARGIN);
            if c.finite(format!("{f}.row.end"), row.end) && row.end < row.start {
                c.fail(format!("{f}.row.end"), format!("{} is before start {}", row.end, row.start));
            }
            Some(row.offset - row.lateral_jitter - reach)
        }
        _ => {
            c.fail(f, "give exactly one of `at` (one object) and `row` (a row of them)");
            None
        }
    }
}
