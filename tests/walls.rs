//! Wall geometry: distance queries against brute force, corners, clipping.

use proptest::prelude::*;
use talus::math::{Vec2, vec2};
use talus::scenario::structures::weir_polygon;
use talus::terrain::profile::Profile;
use talus::terrain::walls::{BedFriction, WallOwner, Walls};

fn scene_walls() -> Walls {
    // A profile with a convex crest and a concave hollow, and a weir on it.
    let profile = Profile::new(
        &[
            (0.0, 1.0),
            (0.5, 0.7),
            (1.0, 0.75),
            (1.4, 0.3),
            (2.0, 0.2),
            (3.0, 0.0),
        ],
        "test",
    )
    .unwrap();
    let weir = weir_polygon(&profile, 2.3, 0.1, 0.05, 90f64.to_radians(), 0.3);
    let owner = WallOwner {
        name: "weir".into(),
        friction: BedFriction::None,
    };
    Walls::build(&profile, BedFriction::None, &[(owner, weir)], 0.05)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn closest_point_equals_brute_force(x in -0.1f64..3.1, dz in -0.06f64..0.06) {
        let walls = scene_walls();
        let z0 = walls.profile().z_at(x.clamp(0.0, 3.0)).unwrap();
        let p = vec2(x, z0 + dz);
        let brute = walls.closest_brute_force(p).unwrap();
        if brute.distance < 0.05 {
            let near = walls.closest_near(p).expect("a wall within the query radius is found");
            prop_assert!((near.distance - brute.distance).abs() < 1e-12);
            // The point is checked on its own: where two segments tie (a corner) the two
            // searches may name different points, but each must lie on the segment it names
            // and at the distance it gives.
            let on = walls.segments[near.segment as usize].closest_point(near.point);
            prop_assert!((on - near.point).norm() < 1e-12, "{:?} is off its segment", near.point);
            prop_assert!(((near.point - p).norm() - near.distance).abs() < 1e-12);
        }
        // Exhaustive check of the distance itself: sample every segment finely.
        let sampled = walls
            .segments
            .iter()
            .flat_map(|s| (0..=2000).map(move |k| s.a + (s.b - s.a) * (k as f64 / 2000.0)))
            .map(|q: Vec2| (q - p).norm())
            .fold(f64::INFINITY, f64::min);
        // The sample spacing is at most 0.6/2000 m, so sampling overestimates by ≤ 1.5e-4 m.
        prop_assert!(brute.distance <= sampled + 1e-12 && sampled - brute.distance < 1.5e-4);
    }
}

#[test]
fn convex_vertex_closest_point_is_the_vertex() {
    let walls = scene_walls();
    // Above the crest at (1.0, 0.75), inside the wedge of both segments' normals.
    let p = vec2(1.0, 0.78);
    let c = walls.closest_near(p).unwrap();
    assert!((c.point - vec2(1.0, 0.75)).norm() < 1e-12, "{:?}", c.point);
    assert!((c.distance - 0.03).abs() < 1e-12);
}

#[test]
fn bed_and_face_meet_at_a_weirs_foot_with_solid_behind_every_segment() {
    let walls = scene_walls();
    let z_foot = walls.profile().z_at(2.3).unwrap();
    let foot = vec2(2.3, z_foot);
    let theta = walls.profile().slope_at(2.3);
    let (t, n) = (
        vec2(theta.cos(), -theta.sin()),
        vec2(theta.sin(), theta.cos()),
    );
    // 1 cm upstream of the face and 1 cm above the bed, in the bed's frame: both walls are at
    // exactly 1 cm, and they are the only walls within 2 cm.
    let p = foot - t * 0.01 + n * 0.01;
    let c = walls.closest_near(p).unwrap();
    assert!((c.distance - 0.01).abs() < 1e-12, "{}", c.distance);
    let within: Vec<_> = walls
        .segments
        .iter()
        .filter(|s| (s.closest_point(p) - p).norm() < 0.0100001)
        .collect();
    assert_eq!(within.len(), 2, "bed and face: {within:?}");
    assert!(within.iter().any(|s| s.owner == 0) && within.iter().any(|s| s.owner == 1));
    // The ground under the weir is gone, the face stops at the ground: no segment pokes into
    // the solid.
    for s in &walls.segments {
        let mid = (s.a + s.b) * 0.5;
        assert!(
            !walls.inside_solid(mid + s.n * 1e-9),
            "segment {s:?} faces into the solid"
        );
        assert!(
            walls.inside_solid(mid - s.n * 1e-6),
            "segment {s:?} has no solid behind it"
        );
    }
    assert!(
        walls.inside_solid(vec2(2.32, z_foot + 0.05)),
        "inside the weir"
    );
    assert!(
        !walls.inside_solid(vec2(2.28, z_foot + 0.05)),
        "upstream of the weir"
    );
}

#[test]
fn signed_distance_is_negative_inside() {
    let walls = scene_walls();
    assert!(walls.signed_distance(vec2(0.5, 0.69)) < 0.0);
    assert!(walls.signed_distance(vec2(0.5, 0.71)) > 0.0);
}
